//! Primitive skeletons: closed singularities inside the obstacles (or outside the workspace)
//! that carry the holes the obstacles make in free space, shape by shape.
//!
//! * 3-D: a torus yields its core circle (a polygon fine enough to stay inside the tube); a
//!   closed tube its polyline; a ball, box, capsule or open tube nothing — unless it touches
//!   the workspace boundary in two separate patches (a pillar from floor to ceiling), when the
//!   chord between the patches inside the obstacle is closed through the outside: out through
//!   each patch, then along a sphere around the workspace.
//! * 2-D: every obstacle not touching the workspace boundary is a hole: its centre (a
//!   capsule's midpoint) is a point singularity; one touching the boundary is joined to the
//!   outside and carries none.
//!
//! Overlapping obstacles can make loops no single primitive has (an arch of three boxes). The
//! union of two intersecting convex sets is contractible (nerve theorem), so an isolated
//! overlapping pair of convex primitives is accepted; anything more tangled is reported as
//! [`SkeletonError::Overlap`] until the general skeletoniser exists.

use chi_core::prelude::{Point, Singularity};

use super::{BoundaryCause, OverlapCause, SkeletonError};
use crate::set::ObstacleSet;
use crate::shape::{Obstacle, Shape};
use crate::workspace::Workspace;

fn is_convex(s: &Shape) -> bool {
    matches!(
        s,
        Shape::Ball { .. } | Shape::Box { .. } | Shape::Capsule { .. }
    )
}

/// Points sampling the tube around a torus' core circle, for distances to other shapes.
fn core_circle(center: [f64; 3], axis: [f64; 3], major: f64, n: usize) -> Vec<[f64; 3]> {
    let a = Point::<3>::from(axis).normalize();
    let u = crate::geometry::perpendicular(&a);
    let w = a.cross(&u);
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let p = Point::<3>::from(center) + (u * t.cos() + w * t.sin()) * major;
            [p.x, p.y, p.z]
        })
        .collect()
}

/// A lower bound on the distance between two obstacles (0 if they intersect).
fn obstacle_distance(a: &Obstacle, b: &Obstacle) -> f64 {
    // Sample the thinner description densely: tori by their core circle, everything else by
    // parry's exact shape-shape distance on the parts.
    if let Shape::Torus {
        center,
        axis,
        major,
        minor,
    } = a.shape()
    {
        let n = 512;
        let sag = major * (1.0 - (std::f64::consts::PI / n as f64).cos());
        let step = major * std::f64::consts::TAU / n as f64;
        return core_circle(*center, *axis, *major, n)
            .iter()
            .map(|p| b.distance(*p))
            .fold(f64::INFINITY, f64::min)
            - minor
            - sag
            - step;
    }
    if matches!(b.shape(), Shape::Torus { .. }) {
        return obstacle_distance(b, a);
    }
    let mut best = f64::INFINITY;
    for (pose1, s1) in a.parry_parts() {
        for (pose2, s2) in b.parry_parts() {
            let d =
                parry3d_f64::query::distance(&pose1, s1, &pose2, s2).map_or(0.0, |r| r.distance);
            best = best.min(d);
        }
    }
    best
}

/// Most segments a torus's skeleton polygon may have (its sagitta must stay inside the tube,
/// so thin tori need many: minor/major ≥ 5.9e-7 fits). A fuzzed torus with a 1e-12 tube asked
/// for 5.8 million, and planning did not finish in two minutes.
pub const MAX_LOOP_SEGMENTS: usize = 4096;

/// Most boundary samples along one axis of a workspace face. A workspace far longer on one
/// axis than its smallest cell would otherwise ask for ~extent/step samples (1e300 of them
/// for a fuzzed scene); past this many, the spacing grows with the extent instead.
const MAX_SAMPLES_PER_AXIS: usize = 4096;

/// Most boundary samples on one workspace face (2^17: a 128³ lattice needs 2^16).
const MAX_FACE_SAMPLES: usize = 1 << 17;

