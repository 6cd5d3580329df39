#!/usr/bin/env bash
# End-to-end checks of `hydroarc tune` and `hydroarc compare` (short runs): the
# files they write (one folder per tuning profile), the tuned fragment feeding
# `run --with` and `compare`, each scenario's profile picked by its control
# period and declared nominal model, the same bits with 1 or N threads, and exit
# code 2 with nothing written on bad input.
source "$(dirname "$0")/cli_lib.sh"
short=(--set simulation.duration_s=0.3 --set simulation.window_start_s=0.15)

# A tiny suite of two scenario files.
mkdir -p "$tmp/suite"
cp "$src/configs/paper.toml" "$tmp/suite/a_paper.toml"
printf '[scenario]\nname = "heavy"\n[disturbance]\noffset_Nm = 60.0\n' > "$tmp/suite/b_heavy.toml"

# The 10 kHz profile: the suite's files run at 10 kHz with the paper's declared model.
"$bin" tune --controller pid --controller drc --config "$src/configs/tuning/10khz.toml" --budget 6 \
  --out "$tmp/tuned" "${short[@]}" > "$tmp/tune_stdout" 2>&1
check "tune exits 0" "[ $? -eq 0 ]"
p="$tmp/tuned/10khz"
# Progress on stderr (not a terminal here: plain lines), one step per simulation
# of the budget of every controller: 6 x 2.
check "tune reports progress, budget x controllers" \
  "grep -Eq '^hydroarc tune: 12/12 done in [0-9hms]+\$' '$tmp/tune_stdout'"
check "tune writes the profile's folder" "[ -d '$p' ] && [ \$(ls '$tmp/tuned' | wc -l) -eq 1 ]"
check "tune writes pid.toml" "[ -s '$p/pid.toml' ]"
check "tune writes drc.toml" "[ -s '$p/drc.toml' ]"
check "tune writes profile.toml" "grep -q '^control_period_s = 1e-04' '$p/profile.toml'"
check "profile.toml holds the declared model" "grep -q '^b2_nominal = 8527.0' '$p/profile.toml'"
check "only the asked controllers" "[ ! -e '$p/nnarc.toml' ]"
check "fragment states the profile" "grep -q \"for the profile '10khz'\" '$p/pid.toml'"
check "fragment states the tuning scenario" "grep -q '^# Tuning scenario: .*configs/tuning/10khz.toml' '$p/pid.toml'"
check "fragment states the plant-derived start" "grep -q '^# Start: plant-derived (w_h = 5804 rad/s' '$p/pid.toml'"
check "fragment states the budget" "grep -q 'budget 6 closed-loop simulations (spent: 6' '$p/pid.toml'"
check "fragment states the cost" "grep -q '# Cost: J = rms_error_rad' '$p/pid.toml'"
check "fragment names its controller" "grep -q '^type = \"pid\"' '$p/pid.toml'"
check "fragment holds the priors" "grep -q '^initial_output = 8527.0' '$p/drc.toml'"
check "tune prints the profile" "grep -q '^  profile 10khz ' '$tmp/tune_stdout'"
check "no temporary files left" "[ -z \"\$(find '$tmp/tuned' -name '*tmp*')\" ]"

"$bin" run "$src/configs/paper.toml" --with "$p/pid.toml" --out "$tmp/run_pid" \
  "${short[@]}" > "$tmp/run_stdout" 2>&1
check "run --with a tuned fragment exits 0" "[ $? -eq 0 ]"
check "run used the pid" "grep -q \"controller 'pid'\" '$tmp/run_stdout'"
check "resolved config records the type" "grep -q '^type = \"pid\"' '$tmp/run_pid/config.toml'"

# Every controller the binary has (controller.type's choices), on the suite's 2 files.
ncontrollers=$("$bin" keys | grep '^controller.type' | sed -e 's/ - .*//' -e 's/.*allowed//' | grep -o '"[a-z_]*"' | wc -l)
nruns=$((2 * ncontrollers))
for n in 1 2; do
  "$bin" compare --suite "$tmp/suite" --tuned "$tmp/tuned" --threads $n --out "$tmp/cmp$n" \
    "${short[@]}" > "$tmp/cmp_stdout$n" 2> "$tmp/cmp_stderr$n"
  check "compare --threads $n exits 0" "[ $? -eq 0 ]"
done
# Progress: plain lines on stderr when it is not a terminal, none on stdout, none
# with --quiet; the results do not depend on it.
check "compare progress ends with 'done in'" \
  "tail -1 '$tmp/cmp_stderr2' | grep -Eq \"^hydroarc compare: $nruns/$nruns done in [0-9hms]+\\\$\""
