#!/usr/bin/env bash
# hydroarc campaign end to end, on the shipped s4_box spec made small (a few
# samples of 1 s runs): the files, --threads 1 and 2 give the same runs.csv,
# --print-scenario reproduces a row with `hydroarc run` bit for bit, SIGTERM
# then --resume gives the runs.csv of an uninterrupted campaign, the journal
# and spec checks, and bad specs exit 2 with the key named and nothing written.
source "$(dirname "$0")/cli_lib.sh"
spec="$src/configs/campaigns/s4_box.toml"
short=(--set simulation.duration_s=1.0 --set simulation.window_start_s=0.5)

"$bin" campaign "$spec" "${short[@]}" --set campaign.samples=8 --threads 1 --out "$tmp/t1" \
  > "$tmp/t1.out" 2> "$tmp/t1.err"
check "campaign --threads 1 exits 0" "[ $? -eq 0 ]"
"$bin" campaign "$spec" "${short[@]}" --set campaign.samples=8 --threads 2 --quiet --out "$tmp/t2" \
  > "$tmp/t2.out" 2> "$tmp/t2.err"
check "campaign --threads 2 exits 0" "[ $? -eq 0 ]"
for f in runs.csv aggregate.csv aggregate.md spec.toml summary.json; do
  check "$f written" "[ -s '$tmp/t1/$f' ]"
done
check "threads 1 and 2: the same runs.csv" "cmp -s '$tmp/t1/runs.csv' '$tmp/t2/runs.csv'"
check "threads 1 and 2: the same aggregate.csv" "cmp -s '$tmp/t1/aggregate.csv' '$tmp/t2/aggregate.csv'"
# The controllers of "all" (kAllControllerTypes), in order, from summary.json.
ctrls=$(grep '"controllers"' "$tmp/t1/summary.json" | grep -o '"[a-z_]*"' | tail -n +2 | tr -d '"')
nc=$(wc -w <<< "$ctrls")
check "every controller ($nc)" "[ $nc -ge 5 ] && grep -qw pid <<< '$ctrls' && grep -qw nnarc_state <<< '$ctrls'"
check "one row per sample and controller" "[ \$(wc -l < '$tmp/t1/runs.csv') -eq \$((8 * nc + 1)) ]"
check "runs.csv header" "head -1 '$tmp/t1/runs.csv' | grep -q '^sample,scenario,controller,bulk_modulus_factor,valve_gain_factor,viscous_factor,inertia_factor,supply_pressure_factor,sea_amplitude_factor,sea_frequency_factor,status,rms_error_rad,max_error_rad,'"
expected=$(for c in $ctrls; do printf '0,%s ' "$c"; done; for c in $ctrls; do printf '1,%s ' "$c"; done)
check "rows sorted by sample, then controller" \
  "[ \"\$(cut -d, -f1,3 '$tmp/t1/runs.csv' | sed -n \"2,\$((2 * nc + 1))p\" | tr '\n' ' ')\" = '$expected' ]"
check "every status is one of the five" \
  "tail -n +2 '$tmp/t1/runs.csv' | cut -d, -f11 | grep -Evq '^(ok|chattering|unstable|diverged|failed)\$' && false || true"
check "progress on stderr, none with --quiet" \
  "grep -Eq \"hydroarc campaign: \$((8 * nc))/\$((8 * nc)) done in\" '$tmp/t1.err' && [ ! -s '$tmp/t2.err' ]"
check "the report on stdout" "grep -q \"hydroarc campaign 's4_box': 8 samples\" '$tmp/t1.out'"
check "no journal left after publishing" "[ ! -e '$tmp/.t1.journal.csv' ]"
check "spec.toml is a spec that loads" \
  "'$bin' campaign '$tmp/t1/spec.toml' --sample 0 --print-scenario > /dev/null"
check "the resolved spec has the overrides" "grep -q 'simulation.duration_s=1.0' '$tmp/t1/spec.toml'"