/// How many intervals of at most `step` cover `extent`, capped at [`MAX_SAMPLES_PER_AXIS`].
fn intervals(extent: f64, step: f64) -> usize {
    let n = (extent / step).ceil();
    if n >= 1.0 && n < MAX_SAMPLES_PER_AXIS as f64 {
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "in 1 … MAX_SAMPLES_PER_AXIS"
        )]
        return n as usize;
    }
    if n >= 1.0 { MAX_SAMPLES_PER_AXIS } else { 1 }
}

/// Samples of the workspace boundary: points on each face at spacing ≤ `step` (coarser when a
/// face would need more than [`MAX_SAMPLES_PER_AXIS`] along an axis or [`MAX_FACE_SAMPLES`]
/// in all), with the face's outward normal.
fn boundary_samples(ws: &Workspace, step: f64) -> Vec<([f64; 3], [f64; 3])> {
    let mut out = Vec::new();
    for axis in 0..3 {
        let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
        let count = |k: usize| intervals(ws.max[k] - ws.min[k], step);
        let (mut nu, mut nw) = (count(u), count(w));
        // A face long on both axes (a workspace 1e-9 thin, 10 wide: 4096² samples) is sampled
        // more coarsely, keeping the aspect, so that a face holds about MAX_FACE_SAMPLES.
        if nu * nw > MAX_FACE_SAMPLES {
            let shrink = (MAX_FACE_SAMPLES as f64 / (nu * nw) as f64).sqrt();
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "positive and at most MAX_SAMPLES_PER_AXIS"
            )]
            let scaled = |n: usize| ((n as f64 * shrink).floor() as usize).max(1);
            (nu, nw) = (scaled(nu), scaled(nw));
        }
        for (side, value) in [(-1.0, ws.min[axis]), (1.0, ws.max[axis])] {
            for i in 0..=nu {
                for j in 0..=nw {
                    let mut p = [0.0; 3];
                    p[axis] = value;
                    p[u] = ws.min[u] + (ws.max[u] - ws.min[u]) * i as f64 / nu as f64;
                    p[w] = ws.min[w] + (ws.max[w] - ws.min[w]) * j as f64 / nw as f64;
                    let mut n = [0.0; 3];
                    n[axis] = side;
                    out.push((p, n));
                }
            }
        }
    }
    out
}

/// Union-find root with path halving.
fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

