//! Singularities in space-time: skeletons swept along their obstacle's motion and closed
//! beyond the planning time range.
//!
//! Planning in space plus time adds the time coordinate t as one more axis (the paper's 3-D +
//! time example). A moving skeleton sweeps a singularity one dimension higher: a 2-D
//! obstacle's representative point sweeps a curve in (x, y, t), a 3-D obstacle's loop sweeps a
//! surface in (x, y, z, t). The skeleton is sampled at the times of [`sample_times`] and
//! consecutive samples are joined linearly (a polyline; a strip of triangles).
//!
//! The sweep covers a time span that contains every lattice time, and is closed beyond it so
//! that it has no boundary:
//! * a swept loop gets a cone cap at each end, its apex a further time step away: the cylinder
//!   loop × [t₀, t₁] plus two caps is a closed (immersed) sphere;
//! * a swept point is joined end to end through a point outside the spatial workspace.
//!
//! The closing pieces lie outside the planning domain (before the first or after the last
//! lattice time, or outside the workspace). The paper joins the loop at t∞ with itself at −t∞
//! instead; both choices give the same χ on every closed chain in the domain, since the two
//! closed surfaces differ by a cycle outside the domain's convex box, whose complement has no
//! second (first, in 3-D) homology — so the cycle bounds there and links nothing inside.

use chi_core::prelude::{ChiError, Point, Simplex, Singularity};

use crate::motion::Motion;
use crate::set::ObstacleSet;
use crate::shape::Shape;
use crate::skeleton::SkeletonError;
use crate::skeleton::primitive;
use crate::workspace::Workspace;

/// The sample times for sweeping a skeleton over [t0, t1]: uniform, with the step from
/// [`Motion::time_step`] (at most `max_step`), both ends included.
///
/// # Panics
/// If `t1 < t0` or `max_step` is not positive.
#[must_use]
pub fn sample_times(
    motion: &Motion,
    reach: f64,
    edge: f64,
    tolerance: f64,
    t0: f64,
    t1: f64,
    max_step: f64,
) -> Vec<f64> {
    assert!(t1 >= t0 && max_step > 0.0, "bad sampling span");
    let step = if motion.is_static() {
        f64::INFINITY
    } else {
        motion
            .time_step(reach, edge, tolerance)
            .unwrap_or(f64::INFINITY)
    }
    .min(max_step);
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a positive count, capped"
    )]
    let n = (((t1 - t0) / step).ceil() as usize).clamp(1, 1_000_000);
    (0..=n)
        .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
        .collect()
}

/// Most triangles a swept skeleton may have (loop points × sample times): beyond it the class
/// keys and the χ offsets would take minutes, so a fast or thin moving obstacle is refused.
pub const MAX_SWEEP_TRIANGLES: usize = 400_000;

fn check_sweep(obstacle: usize, points: usize, times: usize) -> Result<(), SkeletonError> {
    let triangles = 2 * points.max(1) * times;
    if triangles > MAX_SWEEP_TRIANGLES {
        return Err(SkeletonError::Unsupported {
            obstacle,
            why: format!(
                "sweeping its skeleton over the time span needs {times} samples ({triangles} triangles, more than {MAX_SWEEP_TRIANGLES}): slow its motion, thicken it or shorten the time span"
            ),
        });
    }
    Ok(())
}

