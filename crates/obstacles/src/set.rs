//! The obstacles of a scene and everything asked of them, in one place: the point predicate
//! (cell-centre collision), segment tests (swept collision, static and moving), poses in time
//! and skeletons. The work behind the last two lives in [`crate::query::segment`] (per
//! obstacle) and [`crate::skeleton`]; this type's methods are the doors to it.

use parry3d_f64::math::Vector;

use crate::geometry::parry_vector as v;
use crate::motion::Motion;
use crate::shape::{Obstacle, Shape};
use crate::skeleton::method::{Method, Request, Skeletons};
use crate::skeleton::{self, SkeletonError};
use crate::workspace::Workspace;

/// The obstacles of a scene and the robot radius they are grown by.
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    obstacles: Vec<Obstacle>,
    motions: Vec<Motion>,
    robot_radius: f64,
    /// parry's BVH over the obstacles' boxes grown by the robot radius, for sets of
    /// [`BVH_FROM`] obstacles or more (static queries only: moving obstacles are tested
    /// one by one).
    bvh: Option<parry3d_f64::partitioning::Bvh>,
}

/// The number of obstacles from which point and segment queries go through a BVH.
pub const BVH_FROM: usize = 8;

impl ObstacleSet {
    /// A set of obstacles grown by `robot_radius`.
    #[must_use]
    pub fn new(shapes: Vec<Shape>, robot_radius: f64) -> Self {
        let motions = vec![Motion::default(); shapes.len()];
        Self::with_motions(shapes, motions, robot_radius)
    }

    /// A set of moving obstacles: `shapes[i]` is the base pose (at t = 0) of obstacle i, which
    /// moves by `motions[i]`.
    ///
    /// # Panics
    /// If the two lists differ in length.
    #[must_use]
    pub fn with_motions(shapes: Vec<Shape>, motions: Vec<Motion>, robot_radius: f64) -> Self {
        assert_eq!(shapes.len(), motions.len(), "one motion per shape");
        let obstacles: Vec<Obstacle> = shapes.into_iter().map(Obstacle::new).collect();
        let bvh = (obstacles.len() >= BVH_FROM).then(|| {
            let r = robot_radius;
            let leaves: Vec<parry3d_f64::bounding_volume::Aabb> = obstacles
                .iter()
                .map(|o| {
                    let (lo, hi) = o.bounds();
                    parry3d_f64::bounding_volume::Aabb::new(
                        Vector::new(lo[0] - r, lo[1] - r, lo[2] - r),
                        Vector::new(hi[0] + r, hi[1] + r, hi[2] + r),
                    )
                })
                .collect();
            parry3d_f64::partitioning::Bvh::from_leaves(
                parry3d_f64::partitioning::BvhBuildStrategy::default(),
                &leaves,
            )
        });
        Self {
            obstacles,
            motions,
            robot_radius,
            bvh,
        }
    }

    /// The motion of obstacle `i`.
    #[must_use]
    pub fn motion(&self, i: usize) -> &Motion {
        &self.motions[i]
    }

    /// Whether `p` is blocked at time `t` by any obstacle in its pose at `t`.
    #[must_use]
    pub fn blocked_at(&self, p: [f64; 3], t: f64) -> bool {
        self.obstacles
            .iter()
            .zip(&self.motions)
            .any(|(o, m)| o.contains(m.invert(p, t), self.robot_radius))
    }

