#!/usr/bin/env bash
# No source file over 400 lines (issue 18): a file that long has more than one
# job. The files that were already longer are listed in tests/oversize.txt with
# their length when the rule came in; each may only shrink, and leaves the list
# once it fits (the list itself is checked, so it cannot go stale):
#   file_size_test.sh SOURCE_DIR
set -u
src=$1
limit=400
list="$src/tests/oversize.txt"
cd "$src" || exit 1
fail=0
declare -A cap
while read -r file lines; do
  [[ -z "$file" || "$file" == \#* ]] && continue
  cap[$file]=$lines
done < "$list"
while IFS= read -r -d '' f; do
  f=${f#./}
  n=$(wc -l < "$f")
  if [[ -n "${cap[$f]:-}" ]]; then
    if (( n > cap[$f] )); then
      echo "FAIL $f: $n lines, more than its $((cap[$f])) in tests/oversize.txt (split it)"
      fail=1
    elif (( n <= limit )); then
      echo "FAIL $f: $n lines fits the limit of $limit: remove it from tests/oversize.txt"
      fail=1
    fi
    unset "cap[$f]"
  elif (( n > limit )); then
    echo "FAIL $f: $n lines, over the limit of $limit (split it by job)"
    fail=1
  fi
done < <(find src apps python tests bench examples fuzz scripts -type f \
  \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.c' -o -name '*.py' -o \
  -name '*.sh' -o -name '*.m' \) -not -path '*/results/*' -print0)
for f in "${!cap[@]}"; do
  echo "FAIL tests/oversize.txt lists $f, which is gone: remove it"
  fail=1
done
[ $fail -eq 0 ] && echo "ok   every source file within $limit lines or within its listed length"
exit $fail