check "compare progress only on stderr" "! grep -q 'done in' '$tmp/cmp_stdout2'"
check "no terminal control characters in the log" "! grep -q \$'\\r' '$tmp/cmp_stderr2'"
"$bin" compare --suite "$tmp/suite" --tuned "$tmp/tuned" --threads 2 --quiet --out "$tmp/cmpq" \
  "${short[@]}" > "$tmp/cmp_stdoutq" 2> "$tmp/cmp_stderrq"
check "compare --quiet exits 0" "[ $? -eq 0 ]"
check "compare --quiet prints no progress" "[ ! -s '$tmp/cmp_stderrq' ]"
check "compare --quiet: same csv bits" "cmp -s '$tmp/cmp2/comparison.csv' '$tmp/cmpq/comparison.csv'"
check "compare --quiet: same stdout table" \
  "diff <(tail -n +2 '$tmp/cmp_stdout2') <(tail -n +2 '$tmp/cmp_stdoutq') > /dev/null"
"$bin" tune --controller pid --config "$src/configs/tuning/10khz.toml" --budget 2 --quiet \
  --out "$tmp/tunedq" "${short[@]}" > /dev/null 2> "$tmp/tune_stderrq"
check "tune --quiet exits 0" "[ $? -eq 0 ]"
check "tune --quiet prints no progress" "[ ! -s '$tmp/tune_stderrq' ]"
check "comparison.csv written" "[ -s '$tmp/cmp1/comparison.csv' ]"
check "comparison.md written" "[ -s '$tmp/cmp1/comparison.md' ]"
check "one row per controller and scenario" "[ \$(wc -l < '$tmp/cmp1/comparison.csv') -eq $((nruns + 1)) ]"
# The run's identity, the schema's comparison fields (the first ones here; all of them
# and their order: Comparison.ReducedSuiteHasTheTableShapeAndFiniteValues), the
# comparison's own columns.
check "csv header" "head -1 '$tmp/cmp1/comparison.csv' | grep -q '^controller,scenario,upper_bound,gains,profile,rms_error_rad,max_error_rad,max_abs_u_V,.*,rms_error_counts,unstable,chattering,rms_ratio_to_best,max_ratio_to_best,best,status$'"
check "tuned gains used for pid" "grep -q '^pid,a_paper,0,tuned,10khz,' '$tmp/cmp1/comparison.csv'"
check "defaults used for nnarc" "grep -q '^nnarc,a_paper,0,default,10khz,' '$tmp/cmp1/comparison.csv'"
check "md names the profile" "grep -q 'tuned (10khz)' '$tmp/cmp1/comparison.md'"
check "upper bound marked" "grep -q '^nnarc_state,a_paper,1,' '$tmp/cmp1/comparison.csv'"
check "no nan in the table" "! grep -qi 'nan' '$tmp/cmp1/comparison.csv'"
check "same bits with 1 and 2 threads (csv)" "cmp -s '$tmp/cmp1/comparison.csv' '$tmp/cmp2/comparison.csv'"
check "same bits with 1 and 2 threads (md)" "cmp -s '$tmp/cmp1/comparison.md' '$tmp/cmp2/comparison.md'"

bad() {  # name, expected text, args...
  local name=$1 key=$2
  shift 2
  local dir="$tmp/bad_$RANDOM"
  "$bin" "$@" --out "$dir" > "$tmp/bad_stdout" 2> "$tmp/bad_stderr"
  local rc=$?
  check "$name: exit 2" "[ $rc -eq 2 ]"
  check "$name: message names $key" "grep -q -- '$key' '$tmp/bad_stderr'"
  check "$name: no output" "[ ! -e '$dir' ]"
  check "$name: no progress line" "! grep -q 'done in' '$tmp/bad_stderr'"
}
bad "unknown controller" "--controller" tune --controller lqr --budget 2 "${short[@]}"
tc=(--config "$src/configs/tuning/10khz.toml")
bad "bad budget" "--budget" tune "${tc[@]}" --controller pid --budget 0 "${short[@]}"
bad "bad tuning key" "pid.kp" tune "${tc[@]}" --controller pid --budget 2 --set pid.kp=-1
bad "missing tuning file" "nope.toml" tune --config "$tmp/nope.toml" --budget 2
bad "empty suite" "--suite" compare --suite "$tmp/nothing_here" "${short[@]}"
bad "bad override in compare" "simulation.duration_s" compare --suite "$tmp/suite" \
  --set simulation.duration_s=-1
bad "bad controller.type" "controller.type" run "$src/configs/paper.toml" \
  --set controller.type=lqr
printf '[controller]\ntype = "arc"\n' > "$tmp/wrong.toml"
mkdir -p "$tmp/wrongdir/10khz" && cp "$tmp/wrong.toml" "$tmp/wrongdir/10khz/pid.toml"
cp "$p/profile.toml" "$tmp/wrongdir/10khz/"
bad "tuned file for another controller" "controller.type" compare --suite "$tmp/suite" \
  --tuned "$tmp/wrongdir" --controller pid "${short[@]}"
