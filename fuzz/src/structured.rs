//! Structured inputs: scenes and χ inputs built field by field from numbers chosen to break
//! things, most of them well formed so that they reach the planner, and the clamp that keeps
//! one case cheap.

use proptest::prelude::*;
use serde_json::{Value, json};

use crate::mutation::NASTY;

/// A number: usually ordinary (quarters in −8 … 16, so that geometry lands on cell centres
/// and faces), sometimes nasty. Values of the wrong JSON type are left to the mutation
/// harnesses: here they would stop almost every scene at the parser.
pub fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        20 => (-32..64i32).prop_map(|x| json!(f64::from(x) / 4.0)),
        1 => (0..NASTY.len()).prop_map(|k| serde_json::from_str::<Value>(NASTY[k]).unwrap_or(json!(1e308))),
    ]
}

/// A length: usually a positive quarter up to 4, sometimes a nasty number.
pub fn positive() -> impl Strategy<Value = Value> {
    prop_oneof![
        20 => (1..16i32).prop_map(|x| json!(f64::from(x) / 4.0)),
        1 => (0..NASTY.len()).prop_map(|k| serde_json::from_str::<Value>(NASTY[k]).unwrap_or(json!(1e308))),
    ]
}

/// A coordinate list of (almost always) `d` numbers.
pub fn coords(d: usize) -> impl Strategy<Value = Value> {
    prop_oneof![
        40 => prop::collection::vec(number(), d..=d).prop_map(Value::Array),
        1 => prop::collection::vec(number(), 0..5).prop_map(Value::Array),
    ]
}

/// The obstacle types of a structured scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `ball`.
    Ball,
    /// `box` (rotated about z in 2-D, about y in 3-D).
    Box,
    /// `capsule`.
    Capsule,
    /// `voxels`: a small occupancy map, by occupied indices or runs, some out of range.
    Voxels,
    /// `torus`.
    Torus,
    /// `convex`: the hull of a few points.
    Convex,
    /// `mesh`: a tetrahedron (closed, sometimes inside out) or an open fan.
    Mesh,
    /// `tube`, open or closed.
    Tube,
}

impl Kind {
    /// Every type.
    pub const ALL: [Kind; 8] = [
        Kind::Ball,
        Kind::Box,
        Kind::Capsule,
        Kind::Voxels,
        Kind::Torus,
        Kind::Convex,
        Kind::Mesh,
        Kind::Tube,
    ];
    /// The types a 2-D scene takes.
    pub const PLANAR: [Kind; 4] = [Kind::Ball, Kind::Box, Kind::Capsule, Kind::Voxels];
}

/// A collision rule other than the default (`cell-centre`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Collision {
    /// `swept`.
    Swept,
}

impl Collision {
    /// The scene's word for it.
    pub fn name(self) -> &'static str {
        match self {
            Collision::Swept => "swept",
        }
    }
}

/// A skeletoniser other than the default (`auto`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Skeleton {
    /// `voxel`.
    Voxel,
    /// `primitive`.
    Primitive,
}

impl Skeleton {
    /// The scene's word for it.
    pub fn name(self) -> &'static str {
        match self {
            Skeleton::Voxel => "voxel",
            Skeleton::Primitive => "primitive",
        }
    }
}

/// The collision rule and skeletoniser a structured scene names (`None`: left out, the
/// default).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Methods {
    /// `collision`.
    pub collision: Option<Collision>,
    /// `skeleton`.
    pub skeleton: Option<Skeleton>,
}

/// Methods: mostly the defaults, else swept collision, voxel or primitive skeletons, or
/// swept collision with voxel skeletons.
pub fn methods() -> impl Strategy<Value = Methods> {
    let m = |collision, skeleton| {
        Just(Methods {
            collision,
            skeleton,
        })
    };
    prop_oneof![
        2 => m(None, None),
        1 => m(Some(Collision::Swept), None),
        1 => m(None, Some(Skeleton::Voxel)),
        1 => m(None, Some(Skeleton::Primitive)),
        1 => m(Some(Collision::Swept), Some(Skeleton::Voxel)),
    ]
}

