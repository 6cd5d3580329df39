#!/usr/bin/env bash
# The installed package, as a user outside the tree meets it:
#   install_test.sh BUILD_DIR SOURCE_DIR
# 1. cmake --install BUILD_DIR into a temporary prefix (no rebuild).
# 2. tests/install/consumer: find_package(hydroarc), a C++ program on
#    hydroarc::core and examples/c_loop.c on hydroarc::c, built and run.
# 3. pkg-config: cc $(pkg-config --cflags --libs hydroarc) examples/c_loop.c -lm.
# 4. Layering of what was installed: hydroarc::core's link interface, and that
#    of every hydroarc target it names, mentions no toml++ and no threads;
#    libhydroarc_c.so defines nothing of the tuner, the comparison or the pool.
# The consumers use the build's compilers and flags (a sanitizer build's
# libraries need the same -fsanitize to link); CMAKE: the cmake to use.
set -u
cmake=${CMAKE:-cmake}
build=$(readlink -f "$1")
src=$(readlink -f "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; return 1; fi; }
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" | head -1; }

version=$(sed -n 's/^project(hydroarc VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
build_type=$(cache CMAKE_BUILD_TYPE)
cc=$(cache CMAKE_C_COMPILER)
cxx=$(cache CMAKE_CXX_COMPILER)
cflags=$(cache CMAKE_C_FLAGS)
cxxflags=$(cache CMAKE_CXX_FLAGS)
ldflags=$(cache CMAKE_EXE_LINKER_FLAGS)

# 1. Install.
prefix="$tmp/prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1
check "cmake --install exits 0" "[ $? -eq 0 ]" || { cat "$tmp/install.log"; exit 1; }
libdir=$(dirname "$(find "$prefix" -name libhydroarc_c.so | head -1)")
check "libhydroarc_c.so installed" "[ -f '$libdir/libhydroarc_c.so' ]" || exit 1
for f in bin/hydroarc include/hydroarc/hydroarc.h include/hydroarc/version.hpp \
  include/hydroarc/interface/types.hpp include/hydroarc/nn/rbf_network.hpp \
  include/hydroarc/sim/closed_loop.hpp include/hydroarc/io/config.hpp \
  include/hydroarc/eval/tuning.hpp share/bash-completion/completions/hydroarc; do
  check "installed $f" "[ -f '$prefix/$f' ]"
done
for l in core model sim config outputs eval campaign; do
  check "installed libhydroarc_$l.a" "[ -f '$libdir/libhydroarc_$l.a' ]"
done
for f in hydroarcConfig.cmake hydroarcConfigVersion.cmake hydroarcTargets.cmake; do
  check "installed cmake/hydroarc/$f" "[ -f '$libdir/cmake/hydroarc/$f' ]"
done
check "installed pkgconfig/hydroarc.pc" "[ -f '$libdir/pkgconfig/hydroarc.pc' ]"
check "no file of the build tree is referenced" \
  "! grep -rq '$build' '$libdir/cmake/hydroarc' '$libdir/pkgconfig'"
check "installed hydroarc --version" \
  "'$prefix/bin/hydroarc' --version | grep -Eqx 'hydroarc ${version//./\\.}( \(commit [0-9a-f]+\))?'"
check "installed version.hpp has the version" \
  "grep -q '#define HYDROARC_VERSION \"$version\"' '$prefix/include/hydroarc/version.hpp'"

# 2. CMake consumer.
"$cmake" -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DHYDROARC_SOURCE_DIR="$src" -DCMAKE_BUILD_TYPE="$build_type" \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_FLAGS="$cflags" \
  -DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_EXE_LINKER_FLAGS="$ldflags" \
  > "$tmp/consumer.log" 2>&1 &&
  "$cmake" --build "$tmp/consumer" -j 2 >> "$tmp/consumer.log" 2>&1
rc=$?
check "CMake consumer configures and builds" "[ $rc -eq 0 ]" || cat "$tmp/consumer.log"
check "find_package found the installed package" \
  "grep -q 'hydroarc $version from $prefix/' '$tmp/consumer.log'"
"$tmp/consumer/core_consumer" > "$tmp/core.out" 2>&1
check "hydroarc::core consumer exits 0" "[ $? -eq 0 ]" || cat "$tmp/core.out"
check "core consumer: version.hpp is the project version" "grep -qx 'version $version' '$tmp/core.out'"
check "core consumer: network fitted to 0.5 gives 0.5" "grep -qx 'rbf 0.500000' '$tmp/core.out'"
check "core consumer: observer rate on y = 2t is 2" "grep -qx 'omega_hat 2.000000' '$tmp/core.out'"
"$tmp/consumer/c_loop_consumer" > "$tmp/c_loop.out" 2>&1
check "hydroarc::c consumer exits 0" "[ $? -eq 0 ]" || cat "$tmp/c_loop.out"
check "hydroarc::c consumer: bad commands 0" "grep -q 'bad commands 0' '$tmp/c_loop.out'"
check "hydroarc::c consumer: hydroarc_version() is the project version" \
  "grep -q '^c_loop: hydroarc $version,' '$tmp/c_loop.out'"
check "hydroarc::c consumer runs the installed library" \
  "ldd '$tmp/consumer/c_loop_consumer' | grep -q 'libhydroarc_c.so.2 => $libdir/'"

# 3. pkg-config.
export PKG_CONFIG_PATH="$libdir/pkgconfig"
check "pkg-config --modversion hydroarc" "[ \"\$(pkg-config --modversion hydroarc)\" = '$version' ]"
# shellcheck disable=SC2046,SC2086
"$cc" $cflags $(pkg-config --cflags --libs hydroarc) "$src/examples/c_loop.c" -lm $ldflags \
  -o "$tmp/c_loop_pc" > "$tmp/pc.log" 2>&1
check "cc \$(pkg-config --cflags --libs hydroarc) examples/c_loop.c -lm" "[ $? -eq 0 ]" ||
  cat "$tmp/pc.log"
LD_LIBRARY_PATH="$libdir" "$tmp/c_loop_pc" > "$tmp/c_loop_pc.out" 2>&1
check "pkg-config build runs: bad commands 0" "grep -q 'bad commands 0' '$tmp/c_loop_pc.out'" ||
  cat "$tmp/c_loop_pc.out"
check "pkg-config build runs the installed library" \
  "LD_LIBRARY_PATH='$libdir' ldd '$tmp/c_loop_pc' | grep -q 'libhydroarc_c.so.2 => $libdir/'"

# 4a. Link interfaces in the installed export: every LINK property of a target
# (INTERFACE_LINK_LIBRARIES, IMPORTED_LINK_*), from all hydroarcTargets*.cmake.
targets=("$libdir"/cmake/hydroarc/hydroarcTargets*.cmake)
link_props() {
  awk -v t="$1" '
    $0 == "set_target_properties(" t " PROPERTIES" { inside = 1; next }
    inside && $1 == ")" { inside = 0 }
    inside && $1 ~ /LINK/ { print }' "${targets[@]}"
}
check "export: hydroarc::core links hydroarc::interface and Eigen3::Eigen" \
  "link_props hydroarc::core | grep -q 'INTERFACE_LINK_LIBRARIES \"hydroarc::interface;Eigen3::Eigen'"
# The pattern does see toml++ and threads where they belong.
check "export: hydroarc::config names tomlplusplus" "link_props hydroarc::config | grep -qi toml"
check "export: hydroarc::outputs names Threads" "link_props hydroarc::outputs | grep -qi thread"
check "export: hydroarc::app is the campaign layer and below" \
  "link_props hydroarc::app | grep -q 'hydroarc::campaign'"
queue=(hydroarc::core)
seen=" "
while [ ${#queue[@]} -gt 0 ]; do
  t=${queue[0]}
  queue=("${queue[@]:1}")
  case "$seen" in *" $t "*) continue ;; esac
  seen="$seen$t "
  props=$(link_props "$t")
  check "export: $t (from hydroarc::core) names no toml++, no threads" \
    "! grep -Eqi 'toml|thread' <<< \"\$props\""
  for n in $(grep -o 'hydroarc::[A-Za-z0-9_]*' <<< "$props" | sort -u); do queue+=("$n"); done
done
check "export: hydroarc::core's closure includes hydroarc::interface" \
  "[[ '$seen' == *' hydroarc::interface '* ]]"

# 4b. libhydroarc_c.so: nothing of src/app/eval (the study engine, tuning, its start,
# profiles, comparison, thread pool).
nm -C --defined-only "$libdir/libhydroarc_c.so" > "$tmp/c.syms"
check "libhydroarc_c.so defines the C API" "grep -q ' T hydroarc_controller_step$' '$tmp/c.syms'"
check "libhydroarc_c.so holds the core" "grep -q 'hydroarc::RbfNetwork<1>::evaluate' '$tmp/c.syms'"
forbidden='hydroarc::(\(anonymous namespace\)::)?(tune[A-Za-z]*|tuning[A-Za-z]*|Tuning[A-Za-z]*|renderTunedToml|evaluateGains|withGains|isChattering|parallelFor|resolveThreads|ThreadPool|runComparison|renderComparison[A-Za-z]*|suiteFiles|applyTuned|Compar[A-Za-z]*|plant(StartingGains|Priors|Scales)|describePlantStart|tunedProfile[A-Za-z]*|pickProfile|profileKeys|renderProfileToml|runStudy[A-Za-z]*|StudyPlan|StudySink|MemorySink|addStudyBases)\b'
check "libhydroarc_c.so: no tuner, comparison or thread-pool symbol by name" \
  "! grep -Eq '$forbidden' '$tmp/c.syms'"
# And, by construction, none of the global functions those files define.
nm -C --defined-only -A "$libdir/libhydroarc_eval.a" |
  grep -E '(parallel|study|tuning|comparison|starting_gains|profiles)\.cpp\.o: *[0-9a-f]+ T hydroarc::' |
  sed -E 's/^[^ ]* T //' | sort -u > "$tmp/app.syms"
check "app's eval objects define global functions ($(wc -l < "$tmp/app.syms"))" \
  "[ \$(wc -l < '$tmp/app.syms') -ge 10 ]"
sed -E 's/^[0-9a-f]+ [A-Za-z] //' "$tmp/c.syms" | sort -u | comm -12 - "$tmp/app.syms" > "$tmp/both"
check "libhydroarc_c.so defines none of them" "[ ! -s '$tmp/both' ]" || cat "$tmp/both"
# 4c. The core's own objects use neither toml++ nor std::thread.
check "libhydroarc_core.a: no toml++ or std::thread symbol" \
  "! nm -C '$libdir/libhydroarc_core.a' | grep -Eq 'toml::|std::thread'"

# 5. hydroarc_mex.mex (when the build has it: Octave's mkoctfile was found):
# installed with the Octave examples, exporting mexFunction alone, holding
# nothing of app (as libhydroarc_c.so), needing no hydroarc library, and
# loading in Octave from the installed directory, outside the tree.
if [ -f "$build/matlab/hydroarc_mex.mex" ]; then
  mex="$libdir/hydroarc/matlab/hydroarc_mex.mex"
  check "installed lib/hydroarc/matlab/hydroarc_mex.mex" "[ -f '$mex' ]"
  check "installed share/hydroarc/examples/octave/paper_loop.m" \
    "[ -f '$prefix/share/hydroarc/examples/octave/paper_loop.m' ]"
  check "hydroarc_mex.mex exports mexFunction alone" \
    "[ \"\$(nm -D --defined-only '$mex' | awk '\$2 ~ /^[TW]\$/ {print \$3}')\" = mexFunction ]"
  nm -C --defined-only "$mex" > "$tmp/mex.syms"
  check "hydroarc_mex.mex holds the core" "grep -q 'hydroarc::RbfNetwork<1>::evaluate' '$tmp/mex.syms'"
  check "hydroarc_mex.mex: no tuner, comparison or thread-pool symbol by name" \
    "! grep -Eq '$forbidden' '$tmp/mex.syms'"
  sed -E 's/^[0-9a-f]+ [A-Za-z] //' "$tmp/mex.syms" | sort -u | comm -12 - "$tmp/app.syms" \
    > "$tmp/mex_both"
  check "hydroarc_mex.mex defines none of app's eval functions" "[ ! -s '$tmp/mex_both' ]" ||
    cat "$tmp/mex_both"
  check "hydroarc_mex.mex needs no hydroarc library and no build path" \
    "! readelf -d '$mex' | grep -Eq 'hydroarc|$build'"
  if command -v octave-cli > /dev/null; then
    out=$(cd "$tmp" && octave-cli --norc --quiet --no-history --eval \
      "addpath('$libdir/hydroarc/matlab'); printf('%s\n', hydroarc_mex('version')); r = hydroarc_mex('run', '', {'simulation.duration_s', 0.01; 'simulation.window_start_s', 0}); printf('%d\n', r.summary.samples);" 2>&1)
    check "installed hydroarc_mex runs in Octave: its version, a 100-sample run" \
      "[ \"\$out\" = \"$version"$'\n'"100\" ]" || echo "$out"
  fi
fi


# 6. The Python package: the installed CLI plots with the installed package,
# not the source tree's (a marker appended to the installed copy proves which
# one ran); with the bindings built, the installed package imports its core.
pydir="$prefix/lib/python3/dist-packages"
check "installed lib/python3/dist-packages/hydroarc/plot.py" "[ -f '$pydir/hydroarc/plot.py' ]"
echo 'import os, pathlib; pathlib.Path(os.environ["HYDROARC_INSTALL_MARK"]).touch()' \
  >> "$pydir/hydroarc/__init__.py"
"$prefix/bin/hydroarc" run --set simulation.duration_s=0.2 --set simulation.window_start_s=0.1 \
  --out "$tmp/run" --quiet > /dev/null 2>&1
HYDROARC_INSTALL_MARK="$tmp/mark" "$prefix/bin/hydroarc" plot "$tmp/run" > /dev/null 2>&1
check "installed hydroarc plot: figures made by the installed package" \
  "[ -f '$tmp/run/fig2_tracking.png' ] && [ -f '$tmp/mark' ]"
if [ -n "$(find "$build/python/hydroarc" -name '_core*.so' 2> /dev/null)" ]; then
  check "installed package imports its compiled core" \
    "HYDROARC_INSTALL_MARK=$tmp/mark2 PYTHONPATH='$pydir' '$(cache Python3_EXECUTABLE)' -c 'import hydroarc; hydroarc.Scenario()' "
fi

exit $fail
