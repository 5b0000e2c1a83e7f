//! The enumerator against independent answers: a brute-force enumeration of all walks up to a
//! cost bound grouped by class, `pathfinding`'s Dijkstra, and the stated guarantees (order,
//! distinct classes, constraints, the ε bound).

use std::collections::HashMap;

use chi_core::prelude::*;
use chi_graph::prelude::*;
use ordered_float::OrderedFloat;

/// A 6 × 6 grid (axis or full) with two blocked cells holding point singularities.
fn scene(conn: Connectivity) -> (Lattice<2>, ClassKeys<2>, usize, usize) {
    let holes = [Point::<2>::new(1.5, 3.5), Point::<2>::new(3.5, 1.5)];
    let lat = Lattice::<2>::new(
        Point::<2>::zeros(),
        Point::<2>::new(6.0, 6.0),
        [6, 6],
        conn,
        |c| holes.iter().all(|h| (c - h).norm() > 0.1),
    );
    let sings: Vec<Singularity<2>> = holes
        .iter()
        .map(|h| Singularity::point(*h, 1.0).unwrap())
        .collect();
    let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
    let s = lat.locate(&Point::<2>::new(0.5, 0.5)).unwrap();
    let g = lat.locate(&Point::<2>::new(5.5, 5.5)).unwrap();
    (lat, keys, s, g)
}

/// Least cost per class over all walks from s to g of cost ≤ bound (depth-first, exhaustive).
fn brute_force(
    lat: &Lattice<2>,
    keys: &ClassKeys<2>,
    s: usize,
    g: usize,
    bound: f64,
) -> HashMap<ClassKey, f64> {
    let mut best: HashMap<ClassKey, f64> = HashMap::new();
    let m = keys.len();
    let mut stack = vec![(s, 0.0, vec![0i64; m])];
    while let Some((v, c, key)) = stack.pop() {
        if v == g {
            let e = best.entry(key.clone()).or_insert(f64::INFINITY);
            *e = e.min(c);
        }
        for e in lat.edges(v) {
            let w = lat.target(e);
            let nc = c + lat.weight(e);
            if nc <= bound + 1e-9 {
                let d = keys.crossings(&lat.position(v), &lat.position(w)).unwrap();
                let nk: Vec<i64> = key.iter().zip(&d).map(|(a, b)| a + i64::from(*b)).collect();
                stack.push((w, nc, nk));
            }
        }
    }
    best
}

fn enumerate(
    lat: &Lattice<2>,
    keys: &ClassKeys<2>,
    s: usize,
    g: usize,
    q: &Query,
) -> (Vec<PathClass>, SearchStats) {
    let mut memo = EdgeKeys::new(lat.edge_count());
    let mut it = ClassEnumerator::new(lat, keys, &mut memo, s, g, q);
    let out: Vec<PathClass> = it.by_ref().collect();
    let stats = it.stats();
    (out, stats)
}

#[test]
fn first_classes_match_brute_force() {
    for (conn, bound) in [(Connectivity::Axis, 14.0), (Connectivity::Full, 9.5)] {
        let (lat, keys, s, g) = scene(conn);
        let brute = brute_force(&lat, &keys, s, g, bound);
        let mut expect: Vec<f64> = brute.values().copied().collect();
        expect.sort_by(f64::total_cmp);
        let (found, stats) = enumerate(
            &lat,
            &keys,
            s,
            g,
            &Query {
                k: 100,
                limits: Limits {
                    max_cost: bound,
                    ..Limits::default()
                },
                ..Query::default()
            },
        );
        assert_eq!(stats.stop, Some(StopReason::MaxCost));
        assert_eq!(
            found.len(),
            expect.len(),
            "{conn:?}: {found:?} vs {expect:?}"
        );
        for (f, e) in found.iter().zip(&expect) {
            assert!((f.cost - e).abs() < 1e-9, "{conn:?}: {} vs {e}", f.cost);
            assert!(
                (brute[&f.class] - f.cost).abs() < 1e-9,
                "class {:?} cost {} vs brute {}",
                f.class,
                f.cost,
                brute[&f.class]
            );
        }
        eprintln!("{conn:?}: {} classes within {bound}", found.len());
        assert!(
            found.len() >= 3,
            "{conn:?}: the bound should admit several classes"
        );
    }
}

