# Sourced by the shell tests: bin and src from the arguments, a temporary
# folder removed on exit, and check NAME CONDITION, which prints "ok" or
# "FAIL" and remembers a failure for the final `exit $fail`.
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