/// An obstacle of a random type with random (sometimes missing or wrong) fields.
pub fn obstacle(d: usize, timed: bool) -> impl Strategy<Value = Value> {
    let motion = prop_oneof![
        if timed { 3 } else { 20 } => Just(Value::Null),
        1 => (coords(d), coords(d), number()).prop_map(|(v, c, w)| {
            json!({"velocity": v, "rotation": {"center": c, "angular_velocity": w}})
        }),
    ];
    let halves = prop_oneof![
        20 => prop::collection::vec(positive(), d..=d).prop_map(Value::Array),
        1 => coords(d),
    ];
    // Tori, tubes, hulls and meshes are 3-D shapes: mostly not offered in 2-D.
    let offered = if d == 3 {
        Kind::ALL.to_vec()
    } else {
        Kind::PLANAR.to_vec()
    };
    (
        prop_oneof![20 => prop::sample::select(offered), 1 => prop::sample::select(Kind::ALL.to_vec())],
        coords(d),
        halves,
        positive(),
        positive(),
        prop::collection::vec(coords(d), 2..6),
        any::<bool>(),
        motion,
    )
        .prop_map(move |(kind, a, b, r, r2, pts, closed, motion)| {
            let mut o = match kind {
                Kind::Ball => json!({"type": "ball", "center": a, "radius": r}),
                Kind::Box if d == 2 => json!({"type": "box", "center": a, "half_extents": b, "rotation": r2}),
                Kind::Box => json!({"type": "box", "center": a, "half_extents": b, "rotation": [0, r2, 0]}),
                Kind::Capsule => json!({"type": "capsule", "a": a, "b": b, "radius": r}),
                // An occupancy map (also in 2-D): small dims, indices some out of range.
                Kind::Voxels => {
                    let n = pts.len();
                    let dims = vec![n; d];
                    let occupied: Vec<usize> = (0..n * 2).map(|i| (i * 7 + usize::from(closed)) % (n.pow(2) + 2)).collect();
                    if closed {
                        json!({"type": "voxels", "origin": a, "voxel_size": r, "dims": dims, "occupied": occupied})
                    } else {
                        json!({"type": "voxels", "origin": a, "voxel_size": r, "dims": dims, "runs": [[1, n], [n * 2, 3]]})
                    }
                }
                Kind::Torus => json!({"type": "torus", "center": a, "axis": b, "major_radius": r, "minor_radius": r2}),
                Kind::Convex => json!({"type": "convex", "points": pts}),
                // A mesh over the points: a closed tetrahedron when there are four of them
                // (sometimes flipped), else a fan that is open.
                Kind::Mesh => {
                    let n = u32::try_from(pts.len()).unwrap_or(4);
                    let tris: Vec<[u32; 3]> = if n == 4 {
                        if closed { vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]] } else { vec![[0, 1, 2], [0, 1, 3], [0, 3, 2], [1, 2, 3]] }
                    } else {
                        (1..n - 1).map(|i| [0, i, i + 1]).collect()
                    };
                    json!({"type": "mesh", "vertices": pts, "triangles": tris})
                }
                Kind::Tube => json!({"type": "tube", "points": pts, "radius": r, "closed": closed}),
            };
            if !motion.is_null() {
                o["motion"] = motion;
            }
            o
        })
}