# --tuned that does not exist or holds no gains once meant: silently the defaults.
bad "--tuned that does not exist" "--tuned" compare --suite "$tmp/suite" --tuned "$tmp/nope" \
  "${short[@]}"
mkdir -p "$tmp/no_profiles"
cp "$p/pid.toml" "$tmp/no_profiles/"   # the old flat layout: no profile folder
bad "--tuned without profiles" "--tuned" compare --suite "$tmp/suite" --tuned "$tmp/no_profiles" \
  "${short[@]}"
mkdir -p "$tmp/no_gains/10khz" && cp "$p/profile.toml" "$tmp/no_gains/10khz/"
bad "--tuned whose profile has no gains" "--tuned" compare --suite "$tmp/suite" \
  --tuned "$tmp/no_gains" "${short[@]}"
# Each scenario's profile: the same control period and declared nominal model.
mkdir -p "$tmp/suite2"
cp "$tmp/suite/a_paper.toml" "$tmp/suite2/"
printf '[simulation]\ncontrol_period_s = 1e-3\n' > "$tmp/suite2/c_slow.toml"
bad "no profile for a control period" "c_slow.toml: simulation.control_period_s" compare \
  --suite "$tmp/suite2" --tuned "$tmp/tuned" "${short[@]}"
check "no-match message names the period and the profiles" \
  "grep -q \"= 0.001: .*none matches. Profiles: 10khz (control period 1e-04 s)\" '$tmp/bad_stderr'"
printf '[controller]\nb2_nominal = 9000.0\n' > "$tmp/suite2/c_slow.toml"
bad "no profile for a declared model" "(control period 1e-04 s, controller.b2_nominal = 8527, the" \
  compare --suite "$tmp/suite2" --tuned "$tmp/tuned" "${short[@]}"
mkdir -p "$tmp/twice" && cp -r "$p" "$tmp/twice/a" && cp -r "$p" "$tmp/twice/b"
bad "two matching profiles" "2 match (a, b)" compare --suite "$tmp/suite" --tuned "$tmp/twice" \
  "${short[@]}"
# tune: every file of configs/tuning by default (one folder each); a folder
# tuned for another declared model is not mixed into; two files of one stem.
(cd "$src" && "$bin" tune --quiet --controller pid --budget 1 --out "$tmp/all" "${short[@]}" \
  > /dev/null 2>&1)
check "tune defaults to every file of configs/tuning" \
  "[ \$(ls '$src/configs/tuning'/*.toml | wc -l) -eq \$(ls -d '$tmp/all'/*/ | wc -l) ] && [ -s '$tmp/all/1khz/pid.toml' ] && [ -s '$tmp/all/soft_1khz/profile.toml' ]"
(cd "$tmp" && "$bin" tune --quiet --controller pid --budget 1 --out "$tmp/none" > /dev/null \
  2> "$tmp/none_stderr")
check "tune without configs/tuning or --config: exit 2" "[ $? -eq 2 ] && grep -q -- '--config' '$tmp/none_stderr' && [ ! -e '$tmp/none' ]"
cp "$p/pid.toml" "$tmp/pid_before"
"$bin" tune --quiet --controller pid --budget 1 "${tc[@]}" --set controller.b2_nominal=9000 \
  --out "$tmp/tuned" "${short[@]}" > /dev/null 2> "$tmp/mix_stderr"
check "tune into a profile tuned for another model: exit 2" "[ $? -eq 2 ] && grep -q -- \"'--out'\" '$tmp/mix_stderr'"
check "... and the profile is left as it was" "cmp -s '$tmp/pid_before' '$p/pid.toml'"
mkdir -p "$tmp/x1" "$tmp/x2" && cp "$src/configs/tuning/10khz.toml" "$tmp/x1/t.toml" && cp "$src/configs/tuning/10khz.toml" "$tmp/x2/t.toml"
bad "two tuning files of one stem" "--config" tune --controller pid --budget 1 \
  --config "$tmp/x1/t.toml" --config "$tmp/x2/t.toml" "${short[@]}"
# The default gains folder is 'tuned' beside the suite's folder, whatever the
# working directory ($tmp/suite -> $tmp/tuned).
(cd / && "$bin" compare --quiet --suite "$tmp/suite" --controller pid --out "$tmp/cmp_beside" \
  "${short[@]}" > /dev/null 2>&1)
check "compare from another directory finds the tuned folder beside the suite" \
  "grep -q '^pid,a_paper,0,tuned,10khz,' '$tmp/cmp_beside/comparison.csv'"
"$bin" compare --quiet --suite "$tmp/suite" --tuned "" --controller pid --out "$tmp/cmp_none" \
  "${short[@]}" > /dev/null 2>&1
check "--tuned \"\" runs the defaults" "grep -q '^pid,a_paper,0,default,,' '$tmp/cmp_none/comparison.csv'"

exit $fail
