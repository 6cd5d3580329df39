#!/usr/bin/env bash
# The cost of `hydroarc plot` of the paper run against the whole `hydroarc run`
# of it (issue 17's target: at most 3x), alternated, median of N each, the plot's
# CPU time (user + sys: steadier than wall time on a loaded machine), and where the
# plot's time goes (interpreter and imports, reading the time series, drawing and
# saving the figures, the report; of this tree's python/ package).
#   bench/run_plot_time.sh [HYDROARC_BIN] [N]
# HYDROARC_PYTHON_DIR=DIR: time the package in DIR instead of the one the binary runs
# (the source tree's python/ it was built from, or the installed one): the plot is then
# `PYTHONPATH=DIR python3 -m hydroarc.plot RUN`, which is what `hydroarc plot RUN` runs,
# and the breakdown is of DIR's package too.
set -euo pipefail
bin=${1:-build/hydroarc}
n=${2:-5}
src=$(cd "$(dirname "$0")/.." && pwd)
pydir=${HYDROARC_PYTHON_DIR:-}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
now() { date +%s.%N; }
plot() {
  if [[ -n "$pydir" ]]; then
    PYTHONPATH="$pydir" /usr/bin/python3 -m hydroarc.plot "$1"
  else
    "$bin" plot "$1"
  fi
}
# CPU seconds (user + sys) of a command and its children, from bash's `times`.
cpu() { ( "$@" > /dev/null; times ) | awk 'NR == 2 {gsub(/[ms]/, " "); print $1 * 60 + $2 + $3 * 60 + $4}'; }
runs=() plots=() cpus=()
for _ in $(seq "$n"); do
  t0=$(now); "$bin" run "$src/configs/paper.toml" --quiet --out "$out/run" > /dev/null; t1=$(now)
  c=$(cpu plot "$out/run"); t2=$(now)
  runs+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')")
  plots+=("$(awk -v a="$t1" -v b="$t2" 'BEGIN {print b - a}')")
  cpus+=("$c")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
r=$(median "${runs[@]}")
p=$(median "${plots[@]}")
printf 'hydroarc run %.3f s, hydroarc plot %.3f s (CPU %.2f s): plot / run = %.1f (median of %d)%s\n' \
  "$r" "$p" "$(median "${cpus[@]}")" "$(awk -v p="$p" -v r="$r" 'BEGIN {print p / r}')" "$n" \
  "${pydir:+, package $pydir}"
/usr/bin/python3 - "${pydir:-$src/python}" "$out/run" <<'PY'
import sys, time
t0 = time.perf_counter()
sys.path.insert(0, sys.argv[1])
from hydroarc import plot, report  # noqa: E402
t1 = time.perf_counter()
from pathlib import Path  # noqa: E402
d = Path(sys.argv[2])
if hasattr(plot, "load_run_traces"):
    tr = plot.load_run_traces(d)
    t2 = time.perf_counter()
    plot.plot_run(d, tr)
    figures = "the two figures in PNG and SVG"
else:  # an older package: plot_run reads the file again
    tr = plot.rundir.load_traces(plot.rundir.timeseries_path(d), plot.MAX_POINTS)
    t2 = time.perf_counter()
    plot.plot_run(d)
    figures = "reading it again and the two figures in PNG and SVG"
t3 = time.perf_counter()
report.write_report(d)
t4 = time.perf_counter()
print(f"  in one interpreter: imports {t1 - t0:.2f} s, reading timeseries.csv {t2 - t1:.2f} s, "
      f"{figures} {t3 - t2:.2f} s, report.html {t4 - t3:.2f} s")
PY
printf 'machine: %s cores, %s, load %s\n' "$(nproc)" \
  "$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)" "$(cut -d' ' -f1 /proc/loadavg)"
