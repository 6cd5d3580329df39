#!/usr/bin/env bash
# No source file over 400 lines (issue 18): a file that long has more than one
# job. No exceptions: the last two longer files were split by topic.
#   file_size_test.sh SOURCE_DIR
set -u
src=$1
limit=400
cd "$src" || exit 1
fail=0
checked=0
while IFS= read -r -d '' f; do
  f=${f#./}
  n=$(wc -l < "$f")
  checked=$((checked + 1))
  if (( n > limit )); then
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
# A listing that found nothing would pass anything.
if (( checked == 0 )); then
  echo "FAIL no source file found below $src"
  fail=1
fi
[ $fail -eq 0 ] && echo "ok   all $checked source files within $limit lines"
exit $fail