/// Refuses a motion that carries a point of the obstacle (`points`: its box's corners, or its
/// skeleton's points) further in one lattice time step than the workspace's diagonal: the
/// lattice sees the obstacle only at its time steps, so it would jump across the workspace
/// unseen; the sweep's long slivers make Φ slow to integrate (a torus turning about an axis
/// 10⁵ away took minutes), and swept collision's time of impact crawls (a capsule 4e9 long
/// turning at 4.25 rad per unit time ran for minutes).
fn check_speed(
    obstacle: usize,
    motion: &Motion,
    points: &[[f64; 3]],
    ws: &Workspace,
    dt: f64,
) -> Result<(), SkeletonError> {
    let reach = motion.rotation.map_or(0.0, |r| {
        points.iter().map(|&p| r.reach(p)).fold(0.0, f64::max)
    });
    let spin = motion.rotation.map_or(0.0, |r| r.angular_velocity.abs());
    let v = motion.velocity.iter().map(|x| x * x).sum::<f64>().sqrt();
    let per_step = (spin * reach + v) * dt;
    let diag = (0..3)
        .map(|k| (ws.max[k] - ws.min[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    if per_step > diag {
        return Err(SkeletonError::Unsupported {
            obstacle,
            why: format!(
                "it moves up to {per_step:.3e} per time step, more than the workspace diagonal ({diag:.3e}), so the lattice cannot follow it: use a smaller time.dt or a slower motion"
            ),
        });
    }
    Ok(())
}

fn at4(p: [f64; 3], t: f64) -> Point<4> {
    Point::<4>::new(p[0], p[1], p[2], t)
}

/// A closed loop (base pose, vertices in order) swept along `motion` at `times`, capped at
/// both ends by cones with apexes `cap` before the first and after the last time: a closed
/// oriented triangle surface in (x, y, z, t).
///
/// # Errors
/// [`ChiError`] if the result fails validation (e.g. fewer than 2 times or 3 loop points).
pub fn sweep_loop(
    points: &[[f64; 3]],
    motion: &Motion,
    times: &[f64],
    cap: f64,
) -> Result<Singularity<4>, ChiError> {
    let n = points.len();
    let m = times.len();
    if n < 3 || m < 2 {
        return Err(ChiError::Empty {
            what: "swept loop (needs 3 points and 2 times)",
        });
    }
    let ring = |j: usize| -> Vec<Point<4>> {
        points
            .iter()
            .map(|&p| at4(motion.apply(p, times[j]), times[j]))
            .collect()
    };
    let mut simplices = Vec::with_capacity(2 * n * m);
    let mut lower = ring(0);
    for j in 1..m {
        let upper = ring(j);
        for i in 0..n {
            let k = (i + 1) % n;
            simplices.push(Simplex::new(vec![lower[i], lower[k], upper[k]]));
            simplices.push(Simplex::new(vec![lower[i], upper[k], upper[i]]));
        }
        lower = upper;
    }
    // Caps: their rims run opposite to the strip's free edges, so every edge cancels.
    let apex = |j: usize, dt: f64| -> Point<4> {
        let c = points.iter().fold([0.0; 3], |acc, &p| {
            let q = motion.apply(p, times[j]);
            [acc[0] + q[0], acc[1] + q[1], acc[2] + q[2]]
        });
        at4(c.map(|x| x / n as f64), times[j] + dt)
    };
    let (first, last) = (ring(0), ring(m - 1));
    let (a0, a1) = (apex(0, -cap), apex(m - 1, cap));
    for i in 0..n {
        let k = (i + 1) % n;
        simplices.push(Simplex::new(vec![a0, first[k], first[i]]));
        simplices.push(Simplex::new(vec![a1, last[i], last[k]]));
    }
    Singularity::new(simplices)
}

/// A 2-D point (base pose) swept along `motion` at `times` into a curve in (x, y, t), closed
/// through `outside` (a point outside the workspace): from the last sample to `outside` at
/// `cap` after the last time, back to `outside` at `cap` before the first, and to the first
/// sample.
///
/// # Errors
/// [`ChiError`] if the result fails validation.
pub fn sweep_point(
    p: [f64; 2],
    motion: &Motion,
    times: &[f64],
    outside: [f64; 2],
    cap: f64,
) -> Result<Singularity<3>, ChiError> {
    let mut pts: Vec<Point<3>> = times
        .iter()
        .map(|&t| {
            let q = motion.apply([p[0], p[1], 0.0], t);
            Point::<3>::new(q[0], q[1], t)
        })
        .collect();
    let (t0, t1) = (times[0], times[times.len() - 1]);
    pts.push(Point::<3>::new(outside[0], outside[1], t1 + cap));
    pts.push(Point::<3>::new(outside[0], outside[1], t0 - cap));
    Singularity::closed_polyline(&pts)
}

/// The lattice times of a space-time scene: t_j = first + j·dt up to `last`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSpan {
    /// The first lattice time.
    pub first: f64,
    /// The last lattice time.
    pub last: f64,
    /// The lattice time step.
    pub dt: f64,
}

impl TimeSpan {
    /// The lattice times.
    #[must_use]
    pub fn times(&self) -> Vec<f64> {
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "a small non-negative count"
        )]
        let n = ((self.last - self.first) / self.dt).round() as usize;
        (0..=n).map(|j| self.first + j as f64 * self.dt).collect()
    }

    /// The swept span: half a step beyond the lattice times on either side, so every lattice
    /// edge (between two lattice times) meets only the sampled sweep, never a closing piece.
    fn swept(&self) -> (f64, f64) {
        (self.first - self.dt / 2.0, self.last + self.dt / 2.0)
    }
}

