#!/usr/bin/env bash
# Issue 17's probes: no input within the documented ranges crashes a command,
# nothing finished is replaced by accident, no temporary or lock is left, and
# the command line says what went wrong. Each check below failed before the
# change that added it (the issue's reproductions, made small).
source "$(dirname "$0")/cli_lib.sh"
short=(--set simulation.duration_s=0.2 --set simulation.window_start_s=0.1)
# Nothing of hydroarc's beside DIR but DIR itself: no .DIR.tmp.*, .DIR.lock, journal.
nothing_beside() { [ -z "$(ls -A "$(dirname "$1")" | grep "^\.$(basename "$1")\.")" ]; }

spec() {  # spec NAME SAMPLES [DRAW-LINES]: a small campaign of pid on the paper scenario
  printf '[campaign]\nname = "%s"\nbase = "%s/configs/paper.toml"\ntuned = ""\n' "$1" "$src"
  printf 'controllers = ["pid"]\nsamples = %s\nseed = 3\n' "$2"
  printf 'set = ["simulation.duration_s=0.2", "simulation.window_start_s=0.1"]\n'
  printf '[[draw]]\n%s\n' "${3:-key = \"plant.inertia_kgm2\"
dist = \"uniform\"
low = 0.9
high = 1.1
relative = true}"
}
spec a 4 > "$tmp/a.toml"
spec b 3 > "$tmp/b.toml"

# --- thread counts: capped at the machine and the work, said in the output
"$bin" campaign "$tmp/a.toml" --threads 100000 --quiet --out "$tmp/big" > "$tmp/big.out" 2>&1
check "campaign --threads 100000 exits 0 (was: abort, exit 134)" "[ $? -eq 0 ]"
check "the cap is said" "grep -q 'capped at' '$tmp/big.out'"
check "published, nothing left beside it" "[ -s '$tmp/big/runs.csv' ] && nothing_beside '$tmp/big'"

# --- sample counts checked against memory and disk before anything runs
"$bin" campaign "$tmp/a.toml" --set campaign.samples=1000000000 --quiet --out "$tmp/huge" \
  > /dev/null 2> "$tmp/huge.err"
check "1e9 samples: exit 2 with the estimate (was: std::bad_alloc)" \
  "[ $? -eq 2 ] && grep -q \"config key 'campaign.samples'\" '$tmp/huge.err' && grep -q 'GB of memory' '$tmp/huge.err'"
check "nothing created" "[ ! -e '$tmp/huge' ] && nothing_beside '$tmp/huge'"

# --- another spec's finished campaign is never replaced
sum_before=$(md5sum "$tmp/big/runs.csv")
"$bin" campaign "$tmp/b.toml" --quiet --out "$tmp/big" > /dev/null 2> "$tmp/other.err"
check "another spec into a finished campaign: exit 2" "[ $? -eq 2 ]"
check "the message names what it holds" "grep -q \"holds the finished campaign 'a'\" '$tmp/other.err'"
"$bin" campaign "$tmp/b.toml" --quiet --resume --out "$tmp/big" > /dev/null 2>&1
check "the same with --resume: exit 2 (was: silently replaced)" "[ $? -eq 2 ]"
check "the finished campaign is intact" "[ \"\$(md5sum '$tmp/big/runs.csv')\" = '$sum_before' ]"
check "and nothing left beside it" "nothing_beside '$tmp/big'"
"$bin" campaign "$tmp/a.toml" --quiet --out "$tmp/big" > /dev/null 2>&1
check "the same spec rerun into its own output replaces it" "[ $? -eq 0 ] && [ -s '$tmp/big/runs.csv' ]"

# --- lock files go away with their run
"$bin" run --out "$tmp/r" "${short[@]}" --quiet > /dev/null 2>&1
check "run: no lock file left" "[ $? -eq 0 ] && nothing_beside '$tmp/r'"

# --- --out . would be renamed away under the shell
mkdir "$tmp/here"
(cd "$tmp/here" && "$bin" run --out . "${short[@]}" --quiet > /dev/null 2> ../dot.err)
check "--out .: exit 2, the current directory untouched" \
  "[ $? -eq 2 ] && grep -q 'current directory' '$tmp/dot.err' && [ -z \"\$(ls -A '$tmp/here')\" ]"

# --- compare: a file-size limit and an impossible --out
mkdir -p "$tmp/suite"
printf '[scenario]\nname = "short"\n[simulation]\nduration_s = 0.2\nwindow_start_s = 0.1\n' \
  > "$tmp/suite/short.toml"
