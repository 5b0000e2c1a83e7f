#!/usr/bin/env bash
# What relaxation rounds buy (README, the open list's stack): for each shipped map's longest
# problem (k = 10) and three example scenes, `--smooth --smooth-rounds R` for R = 0..3, the
# least process time of three runs and the total smoothed length.
#
#   scripts/smoothing_rounds.sh [BINARY [MAPS_DIR]]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin=${1:-$root/target/release/chi-plan}
maps=${2:-$root/../shared/maps}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {
  local name=$1; shift
  for r in 0 1 2 3; do
    best=
    for _ in 1 2 3; do
      /usr/bin/time -f "%e" -o "$tmp/t" "$bin" plan --quiet "$@" --smooth --smooth-rounds "$r" > "$tmp/out.json"
      t=$(cat "$tmp/t")
      best=$(python3 -c "print(min(float('$t'), float('${best:-inf}')))")
    done
    total=$(python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); print(round(sum(c["cost"] for c in d["classes"]), 3), len(d["classes"]))' "$tmp/out.json")
    echo "$name rounds=$r ${best} s, total length and classes: $total"
  done
}
for n in Berlin_0_256 16room_001 random512-10-1; do
  m="$maps/movingai/$n.map"
  read -r _ _ _ _ sx sy gx gy _ <<< "$(tail -1 "$m.scen")"
  run "$n" --map "$m" --start "$sx.5,$sy.5" --goal "$gx.5,$gy.5" --k 10
done
for s in linked_tori rotating_loop_4d discs_2d; do
  run "$s" "$root/examples/scenes/$s.json"
done