fn invalid(obstacle: usize) -> impl Fn(ChiError) -> SkeletonError {
    move |e| SkeletonError::Invalid {
        obstacle,
        why: e.to_string(),
    }
}

/// How far inside its obstacle a swept skeleton lies (the thickness the sampling tolerance
/// is a fraction of). For a box or capsule this is the depth of its axis or centre, which is
/// what a moving 2-D obstacle sweeps (moving 3-D boxes and capsules carry no loop).
fn depth(shape: &Shape) -> f64 {
    match shape {
        // The core polygon's chords keep a sagitta ≤ minor/2 (see `skeletons_3d`).
        Shape::Torus { minor, .. } => minor / 2.0,
        Shape::Tube { radius, .. } | Shape::Ball { radius, .. } | Shape::Capsule { radius, .. } => {
            *radius
        }
        Shape::Box { half_extents, .. } => half_extents[0].min(half_extents[1]),
        // No primitive skeleton to sweep: the skeleton rules refuse these first.
        Shape::Mesh { .. } | Shape::Convex { .. } | Shape::Voxels(_) => 0.0,
    }
}

/// Refuses any moving obstacle some point of which (a corner of its box, which bounds
/// the distance from the rotation axis) moves further per time step `dt` than the
/// workspace's diagonal. Space-time scenes check this before anything is built.
///
/// # Errors
/// [`SkeletonError::Unsupported`] naming the obstacle and the fix.
pub(crate) fn check_speeds(
    set: &ObstacleSet,
    ws: &Workspace,
    dt: f64,
) -> Result<(), SkeletonError> {
    for (i, o) in set.obstacles().iter().enumerate() {
        let (lo, hi) = o.bounds();
        let corners: Vec<[f64; 3]> = (0..8)
            .map(|c| std::array::from_fn(|k| if c >> k & 1 == 0 { lo[k] } else { hi[k] }))
            .collect();
        check_speed(i, set.motion(i), &corners, ws, dt)?;
    }
    Ok(())
}

