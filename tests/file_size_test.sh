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
done < <(
  # The tracked files in a git checkout (a developer's scratch files do not
  # count), every file below the folders otherwise (a source tarball).
  dirs=(src apps python tests bench examples fuzz scripts)
  pattern='\.(cpp|hpp|h|c|py|sh|m)$'
  if git -C "$src" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
    git -C "$src" ls-files -z -- "${dirs[@]}" | tr '\0' '\n' | grep -E "$pattern" |
      grep -v '/results/' | tr '\n' '\0'
  else
    find "${dirs[@]}" -type f -not -path '*/results/*' -print0 | tr '\0' '\n' |
      grep -E "$pattern" | tr '\n' '\0'
  fi
)
for f in "${!cap[@]}"; do
  echo "FAIL tests/oversize.txt lists $f, which is gone: remove it"
  fail=1
done
[ $fail -eq 0 ] && echo "ok   every source file within $limit lines or within its listed length"
exit $fail