/// Connected patches of the boundary samples inside obstacle `o` (grown by `grow`): samples
/// within 1.5 `step` of each other join. A hash grid of that size means each sample meets
/// only the samples of its 27 neighbouring grid cells, so the work is linear in the samples
/// (all pairs made a robot radius covering the boundary take minutes).
fn contact_patches(
    o: &Obstacle,
    samples: &[([f64; 3], [f64; 3])],
    step: f64,
    grow: f64,
) -> Vec<Vec<usize>> {
    let inside: Vec<usize> = (0..samples.len())
        .filter(|&i| o.contains(samples[i].0, grow))
        .collect();
    let lim = 1.5 * step;
    #[expect(
        clippy::cast_possible_truncation,
        reason = "a grid index; samples are bounded coordinates, saturating cast is fine"
    )]
    let bucket = |p: [f64; 3]| p.map(|x| (x / lim).floor() as i64);
    let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> =
        std::collections::HashMap::new();
    for (i, &sample) in inside.iter().enumerate() {
        grid.entry(bucket(samples[sample].0)).or_default().push(i);
    }
    let mut parent: Vec<usize> = (0..inside.len()).collect();
    for (i, &sample) in inside.iter().enumerate() {
        let a = samples[sample].0;
        let c = bucket(a);
        for d in 0..27_i64 {
            let key = [
                c[0].saturating_add(d % 3 - 1),
                c[1].saturating_add(d / 3 % 3 - 1),
                c[2].saturating_add(d / 9 - 1),
            ];
            for &j in grid.get(&key).map_or(&[][..], Vec::as_slice) {
                if j <= i {
                    continue;
                }
                let b = samples[inside[j]].0;
                let d2: f64 = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum();
                if d2 <= lim * lim {
                    let (ra, rb) = (find(&mut parent, i), find(&mut parent, j));
                    parent[ra] = rb;
                }
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> =
        std::collections::BTreeMap::new();
    for (i, &sample) in inside.iter().enumerate() {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(sample);
    }
    // In order of each patch's first sample, so the loop orientation does not depend on
    // which root the union-find picked.
    let mut patches: Vec<Vec<usize>> = groups.into_values().collect();
    patches.sort_unstable_by_key(|p| p[0]);
    patches
}

/// Checks overlaps: see the module docs for what is accepted.
///
/// # Errors
/// [`SkeletonError::Overlap`] naming a pair.
pub(crate) fn check_overlaps(
    set: &ObstacleSet,
    boundary_touching: &[bool],
) -> Result<(), SkeletonError> {
    let obs = set.obstacles();
    let n = obs.len();
    let mut degree = vec![0usize; n];
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in (i + 1)..n {
            if obstacle_distance(&obs[i], &obs[j]) <= 2.0 * set.robot_radius() {
                degree[i] += 1;
                degree[j] += 1;
                pairs.push((i, j));
            }
        }
    }
    for &(a, b) in &pairs {
        let cause = if !is_convex(obs[a].shape()) || !is_convex(obs[b].shape()) {
            OverlapCause::NotConvex
        } else if degree[a] > 1 || degree[b] > 1 {
            OverlapCause::ThirdObstacle
        } else if boundary_touching[a] || boundary_touching[b] {
            OverlapCause::Boundary
        } else {
            continue;
        };
        return Err(SkeletonError::Overlap { a, b, cause });
    }
    Ok(())
}

/// The skeletons of a 3-D scene: (obstacle index, closed singularity) pairs.
///
/// `step` is the boundary sampling resolution for contact patches (the lattice's cell
/// size is a good choice: a contact smaller than a cell blocks no cell anyway).
///
/// # Errors
/// [`SkeletonError`] as the module docs describe.
pub fn skeletons_3d(
    set: &ObstacleSet,
    ws: &Workspace,
    step: f64,
) -> Result<Vec<(usize, Singularity<3>)>, SkeletonError> {
    check_primitive(set)?;
    let samples = boundary_samples(ws, step / 2.0);
    let grow = set.robot_radius();
    let patches: Vec<Vec<Vec<usize>>> = set
        .obstacles()
        .iter()
        .map(|o| contact_patches(o, &samples, step / 2.0, grow))
        .collect();
    let touching: Vec<bool> = patches.iter().map(|p| !p.is_empty()).collect();
    check_overlaps(set, &touching)?;
    let mut out = Vec::new();
    for (i, o) in set.obstacles().iter().enumerate() {
        let pts: Vec<Point<3>> = match o.shape() {
            Shape::Torus {
                center,
                axis,
                major,
                minor,
            } => {
                if minor >= major {
                    return Err(SkeletonError::Unsupported {
                        obstacle: i,
                        why: "a torus needs minor_radius < major_radius".into(),
                    });
                }
                // Chord sagitta R (1 − cos(π/n)) ≤ minor/2 keeps the polygon in the tube.
                #[expect(
                    clippy::cast_possible_truncation,
                    clippy::cast_sign_loss,
                    reason = "positive and small"
                )]
                let n = ((std::f64::consts::PI / (1.0 - minor / (2.0 * major)).acos()).ceil()
                    as usize)
                    .max(16);
                if n > MAX_LOOP_SEGMENTS {
                    return Err(SkeletonError::Unsupported {
                        obstacle: i,
                        why: format!(
                            "a torus this thin (minor/major = {:.1e}) needs more than {MAX_LOOP_SEGMENTS} skeleton segments to stay inside its tube; thicken it",
                            minor / major
                        ),
                    });
                }
                core_circle(*center, *axis, *major, n)
                    .into_iter()
                    .map(Point::<3>::from)
                    .collect()
            }
            Shape::Tube {
                points,
                closed: true,
                ..
            } => points.iter().map(|p| Point::<3>::from(*p)).collect(),
            _ => Vec::new(),
        };
        if !pts.is_empty() {
            if touching[i] {
                return Err(SkeletonError::Boundary {
                    obstacle: i,
                    patches: patches[i].len(),
                    cause: Some(BoundaryCause::OwnHole),
                });
            }
            let s = Singularity::closed_polyline(&pts).map_err(|e| SkeletonError::Invalid {
                obstacle: i,
                why: e.to_string(),
            })?;
            out.push((i, s));
            continue;
        }
        match patches[i].len() {
            0 | 1 => {}
            2 if is_convex(o.shape()) => {
                let s = close_through_outside(o, ws, &samples, &patches[i]).map_err(|cause| {
                    SkeletonError::Boundary {
                        obstacle: i,
                        patches: 2,
                        cause: Some(cause),
                    }
                })?;
                let s = Singularity::closed_polyline(&s).map_err(|e| SkeletonError::Invalid {
                    obstacle: i,
                    why: e.to_string(),
                })?;
                out.push((i, s));
            }
            k => {
                return Err(SkeletonError::Boundary {
                    obstacle: i,
                    patches: k,
                    cause: (!is_convex(o.shape())).then_some(BoundaryCause::NotConvex),
                });
            }
        }
    }
    Ok(out)
}