/// The skeletons of a 3-D + time scene: each 3-D skeleton loop swept along its obstacle's
/// motion over `span` and capped (see the module docs), in (x, y, z, t).
///
/// The skeleton rules of [`primitive::skeletons_3d`] are checked at every lattice time
/// (overlaps and boundary contacts change as obstacles move). The sampling tolerance is a
/// quarter of the skeleton's depth inside its obstacle (a torus: minor/4).
///
/// # Errors
/// As [`primitive::skeletons_3d`] at any lattice time; [`SkeletonError::Unsupported`]
/// for a moving obstacle that touches the workspace boundary.
pub fn skeletons_3d(
    set: &ObstacleSet,
    ws: &Workspace,
    step: f64,
    span: &TimeSpan,
) -> Result<Vec<(usize, Singularity<4>)>, SkeletonError> {
    for t in span.times() {
        for (i, _) in primitive::skeletons_3d(&set.at_time(t), ws, step)? {
            let moving = !set.motion(i).is_static();
            let own_loop = matches!(
                set.obstacles()[i].shape(),
                Shape::Torus { .. } | Shape::Tube { closed: true, .. }
            );
            if moving && !own_loop {
                return Err(SkeletonError::Unsupported {
                    obstacle: i,
                    why: "a moving obstacle touching the workspace boundary is not supported"
                        .into(),
                });
            }
        }
    }
    // The shapes are given in their pose at t = 0, the base pose of every motion.
    let base = primitive::skeletons_3d(set, ws, step)?;
    let (t0, t1) = span.swept();
    base.into_iter()
        .map(|(i, s)| {
            let m = set.motion(i);
            let pts: Vec<[f64; 3]> = s
                .simplices()
                .iter()
                .map(|e| {
                    let v = e.vertices()[0];
                    [v[0], v[1], v[2]]
                })
                .collect();
            let reach = m
                .rotation
                .map_or(0.0, |r| pts.iter().map(|&p| r.reach(p)).fold(0.0, f64::max));
            let edge = s
                .simplices()
                .iter()
                .map(Simplex::radius)
                .fold(0.0, f64::max)
                * 2.0;
            check_speed(i, m, &pts, ws, span.dt)?;
            let tol = depth(set.obstacles()[i].shape()) / 4.0;
            let times = sample_times(m, reach, edge, tol, t0, t1, f64::INFINITY);
            check_sweep(i, pts.len(), times.len())?;
            sweep_loop(&pts, m, &times, span.dt)
                .map(|s| (i, s))
                .map_err(invalid(i))
        })
        .collect()
}

/// The skeletons of a 2-D + time scene by the voxel skeletoniser: `grid` is the (x, y, t)
/// grid of the blocked lattice cells (as in
/// [`crate::skeleton::complete::check_space_time_2d`]), and its loops
/// ([`crate::skeleton::voxel::VoxelGrid::loops_with`], in the topology `adjacency` names) are closed curves of (x, y, t), each owned by the
/// first obstacle blocking its named voxel then. For obstacles whose swept points miss
/// holes, e.g. two discs whose cells touch as they pass each other.
///
/// # Errors
/// [`SkeletonError::Invalid`] if a loop fails chi-core's validation.
pub fn voxel_skeletons_2d(
    set: &ObstacleSet,
    grid: &crate::skeleton::voxel::VoxelGrid,
    adjacency: crate::skeleton::voxel::Adjacency,
) -> Result<Vec<(usize, Singularity<3>)>, SkeletonError> {
    let grow = set.robot_radius();
    grid.loops_with(adjacency)
        .into_iter()
        .map(|l| {
            let c = grid.centre(grid.coords(l.voxel));
            let owner = (0..set.obstacles().len())
                .find(|&i| {
                    set.obstacles()[i].contains(set.motion(i).invert([c[0], c[1], 0.0], c[2]), grow)
                })
                .unwrap_or(0);
            let pts: Vec<Point<3>> = l.points.iter().map(|&p| Point::<3>::from(p)).collect();
            Singularity::closed_polyline(&pts)
                .map(|s| (owner, s))
                .map_err(invalid(owner))
        })
        .collect()
}

