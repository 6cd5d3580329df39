#!/usr/bin/env bash
# `hydroarc run`'s outputs end to end (docs/outputs.md): decimation and columns,
# HDF5, the free-space refusal, a run directory published whole (concurrent
# runs, stale figures, files of others), SIGINT/SIGTERM (exit 130/143, nothing
# left, the previous contents intact), write errors naming the file and the
# operating system's reason, progress.
source "$(dirname "$0")/cli_lib.sh"
short=(--set simulation.duration_s=0.2 --set simulation.window_start_s=0.1)
# No temporaries beside or inside DIR (the lock file .DIR.lock goes with its run).
no_temps() { [ -z "$(ls -A "$(dirname "$1")" | grep "^\.$(basename "$1")\.tmp")" ] &&
  { [ ! -d "$1" ] || [ -z "$(ls -A "$1" | grep tmp)" ]; }; }

# --- decimation and columns
out="$tmp/dec"
"$bin" run --out "$out" --set simulation.duration_s=1 --set simulation.window_start_s=0.5 \
  --set output.decimation=10 --set output.columns=t,theta_ref,theta > "$tmp/stdout" 2>&1
check "decimated run exits 0" "[ $? -eq 0 ]"
check "columns: header is the selection" "[ \"\$(head -1 '$out/timeseries.csv')\" = 't,theta_ref,theta' ]"
check "decimation: 10000 samples / 10 rows" "[ \$(wc -l < '$out/timeseries.csv') -eq 1001 ]"
check "decimation: every 10th sample (t = 0.001 s apart)" \
  "[ \"\$(sed -n 3p '$out/timeseries.csv' | cut -d, -f1)\" = '0.001' ]"
check "metrics still on every sample" "grep -q '\"samples\": 10000,' '$out/summary.json'"
check "resolved config records output.decimation" "grep -qx 'decimation = 10' '$out/config.toml'"
cp "$out/summary.json" "$tmp/dec_sum"
"$bin" run --out "$out" --set simulation.duration_s=1 --set simulation.window_start_s=0.5 \
  > /dev/null 2>&1
check "same metrics without decimation" \
  "diff <(grep -v wall_time '$out/summary.json') <(grep -v wall_time '$tmp/dec_sum') > /dev/null"

"$bin" run --out "$tmp/badcol" --set output.columns=t,thetta > /dev/null 2> "$tmp/err"
check "unknown column: exit 2" "[ $? -eq 2 ]"
check "unknown column: names the key" "grep -q \"output.columns\" '$tmp/err'"
check "unknown column: names the bad name" "grep -q '\"thetta\" is not a column' '$tmp/err'"
check "unknown column: lists the allowed names" "grep -q 't theta_ref theta omega' '$tmp/err'"
check "unknown column: nothing written" "[ ! -e '$tmp/badcol' ]"
"$bin" run --out "$tmp/baddec" --set output.decimation=0 > /dev/null 2> "$tmp/err"
check "decimation 0: exit 2 naming the key" "[ $? -eq 2 ] && grep -q output.decimation '$tmp/err'"

# --- HDF5: timeseries.h5 instead of timeseries.csv (h5py compares it in tests/python)
"$bin" run --out "$tmp/h5" "${short[@]}" --set output.format=hdf5 > /dev/null 2>&1
check "hdf5 run exits 0" "[ $? -eq 0 ]"
check "hdf5: timeseries.h5 written, no csv" "[ -s '$tmp/h5/timeseries.h5' ] && [ ! -e '$tmp/h5/timeseries.csv' ]"
check "hdf5: HDF5 signature" "head -c 8 '$tmp/h5/timeseries.h5' | od -An -c | grep -q 'H   D   F'"

# --- free space: a day at 100 kHz would need ~4.7 TB, more than any test machine has
"$bin" run --out "$tmp/huge" --set simulation.duration_s=86400 \
  --set simulation.control_period_s=1e-5 --set simulation.plant_step_s=1e-5 > /dev/null 2> "$tmp/err"