    /// The obstacles.
    #[must_use]
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The robot radius.
    #[must_use]
    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }

    /// The obstacles whose grown boxes meet the box [lo, hi]: through the BVH when there is
    /// one, else all of them (indices, in no particular order).
    pub(crate) fn candidates(&self, lo: [f64; 3], hi: [f64; 3]) -> Vec<usize> {
        match &self.bvh {
            None => (0..self.obstacles.len()).collect(),
            Some(bvh) => {
                let query = parry3d_f64::bounding_volume::Aabb::new(v(lo), v(hi));
                bvh.intersect_aabb(&query).map(|i| i as usize).collect()
            }
        }
    }

    /// Whether `p` is blocked by any obstacle (cell-centre semantics).
    #[must_use]
    pub fn blocked(&self, p: [f64; 3]) -> bool {
        self.blocking(p).is_some()
    }

    /// Index of the first obstacle blocking `p`.
    #[must_use]
    pub fn blocking(&self, p: [f64; 3]) -> Option<usize> {
        if self.bvh.is_none() {
            return self
                .obstacles
                .iter()
                .position(|o| o.contains(p, self.robot_radius));
        }
        self.candidates(p, p)
            .into_iter()
            .filter(|&i| self.obstacles[i].contains(p, self.robot_radius))
            .min()
    }

    // Moving obstacles.

    /// The self with every obstacle in its pose at time t.
    #[must_use]
    pub fn at_time(&self, t: f64) -> ObstacleSet {
        ObstacleSet::new(
            self.obstacles()
                .iter()
                .enumerate()
                .map(|(i, o)| o.shape().moved(self.motion(i), t))
                .collect(),
            self.robot_radius(),
        )
    }

    /// Refuses any moving obstacle some point of which (a corner of its box, which bounds
    /// the distance from the rotation axis) moves further per time step `dt` than the
    /// workspace's diagonal. Space-time scenes check this before anything is built.
    ///
    /// # Errors
    /// [`SkeletonError::Unsupported`] naming the obstacle and the fix.
    pub fn check_speeds(&self, ws: &Workspace, dt: f64) -> Result<(), SkeletonError> {
        skeleton::space_time::check_speeds(self, ws, dt)
    }

    // Skeletons.

    /// The skeletons `request` asks for, by `method`: the one entry point to the
    /// skeletonisers (each also callable on its own: [`skeleton::primitive::skeletons_3d`],
    /// [`skeleton::voxel::skeletons_3d`], [`skeleton::space_time::skeletons_3d`] and their
    /// 2-D twins).
    ///
    /// ```
    /// use obstacles::skeleton::method::{BlockedCells, Method, Request, Skeletons};
    /// use obstacles::skeleton::voxel::{Adjacency, VoxelGrid};
    /// use obstacles::{Completeness, ObstacleSet, Shape, Workspace};
    /// let set = ObstacleSet::new(vec![Shape::Torus {
    ///     center: [5.0; 3], axis: [0.0, 0.0, 1.0], major: 3.0, minor: 1.0,
    /// }], 0.0);
    /// let ws = Workspace { min: [0.0; 3], max: [10.0; 3] };
    /// let grid = VoxelGrid::from_fn([0.0; 3], [0.5; 3], [20; 3], |c| set.blocked(c));
    /// let cells = BlockedCells { grid: &grid, adjacency: Adjacency::Closed, completeness: Completeness::Exact };
    /// let request = Request::Static { workspace: &ws, step: 0.5, cells };
    /// // The ring's one hole, whichever skeletoniser is used.
    /// for method in [Method::Auto, Method::Primitive, Method::Voxel] {
    ///     let Ok(Skeletons::D3(loops)) = set.skeletons(method, request) else { panic!() };
    ///     assert_eq!(loops.len(), 1);
    /// }
    /// ```
    ///
    /// # Errors
    /// What the skeletoniser used reports ([`SkeletonError`]); [`Method::Voxel`] for a
    /// 3-D + time request, which only sweeps primitives.
    pub fn skeletons(
        &self,
        method: Method,
        request: Request<'_>,
    ) -> Result<Skeletons, SkeletonError> {
        skeleton::method::skeletons(self, method, request)
    }

    // Segments (swept collision).

    /// Swept semantics for an edge: whether the robot ball moved from `a` to `b` meets any
    /// obstacle (see the module docs). `a` and `b` should be free.
    ///
    /// ```
    /// use obstacles::{ObstacleSet, Shape};
    /// let set = ObstacleSet::new(vec![Shape::Ball { center: [0.0, 0.0, 0.0], radius: 1.0 }], 0.25);
    /// assert!(set.segment_blocked([-2.0, 1.2, 0.0], [2.0, 1.2, 0.0])); // 1.2 < 1.25
    /// assert!(!set.segment_blocked([-2.0, 1.3, 0.0], [2.0, 1.3, 0.0]));
    /// ```
    #[must_use]
    pub fn segment_blocked(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        let r = self.robot_radius();
        let lo: [f64; 3] = std::array::from_fn(|k| a[k].min(b[k]));
        let hi: [f64; 3] = std::array::from_fn(|k| a[k].max(b[k]));
        self.candidates(lo, hi).into_iter().any(|i| {
            let o = &self.obstacles()[i];
            let (olo, ohi) = o.bounds();
            let near = (0..3).all(|k| lo[k] <= ohi[k] + r && hi[k] >= olo[k] - r);
            near && o.segment_within(a, b, r)
        })
    }

    /// Swept semantics for a space-time edge: whether the robot ball moving linearly from
    /// `a` at `t0` to `b` at `t1` meets any obstacle moving by its motion (see the module
    /// docs). The ends should be free.
    #[must_use]
    pub fn segment_blocked_during(&self, a: ([f64; 3], f64), b: ([f64; 3], f64)) -> bool {
        let r = self.robot_radius();
        self.obstacles()
            .iter()
            .enumerate()
            .any(|(i, o)| o.moving_segment_within(self.motion(i), a, b, r))
    }
}