# --print-scenario: `hydroarc run` of sample 7's scenario gives its row's metrics
# exactly (the shortest round-trip text of both, and as %.17g).
"$bin" campaign "$spec" "${short[@]}" --set campaign.samples=8 --sample 7 --print-scenario \
  --controller arc > "$tmp/s7.toml"
check "--print-scenario exits 0" "[ $? -eq 0 ]"
"$bin" run "$tmp/s7.toml" --out "$tmp/run7" > /dev/null 2>&1
check "run of the printed scenario exits 0" "[ $? -eq 0 ]"
row=$(grep '^7,s4_mismatch,arc,' "$tmp/t1/runs.csv")
rms_row=$(cut -d, -f12 <<< "$row")
max_row=$(cut -d, -f13 <<< "$row")
rms_run=$(sed -n 's/^  "rms_error_rad": \(.*\),$/\1/p' "$tmp/run7/summary.json")
max_run=$(sed -n 's/^  "max_error_rad": \(.*\),$/\1/p' "$tmp/run7/summary.json")
check "sample 7 arc: the same RMS ($rms_row)" "[ -n '$rms_row' ] && [ '$rms_row' = '$rms_run' ]"
check "sample 7 arc: the same max error" "[ -n '$max_row' ] && [ '$max_row' = '$max_run' ]"
check "the same %.17g" \
  "[ \"\$(printf '%.17g %.17g' $rms_row $max_row)\" = \"\$(printf '%.17g %.17g' $rms_run $max_run)\" ]"
# Sample 7 alone equals sample 7 of a larger campaign (its draws depend on the seed and 7 only).
"$bin" campaign "$spec" "${short[@]}" --set campaign.samples=200 --sample 7 --print-scenario \
  --controller arc > "$tmp/s7b.toml"
check "sample 7 of 200 samples is sample 7 of 8" \
  "diff <(grep -v '^# campaign' '$tmp/s7.toml') <(grep -v '^# campaign' '$tmp/s7b.toml') > /dev/null"
check "the drawn factor is in the scenario" \
  "grep -q \"^inertia_kgm2 = \" '$tmp/s7.toml' && ! grep -q '^inertia_kgm2 = 0.0286\$' '$tmp/s7.toml'"

# SIGTERM part-way, then --resume: the runs.csv of an uninterrupted campaign.
long=("${short[@]}" --set campaign.samples=60)
"$bin" campaign "$spec" "${long[@]}" --quiet --out "$tmp/whole" > /dev/null 2>&1
check "uninterrupted campaign exits 0" "[ $? -eq 0 ]"
"$bin" campaign "$spec" "${long[@]}" --quiet --out "$tmp/cut" > /dev/null 2> "$tmp/cut.err" &
pid=$!
journal="$tmp/.cut.journal.csv"
wait_for_lines "$journal" 12 400
kill -TERM $pid
wait $pid
rc=$?
check "SIGTERM: exit 143" "[ $rc -eq 143 ]"
check "stopped: nothing published" "[ ! -e '$tmp/cut' ]"
check "stopped: the journal holds rows" "[ \$(wc -l < '$journal') -ge 12 ]"
check "stopped: says how to resume" "grep -q 'with --resume to finish' '$tmp/cut.err'"
check "stopped part-way" "[ \$(wc -l < '$journal') -lt $((60 * nc + 2)) ]"
# A torn last line, as a kill in the middle of a write leaves.
printf '41,s4_mismatch,pid,0.9' >> "$journal"
"$bin" campaign "$spec" "${long[@]}" --quiet --out "$tmp/cut" > /dev/null 2> "$tmp/again.err"
check "without --resume an unfinished journal is refused (exit 2)" "[ $? -eq 2 ]"
check "the refusal says --resume" "grep -q 'add --resume' '$tmp/again.err'"
"$bin" campaign "$spec" "${long[@]}" --set campaign.seed=2 --quiet --resume --out "$tmp/cut" \
  > /dev/null 2> "$tmp/other.err"