/// The skeletons of a 2-D + time scene: each obstacle's representative point swept along
/// its motion over `span` and closed outside the workspace, in (x, y, t). A static
/// obstacle touching the workspace boundary carries none (as in
/// [`primitive::skeletons_2d`]); a moving one always does.
///
/// # Errors
/// [`SkeletonError::Unsupported`] for tori and tubes.
pub fn skeletons_2d(
    set: &ObstacleSet,
    ws: &Workspace,
    step: f64,
    span: &TimeSpan,
) -> Result<Vec<(usize, Singularity<3>)>, SkeletonError> {
    let touching = primitive::touching_2d(set, ws, step);
    let (t0, t1) = span.swept();
    let outside = [
        ws.max[0] + (ws.max[0] - ws.min[0]),
        f64::midpoint(ws.min[1], ws.max[1]),
    ];
    let mut out = Vec::new();
    for (i, &touches) in touching.iter().enumerate() {
        let c = primitive::centre_2d(set, i)?;
        let m = set.motion(i);
        if m.is_static() && touches {
            continue;
        }
        check_speed(i, m, &[c], ws, span.dt)?;
        let reach = m.rotation.map_or(0.0, |r| r.reach(c));
        let tol = depth(set.obstacles()[i].shape()) / 4.0;
        let times = sample_times(m, reach, 0.0, tol, t0, t1, f64::INFINITY);
        check_sweep(i, 1, times.len())?;
        let s = sweep_point([c[0], c[1]], m, &times, outside, span.dt).map_err(invalid(i))?;
        out.push((i, s));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Rotation;

    fn ring(n: usize, r: f64) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                [5.0, 5.0 + r * a.cos(), 5.0 + r * a.sin()]
            })
            .collect()
    }

    /// chi-core's validation (boundary cancels, connected, non-degenerate) accepts the capped
    /// sweep, static or rotating.
    #[test]
    fn swept_loop_is_a_closed_surface() {
        let rot = Motion {
            rotation: Rotation::new([0.0, 0.0, 1.0], [5.0, 5.0, 5.0], 0.17),
            velocity: [0.0; 3],
        };
        for m in [Motion::default(), rot] {
            let times = sample_times(&m, 3.1, 1.3, 0.2, -0.5, 19.5, 1.0);
            let s = sweep_loop(&ring(16, 3.1), &m, &times, 1.0).unwrap();
            assert_eq!(s.simplex_dim(), 2);
            assert_eq!(s.simplices().len(), 2 * 16 * (times.len() - 1) + 2 * 16);
        }
    }

    #[test]
    fn swept_point_is_a_closed_curve() {
        let m = Motion {
            rotation: None,
            velocity: [0.3, -0.1, 0.0],
        };
        let times = sample_times(&m, 0.0, 0.0, 0.1, -0.5, 9.5, 1.0);
        let s = sweep_point([2.0, 3.0], &m, &times, [-20.0, 5.0], 1.0).unwrap();
        assert_eq!(s.simplices().len(), times.len() + 2);
    }

    /// Every point of the sampled strip lies within the tolerance of the true moving loop:
    /// points of the triangles at times between samples, against the exact polygon at that
    /// time.
    #[test]
    fn sampled_sweep_stays_within_tolerance() {
        let m = Motion {
            rotation: Rotation::new([0.3, 0.0, 1.0], [5.0, 4.0, 5.0], 0.6),
            velocity: [0.05, 0.0, 0.1],
        };
        let pts = ring(16, 3.1);
        let reach = pts
            .iter()
            .map(|&p| m.rotation.unwrap().reach(p))
            .fold(0.0, f64::max);
        let edge = (0..16)
            .map(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % 16]);
                (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
            })
            .fold(0.0, f64::max);
        let tol = 0.1;
        let times = sample_times(&m, reach, edge, tol, 0.0, 10.0, 10.0);
        let s = sweep_loop(&pts, &m, &times, 1.0).unwrap();
        let strip = &s.simplices()[..s.simplices().len() - 32];
        let mut worst: f64 = 0.0;
        for tri in strip {
            let v = tri.vertices();
            for (a, b) in [(0.2, 0.3), (0.5, 0.25), (0.1, 0.8), (0.33, 0.33)] {
                let p = v[0] * (1.0 - a - b) + v[1] * a + v[2] * b;
                // Distance at the same time to the true polygon (its edges, densely).
                let t = p[3];
                let d = (0..16)
                    .flat_map(|i| {
                        let (x, y) = (m.apply(pts[i], t), m.apply(pts[(i + 1) % 16], t));
                        (0..=64).map(move |s| {
                            let u = f64::from(s) / 64.0;
                            let q: [f64; 3] = std::array::from_fn(|k| x[k] + (y[k] - x[k]) * u);
                            (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>().sqrt()
                        })
                    })
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
            }
        }
        assert!(worst <= tol, "deviation {worst} > {tol}");
        assert!(worst > 0.05 * tol, "sampling needlessly fine: {worst}");
    }
}