/// A whole scene: workspace, a small grid (sometimes a huge or empty one), obstacles, start,
/// goal, query options and sometimes a time axis.
pub fn scene() -> impl Strategy<Value = Value> {
    (2..=3usize).prop_flat_map(|d| {
        let cells = prop_oneof![
            30 => prop::collection::vec(1..10usize, d..=d).prop_map(|c| json!(c)),
            1 => prop::collection::vec(0..3usize, 0..4).prop_map(|c| json!(c)),
            1 => Just(json!(vec![1_000_000_000usize; d])),
        ];
        let query = (
            prop_oneof![Just(Value::Null), (0..30usize).prop_map(|k| json!(k))],
            prop_oneof![Just(Value::Null), number()],
            prop_oneof![Just(Value::Null), number()],
            prop_oneof![Just(Value::Null), prop::collection::vec(-3..3i64, 0..3).prop_map(|k| json!(k))],
            prop_oneof![Just(Value::Null), prop::collection::vec(coords(d), 0..4).prop_map(Value::Array)],
            prop::sample::select(vec!["exact", "euclidean", "zero", "astar"]),
        )
            .prop_map(|(k, eps, max_cost, target, same, h)| {
                let mut q = json!({"heuristic": h, "max_expansions": 200_000});
                for (name, v) in [("k", k), ("epsilon", eps), ("max_cost", max_cost), ("target", target), ("same_class_as", same)] {
                    if !v.is_null() {
                        q[name] = v;
                    }
                }
                q
            });
        let time = prop_oneof![
            2 => Just(Value::Null),
            1 => (prop_oneof![10 => 2..8usize, 1 => 0..2usize], positive(), positive())
                .prop_map(|(s, dt, w)| json!({"steps": s, "dt": dt, "weight": w})),
        ];
        (time, any::<u64>()).prop_flat_map(move |(time, _)| {
            let timed = !time.is_null();
            (
                prop_oneof![20 => Just(json!(vec![0.0; d])), 1 => coords(d)],
                prop_oneof![20 => Just(json!(vec![8.0; d])), 1 => coords(d)],
                cells.clone(),
                prop::sample::select(vec!["full", "axis"]),
                prop_oneof![3 => Just(json!(0.0)), 1 => (0..4i32).prop_map(|r| json!(f64::from(r) / 4.0))],
                (prop::collection::vec(obstacle(d, timed), 0..4), methods()),
                prop_oneof![3 => Just(json!(vec![0.5; d])), 1 => coords(d)],
                prop_oneof![3 => Just(json!(vec![7.5; d])), 1 => coords(d)],
                query.clone(),
                Just(time),
            )
        })
            .prop_map(|(min, max, cells, conn, rr, (obs, mode), start, goal, query, time)| {
                let mut s = json!({
                    "workspace": {"min": min, "max": max},
                    "grid": {"cells": cells, "connectivity": conn},
                    "robot_radius": rr, "obstacles": obs,
                    "start": start, "goal": goal, "query": query,
                });
                if let Some(c) = mode.collision {
                    s["collision"] = json!(c.name());
                }
                if let Some(k) = mode.skeleton {
                    s["skeleton"] = json!(k.name());
                }
                if !time.is_null() {
                    s["time"] = time;
                }
                s
            })
    })
}

/// A χ input: singularities (points, polylines, simplices) and chains in R^d, d = 2 … 4,
/// with nasty coordinates, repeated vertices and open loops among them.
pub fn chi_input() -> impl Strategy<Value = Value> {
    (2..=4usize).prop_flat_map(|d| {
        let pts = move |n: std::ops::Range<usize>| prop::collection::vec(coords(d), n);
        let sing = prop_oneof![
            2 => (pts(1..2), prop_oneof![Just(json!(1)), number()]).prop_map(|(p, s)| json!({"points": p, "sign": s})),
            3 => (pts(0..7), any::<bool>()).prop_map(|(p, c)| json!({"polyline": p, "closed": c})),
            1 => prop::collection::vec(pts(1..4), 0..4).prop_map(|s| json!({"simplices": s})),
            1 => Just(json!({})),
        ];
        let chain = prop_oneof![
            4 => (pts(0..7), any::<bool>()).prop_map(|(p, c)| json!({"polyline": p, "closed": c})),
            1 => prop::collection::vec(pts(1..4), 0..4).prop_map(|s| json!({"simplices": s})),
        ];
        (prop::collection::vec(sing, 0..3), prop::collection::vec(chain, 0..3))
            .prop_map(|(s, c)| json!({"singularities": s, "chains": c}))
    })
}

/// Clamps the lattice and the search of a parsed scene so that one case stays cheap, keeping
/// sizes the planner must refuse (over its cell cap) as they are.
pub fn keep_cheap(v: &mut Value) {
    if let Some(cells) = v.pointer_mut("/grid/cells").and_then(Value::as_array_mut) {
        let total = cells
            .iter()
            .map(|c| c.as_u64().unwrap_or(1))
            .fold(1u64, u64::saturating_mul);
        if (4096..=100_000_000).contains(&total) {
            for c in cells.iter_mut() {
                if c.as_u64().is_some_and(|n| n > 12) {
                    *c = json!(12);
                }
            }
        }
    }
    if let Some(steps) = v.pointer_mut("/time/steps")
        && steps.as_u64().is_some_and(|s| s > 12)
    {
        *steps = json!(12);
    }
    if let Some(q) = v.get_mut("query").and_then(Value::as_object_mut) {
        let capped = q
            .get("max_expansions")
            .and_then(Value::as_u64)
            .is_some_and(|x| x <= 200_000);
        if !capped {
            q.insert("max_expansions".into(), json!(200_000));
        }
    }
}
