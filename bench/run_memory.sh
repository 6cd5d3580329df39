#!/usr/bin/env bash
# Peak resident memory of `hydroarc run`: the paper scenario for 10 s and for
# one hour, both with output.decimation = 100, and the 10 s run with every
# sample written. Bounded memory means the hour's peak is within a few MB of
# the 10 s run's. The hour takes 1-3 minutes of wall time.
#   bench/run_memory.sh [HYDROARC_BIN] [HOUR_S]
set -euo pipefail
bin=${1:-build/hydroarc}
hour=${2:-3600}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
peak() {  # the child's peak RSS [MB] (getrusage of the children: no extra tool)
  python3 -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print("%.1f" % (resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0))' "$@"
}
full=$(peak "$bin" run --quiet --out "$out/a")
short=$(peak "$bin" run --quiet --out "$out/b" --set output.decimation=100)
long=$(peak "$bin" run --quiet --out "$out/c" --set output.decimation=100 \
  --set simulation.duration_s="$hour")
printf 'peak RSS: 10 s every sample %s MB; decimation 100: 10 s %s MB, %s s %s MB\n' \
  "$full" "$short" "$hour" "$long"
printf 'machine: %s cores, %s\n' "$(nproc)" "$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
