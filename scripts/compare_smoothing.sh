#!/usr/bin/env bash
# Smoothed lengths of two chi-plan binaries on the same problems: the README's comparison of
# how well paths of equal lattice cost but different shape smooth (the open list's stack
# against the tie-break).
#
#   scripts/compare_smoothing.sh OLD_BINARY NEW_BINARY MAP N [ROUNDS]
#
# N problems spread evenly over MAP's .scen file, k = 3, `--smooth --smooth-rounds ROUNDS`
# (0 by default); prints the mean, least and largest ratio NEW / OLD over the classes, and
# how many are more than 0.5 % longer or shorter.
set -euo pipefail
old=$1; new=$2; map=$3; n=$4; rounds=${5:-0}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
total=$(wc -l < "$map.scen")
for which in old new; do
  bin=${!which}
  for i in $(seq 1 "$n"); do
    line=$(( 2 + (total - 2) * i / (n + 1) ))
    read -r _ _ _ _ sx sy gx gy _ <<< "$(sed -n "${line}p" "$map.scen")"
    "$bin" plan --quiet --map "$map" --start "$sx.5,$sy.5" --goal "$gx.5,$gy.5" --k 3 \
      --smooth --smooth-rounds "$rounds" |
      python3 -c 'import json, sys; print(" ".join(str(c["cost"]) for c in json.load(sys.stdin)["classes"]))' \
      >> "$tmp/$which"
  done
done
python3 - "$tmp/old" "$tmp/new" <<'PY'
import statistics, sys
a = [list(map(float, l.split())) for l in open(sys.argv[1])]
b = [list(map(float, l.split())) for l in open(sys.argv[2])]
r = [y / x for la, lb in zip(a, b) for x, y in zip(la, lb)]
print(f"{len(r)} classes: new / old mean {statistics.mean(r):.5f}, least {min(r):.4f}, "
      f"largest {max(r):.4f}; > 0.5 % longer {sum(x > 1.005 for x in r)}, "
      f"> 0.5 % shorter {sum(x < 0.995 for x in r)}")
PY