# 1 KB: the message on stderr fits, comparison.csv of six controllers does not.
(ulimit -f 1; "$bin" compare --suite "$tmp/suite" --tuned "" --quiet \
  --out "$tmp/cmp" > /dev/null 2> "$tmp/fsize.err")
rc=$?
check "compare under ulimit -f: a failure (exit 1), not SIGXFSZ (153)" "[ $rc -eq 1 ]"
check "the reason is named" "grep -q 'File too large' '$tmp/fsize.err'"
check "no temporaries left, nothing published" "[ ! -e '$tmp/cmp' ] && nothing_beside '$tmp/cmp'"
"$bin" compare --suite "$tmp/suite" --tuned "" --controller pid --quiet --out "$tmp/cmp" > /dev/null 2>&1
check "the next compare into it works" "[ $? -eq 0 ] && [ -s '$tmp/cmp/comparison.csv' ]"
echo stale > "$tmp/cmp/comparison_rms_error_rad.png"
"$bin" compare --suite "$tmp/suite" --tuned "" --controller pid --quiet --out "$tmp/cmp" > /dev/null 2>&1
check "compare publishes its directory whole (an earlier figure goes)" \
  "[ $? -eq 0 ] && [ ! -e '$tmp/cmp/comparison_rms_error_rad.png' ] && nothing_beside '$tmp/cmp'"
: > "$tmp/afile"
"$bin" compare --suite "$tmp/suite" --tuned "" --controller pid --out "$tmp/afile/x" \
  > /dev/null 2> "$tmp/nodir.err"
check "compare into an impossible --out fails before any simulation" \
  "[ $? -eq 1 ] && ! grep -q 'hydroarc compare: 1/' '$tmp/nodir.err'"

# --- a campaign whose every run failed
spec allfail 2 'key = "simulation.window_start_s"
dist = "uniform"
low = 0.5
high = 0.6' > "$tmp/allfail.toml"
"$bin" campaign "$tmp/allfail.toml" --quiet --out "$tmp/allfail" > "$tmp/allfail.out" 2> "$tmp/allfail.err"
check "every run failed: exit 1 (was 0)" "[ $? -eq 1 ] && grep -q 'every one of the 2 runs failed' '$tmp/allfail.err'"
check "its table says n/a, not nan" "grep -q 'n/a' '$tmp/allfail.out' && ! grep -qi 'nan' '$tmp/allfail.out'"

# --- a draw whose support maps past the largest double
# An unbounded key (its range is anyValue): every drawn value times 1e308 overflows.
spec inf 2 'key = "plant.added_inertia_phase_rad"
dist = "uniform"
low = 2.0
high = 3.0
scale = 1e308' > "$tmp/inf.toml"
"$bin" campaign "$tmp/inf.toml" --quiet --out "$tmp/inf" > /dev/null 2> "$tmp/inf.err"
check "a draw that overflows to inf is refused (exit 2)" "[ $? -eq 2 ] && grep -q 'draw.0' '$tmp/inf.err'"

# --- extreme plant values: refused by their own key, with a finite bound
for kv in plant.viscous_Nms_per_rad=1e300 plant.inertia_kgm2=1e-300 plant.bulk_modulus_Pa=1e300; do
  "$bin" run --out "$tmp/x" --set "$kv" --quiet > /dev/null 2> "$tmp/kv.err"
  rc=$?
  check "--set $kv: exit 2 naming ${kv%%=*}" \
    "[ $rc -eq 2 ] && grep -q \"config key '${kv%%=*}'\" '$tmp/kv.err'"
  check "--set $kv: no inf or nan in the message" "! grep -Eqi '\\b(inf|nan)\\b' '$tmp/kv.err'"
done
"$bin" run --out "$tmp/x" --set plant.bulk_modulus_Pa=1e11 --quiet > /dev/null 2> "$tmp/stiff.err"
check "a step past RK4's limit names the keys that set the fastest mode" \
  "[ $? -eq 2 ] && grep -q 'set most by .*plant.bulk_modulus_Pa' '$tmp/stiff.err'"

# --- honest status: a run saturated over a third of its window is not "ok"
sat=(--set reference.amplitude_rad=0.8 --set reference.frequency_rad_s=6
  --set simulation.duration_s=2 --set simulation.window_start_s=1)