check "too big for the disk: exit 2" "[ $? -eq 2 ]"
check "too big: says the estimate" "grep -Eq 'would take up to [0-9.]+ TB' '$tmp/err'"
check "too big: says the free space" "grep -q ' free on ' '$tmp/err'"
check "too big: hints at output.decimation" "grep -q 'raise output.decimation' '$tmp/err'"
check "too big: nothing written" "[ ! -e '$tmp/huge' ] && [ -z \"\$(ls -A '$tmp' | grep huge)\" ]"
"$bin" run --out "$tmp/huge" --set simulation.duration_s=86400 \
  --set simulation.control_period_s=1e-6 --set simulation.plant_step_s=1e-6 \
  --set output.decimation=100000000 --set simulation.duration_s=0.001 \
  --set simulation.window_start_s=0 > /dev/null 2>&1
check "a decimated short run fits" "[ $? -eq 0 ]"

# --- a run directory is replaced whole: stale figures and report go
out="$tmp/run"
"$bin" run --out "$out" "${short[@]}" > /dev/null 2>&1
for f in fig2_tracking.png fig2_tracking.svg fig3_estimates.png fig3_estimates.svg report.html; do
  echo stale > "$out/$f"
done
"$bin" run --out "$out" "${short[@]}" --set scenario.name=fresh > /dev/null 2>&1
check "rerun exits 0" "[ $? -eq 0 ]"
check "stale figures and report removed" \
  "[ \"\$(ls -A '$out' | sort | tr '\n' ' ')\" = 'config.toml summary.json timeseries.csv ' ]"
check "no lock file beside, no temporaries" "[ ! -e '$tmp/.run.lock' ] && no_temps '$out'"
echo mine > "$out/notes.txt"
"$bin" run --out "$out" "${short[@]}" > /dev/null 2> "$tmp/err"
check "a foreign file: refused (exit 2: bad input)" "[ $? -eq 2 ]"
check "a foreign file: named" "grep -q \"notes.txt\" '$tmp/err'"
check "a foreign file: kept, run files intact" \
  "[ -e '$out/notes.txt' ] && grep -q '\"scenario\": \"fresh\"' '$out/summary.json' && no_temps '$out'"
rm "$out/notes.txt"

# --- two runs into one --out at once: the files always belong to one run.
# A: name A, decimation 2 (1001 lines); B: name B, decimation 4 (501 lines).
out="$tmp/race"
mixed=0
refused=0
bad_exit=0
for i in $(seq 20); do
  "$bin" run --out "$out" "${short[@]}" --set scenario.name=A --set output.decimation=2 \
    > /dev/null 2> "$tmp/errA" &
  pa=$!
  "$bin" run --out "$out" "${short[@]}" --set scenario.name=B --set output.decimation=4 \
    > /dev/null 2> "$tmp/errB" &
  pb=$!
  wait $pa; ra=$?
  wait $pb; rb=$?
  for r in "$ra:$tmp/errA" "$rb:$tmp/errB"; do
    rc=${r%%:*}
    if [ "$rc" -eq 1 ] && grep -q 'another hydroarc run is writing' "${r#*:}"; then
      refused=$((refused + 1))
    elif [ "$rc" -ne 0 ]; then bad_exit=1; cat "${r#*:}"; fi
  done
  s=$(sed -n 's/^  "scenario": "\(.*\)",$/\1/p' "$out/summary.json")
  c=$(sed -n "s/^name = '\(.*\)'\$/\1/p" "$out/config.toml")
  lines=$(wc -l < "$out/timeseries.csv")
  want=$([ "$s" = A ] && echo 1001 || echo 501)
  if [ "$s" != "$c" ] || [ "$lines" -ne "$want" ] || ! no_temps "$out"; then
    mixed=$((mixed + 1))
    echo "  try $i: summary '$s', config '$c', $lines lines"
  fi