/// The skeletons of a 2-D scene: one signed point per obstacle that does not touch the
/// workspace boundary, at its centre. An obstacle touching the boundary is joined to the
/// outside: no path can wind around it, so it carries no hole (`step` is the boundary
/// sampling resolution, as in [`skeletons_3d`]).
///
/// # Errors
/// [`SkeletonError::Unsupported`] for tori and tubes.
pub fn skeletons_2d(
    set: &ObstacleSet,
    ws: &Workspace,
    step: f64,
) -> Result<Vec<(usize, Singularity<2>)>, SkeletonError> {
    let mut out = Vec::new();
    let touching = touching_2d(set, ws, step);
    for (i, &touches) in touching.iter().enumerate() {
        let c = centre_2d(set, i)?;
        if touches {
            continue;
        }
        let s = Singularity::point(Point::<2>::new(c[0], c[1]), 1.0).map_err(|e| {
            SkeletonError::Invalid {
                obstacle: i,
                why: e.to_string(),
            }
        })?;
        out.push((i, s));
    }
    Ok(out)
}

/// Refuses shapes that have no primitive skeleton (meshes, convex hulls, voxel maps).
fn check_primitive(set: &ObstacleSet) -> Result<(), SkeletonError> {
    match set.obstacles().iter().position(|o| !o.shape().is_primitive()) {
        Some(i) => Err(SkeletonError::Unsupported {
            obstacle: i,
            why: "meshes, convex hulls and voxel maps have no primitive skeleton: use \"skeleton\": \"auto\" or \"voxel\" (static scenes only)".into(),
        }),
        None => Ok(()),
    }
}

/// A 2-D obstacle's representative point: its centre (a capsule's midpoint).
pub(crate) fn centre_2d(set: &ObstacleSet, i: usize) -> Result<[f64; 3], SkeletonError> {
    check_primitive(set)?;
    match set.obstacles()[i].shape() {
        Shape::Ball { center, .. } | Shape::Box { center, .. } => Ok(*center),
        Shape::Capsule { a, b, .. } => {
            Ok([f64::midpoint(a[0], b[0]), f64::midpoint(a[1], b[1]), 0.0])
        }
        _ => Err(SkeletonError::Unsupported {
            obstacle: i,
            why: "2-D scenes take balls, boxes and capsules".into(),
        }),
    }
}

/// Per obstacle, whether it (grown by the robot radius) touches the boundary of the 2-D
/// workspace rectangle, sampled every `step / 2` (at most [`MAX_SAMPLES_PER_AXIS`] per side).
pub(crate) fn touching_2d(set: &ObstacleSet, ws: &Workspace, step: f64) -> Vec<bool> {
    let mut samples = Vec::new();
    for axis in 0..2 {
        let u = 1 - axis;
        let n = intervals(ws.max[u] - ws.min[u], step / 2.0);
        for value in [ws.min[axis], ws.max[axis]] {
            for i in 0..=n {
                let mut p = [0.0; 3];
                p[axis] = value;
                p[u] = ws.min[u] + (ws.max[u] - ws.min[u]) * i as f64 / n as f64;
                samples.push(p);
            }
        }
    }
    set.obstacles()
        .iter()
        .map(|o| samples.iter().any(|&p| o.contains(p, set.robot_radius())))
        .collect()
}

