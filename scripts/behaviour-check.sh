#!/usr/bin/env bash
# A redesign that must not change behaviour, checked: run two builds of the CLI
# on the same inputs and compare every number they write.
#   scripts/behaviour-check.sh OLD_BIN NEW_BIN [WORK_DIR [ALLOWED]]
# OLD_BIN, NEW_BIN: hydroarc executables (e.g. a worktree of the previous
# commit built in Release, and build/hydroarc). Each runs on its own tree's
# configs: OLD_TREE and NEW_TREE (default: this script's tree) when they are
# not the same. ALLOWED: a file of the differences a change declares, one
# "GLOB<TAB>SED-EXPRESSION" a line (e.g. a renamed key or a status word), applied
# to the old output of each file whose path (relative to the run) matches GLOB
# before the comparison; "#" lines are comments. Runs, for each: the built-in
# paper scenario and configs/paper.toml (time series, summary, resolved config);
# three suite scenarios with other controllers (time series); hydroarc compare
# on the whole suite with the tuned gains; hydroarc tune for every controller
# with a budget of 12; a campaign of s4_box (4 samples, every controller, on
# all threads and on one); tune --campaign of two controllers and of one
# (budget 4, 6 plants); hydroarc keys. Every file is compared byte for byte,
# except the wall-clock fields (wall_time_s) and version/commit/program lines, which
# are masked, resolved configs (compared as key = value sets) and key listings
# (compared without their descriptions). Exit 0 when everything is identical.
# A key a binary spells otherwise (nnarc.kinematic_feedforward, controller.* before
# issue 18) is given to each binary under its own name.
set -euo pipefail
old=$(readlink -f "$1"); new=$(readlink -f "$2")
work=$(readlink -f "${3:-$(mktemp -d)}")
allowed=${4:+$(readlink -f "$4")}
# Outputs of an earlier check would be compared as if fresh: refuse them.
if [ -n "$(ls -A "$work" 2>/dev/null)" ]; then
  echo "behaviour-check: '$work' is not empty (an earlier check's outputs?): give an empty or new folder" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")/.." && pwd)
old_tree=$(readlink -f "${OLD_TREE:-$here}"); new_tree=$(readlink -f "${NEW_TREE:-$here}")
produce() {
  local bin=$1 out=$2
  mkdir -p "$out"
  cd "$3"
  local kff=nnarc.kinematic_feedforward
  "$bin" keys "$kff" >/dev/null 2>&1 || kff=controller.kinematic_feedforward
  "$bin" run --out "$out/default" >/dev/null
  "$bin" run configs/paper.toml --out "$out/paper" >/dev/null
  "$bin" run configs/suite/s2_sensors.toml --set controller.type=pid --out "$out/s2_pid" >/dev/null
  "$bin" run configs/suite/s3_underwater_arm.toml --set controller.type=arc --out "$out/s3_arc" >/dev/null
  "$bin" run configs/suite/s4_mismatch.toml --with configs/tuned/10khz/nnarc.toml \
    --set "$kff=true" --out "$out/s4_nnarc_kff" >/dev/null
  "$bin" run configs/suite/s5_disturbances.toml --set controller.type=nnarc_state --out "$out/s5_state" >/dev/null
  "$bin" compare --quiet --out "$out/compare" >/dev/null
  "$bin" tune --quiet --budget 12 --out "$out/tune" >/dev/null
  "$bin" campaign configs/campaigns/s4_box.toml --set campaign.samples=4 --quiet \
    --out "$out/campaign" >/dev/null
  "$bin" campaign configs/campaigns/s4_box.toml --set campaign.samples=4 --threads 1 --quiet \
    --out "$out/campaign_1thread" >/dev/null
  "$bin" tune --quiet --campaign configs/campaigns/s4_box.toml --controller pid --controller arc \
    --budget 4 --set campaign.tune_samples=6 --out "$out/tune_campaign" >/dev/null
  # One controller: the cores left over are shared by each candidate's plants.
  "$bin" tune --quiet --campaign configs/campaigns/s4_box.toml --controller nnarc_dc \
    --budget 4 --set campaign.tune_samples=6 --out "$out/tune_campaign_one" >/dev/null
  "$bin" keys > "$out/keys.txt"
  "$bin" keys --markdown > "$out/keys.md"
}
[ -d "$work/old" ] || produce "$old" "$work/old" "$old_tree"  # reuse the old outputs
produce "$new" "$work/new" "$new_tree"
# Resolved configs are compared as sets of key = value (the key order and
# comments may change); key listings as key, type, default and range (the
# descriptions may change); everything else byte for byte.
# A campaign writes its base's absolute path (spec.toml), so its tree's path
# is written <tree>; its spec_hash covers that path, so it is compared only
# when both trees are one.
mask() {
  local tree=$2
  case "$1" in
    *.toml) python3 -c '
import sys, tomllib
def walk(p, x):
    for k, v in x.items():
        kk = p + "." + k if p else k
        if isinstance(v, dict): walk(kk, v)
        else: print(kk, "=", repr(v))
walk("", tomllib.load(open(sys.argv[1], "rb")))' "$1" | sed "s#$tree/#<tree>/#g" | sort ;;
    */keys.txt) sed -E 's/ \((paper|notes|ours)\) - .*$//' "$1" | sort ;;
    */keys.md) awk -F'|' '{print $2 $3 $4 $5}' "$1" | sort ;;
    *.json) python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("wall_time_s", "version", "commit", "program"): d.pop(k, None)
if sys.argv[2] == "1": d.pop("spec_hash", None)
print(json.dumps(d, sort_keys=True, indent=1))' "$1" "$two_trees" ;;  # the keys as a set
    *) sed -E 's/"wall_time_s": *[^,}]*/"wall_time_s": X/; /"(version|commit)":/d' "$1" ;;
  esac
}
# Outputs compared as sets (sorted by mask): sorted again after a renaming.
sets() { case "$1" in *.toml | */keys.txt | */keys.md) sort ;; *) cat ;; esac; }
# The old output with the declared differences applied.
allow() {
  local rel=$1 glob expr
  if [ -z "$allowed" ]; then cat; return; fi
  local script=()
  while IFS=$'\t' read -r glob expr; do
    [ -z "$glob" ] || [ "${glob:0:1}" = "#" ] && continue
    # shellcheck disable=SC2053
    [[ $rel == $glob ]] && script+=(-e "$expr")
  done < "$allowed"
  if [ ${#script[@]} -eq 0 ]; then cat; else sed -E "${script[@]}"; fi
}
two_trees=0
[ "$old_tree" = "$new_tree" ] || two_trees=1
status=0
while IFS= read -r f; do
  rel=${f#"$work/old/"}
  if [ ! -f "$work/new/$rel" ]; then echo "missing in new: $rel"; status=1; continue; fi
  if ! cmp -s <(mask "$f" "$old_tree" | allow "$rel" | sets "$f") <(mask "$work/new/$rel" "$new_tree"); then
    echo "DIFFERS: $rel"; status=1
  fi
done < <(find "$work/old" -type f | sort)
n=$(find "$work/old" -type f | wc -l)
[ $status -eq 0 ] && echo "behaviour-check: $n files identical (wall time and version masked${allowed:+, the differences of $allowed allowed}) in $work"
exit $status