#[test]
fn k1_equals_dijkstra_and_paths_are_real() {
    for conn in [Connectivity::Axis, Connectivity::Full] {
        let (lat, keys, s, g) = scene(conn);
        let (found, _) = enumerate(
            &lat,
            &keys,
            s,
            g,
            &Query {
                k: 1,
                ..Query::default()
            },
        );
        let succ = |v: &usize| {
            lat.edges(*v)
                .map(|e| (lat.target(e), OrderedFloat(lat.weight(e))))
                .collect::<Vec<_>>()
        };
        let (_, cost) = pathfinding::prelude::dijkstra(&s, succ, |v| *v == g).unwrap();
        assert!((found[0].cost - cost.0).abs() < 1e-12);
        // The path is a walk of the graph from s to g whose weights sum to the cost, and its
        // key and χ agree with chi-core's own evaluation of the polyline.
        let p = &found[0].vertices;
        assert_eq!((p[0], *p.last().unwrap()), (s, g));
        let mut total = 0.0;
        for w in p.windows(2) {
            let e = lat
                .edges(w[0])
                .find(|&e| lat.target(e) == w[1])
                .expect("consecutive vertices are joined by an edge");
            total += lat.weight(e);
        }
        assert!((total - found[0].cost).abs() < 1e-12);
        let pts: Vec<Point<2>> = p.iter().map(|&v| lat.position(v)).collect();
        assert_eq!(keys.path_key(&pts).unwrap(), found[0].class);
        let chi = keys.path_chi(&pts).unwrap();
        for (a, b) in chi.iter().zip(&found[0].chi) {
            assert!((a.value - b).abs() < 1e-12);
        }
    }
}

#[test]
fn costs_nondecreasing_classes_distinct() {
    let (lat, keys, s, g) = scene(Connectivity::Full);
    let (found, stats) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 25,
            ..Query::default()
        },
    );
    assert_eq!(found.len(), 25);
    assert_eq!(stats.stop, Some(StopReason::FoundK));
    for w in found.windows(2) {
        assert!(w[0].cost <= w[1].cost + 1e-12);
    }
    let mut classes: Vec<&ClassKey> = found.iter().map(|c| &c.class).collect();
    classes.sort();
    classes.dedup();
    assert_eq!(classes.len(), 25);
}

#[test]
fn weighted_astar_is_within_epsilon_of_each_class_optimum() {
    let (lat, keys, s, g) = scene(Connectivity::Full);
    let brute = brute_force(&lat, &keys, s, g, 9.5);
    for eps in [1.5, 3.0] {
        let (found, _) = enumerate(
            &lat,
            &keys,
            s,
            g,
            &Query {
                k: 50,
                epsilon: eps,
                heuristic: Heuristic::Euclidean,
                limits: Limits {
                    max_cost: 9.5,
                    ..Limits::default()
                },
                ..Query::default()
            },
        );
        assert!(!found.is_empty());
        for f in &found {
            let opt = brute[&f.class];
            assert!(
                f.cost <= eps * opt + 1e-9,
                "ε = {eps}: {} > ε × {opt}",
                f.cost
            );
        }
    }
}

#[test]
#[expect(
    clippy::too_many_lines,
    reason = "one case per class filter, in sequence"
)]
fn constraints_are_honoured() {
    let (lat, keys, s, g) = scene(Connectivity::Full);
    let (all, _) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 6,
            ..Query::default()
        },
    );
    // Target: exactly that class, at its optimum.
    let t = all[4].class.clone();
    let (only, stats) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 10,
            filters: ClassFilters {
                target: Some(t.clone()),
                ..ClassFilters::default()
            },
            ..Query::default()
        },
    );
    assert_eq!(only.len(), 1);
    assert_eq!(only[0].class, t);
    assert!((only[0].cost - all[4].cost).abs() < 1e-12);
    assert_eq!(stats.stop, Some(StopReason::FoundK));
    // Forbidden: the two cheapest never appear, the rest keep their order.
    let (rest, _) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 4,
            filters: ClassFilters {
                forbidden: vec![all[0].class.clone(), all[1].class.clone()],
                ..ClassFilters::default()
            },
            ..Query::default()
        },
    );
    assert_eq!(
        rest.iter().map(|c| c.class.clone()).collect::<Vec<_>>(),
        all[2..6]
            .iter()
            .map(|c| c.class.clone())
            .collect::<Vec<_>>()
    );
    // Allowed set.
    let allowed = vec![all[3].class.clone(), all[5].class.clone()];
    let (some, _) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 10,
            limits: Limits {
                max_cost: all[5].cost + 1.0,
                ..Limits::default()
            },
            filters: ClassFilters {
                allowed: Some(allowed.clone()),
                ..ClassFilters::default()
            },
            ..Query::default()
        },
    );
    assert_eq!(
        some.iter().map(|c| c.class.clone()).collect::<Vec<_>>(),
        allowed
    );
    // |χ| bound: nothing returned winds more than once around either hole.
    let (tame, _) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 8,
            limits: Limits {
                max_cost: 30.0,
                ..Limits::default()
            },
            filters: ClassFilters {
                max_abs_chi: Some(vec![1.0, 1.0]),
                ..ClassFilters::default()
            },
            ..Query::default()
        },
    );
    assert!(!tame.is_empty() && tame.iter().all(|c| c.chi.iter().all(|x| x.abs() <= 1.0)));
    // Same class as a reference path (the third class's own path).
    let pts: Vec<Point<2>> = all[2].vertices.iter().map(|&v| lat.position(v)).collect();
    let mut memo = EdgeKeys::new(lat.edge_count());
    let again: Vec<PathClass> =
        ClassEnumerator::new(&lat, &keys, &mut memo, s, g, &Query::default())
            .same_class_as(&pts)
            .unwrap()
            .collect();
    assert_eq!(again.len(), 1);
    assert_eq!(again[0].class, all[2].class);
}