"$bin" run --out "$tmp/sat" "${sat[@]}" --quiet > /dev/null 2>&1
check "a saturated run: status saturated (was ok), its window fraction stated" \
  "grep -q '\"status\": \"saturated\"' '$tmp/sat/summary.json' && grep -q '\"saturated_window_fraction\": 0.3' '$tmp/sat/summary.json'"
"$bin" run --out "$tmp/sat" "${sat[@]}" --set simulation.saturation_limit=0.5 --quiet > /dev/null 2>&1
check "simulation.saturation_limit sets the bound" "! grep -q '\"status\": \"saturated\"' '$tmp/sat/summary.json'"

# --- the command line guides
"$bin" runn > /dev/null 2> "$tmp/typo.err"
check "a mistyped command: exit 2, did you mean" "[ $? -eq 2 ] && grep -q \"did you mean 'run'\" '$tmp/typo.err'"
"$bin" campaign "$tmp/a.toml" --controller pid --out "$tmp/c2" > /dev/null 2> "$tmp/needs.err"
check "campaign --controller without --print-scenario: exit 2 (was ignored)" \
  "[ $? -eq 2 ] && [ ! -e '$tmp/c2' ] && grep -q 'print-scenario' '$tmp/needs.err'"
"$bin" run --with "$src/configs/tuned/1khz/pid.toml" --out "$tmp/w" "${short[@]}" --quiet \
  > /dev/null 2> "$tmp/with.err"
check "--with gains of another control period: exit 2 naming it" \
  "[ $? -eq 2 ] && grep -q 'control_period_s = 0.001' '$tmp/with.err' && [ ! -e '$tmp/w' ]"
"$bin" run --with "$src/configs/tuned/1khz/pid.toml" --force-gains --out "$tmp/w" "${short[@]}" \
  --quiet > /dev/null 2>&1
check "--force-gains applies them" "[ $? -eq 0 ] && grep -q '^type = \"pid\"' '$tmp/w/config.toml'"
"$bin" run "$src/configs/suite/s2_sensors.toml" --with "$src/configs/tuned/1khz/pid.toml" \
  --out "$tmp/w2" "${short[@]}" --quiet > /dev/null 2>&1
check "--with gains of the run's own profile: accepted" "[ $? -eq 0 ]"
"$bin" keys plnt > /dev/null 2> "$tmp/keys.err"
check "keys PREFIX of no key: exit 2, did you mean" "[ $? -eq 2 ] && grep -q \"did you mean 'plant'\" '$tmp/keys.err'"
"$bin" keys plant.valve. | cut -d' ' -f1 > "$tmp/valve_keys"
check "keys PREFIX lists only those keys" \
  "[ -s '$tmp/valve_keys' ] && ! grep -qv '^plant\\.valve\\.' '$tmp/valve_keys'"
check "list controllers names all six" "[ \$(\"$bin\" list controllers | wc -l) -eq 6 ]"
check "list profiles of the shipped suite" \
  "\"$bin\" list profiles --suite '$src/configs/suite' | grep -q '^1khz .*control period 0.001 s'"
"$bin" run --controller arc --out "$tmp/rc" "${short[@]}" --quiet > /dev/null 2>&1
check "run --controller NAME" "[ $? -eq 0 ] && grep -q '^type = \"arc\"' '$tmp/rc/config.toml'"
check "every command's --help ends with an example" \
  "for c in run tune compare campaign plot keys list diff; do \"$bin\" \$c --help | grep -q '^Example: hydroarc '\$c || exit 1; done"
# bash completion: commands, and --set KEY= from hydroarc keys.
(
  PATH="$(dirname "$bin"):$PATH"
  source "$src/share/hydroarc-completion.bash"
  COMP_WORDS=(hydroarc camp); COMP_CWORD=1; _hydroarc
  [ "${COMPREPLY[*]}" = campaign ] || exit 1
  COMP_WORDS=(hydroarc run --set plant.inertia_k); COMP_CWORD=3; _hydroarc
  [ "${COMPREPLY[*]}" = plant.inertia_kgm2= ]
) 2> /dev/null
check "bash completion: commands and --set keys" "[ $? -eq 0 ]"
# --- a --set the chosen controller never reads: a warning, the run unchanged
"$bin" run --out "$tmp/unread" "${short[@]}" --set pid.kp=3 --quiet > /dev/null 2> "$tmp/unread.err"
check "run nnarc --set pid.kp: exit 0 with a warning naming the key and its reader" \
  "[ $? -eq 0 ] && grep -q 'warning: --set pid.kp=3 has no effect: controller nnarc never reads it (read by pid only)' '$tmp/unread.err'"
