#!/usr/bin/env bash
# What the search's tie-break (among states whose f agree to 2^-32 relative, the larger g
# first: `priority` in crates/chi-graph/src/enumerator/relax.rs) costs and buys: the README's
# figures on the 16³ scene and on random maps.
#
#   scripts/tie_break.sh [COMMIT [BITS | lifo]]      (default HEAD)
#
# Makes a second commit beside COMMIT (in a worktree, on no branch) whose priority is f's
# bits alone or, with BITS given, whose tie-break takes BITS mantissa bits (TIE_BITS; fewer
# is weaker: f ordered to 2^-(52-BITS) relative before g), or, with `lifo`, whose priority
# is f alone and whose open list pops the state pushed last among equal priorities (a stack
# beside the heap: scripts/lifo_open_list.patch, made against a01985c), then
#   1. scripts/warm_queries.sh on both: warm 16³ k = 10 queries, time and instructions;
#   2. both `chi-plan plan` binaries, k = 1, each stopped by --max-seconds 60, on
#      random512-10-1's longest problem and on a 2048² random map at 10 %
#      (scripts/grid_maps.py, seed 3: 418 997 blocked cells) from corner to corner;
#   3. with `lifo`, the smoothing test around one disc in the variant's worktree.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
base="$(git -C "$root" rev-parse --short "${1:-HEAD}")"
bits="${2:-}"
work=/tmp/tie_break
mkdir -p "$work"
wt="$work/other_${base}_${bits:-none}"
[ -d "$wt" ] || git -C "$root" worktree add -f --detach "$wt" "$base" > /dev/null
relax="$wt/crates/chi-graph/src/enumerator/relax.rs"
commit() {
  git -C "$wt" -c user.name=tie_break -c user.email=tie_break@localhost commit -q -am "$1"
}
if [ "$bits" = lifo ]; then
  what="a stack among equal f"
  if ! grep -q "STACKED" "$wt/crates/chi-graph/src/open_list.rs"; then
    git -C "$wt" apply "$root/scripts/lifo_open_list.patch"
    commit "$what (scripts/tie_break.sh lifo)"
  fi
elif [ -n "$bits" ]; then
  what="a tie-break of $bits bits"
  if ! grep -q "^const TIE_BITS: u32 = $bits;" "$relax"; then
    sed -i "s/^const TIE_BITS: u32 = .*;/const TIE_BITS: u32 = $bits;/" "$relax"
    commit "$what (scripts/tie_break.sh)"
  fi
else
  what="f alone"
  if grep -q '(f.to_bits() & !mask) | deeper' "$relax"; then
    sed -i 's/^    (f.to_bits() & !mask) | deeper$/    let _ = (mask, deeper);\n    f.to_bits()/' "$relax"
    commit "priority without the tie-break (scripts/tie_break.sh)"
  fi
fi
other="$(git -C "$wt" rev-parse --short HEAD)"
echo "== $base (tie-break) against $other ($what)"
"$root/scripts/warm_queries.sh" "$base" "$other"

map="$root/../shared/maps/movingai/random512-10-1.map"
big="$work/random2048-10"
[ -f "$big.map" ] || python3 "$root/scripts/grid_maps.py" random 2048 10 --seed 3 "$big" > /dev/null
summary='import json, sys
d = json.load(sys.stdin)
s = d["stats"]
print(s["stop"], "cost", [round(c["cost"], 4) for c in d["classes"]], s["expansions"], "expansions")'
for c in "$base" "$other"; do
  dir="/tmp/warm_queries/$c"
  (cd "$dir" && CARGO_TARGET_DIR="/tmp/warm_queries/target_$c" cargo build -q --release --bin chi-plan)
  bin="/tmp/warm_queries/target_$c/release/chi-plan"
  echo "== $c: random512-10-1, 98 0 -> 480 511 (optimum 677.431), k = 1"
  /usr/bin/time -f "%e s, %M KB peak" "$bin" plan --quiet --map "$map" --start 98.5,0.5 \
    --goal 480.5,511.5 --k 1 --max-seconds 60 | python3 -c "$summary"
  echo "== $c: random2048-10 (seed 3), 1 1 -> 2046 2046, k = 1"
  /usr/bin/time -f "%e s, %M KB peak" "$bin" plan --quiet --map "$big.map" --start 1.5,1.5 \
    --goal 2046.5,2046.5 --k 1 --max-seconds 60 | python3 -c "$summary"
done
if [ "$bits" = lifo ]; then
  echo "== $other: smoothing around one disc (within 1 % of the analytic length?)"
  (cd "/tmp/warm_queries/$other" && CARGO_TARGET_DIR="/tmp/warm_queries/target_$other" \
    cargo test -q --release --test integration smoothed_paths_around_a_disc 2>&1 |
    grep -E "test result|smoothed [0-9]" || true)
fi