done
check "concurrent runs: never files of two runs side by side (20 tries)" "[ $mixed -eq 0 ]"
check "concurrent runs: a loser is refused with a clear error, nothing else fails" "[ $bad_exit -eq 0 ]"
echo "     ($refused of 40 runs refused as concurrent)"

# --- signals: stop between samples, no temporary left, previous contents intact
out="$tmp/sig"
"$bin" run --out "$out" "${short[@]}" --set scenario.name=before > /dev/null 2>&1
cp -r "$out" "$tmp/sig_before"
for s in TERM:143 INT:130; do
  sig=${s%%:*}
  want=${s#*:}
  quiet=()
  [ "$sig" = INT ] && quiet=(--quiet)
  "$bin" run --out "$out" --set simulation.duration_s=3600 --set output.decimation=100 "${quiet[@]}" \
    > /dev/null 2> "$tmp/err_$sig" &
  pid=$!
  sleep 2.6
  kill -"$sig" $pid
  wait $pid
  rc=$?
  check "SIG$sig: exit $want" "[ $rc -eq $want ]"
  check "SIG$sig: says so" "grep -q 'interrupted by SIG$sig' '$tmp/err_$sig'"
  check "SIG$sig: no temporary left" "no_temps '$out'"
  check "SIG$sig: previous contents intact" "diff -r '$tmp/sig_before' '$out' > /dev/null"
done
check "progress shown for a run over 2 s (plain lines off a terminal)" \
  "grep -q '^hydroarc run: [0-9]*/36000000 ([0-9]*%), 2s elapsed' '$tmp/err_TERM'"
check "--quiet: no progress" "! grep -q '^hydroarc run: [0-9]' '$tmp/err_INT'"
check "a stopped run prints no 'done' line" "! grep -q 'done in' '$tmp/err_TERM'"

# --- write errors name the file and the operating system's reason (even for root)
"$bin" run --out /dev/null/x "${short[@]}" > /dev/null 2> "$tmp/err"
check "--out under a file: exit 1" "[ $? -eq 1 ]"
check "--out under a file: names the path and the reason" \
  "grep -q \"'/dev/null'.*Not a directory\" '$tmp/err'"
# A file-size limit (ulimit -f, in 1 kB blocks) stops the CSV at 200 kB: EFBIG.
(ulimit -f 200; "$bin" run --out "$out" "${short[@]}" > /dev/null 2> "$tmp/err")
rc=$?
check "file too large: exit 1" "[ $rc -eq 1 ]"
check "file too large: names timeseries.csv and the reason" \
  "grep -q \"timeseries.csv': File too large\" '$tmp/err'"
check "file too large: no temporary left, previous contents intact" \
  "no_temps '$out' && diff -r '$tmp/sig_before' '$out' > /dev/null"
# The same in HDF5: libhdf5 is left with a file it could not close; exit 1, not a crash
# in its exit handler (SIGSEGV, 139, before H5dont_atexit).
(ulimit -f 200; "$bin" run --out "$out" "${short[@]}" --set output.format=hdf5 > /dev/null 2> "$tmp/err")
rc=$?
check "HDF5, file too large: exit 1" "[ $rc -eq 1 ]"
check "HDF5, file too large: names timeseries.h5 and the reason" \
  "grep -q \"timeseries.h5': File too large\" '$tmp/err'"
check "HDF5, file too large: no temporary left, previous contents intact" \
  "no_temps '$out' && diff -r '$tmp/sig_before' '$out' > /dev/null"

# --- a symlinked --out: the link stays a link, the run lands in its target
mkdir -p "$tmp/real_target"
ln -s "$tmp/real_target" "$tmp/link_out"
"$bin" run --quiet --out "$tmp/link_out" --set simulation.duration_s=0.05 \
  --set simulation.window_start_s=0 > /dev/null 2>&1
check "symlinked --out: exit 0" "[ $? -eq 0 ]"
check "symlinked --out: still a symlink" "[ -L '$tmp/link_out' ]"
check "symlinked --out: files in the target" "[ -s '$tmp/real_target/summary.json' ]"

exit $fail