"$bin" run --controller pid --out "$tmp/unread2" "${short[@]}" --set controller.adapt=false \
  --quiet > /dev/null 2> "$tmp/unread2.err"
check "pid --set controller.adapt: warned (the switch of the adaptive controllers)" \
  "grep -q 'controller pid never reads it (read by nnarc, nnarc_state, arc, nnarc_dc only)' '$tmp/unread2.err'"
"$bin" run --controller nnarc_dc --out "$tmp/unread4" "${short[@]}" --set controller.adapt=false \
  --quiet > /dev/null 2> "$tmp/unread4.err"
check "nnarc_dc --set controller.adapt: read, no warning (was: nnarc's switch only)" \
  "[ \$? -eq 0 ] && [ ! -s '$tmp/unread4.err' ]"
"$bin" run --controller nnarc_dc --out "$tmp/renamed" "${short[@]}" --set nnarc_dc.adapt=false \
  --quiet > /dev/null 2> "$tmp/renamed.err"
check "the old nnarc_dc.adapt: exit 2 naming its new name" \
  "[ \$? -eq 2 ] && grep -q \"config key 'nnarc_dc.adapt'.*renamed to controller.adapt\" '$tmp/renamed.err' && [ ! -e '$tmp/renamed' ]"
# NNARC's gains moved from controller.* to nnarc.* (issue 18): the old names refused, saying so.
"$bin" run --out "$tmp/renamed2" "${short[@]}" --set controller.lambda=100 --quiet \
  > /dev/null 2> "$tmp/renamed2.err"
check "--set controller.lambda: exit 2 naming nnarc.lambda" \
  "[ \$? -eq 2 ] && grep -q \"config key 'controller.lambda'.*no such key: renamed to nnarc.lambda (\" '$tmp/renamed2.err' && [ ! -e '$tmp/renamed2' ]"
printf '[controller]\ntype = "drc"\n\n[controller.f2]\ngamma = 3.0\n' > "$tmp/old_gains.toml"
"$bin" run "$tmp/old_gains.toml" --out "$tmp/renamed3" "${short[@]}" --quiet \
  > /dev/null 2> "$tmp/renamed3.err"
check "a file with [controller.f2]: exit 2 naming nnarc.f2.gamma" \
  "[ \$? -eq 2 ] && grep -q 'renamed to nnarc.f2.gamma' '$tmp/renamed3.err' && [ ! -e '$tmp/renamed3' ]"
"$bin" keys controller.f2 > /dev/null 2> "$tmp/renamed4.err"
check "keys controller.f2: exit 2 naming nnarc.f2" \
  "[ \$? -eq 2 ] && grep -q \"no key begins with 'controller.f2': renamed to nnarc.f2 (\" '$tmp/renamed4.err'"
"$bin" run --controller pid --out "$tmp/unread3" "${short[@]}" --set pid.kp=3 \
  --set plant.inertia_kgm2=0.9 --quiet > /dev/null 2> "$tmp/unread3.err"
check "a key the controller reads, or a plant key: no warning" "[ ! -s '$tmp/unread3.err' ]"
"$bin" run --controller pid --out "$tmp/unread5" "${short[@]}" --set nnarc.robust_gain=nonlinear \
  --quiet > /dev/null 2> "$tmp/unread5.err"
check "pid --set nnarc.robust_gain (a choice of the nnarc gains): warned" \
  "grep -q 'nnarc.robust_gain=nonlinear has no effect: controller pid never reads it' '$tmp/unread5.err'"
"$bin" campaign "$tmp/a.toml" --set arc.k2=2 --set campaign.samples=1 --quiet --out "$tmp/unread4" \
  > /dev/null 2> "$tmp/unread4.err"
check "campaign of pid --set arc.k2: warned, campaign.samples not" \
  "grep -q 'arc.k2=2 has no effect' '$tmp/unread4.err' && ! grep -q 'campaign.samples' '$tmp/unread4.err'"
