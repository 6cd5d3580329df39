#!/usr/bin/env bash
# The configure-time FMA guard (cmake/HydroarcNoFma.cmake), on its own project:
#   fma_guard_test.sh SOURCE_DIR CXX_COMPILER
# 1. No flags: configures. 2. -mfma: fails, naming the flag and
# HYDROARC_ALLOW_FMA. 3. -mfma with HYDROARC_ALLOW_FMA=ON: configures, with a
# warning that the results differ from the reference bits. 4. The same build
# directory without -mfma again: configures (the check is not cached).
set -u
src=$(readlink -f "$1")
cxx=$2
cmake=${CMAKE:-cmake}
if [ "$(uname -m)" != x86_64 ]; then echo "skipped: -mfma is an x86-64 flag"; exit 0; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
conf() {  # conf LOG ARGS...: configures tests/fma_guard in $tmp/b
  local log=$1; shift
  "$cmake" -S "$src/tests/fma_guard" -B "$tmp/b" -DHYDROARC_SOURCE_DIR="$src" \
    -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release "$@" >"$log" 2>&1
}
check "no flags: configures" 'conf $tmp/1.log -DCMAKE_CXX_FLAGS='
check "-mfma: fails" '! conf $tmp/2.log -DCMAKE_CXX_FLAGS=-mfma'
check "-mfma: the message names the flag and the option" \
  'grep -q -- "-mfma" $tmp/2.log && grep -q "HYDROARC_ALLOW_FMA=ON" $tmp/2.log'
check "-mfma, HYDROARC_ALLOW_FMA=ON: configures" \
  'conf $tmp/3.log -DCMAKE_CXX_FLAGS=-mfma -DHYDROARC_ALLOW_FMA=ON'
check "-mfma, HYDROARC_ALLOW_FMA=ON: warns that the results differ" \
  'grep -q "differ from the" $tmp/3.log'
check "no flags again, same build directory: configures" \
  'conf $tmp/4.log -DCMAKE_CXX_FLAGS= -DHYDROARC_ALLOW_FMA=OFF'
[ $fail -eq 0 ] || { tail -n 20 "$tmp"/*.log; }
exit $fail