#[test]
#[expect(clippy::too_many_lines, reason = "one case per limit, in sequence")]
fn limits_stop_the_search_with_a_reason() {
    let (lat, keys, s, g) = scene(Connectivity::Full);
    let (_, st) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 1000,
            limits: Limits {
                max_expansions: 500,
                ..Limits::default()
            },
            ..Query::default()
        },
    );
    assert_eq!(st.stop, Some(StopReason::MaxExpansions));
    assert_eq!(st.expansions, 500);
    let (_, st) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 1000,
            limits: Limits {
                max_states: 300,
                ..Limits::default()
            },
            ..Query::default()
        },
    );
    assert_eq!(st.stop, Some(StopReason::MemoryCap));
    assert!(st.states <= 300);
    // A byte cap counts the per-key rows as well as the states: the search stops before the
    // total it reports exceeds the cap, keeping the classes already returned.
    let all_bytes = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 40,
            ..Query::default()
        },
    )
    .1;
    let cap = all_bytes.bytes / 3;
    let (some, st) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            k: 40,
            limits: Limits {
                max_bytes: cap,
                ..Limits::default()
            },
            ..Query::default()
        },
    );
    assert_eq!(st.stop, Some(StopReason::MemoryCap));
    assert!(st.bytes <= cap, "{} > {cap}", st.bytes);
    assert!(some.len() < 40);
    // A byte cap too small for the start's row stops before the first expansion.
    let (none, st) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            limits: Limits {
                max_bytes: 8,
                ..Limits::default()
            },
            ..Query::default()
        },
    );
    assert!(none.is_empty());
    assert_eq!((st.stop, st.expansions), (Some(StopReason::MemoryCap), 0));
    // A wall-clock limit that has already run out stops at the first look at the clock,
    // which comes before the first expansion.
    let (none, st) = enumerate(
        &lat,
        &keys,
        s,
        g,
        &Query {
            limits: Limits {
                max_time: Some(std::time::Duration::ZERO),
                ..Limits::default()
            },
            ..Query::default()
        },
    );
    assert!(none.is_empty());
    assert_eq!((st.stop, st.expansions), (Some(StopReason::TimeLimit), 0));
    // An enclosed goal: no path at all, a fast exhausted answer.
    let lat2 = Lattice::<2>::new(
        Point::<2>::zeros(),
        Point::<2>::new(6.0, 6.0),
        [6, 6],
        Connectivity::Full,
        |c| {
            !((c.x - 4.5).abs() < 1.2 && (c.y - 4.5).abs() < 1.2)
                || (c.x - 4.5).abs() < 0.1 && (c.y - 4.5).abs() < 0.1
        },
    );
    let g2 = lat2.locate(&Point::<2>::new(4.5, 4.5)).unwrap();
    let (none, st) = enumerate(
        &lat2,
        &keys,
        lat2.locate(&Point::<2>::new(0.5, 0.5)).unwrap(),
        g2,
        &Query::default(),
    );
    assert!(none.is_empty());
    assert_eq!(st.stop, Some(StopReason::Exhausted));
    assert_eq!(st.expansions, 0);
}