/// The loop through a convex obstacle touching the boundary in two patches: the chord between
/// the patches (inside the obstacle by convexity), out through each patch along its face
/// normal, and around a sphere enclosing the workspace.
fn close_through_outside(
    o: &Obstacle,
    ws: &Workspace,
    samples: &[([f64; 3], [f64; 3])],
    patches: &[Vec<usize>],
) -> Result<Vec<Point<3>>, BoundaryCause> {
    // Per patch, the contact sample deepest inside the obstacle proper.
    let pick = |patch: &[usize]| -> Result<(Point<3>, Point<3>), BoundaryCause> {
        let best = patch
            .iter()
            .copied()
            .filter(|&i| o.contains(samples[i].0, 0.0))
            .min_by(|&a, &b| {
                let (pa, pb) = (
                    Point::<3>::from(samples[a].0),
                    Point::<3>::from(samples[b].0),
                );
                let c = centroid(patch, samples);
                (pa - c).norm().total_cmp(&(pb - c).norm())
            })
            .ok_or(BoundaryCause::GrownOnly)?;
        Ok((
            Point::<3>::from(samples[best].0),
            Point::<3>::from(samples[best].1),
        ))
    };
    let (a, na) = pick(&patches[0])?;
    let (b, nb) = pick(&patches[1])?;
    let lo = Point::<3>::from(ws.min);
    let hi = Point::<3>::from(ws.max);
    let centre = (lo + hi) / 2.0;
    let half_diag = (hi - lo).norm() / 2.0;
    let radius = 1.5 * half_diag;
    let margin = 0.05 * half_diag;
    let (a_out, b_out) = (a + na * margin, b + nb * margin);
    let on_sphere = |p: Point<3>| centre + (p - centre).normalize() * radius;
    let (sa, sb) = (on_sphere(a_out), on_sphere(b_out));
    let mut loop_pts = vec![a, b, b_out, sb];
    loop_pts.extend(outside_arc(centre, radius, sb, sa));
    loop_pts.push(a_out);
    Ok(loop_pts)
}

/// The great-circle arc of the sphere (`centre`, `radius`) from `from` (excluded) to `to`
/// (included), both on the sphere, in steps of ≤ 10° (chords stay outside a box whose half
/// diagonal is below radius · cos 5°). Antipodal ends take a detour through a third point.
pub(crate) fn outside_arc(
    centre: Point<3>,
    radius: f64,
    from: Point<3>,
    to: Point<3>,
) -> Vec<Point<3>> {
    let (ua, ub) = ((to - centre).normalize(), (from - centre).normalize());
    let mut arc = Vec::new();
    let mut way = vec![ub];
    if ua.dot(&ub) < -0.99 {
        way.push(crate::geometry::perpendicular(&ua));
    }
    way.push(ua);
    for w in way.windows(2) {
        let angle = w[0].dot(&w[1]).clamp(-1.0, 1.0).acos();
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "positive and small"
        )]
        let steps = ((angle / 10f64.to_radians()).ceil() as usize).max(1);
        for s in 1..steps {
            let t = s as f64 / steps as f64;
            let p = (w[0] * (1.0 - t) + w[1] * t).normalize();
            arc.push(centre + p * radius);
        }
        arc.push(centre + w[1] * radius);
    }
    // The last point is `to` itself, recomputed: keep the caller's.
    arc.pop();
    arc.push(to);
    arc
}

fn centroid(patch: &[usize], samples: &[([f64; 3], [f64; 3])]) -> Point<3> {
    let mut c = Point::<3>::zeros();
    for &i in patch {
        c += Point::<3>::from(samples[i].0);
    }
    c / patch.len() as f64
}
