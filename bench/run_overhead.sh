#!/usr/bin/env bash
# The cost of `hydroarc run`'s outputs: runs the paper scenario N times and
# reports the wall time of the whole process (simulation, timeseries.csv,
# summary.json, config.toml, start-up) against the simulation alone
# (wall_time_s of summary.json), median of N.
#   bench/run_overhead.sh [HYDROARC_BIN] [N] [extra run args...]
set -euo pipefail
bin=${1:-build/hydroarc}
n=${2:-9}
shift $(( $# >= 2 ? 2 : $# ))
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
quiet=()
"$bin" run --help 2>/dev/null | grep -q -- --quiet && quiet=(--quiet)  # older builds lack it
procs=() sims=()
for _ in $(seq "$n"); do
  t0=$(date +%s.%N)
  "$bin" run "${quiet[@]}" --out "$out/run" "$@" > /dev/null
  t1=$(date +%s.%N)
  procs+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')")
  sims+=("$(sed -n 's/.*"wall_time_s": \([0-9.e+-]*\).*/\1/p' "$out/run/summary.json")")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
p=$(median "${procs[@]}")
s=$(median "${sims[@]}")
printf 'hydroarc run x %d (%s): process %.3f s, simulation (wall_time_s) %.3f s, ratio %.2f\n' \
  "$n" "$bin" "$p" "$s" "$(awk -v p="$p" -v s="$s" 'BEGIN {print p / s}')"
printf 'machine: %s cores, %s\n' "$(nproc)" "$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