#[test]
fn a_sparse_search_that_grows_moves_to_rows_and_returns_the_same_classes() {
    // Under `auto` a search that starts in the sparse table (here: a byte cap whose quarter
    // is below the rows of the five keys expected for one hole) moves its states to dense
    // rows once it holds states for half the vertices, and back to the table if new keys
    // outgrow the rows' budget. Both moves must leave the answer alone: the same classes,
    // costs and paths as the table alone and as rows alone.
    let hole = Point::<2>::new(30.5, 30.5);
    let lat = Lattice::<2>::new(
        Point::<2>::zeros(),
        Point::<2>::new(60.0, 60.0),
        [60, 60],
        Connectivity::Full,
        |c| (c - hole).norm() > 0.1,
    );
    let keys = ClassKeys::new(
        &[Singularity::point(hole, 1.0).unwrap()],
        KeyOptions::default(),
    )
    .unwrap();
    let s = lat.locate(&Point::<2>::new(0.5, 0.5)).unwrap();
    let g = lat.locate(&Point::<2>::new(59.5, 59.5)).unwrap();
    // Five rows of 3 600 vertices are 216 000 bytes: a cap of 850 000 leaves 212 500 for
    // rows, enough for four keys (k = 3 needs about that many) and not for nine (k = 8).
    let cap = 850_000;
    for (k, ends_in_rows) in [(3, true), (8, false)] {
        let q = |storage: StateStorage, max_bytes: usize| Query {
            k,
            storage,
            limits: Limits {
                max_bytes,
                ..Limits::default()
            },
            ..Query::default()
        };
        let mut memo = EdgeKeys::new(lat.edge_count());
        let mut it =
            ClassEnumerator::new(&lat, &keys, &mut memo, s, g, &q(StateStorage::Auto, cap));
        let auto: Vec<PathClass> = it.by_ref().collect();
        let st = it.stats();
        assert_eq!(it.is_sparse(), !ends_in_rows, "k = {k}: {st:?}");
        assert!(st.bytes <= cap, "k = {k}: {} > {cap}", st.bytes);
        assert_eq!(auto.len(), k, "k = {k}: {st:?}");
        for (storage, bytes) in [(StateStorage::Sparse, cap), (StateStorage::Dense, 1 << 30)] {
            let (other, _) = enumerate(&lat, &keys, s, g, &q(storage, bytes));
            assert_eq!(other.len(), auto.len(), "k = {k}, {storage:?}");
            for (a, b) in auto.iter().zip(&other) {
                assert_eq!(
                    (a.cost.to_bits(), &a.class, &a.vertices),
                    (b.cost.to_bits(), &b.class, &b.vertices),
                    "k = {k}, {storage:?}"
                );
            }
        }
    }
}

#[test]
fn paged_rows_on_a_large_graph_return_the_classes_of_the_table_and_of_whole_rows() {
    // Rows are paged (64 vertices a page) on graphs of more than 64 Ki vertices, and a sparse
    // search moves to them after 45 000 states here (half the vertices), taking pages only
    // where its states are. A page indexed wrongly, or a state lost in a move, changes a
    // class, a cost or a path. Dijkstra order (no heuristic) makes the search wide; the byte
    // caps make it start in the table, then move to rows, and (at the smallest) back.
    let hole = Point::<2>::new(150.5, 150.5);
    let lat = Lattice::<2>::new(
        Point::<2>::zeros(),
        Point::<2>::new(300.0, 300.0),
        [300, 300],
        Connectivity::Full,
        |c| (c - hole).norm() > 0.1,
    );
    assert!(lat.vertex_count() > 1 << 16);
    let keys = ClassKeys::new(
        &[Singularity::point(hole, 1.0).unwrap()],
        KeyOptions::default(),
    )
    .unwrap();
    let s = lat.locate(&Point::<2>::new(100.5, 140.5)).unwrap();
    let g = lat.locate(&Point::<2>::new(200.5, 160.5)).unwrap();
    let q = |storage: StateStorage, max_bytes: usize| Query {
        k: 4,
        storage,
        heuristic: Heuristic::Zero,
        limits: Limits {
            max_bytes,
            ..Limits::default()
        },
        ..Query::default()
    };
    let (table, st) = enumerate(&lat, &keys, s, g, &q(StateStorage::Sparse, 1 << 30));
    assert_eq!(table.len(), 4, "{st:?}");
    assert!(st.states > 90_000, "a wide search: {st:?}");
    let mut ended_in_rows = false;
    // 5 whole rows of 90 000 vertices are 5.4 MB: a quarter of these caps does not hold
    // them, so `auto` starts in the table.
    for cap in [16 << 20, 20 << 20, 1 << 30] {
        let mut memo = EdgeKeys::new(lat.edge_count());
        let mut it =
            ClassEnumerator::new(&lat, &keys, &mut memo, s, g, &q(StateStorage::Auto, cap));
        let auto: Vec<PathClass> = it.by_ref().collect();
        // The largest cap starts in rows; the others start in the table.
        ended_in_rows |= cap < 1 << 30 && !it.is_sparse();
        let (rows, _) = enumerate(&lat, &keys, s, g, &q(StateStorage::Dense, 1 << 30));
        for other in [&auto, &rows] {
            assert_eq!(other.len(), table.len(), "cap {cap}");
            for (a, b) in table.iter().zip(other.iter()) {
                assert_eq!(
                    (a.cost.to_bits(), &a.class, &a.vertices),
                    (b.cost.to_bits(), &b.class, &b.vertices),
                    "cap {cap}"
                );
            }
        }
    }
    assert!(
        ended_in_rows,
        "a search that started in the table ended in paged rows"
    );
}

