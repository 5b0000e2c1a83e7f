#!/usr/bin/env bash
# Warm k = 10 queries on the 16³ linked-tori scene, for commits side by side: the README's
# comparison of the search's speed across commits (the `bench` subcommand and criterion
# benches do not exist at every commit, the library's Planner API does).
#
#   scripts/warm_queries.sh COMMIT [COMMIT ...]
#   CELLS=64 REPS=4 WARM_COUNTED=1 scripts/warm_queries.sh COMMIT [COMMIT ...]
#   ROUNDS=6 REPS=1000 scripts/warm_queries.sh COMMIT [COMMIT ...]
#
# For each commit: a worktree under /tmp/warm_queries/COMMIT, a harness example written into
# it (build the planner, plan once cold, then REPS warm queries, 2 000 by default), built in
# release. Then the binaries run alternately, ROUNDS rounds (3 by default), each printing the
# cold query and ms per warm query, then the least per commit (the median moves by 10 % from
# run to run on the 2-core machine); with valgrind installed, the instructions of one warm query (callgrind:
# 1 + WARM_COUNTED queries less 1, over WARM_COUNTED, 5 by default). CELLS (16 by default)
# refines the scene's grid to CELLS³ cells over the same workspace, as `chi-plan bench`'s
# 32³ and 64³ rows do.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work=/tmp/warm_queries
mkdir -p "$work"
cells=${CELLS:-16}
warm=${WARM_COUNTED:-5}
scene="$work/linked_tori_$cells.json"
sed "s/\"cells\": \[16, 16, 16\]/\"cells\": [$cells, $cells, $cells]/" \
  "$root/examples/scenes/linked_tori.json" > "$scene"
grep -q "\"cells\": \[$cells, $cells, $cells\]" "$scene"
bins=()
for c in "$@"; do
  wt="$work/$c"
  [ -d "$wt" ] || git -C "$root" worktree add -f "$wt" "$c" > /dev/null
  cat > "$wt/examples/zz_warm_queries.rs" <<'RS'
//! Warm queries on one scene (written by scripts/warm_queries.sh).
use chi_plan::{planner::Planner, scene};
fn main() {
    let mut args = std::env::args().skip(1);
    let file = args.next().expect("scene file");
    let n: usize = args.next().map_or(0, |a| a.parse().expect("a count"));
    let spec = scene::parse(&std::fs::read_to_string(file).expect("readable")).expect("a scene");
    let mut p = Planner::<3>::new(&spec).expect("a planner");
    let mut q = spec.query.clone();
    q.k = Some(10);
    let mut plan = || p.plan(&spec.start, &spec.goal, &q).expect("a plan").classes.len();
    if n > 0 {
        // n queries, for instruction counts: the first is cold.
        let found: usize = (0..n).map(|_| plan()).sum();
        assert_eq!(found, 10 * n);
        return;
    }
    let t = std::time::Instant::now();
    plan();
    let cold = t.elapsed().as_secs_f64() * 1e3;
    let reps: usize = std::env::var("REPS").map_or(2000, |r| r.parse().expect("a count"));
    let t = std::time::Instant::now();
    let found: usize = (0..reps).map(|_| plan()).sum();
    assert_eq!(found, 10 * reps);
    let warm = t.elapsed().as_secs_f64() * 1e3 / reps as f64;
    println!("cold {cold:.1} ms, {warm:.3} ms a warm query (mean of {reps})");
}
RS
  (cd "$wt" && CARGO_TARGET_DIR="$work/target_$c" cargo build -q --release --example zz_warm_queries)
  bins+=("$work/target_$c/release/examples/zz_warm_queries")
done
declare -A least
for round in $(seq 1 "${ROUNDS:-3}"); do
  for i in "${!bins[@]}"; do
    line="$("${bins[$i]}" "$scene")"
    echo "${*:$((i + 1)):1}: $line"
    ms=$(sed -n 's/.*, \([0-9.]*\) ms a warm query.*/\1/p' <<< "$line")
    if [ -z "${least[$i]:-}" ] || awk "BEGIN { exit !($ms < ${least[$i]}) }"; then
      least[$i]=$ms
    fi
  done
done
for i in "${!bins[@]}"; do
  echo "${*:$((i + 1)):1}: least of ${ROUNDS:-3} rounds ${least[$i]} ms a warm query"
done
if command -v valgrind > /dev/null; then
  for i in "${!bins[@]}"; do
    count() {
      valgrind --tool=callgrind --callgrind-out-file=/dev/null "${bins[$i]}" "$scene" "$1" 2>&1 |
        sed -n 's/.*refs: *//p' | tr -d ,
    }
    one=$(count 1); more=$(count $((1 + warm)))
    echo "${*:$((i + 1)):1}: $(( (more - one) / warm )) instructions a warm query"
  done
fi