# --- hydroarc diff: two runs or comparisons side by side (exit as diff(1))
"$bin" run --out "$tmp/da" "${short[@]}" --quiet > /dev/null 2>&1
"$bin" run --out "$tmp/db" "${short[@]}" --quiet > /dev/null 2>&1
"$bin" run --out "$tmp/dc" "${short[@]}" --set reference.amplitude_rad=0.4 --quiet > /dev/null 2>&1
"$bin" diff "$tmp/da" "$tmp/db" > "$tmp/dab.out" 2>&1
check "diff of two runs of one scenario: exit 0, identical series" \
  "[ $? -eq 0 ] && grep -q '^time series: identical' '$tmp/dab.out' && grep -q '^no difference' '$tmp/dab.out'"
"$bin" diff "$tmp/da" "$tmp/dc" > "$tmp/dac.out" 2>&1
check "diff with another amplitude: exit 1, the key, the metrics and the first differing sample" \
  "[ $? -eq 1 ] && grep -q 'reference.amplitude_rad: 0.5 -> 0.4' '$tmp/dac.out' && grep -Eq '^  rms_error_rad .*[*]$' '$tmp/dac.out' && grep -q '^time series: first difference at row 0, t = 0 s, column u' '$tmp/dac.out'"
mkdir -p "$tmp/suite1"
printf '[scenario]\nname = "short"\n[simulation]\nduration_s = 0.2\nwindow_start_s = 0.1\n' > "$tmp/suite1/short.toml"
"$bin" compare --suite "$tmp/suite1" --tuned "" --controller pid --controller arc --quiet --out "$tmp/ca" > /dev/null 2>&1
"$bin" compare --suite "$tmp/suite1" --tuned "" --controller pid --quiet --out "$tmp/cb" > /dev/null 2>&1
"$bin" diff "$tmp/ca" "$tmp/cb" > "$tmp/cab.out" 2>&1
check "diff of two comparisons: exit 1, the pair only one has" \
  "[ $? -eq 1 ] && grep -q '^short / arc: only in A' '$tmp/cab.out' && ! grep -q 'short / pid' '$tmp/cab.out'"
"$bin" diff "$tmp/da" "$tmp/ca" > /dev/null 2> "$tmp/dbad.err"
check "diff of a run and a comparison: exit 2, saying so" \
  "[ $? -eq 2 ] && grep -q 'give two of one kind' '$tmp/dbad.err'"
# --- compare and tune act on SIGTERM/SIGINT inside a run (the stop token in the
# closed loop): a one-hour scenario is stopped in well under its run, with exit
# 128 + signal, nothing published and the earlier result intact. The bound (20 s)
# is generous: the loop reads the token every 1024 samples (bench/run_stop_latency.sh
# measures the latency).
mkdir -p "$tmp/suite_long"
printf '[scenario]\nname = "long"\n[simulation]\nduration_s = 3600.0\nwindow_start_s = 1.0\n' \
  > "$tmp/suite_long/long.toml"
# stop_probe SIG ERR CMD...: runs CMD in the background, signals it after 1.5 s;
# sets rc (its exit code) and took (seconds from the signal to its exit).
stop_probe() {
  local sig=$1 err=$2
  shift 2
  "$@" > /dev/null 2> "$err" &
  local p=$!
  sleep 1.5
  local start
  start=$(date +%s)
  kill -"$sig" $p
  wait $p
  rc=$?
  took=$(($(date +%s) - start))
}
cp -r "$tmp/ca" "$tmp/ca_before"
stop_probe TERM "$tmp/cstop.err" "$bin" compare --suite "$tmp/suite_long" --tuned "" \
  --controller pid --quiet --out "$tmp/ca"
check "compare: SIGTERM inside a one-hour run exits 143 within 20 s (took ${took} s)" \
  "[ $rc -eq 143 ] && [ $took -le 20 ]"
check "compare: says so, nothing published, the earlier comparison intact, no temporary" \
  "grep -q 'interrupted by SIGTERM' '$tmp/cstop.err' && diff -r '$tmp/ca_before' '$tmp/ca' > /dev/null && nothing_beside '$tmp/ca'"
stop_probe INT "$tmp/tstop.err" "$bin" tune --config "$tmp/suite_long/long.toml" --controller pid \
  --budget 5 --quiet --out "$tmp/tuned_stop"
check "tune: SIGINT inside a one-hour run exits 130 within 20 s (took ${took} s)" \
  "[ $rc -eq 130 ] && [ $took -le 20 ]"
check "tune: says so and writes no profile" \
  "grep -q 'interrupted by SIGINT' '$tmp/tstop.err' && [ ! -e '$tmp/tuned_stop/long' ]"
exit $fail