/// The memo's deltas, stored end to end in one pool and found again by hash, are what
/// chi-core's crossing counts give for every edge, before and after [`EdgeKeys::clear`]
/// (which gives their memory back), and a search with a cleared memo returns the classes of
/// a fresh one.
#[test]
fn memo_deltas_equal_the_crossing_counts_before_and_after_clearing() {
    // 14 point holes on a 24 × 24 lattice: rays of nearby holes overlap, so edges cross
    // several at once and many deltas are distinct.
    let holes: Vec<Point<2>> = (0..14)
        .map(|i| {
            // Off every edge's line: (n + 0.3, m + 0.6) is on no row or column of cell
            // centres and on neither diagonal through them.
            let (n, m) = ((i * 7) % 17, (i * 4 + i / 3) % 17);
            Point::<2>::new(f64::from(3 + n) + 0.3, f64::from(3 + m) + 0.6)
        })
        .collect();
    let lat = Lattice::<2>::new(
        Point::<2>::zeros(),
        Point::<2>::new(24.0, 24.0),
        [24, 24],
        Connectivity::Full,
        |c| holes.iter().all(|h| (c - h).norm() > 0.3),
    );
    let sings: Vec<Singularity<2>> = holes
        .iter()
        .map(|h| Singularity::point(*h, 1.0).unwrap())
        .collect();
    let keys = ClassKeys::new(&sings, KeyOptions::default()).unwrap();
    let mut memo = EdgeKeys::new(lat.edge_count());
    let check = |memo: &mut EdgeKeys, order: &mut dyn Iterator<Item = usize>| {
        let mut distinct = std::collections::HashSet::new();
        for u in order {
            for (e, w, _) in lat.out_edges(u) {
                let want = keys.crossings(&lat.position(u), &lat.position(w)).unwrap();
                let mut got = vec![0; keys.len()];
                match memo.get(&lat, &keys, u, e) {
                    chi_graph::edge_keys::Delta::Zero => {}
                    chi_graph::edge_keys::Delta::Blocked => panic!("edge {e} blocked"),
                    chi_graph::edge_keys::Delta::Crossings(c, slot) => {
                        distinct.insert((slot, c.len() > 1));
                        for x in c {
                            got[x.component as usize] += x.delta;
                        }
                    }
                }
                assert_eq!(got, want, "edge {e} from {u}");
            }
        }
        (distinct.len(), distinct.iter().filter(|d| d.1).count())
    };
    let n = lat.vertex_count();
    let distinct = check(&mut memo, &mut (0..n));
    assert!(
        distinct.0 > 30 && distinct.1 > 5,
        "{distinct:?} distinct deltas, of several crossings"
    );
    let full = memo.cache_bytes();
    memo.clear();
    assert!(
        memo.cache_bytes() < full / 4,
        "{} of {full}",
        memo.cache_bytes()
    );
    assert_eq!(memo.known(), 0);
    assert_eq!(check(&mut memo, &mut (0..n).rev()), distinct);

    let (s, g) = (lat.locate(&Point::<2>::new(0.5, 0.5)).unwrap(), n - 1);
    let q = Query {
        k: 8,
        ..Query::default()
    };
    memo.clear();
    let again: Vec<PathClass> = ClassEnumerator::new(&lat, &keys, &mut memo, s, g, &q).collect();
    let (fresh, _) = enumerate(&lat, &keys, s, g, &q);
    assert_eq!(again.len(), 8);
    for (a, b) in again.iter().zip(&fresh) {
        assert_eq!(a.class, b.class);
        assert_eq!(a.vertices, b.vertices);
        assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    }
}
