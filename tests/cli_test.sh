#!/usr/bin/env bash
# End-to-end checks of `hydroarc run`: the files it writes and, on bad input,
# exit code 2 with a message naming the key, and no output at all.
source "$(dirname "$0")/cli_lib.sh"

out="$tmp/run"
"$bin" run "$src/configs/paper.toml" --out "$out" --set simulation.duration_s=1 \
  --set simulation.window_start_s=0.5 > "$tmp/stdout" 2>&1
check "good run exits 0" "[ $? -eq 0 ]"
check "timeseries.csv written" "[ -s '$out/timeseries.csv' ]"
check "summary.json written" "[ -s '$out/summary.json' ]"
check "config.toml written" "[ -s '$out/config.toml' ]"
check "one row per sample" "[ \$(wc -l < '$out/timeseries.csv') -eq 10001 ]"
check "header has the required columns" \
  "head -1 '$out/timeseries.csv' | grep -q '^t,theta_ref,theta,omega,omega_hat,p_load,u,'"
for k in rms_error_rad max_error_rad window_s max_abs_u_V u_total_variation_V_per_s \
  saturated_fraction wall_time_s; do
  check "summary has $k" "grep -q '\"$k\"' '$out/summary.json'"
done
# One version: project(VERSION) of CMakeLists.txt, in --version, summary.json and
# config.toml's first line, with the same commit (empty outside a git checkout).
version=$(sed -n 's/^project(hydroarc VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
check "CMakeLists.txt declares a version" "[ -n '$version' ]"
"$bin" --version > "$tmp/version" 2>&1
check "--version exits 0" "[ $? -eq 0 ]"
check "--version prints the project version" \
  "grep -Eqx 'hydroarc ${version//./\\.}( \(commit [0-9a-f]{4,}\))?' '$tmp/version'"
commit=$(sed -n 's/.*(commit \(.*\))$/\1/p' "$tmp/version")
check "summary records the version" "grep -qx '  \"version\": \"$version\",' '$out/summary.json'"
check "summary records the commit" "grep -qx '  \"commit\": \"$commit\",' '$out/summary.json'"
if [ -n "$commit" ]; then first="# hydroarc $version, commit $commit"; else first="# hydroarc $version"; fi
check "config.toml starts with the version" "[ \"\$(head -1 '$out/config.toml')\" = '$first' ]"
check "no temporary files left" "[ -z \"\$(ls -A '$out' | grep tmp)\" ]"
check "summary table printed" "grep -q 'RMS tracking error' '$tmp/stdout'"

# The resolved config reproduces the run bit for bit.
"$bin" run "$out/config.toml" --out "$tmp/rerun" > /dev/null 2>&1
check "resolved config reruns" "[ $? -eq 0 ]"
check "rerun is bit-identical" "cmp -s '$out/timeseries.csv' '$tmp/rerun/timeseries.csv'"

# `hydroarc plot DIR` runs python3 -m hydroarc.plot on the source tree's package;
# an existing PYTHONPATH is kept behind it, not replaced (its sitecustomize.py,
# imported at start-up, leaves a marker).
mkdir -p "$tmp/pp"
printf 'import os\nopen(os.environ["HYDROARC_TEST_MARK"], "w").close()\n' > "$tmp/pp/sitecustomize.py"
HYDROARC_TEST_MARK="$tmp/pp_seen" PYTHONPATH="$tmp/pp" "$bin" plot "$out" \
  > "$tmp/plot_stdout" 2> "$tmp/plot_stderr"
check "plot on a run directory exits 0" "[ $? -eq 0 ]"
check "plot keeps the caller's PYTHONPATH" "[ -e '$tmp/pp_seen' ]"
for f in fig2_tracking.png fig3_estimates.png report.html; do
  check "plot writes $f" "[ -s '$out/$f' ]"
done
check "plot: PNG signature" "head -c 8 '$out/fig2_tracking.png' | od -An -c | grep -q 'P   N   G'"
check "plot: report embeds the figures" "grep -q 'data:image/png;base64' '$out/report.html'"
check "plot lists the files it wrote" "grep -q 'report.html' '$tmp/plot_stdout'"
check "plot leaves no temporary files" "[ -z \"\$(ls -A '$out' | grep tmp)\" ]"
"$bin" plot "$tmp/no_such_dir" > /dev/null 2> "$tmp/plot_stderr"
check "plot on a missing directory exits 2" "[ $? -eq 2 ]"
check "plot on a missing directory says so" "grep -q 'does not exist' '$tmp/plot_stderr'"
check "plot creates nothing there" "[ ! -e '$tmp/no_such_dir' ]"
"$bin" plot > /dev/null 2>&1
check "plot without DIR exits 2" "[ $? -eq 2 ]"

bad() {  # name, expected key, args...
  local name=$1 key=$2
  shift 2
  local dir="$tmp/bad_$RANDOM"
  "$bin" run "$@" --out "$dir" > "$tmp/bad_stdout" 2> "$tmp/bad_stderr"
  local rc=$?
  check "$name: exit 2" "[ $rc -eq 2 ]"
  check "$name: message names $key" "grep -q -- '$key' '$tmp/bad_stderr'"
  check "$name: no output" "[ ! -e '$dir' ]"
}
bad "unknown key" "plant.inertia" --set plant.inertia=1
bad "out of range" "plant.inertia_kgm2" --set plant.inertia_kgm2=-1
bad "non-finite" "observer.epsilon_s" --set observer.epsilon_s=inf
bad "wrong type" "controller.adapt" --set controller.adapt=2
bad "step ratio" "simulation.plant_step_s" --set simulation.plant_step_s=3e-5
printf '[plant]\nbulk_modulus_Pa = "stiff"\n' > "$tmp/bad.toml"
bad "bad file value" "plant.bulk_modulus_Pa" "$tmp/bad.toml"
bad "missing file" "nope.toml" "$tmp/nope.toml"
# A regular file its reader may not open: only a user without the right meets it,
# so as root the check runs the binary as nobody (when nobody can run it at all).
as_nobody=(setpriv --reuid=65534 --regid=65534 --clear-groups)
if [ "$(id -u)" -eq 0 ] && command -v setpriv > /dev/null &&
  "${as_nobody[@]}" "$bin" --version > /dev/null 2>&1; then
  chmod 755 "$tmp" && mkdir -m 755 "$tmp/unreadable"
  printf '[plant]\ninertia_kgm2 = 0.03\n' > "$tmp/unreadable/secret.toml"
  chmod 000 "$tmp/unreadable/secret.toml"
  "${as_nobody[@]}" "$bin" run "$tmp/unreadable/secret.toml" --out "$tmp/unreadable/out" \
    > /dev/null 2> "$tmp/unreadable.err"
  check "an unreadable file: exit 2, says why" \
    "[ $? -eq 2 ] && grep -q 'a readable TOML file (Permission denied)' '$tmp/unreadable.err'"
fi
# A run that no longer follows (finite, max error >= 0.1 rad: "unstable" in the one
# status vocabulary, docs/results.md) says so and exits 1 (its files are kept).
"$bin" run --set plant.u_max_V=0.01 --set controller.u_max_V=0.01 --set simulation.duration_s=2 \
  --set simulation.window_start_s=1 --out "$tmp/diverged" > "$tmp/div_stdout" 2> "$tmp/div_stderr"
check "diverged run exits 1" "[ $? -eq 1 ]"
check "unstable run: summary.json status" "grep -q '\"status\": \"unstable\"' '$tmp/diverged/summary.json'"
check "unstable run: the table says UNSTABLE and why" "grep -q 'UNSTABLE: max error' '$tmp/div_stdout'"
check "unstable run: stderr says so" "grep -q 'the run is unstable' '$tmp/div_stderr'"
check "a good run's status is ok" "grep -q '\"status\": \"ok\"' '$out/summary.json'"
# Inputs that once passed and gave nonsense with exit code 0.
mkdir -p "$tmp/a_dir"
bad "directory as CONFIG" "directory" "$tmp/a_dir"
bad "directory as --with" "directory" --with "$tmp/a_dir"
bad "plant step too small to finish" "simulation.plant_step_s" --set simulation.plant_step_s=1e-300
bad "plant step beyond RK4's stability" "stability limit" \
  --set simulation.control_period_s=1e-3 --set simulation.plant_step_s=5e-4
bad "window with no sample" "simulation.window_start_s" \
  --set simulation.duration_s=1 --set simulation.window_start_s=0.99995
printf '[plant\n' > "$tmp/syntax.toml"
bad "TOML syntax error: file:line:column" "syntax.toml:1:" "$tmp/syntax.toml"

"$bin" run > /dev/null 2>&1
check "missing --out exits 2" "[ $? -eq 2 ]"
"$bin" keys | grep -q "nnarc.f2.gamma"
check "keys lists the schema" "[ $? -eq 0 ]"

# The parameter reference in docs/ is generated from the schema: it must be current.
"$bin" keys --markdown | cmp -s - "$src/docs/parameters.md"
check "docs/parameters.md matches 'hydroarc keys --markdown'" "[ $? -eq 0 ]"

exit $fail