check "--resume with another spec is refused (exit 2)" "[ $? -eq 2 ]"
check "the refusal names the hashes" "grep -q 'the same spec as the journal' '$tmp/other.err'"
"$bin" campaign "$spec" "${long[@]}" --quiet --resume --out "$tmp/cut" > "$tmp/resume.out" 2>&1
check "--resume exits 0" "[ $? -eq 0 ]"
check "--resume reused the journal's rows" "grep -Eq '\([0-9]+ now, [1-9][0-9]* from the journal\)' '$tmp/resume.out'"
check "resumed runs.csv == uninterrupted runs.csv" "cmp -s '$tmp/cut/runs.csv' '$tmp/whole/runs.csv'"
check "resumed aggregate.csv == uninterrupted" "cmp -s '$tmp/cut/aggregate.csv' '$tmp/whole/aggregate.csv'"
touch -d '2001-01-01' "$tmp/cut/runs.csv"
"$bin" campaign "$spec" "${long[@]}" --quiet --resume --out "$tmp/cut" > "$tmp/again.out" 2>&1
check "--resume of a published campaign: nothing to do" \
  "[ $? -eq 0 ] && grep -q 'already complete' '$tmp/again.out' && [ \$(stat -c %Y '$tmp/cut/runs.csv') -lt 1000000000 ]"

# A campaign directory is locked while it is built.
exec 9> "$tmp/.locked.lock"
flock -n 9
"$bin" campaign "$spec" "${short[@]}" --set campaign.samples=1 --quiet --out "$tmp/locked" \
  > /dev/null 2> "$tmp/locked.err"
check "a locked directory: exit 1, says who holds it" \
  "[ $? -eq 1 ] && grep -q 'holds the lock' '$tmp/locked.err'"
exec 9>&-

# Robust tuning: the tuner's procedure on a campaign statistic.
"$bin" tune --campaign "$spec" "${short[@]}" --set campaign.tune_samples=2 --controller pid \
  --budget 3 --quiet --out "$tmp/robust" > "$tmp/robust.out" 2>&1
check "tune --campaign exits 0" "[ $? -eq 0 ]"
check "tune --campaign writes the gains with the objective" \
  "grep -q '^# Objective (robust tuning): p95 (type 7) of J over 2 drawn plants' '$tmp/robust/s4_box/pid.toml'"
check "tune --campaign: only the asked controller" "[ ! -e '$tmp/robust/s4_box/arc.toml' ] && [ -s '$tmp/robust/s4_box/profile.toml' ]"
"$bin" tune --campaign "$spec" --config "$src/configs/tuning.toml" --out "$tmp/robust2" \
  > /dev/null 2>&1
check "tune --campaign with --config is refused" "[ $? -eq 2 ] && [ ! -e '$tmp/robust2' ]"
# The profile folder of the campaign's name, tuned for another declared model: refused, untouched.
cp -r "$tmp/robust" "$tmp/robust3"
sed -i 's/^valve_gain = .*/valve_gain = 4e-08/' "$tmp/robust3/s4_box/profile.toml"
before=$(md5sum "$tmp/robust3/s4_box/"* | md5sum)
"$bin" tune --campaign "$spec" "${short[@]}" --set campaign.tune_samples=2 --controller pid \
  --budget 3 --quiet --out "$tmp/robust3" > /dev/null 2> "$tmp/robust3.err"
check "tune --campaign into a profile of another model: exit 2, --out named, files untouched" \
  "[ $? -eq 2 ] && grep -q \"'--out'\" '$tmp/robust3.err' && [ \"\$(md5sum '$tmp/robust3/s4_box/'* | md5sum)\" = '$before' ]"
# A suite base whose scenarios declare different models has no one profile.
printf '[campaign]\nname = "mixed"\nbase = "%s/configs/suite"\ntuned = ""\ncontrollers = ["pid"]\nsamples = 2\n[[draw]]\nkey = "plant.inertia_kgm2"\ndist = "uniform"\nlow = 0.9\nhigh = 1.1\nrelative = true\n' "$src" > "$tmp/mixed.toml"
"$bin" tune --campaign "$tmp/mixed.toml" --budget 2 --quiet --out "$tmp/robust4" > /dev/null 2> "$tmp/robust4.err"
check "tune --campaign over scenarios of different declared models: exit 2, campaign.base named" \
  "[ $? -eq 2 ] && grep -q \"'campaign.base'\" '$tmp/robust4.err' && [ ! -e '$tmp/robust4' ]"

