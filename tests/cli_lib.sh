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
# wait_for_lines FILE N [TRIES]: until FILE exists with at least N lines (a campaign's
# journal filling), polling every 20 ms, at most TRIES times (default 600).
wait_for_lines() {
  local file=$1 n=$2 tries=${3:-600}
  for _ in $(seq 1 "$tries"); do
    [ -f "$file" ] && [ "$(wc -l < "$file")" -ge "$n" ] && return 0
    sleep 0.02
  done
  return 1
}
