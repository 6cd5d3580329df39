#!/usr/bin/env bash
# The paper scenario's loop stepped from Octave through hydroarc_mex, timed
# against the command line and against a loop written in plain Octave:
#   bench/run_octave_loop.sh [BUILD_DIR]     (default: build; REPS=3, PURE_S=1)
# 1. `hydroarc run configs/paper.toml` (NNARC, 10 s = 100 000 samples): the
#    whole command's time and its wall_time_s (the simulation alone), median of REPS.
# 2. examples/octave/paper_loop.m on the same scenario: per sample, the plant's
#    state, measure, reference, the controller's step and the plant's advance,
#    each a MEX call from the Octave loop; median of REPS.
# 3. The ratio the issue asks for, on one scenario both loops can run: the
#    paper scenario with controller.type = pid over PURE_S seconds, the MEX loop
#    (paper_loop.m) against bench/octave/pure_octave_pid_loop.m (plant, RK4 and
#    PID in plain Octave; there is no Octave NNARC to compare with), after
#    checking that both give the same RMS error.
# Not a test: the numbers depend on the machine and its load (docs/matlab.md).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(readlink -f "${1:-$src/build}")
reps=${REPS:-3}
pure_s=${PURE_S:-1}
bin="$build/hydroarc"
mexdir="$build/matlab"
[ -x "$bin" ] && [ -f "$mexdir/hydroarc_mex.mex" ] ||
  { echo "run_octave_loop: build hydroarc and hydroarc_mex first (cmake --build $build)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(octave-cli --version | head -1)"
for i in $(seq "$reps"); do
  t0=$(date +%s.%N)
  "$bin" run "$src/configs/paper.toml" --out "$tmp/run$i" --quiet > /dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }' >> "$tmp/cli_total"
  sed -n 's/.*"wall_time_s": \([0-9.e+-]*\).*/\1/p' "$tmp/run$i/summary.json" >> "$tmp/cli_sim"
  rm -rf "$tmp/run$i"
done
cli_total=$(median < "$tmp/cli_total")
cli_sim=$(median < "$tmp/cli_sim")

cd "$src"
octave-cli --norc --quiet --no-history --eval "
  addpath('$mexdir'); addpath('$src/examples/octave'); addpath('$src/bench/octave');
  w = zeros($reps, 1);
  for i = 1:$reps, [s, c, w(i)] = paper_loop('configs/paper.toml'); end
  printf('mex_loop %.6f %.17g\n', median(w), s.rms_error_rad);
  pid = {'controller.type', 'pid'; 'simulation.duration_s', $pure_s; 'simulation.window_start_s', $pure_s / 2};
  wm = zeros($reps, 1);
  for i = 1:$reps, [sm, cm, wm(i)] = paper_loop('', pid); end
  [cp, wp] = pure_octave_pid_loop($pure_s);
  sp = hydroarc_mex('metrics', cp, $pure_s / 2);
  printf('pid %d %.6f %.6f %.17g %.17g\n', numel(cm.t), median(wm), wp, sm.rms_error_rad, sp.rms_error_rad);
" > "$tmp/octave.out"
read -r _ mex_loop mex_rms < <(grep '^mex_loop' "$tmp/octave.out")
read -r _ pid_n pid_mex pid_pure rms_mex rms_pure < <(grep '^pid' "$tmp/octave.out")

awk -v ct="$cli_total" -v cs="$cli_sim" -v ml="$mex_loop" -v rms="$mex_rms" -v n="$pid_n" \
    -v pm="$pid_mex" -v pp="$pid_pure" -v rm="$rms_mex" -v rp="$rms_pure" -v reps="$reps" 'BEGIN {
  printf "paper scenario (NNARC, 100000 samples), median of %d:\n", reps
  printf "  hydroarc run (whole command, 40 MB CSV)   %8.3f s\n", ct
  printf "  hydroarc run wall_time_s (simulation)     %8.3f s\n", cs
  printf "  Octave loop, MEX step (paper_loop.m)      %8.3f s  (%.1f us/sample; %.0fx the CLI command, %.0fx its simulation; RMS %.6g rad)\n", ml, ml / 100000 * 1e6, ml / ct, ml / cs, rms
  printf "paper scenario with controller.type = pid, %d samples:\n", n
  printf "  Octave loop, MEX step                     %8.3f s  (%.1f us/sample)\n", pm, pm / n * 1e6
  printf "  pure-Octave loop (plant, RK4, PID)        %8.3f s  (%.1f us/sample)\n", pp, pp / n * 1e6
  printf "  ratio pure Octave / MEX step              %8.1fx   (RMS %.17g vs %.17g rad: %s)\n", pp / pm, rp, rm, (rp == rm) ? "the same" : "DIFFERENT"
}'