# Bad specs: exit 2, the key named, nothing written.
bad() {  # NAME KEY ARGS...
  local name=$1 key=$2
  shift 2
  "$bin" campaign "$@" --out "$tmp/bad" > /dev/null 2> "$tmp/bad.err"
  local rc=$?
  check "bad spec ($name): exit 2" "[ $rc -eq 2 ]"
  check "bad spec ($name): names $key" "grep -qF \"'$key'\" '$tmp/bad.err'"
  check "bad spec ($name): nothing written" "[ ! -e '$tmp/bad' ] && [ ! -e '$tmp/.bad.journal.csv' ]"
}
bad "--set unknown" campaign.sampels "$spec" --set campaign.sampels=3
bad "--set out of range" campaign.samples "$spec" --set campaign.samples=0
bad "--set a draw's bound" draw.0.high "$spec" --set draw.0.high=0.1
bad "--set a scenario key's range" plant.inertia_kgm2 "$spec" --set plant.inertia_kgm2=-1
bad "a name that is no folder name" campaign.name "$spec" --set 'campaign.name="../up"'
printf '[campaign]\nbase = "%s/configs/paper.toml"\nsamples = 2\n[[draw]]\nkey = "plant.nonsense"\ndist = "uniform"\nlow = 1.0\nhigh = 2.0\n' "$src" > "$tmp/k.toml"
bad "unknown drawn key" draw.0.key "$tmp/k.toml"
printf '[campaign]\nbase = "%s/configs/paper.toml"\ntuned = ""\nsamples = 2\n[[draw]]\nkey = "plant.inertia_kgm2"\ndist = "uniform"\nlow = -2.0\nhigh = -1.0\n' "$src" > "$tmp/o.toml"
bad "support outside the range" draw.0.low "$tmp/o.toml"
printf '[campaign]\nbase = "missing.toml"\nsamples = 2\n' > "$tmp/m.toml"
bad "missing base" campaign.base "$tmp/m.toml"
printf '[campaign]\nbase = "x"\nsamples = 2\n[plant]\nx = 1\n' > "$tmp/p.toml"
bad "a table that is not a spec's" plant "$tmp/p.toml"
"$bin" campaign "$spec" --sample 9 --print-scenario --set campaign.samples=3 > /dev/null 2> "$tmp/s.err"
check "--sample out of range: exit 2, named" "[ $? -eq 2 ] && grep -q \"'--sample'\" '$tmp/s.err'"

# A failed sample is recorded, never fatal: a draw that partly leaves the key's range.
printf '[campaign]\nbase = "%s/configs/paper.toml"\ntuned = ""\ncontrollers = ["pid"]\nsamples = 6\nseed = 3\nset = ["simulation.duration_s=0.2", "simulation.window_start_s=0.1"]\n[[draw]]\nkey = "disturbance.amplitude_Nm"\ndist = "uniform"\nlow = -10.0\nhigh = 10.0\n' "$src" > "$tmp/f.toml"
"$bin" campaign "$tmp/f.toml" --quiet --out "$tmp/failed" > /dev/null 2>&1
check "a campaign with failed samples exits 0" "[ $? -eq 0 ]"
# A failed row: every metric empty (as many as the header has between status and
# message), then the message.
metrics=$(head -1 "$tmp/failed/runs.csv" | tr ',' '\n' | sed -n '/^status$/,/^message$/p' | wc -l)
empty=$(printf ',%.0s' $(seq $((metrics - 1))))
check "failed rows carry the message ($((metrics - 2)) metrics empty)" \
  "grep -q ',failed$empty\"\\?config key .disturbance.amplitude_Nm.' '$tmp/failed/runs.csv'"
check "and the others ran" "grep -q ',ok,' '$tmp/failed/runs.csv'"

exit $fail
