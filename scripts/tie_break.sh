#!/usr/bin/env bash
# What the search's tie-break (among states whose f agree to 2^-32 relative, the larger g
# first: `priority` in crates/chi-graph/src/enumerator/relax.rs) costs and buys: the README's
# figures on the 16³ scene and on the 512² random map.
#
#   scripts/tie_break.sh [COMMIT]      (default HEAD)
#
# Makes a second commit beside COMMIT (in a worktree, on no branch) whose priority is f's
# bits alone, then
#   1. scripts/warm_queries.sh on both: warm 16³ k = 10 queries, time and instructions;
#   2. both `chi-plan plan` binaries on random512-10-1's longest problem (k = 1), the one
#      without the tie-break stopped by --max-seconds 60.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
base="$(git -C "$root" rev-parse --short "${1:-HEAD}")"
work=/tmp/tie_break
mkdir -p "$work"
wt="$work/untied"
[ -d "$wt" ] || git -C "$root" worktree add -f --detach "$wt" "$base" > /dev/null
relax="$wt/crates/chi-graph/src/enumerator/relax.rs"
if grep -q '(f.to_bits() & !mask) | deeper' "$relax"; then
  sed -i 's/^    (f.to_bits() & !mask) | deeper$/    let _ = (mask, deeper);\n    f.to_bits()/' "$relax"
  git -C "$wt" -c user.name=tie_break -c user.email=tie_break@localhost commit -q -am \
    "priority without the tie-break (scripts/tie_break.sh)"
fi
untied="$(git -C "$wt" rev-parse --short HEAD)"
echo "== $base (tie-break) against $untied (f alone)"
"$root/scripts/warm_queries.sh" "$base" "$untied"

map="$root/../shared/maps/movingai/random512-10-1.map"
for c in "$base" "$untied"; do
  dir="/tmp/warm_queries/$c"
  (cd "$dir" && CARGO_TARGET_DIR="/tmp/warm_queries/target_$c" cargo build -q --release --bin chi-plan)
  echo "== $c: random512-10-1, 98 0 -> 480 511 (optimum 677.431), k = 1"
  /usr/bin/time -f "%e s, %M KB peak" "/tmp/warm_queries/target_$c/release/chi-plan" plan \
    --quiet --map "$map" --start 98.5,0.5 --goal 480.5,511.5 --k 1 --max-seconds 60 |
    python3 -c 'import json, sys
d = json.load(sys.stdin)
s = d["stats"]
print(s["stop"], "cost", [round(c["cost"], 4) for c in d["classes"]], s["expansions"], "expansions")'
done
