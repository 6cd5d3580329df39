#!/usr/bin/env bash
# How fast each command acts on SIGTERM and SIGINT (issue 17: within about a
# second at any point): starts a long run, compare, campaign and tune, sends
# the signal after DELAY seconds, and reports the time to exit, the exit code
# (128 + signal) and whether anything was left beside the output directory.
#   bench/run_stop_latency.sh [HYDROARC_BIN] [DELAY_S]
set -uo pipefail
bin=${1:-build/hydroarc}
delay=${2:-3}
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
long=(--set simulation.duration_s=600)
printf '[campaign]\nname = "long"\nbase = "%s/configs/paper.toml"\ntuned = ""\n' "$src" > "$tmp/c.toml"
printf 'controllers = ["pid", "nnarc"]\nsamples = 1000\nseed = 1\n' >> "$tmp/c.toml"
printf '[[draw]]\nkey = "plant.inertia_kgm2"\ndist = "uniform"\nlow = 0.9\nhigh = 1.1\nrelative = true\n' >> "$tmp/c.toml"
mkdir -p "$tmp/suite"
printf '[simulation]\nduration_s = 600.0\n' > "$tmp/suite/long.toml"
probe() {  # probe NAME SIGNAL OUT ARGS...
  local name=$1 sig=$2 out=$3
  shift 3
  "$bin" "$@" --quiet --out "$out" > /dev/null 2>&1 &
  local pid=$!
  sleep "$delay"
  local t0
  t0=$(date +%s.%N)
  kill -s "$sig" "$pid"
  wait "$pid"
  local rc=$?
  local t1
  t1=$(date +%s.%N)
  local left
  left=$(ls -A "$(dirname "$out")" | grep -c "^\.$(basename "$out")\." || true)
  printf '%-9s %-7s exit %3d after %.2f s; %s left beside the directory\n' "$name" "$sig" "$rc" \
    "$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')" "$left"
}
for sig in TERM INT; do
  probe run "$sig" "$tmp/run_$sig" run "${long[@]}"
  probe compare "$sig" "$tmp/cmp_$sig" compare --suite "$tmp/suite" --tuned "" --controller pid
  probe campaign "$sig" "$tmp/camp_$sig" campaign "$tmp/c.toml"
  probe tune "$sig" "$tmp/tune_$sig" tune --config "$tmp/suite/long.toml" --controller pid --budget 5
done
printf 'machine: %s cores, load %s\n' "$(nproc)" "$(cut -d' ' -f1 /proc/loadavg)"
