//! A session: one scene and its planner, as every skin holds them — the `chi-plan` command
//! line, the C ABI, the Python module (and through it the ROS node). It owns the dispatch on
//! the scene's dimension (known only at run time), the query merge and obstacle moves, so
//! each skin only converts its own types.
//!
//! ```
//! use chi_plan::{scene, session::Session};
//! let spec = scene::parse(r#"{
//!     "workspace": {"min": [0, 0], "max": [10, 10]}, "grid": {"cells": [20, 20]},
//!     "obstacles": [{"type": "ball", "center": [5.25, 5.25], "radius": 1.5}],
//!     "start": [1, 5], "goal": [9, 5], "query": {"k": 1} }"#).unwrap();
//! let mut session = Session::new(spec).unwrap();
//! // The scene's own query asks for one class; an override asks for two.
//! let over = scene::QuerySpec { k: Some(2), ..Default::default() };
//! assert_eq!(session.plan(None, None, &over).unwrap().classes.len(), 2);
//! // The disc moved off the straight line still leaves a class on either side of it.
//! session.set_obstacle_pose(0, &[0.0, 2.0], [0.0; 3]).unwrap();
//! assert_eq!(session.plan(None, None, &over).unwrap().classes.len(), 2);
//! ```

use chi_graph::prelude::SearchStats;

use crate::InputError;
use crate::layers::Layers;
use crate::output::PlanOut;
use crate::planner::Planner;
use crate::scene::{QuerySpec, SceneSpec};

/// The largest lattice dimension a scene can have: 3-D space and time.
pub const MAX_PLANNER_DIM: usize = 4;

/// A planner of whichever dimension the scene asks for: 2-D, 3-D, 2-D + time or 3-D + time.
pub enum AnyPlanner {
    /// 2-D.
    D2(Planner<2>),
    /// 3-D, or 2-D + time.
    D3(Planner<3>),
    /// 3-D + time.
    D4(Planner<4>),
}

/// Runs `$body` with `$p` bound to the planner inside an [`AnyPlanner`], whatever its D.
macro_rules! with_planner {
    ($any:expr, $p:ident => $body:expr) => {
        match $any {
            AnyPlanner::D2($p) => $body,
            AnyPlanner::D3($p) => $body,
            AnyPlanner::D4($p) => $body,
        }
    };
}

impl AnyPlanner {
    /// The planner for `spec`'s dimension.
    ///
    /// # Errors
    /// An [`InputError`] naming the offending field.
    pub fn new(spec: &SceneSpec) -> Result<Self, InputError> {
        Self::new_with_progress(spec, &mut |_| {})
    }

    /// As [`Planner::new_with_progress`].
    ///
    /// # Errors
    /// As [`AnyPlanner::new`].
    pub fn new_with_progress(
        spec: &SceneSpec,
        progress: &mut dyn FnMut(&str),
    ) -> Result<Self, InputError> {
        let sd = spec.workspace.min.len();
        Ok(match sd + usize::from(spec.time.is_some()) {
            2 => Self::D2(Planner::new_with_progress(spec, progress)?),
            3 => Self::D3(Planner::new_with_progress(spec, progress)?),
            MAX_PLANNER_DIM if sd == 3 => Self::D4(Planner::new_with_progress(spec, progress)?),
            _ => {
                return Err(InputError::new(
                    "workspace.min",
                    format!("has {sd} coordinates; scenes are 2-D or 3-D"),
                ));
            }
        })
    }

    /// As [`Planner::plan`].
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan(
        &mut self,
        start: &[f64],
        goal: &[f64],
        q: &QuerySpec,
    ) -> Result<PlanOut, InputError> {
        self.plan_with_progress(start, goal, q, &mut |_, _| {})
    }

    /// As [`Planner::plan_with_progress`].
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan_with_progress(
        &mut self,
        start: &[f64],
        goal: &[f64],
        q: &QuerySpec,
        progress: &mut dyn FnMut(&SearchStats, usize),
    ) -> Result<PlanOut, InputError> {
        with_planner!(self, p => p.plan_with_progress(start, goal, q, progress))
    }

    /// Coordinates of a lattice point (space, and time in space-time scenes).
    #[must_use]
    pub fn dim(&self) -> usize {
        match self {
            Self::D2(_) => 2,
            Self::D3(_) => 3,
            Self::D4(_) => 4,
        }
    }

    /// As [`Planner::layers`].
    #[must_use]
    pub fn layers(&self) -> Layers {
        with_planner!(self, p => p.layers())
    }

    /// Number of singularity components (entries of a class key).
    #[must_use]
    pub fn components(&self) -> usize {
        with_planner!(self, p => p.keys().len())
    }

    /// The scene the planner was built from, as lowered.
    #[must_use]
    pub fn scene(&self) -> &crate::lower::Scene {
        with_planner!(self, p => p.scene())
    }

    /// As [`Planner::held_bytes`].
    #[must_use]
    pub fn held_bytes(&self) -> crate::planner::HeldBytes {
        with_planner!(self, p => p.held_bytes())
    }
}

/// One scene and its planner: build once, plan many times, move obstacles between plans.
pub struct Session {
    spec: SceneSpec,
    planner: AnyPlanner,
}

impl Session {
    /// Builds the planner for `spec`.
    ///
    /// # Errors
    /// An [`InputError`] naming the offending field.
    pub fn new(spec: SceneSpec) -> Result<Self, InputError> {
        Self::new_with_progress(spec, &mut |_| {})
    }

    /// As [`Session::new`], naming each build phase to `progress` as it starts.
    ///
    /// # Errors
    /// As [`Session::new`].
    pub fn new_with_progress(
        spec: SceneSpec,
        progress: &mut dyn FnMut(&str),
    ) -> Result<Self, InputError> {
        let planner = AnyPlanner::new_with_progress(&spec, progress)?;
        Ok(Self { spec, planner })
    }

    /// The scene as given.
    #[must_use]
    pub fn spec(&self) -> &SceneSpec {
        &self.spec
    }

    /// The planner.
    #[must_use]
    pub fn planner(&self) -> &AnyPlanner {
        &self.planner
    }

    /// The scene's query with the fields `over` sets replacing the scene's.
    #[must_use]
    pub fn query(&self, over: &QuerySpec) -> QuerySpec {
        self.spec.query.overridden_by(over.clone())
    }

    /// Plans from `start` to `goal` (the scene's when `None`) with the scene's query
    /// overridden by the fields `over` sets.
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan(
        &mut self,
        start: Option<&[f64]>,
        goal: Option<&[f64]>,
        over: &QuerySpec,
    ) -> Result<PlanOut, InputError> {
        self.plan_with_progress(start, goal, over, &mut |_, _| {})
    }

    /// As [`Session::plan`], reporting progress as [`Planner::plan_with_progress`] does.
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn plan_with_progress(
        &mut self,
        start: Option<&[f64]>,
        goal: Option<&[f64]>,
        over: &QuerySpec,
        progress: &mut dyn FnMut(&SearchStats, usize),
    ) -> Result<PlanOut, InputError> {
        let q = self.query(over);
        let start = start.unwrap_or(&self.spec.start);
        let goal = goal.unwrap_or(&self.spec.goal);
        self.planner.plan_with_progress(start, goal, &q, progress)
    }

    /// Moves obstacle `index` (in scene order) to a new pose relative to the scene as given
    /// (see [`SceneSpec::with_obstacle_pose`]) and rebuilds the planner; on failure the
    /// session is left unchanged.
    ///
    /// # Errors
    /// An out-of-range [`InputError`] at `index` for an obstacle the scene does not list, or
    /// the rebuilt scene's error.
    pub fn set_obstacle_pose(
        &mut self,
        index: usize,
        translation: &[f64],
        rotation: [f64; 3],
    ) -> Result<(), InputError> {
        let n = self.spec.obstacles.len();
        if index >= n {
            return Err(InputError::out_of_range(
                "index",
                format!("obstacle {index} of {n}"),
            ));
        }
        let moved = self.spec.with_obstacle_pose(index, translation, rotation)?;
        *self = Self::new(moved)?;
        Ok(())
    }

    /// Coordinates of a path point (space, plus time in space-time scenes).
    #[must_use]
    pub fn dim(&self) -> usize {
        self.planner.dim()
    }

    /// Coordinates of a start or goal point (space only).
    #[must_use]
    pub fn point_dim(&self) -> usize {
        self.spec.workspace.min.len()
    }

    /// Number of χ components (entries of a class key).
    #[must_use]
    pub fn components(&self) -> usize {
        self.planner.components()
    }

    /// What a picture of this session's scene draws.
    #[must_use]
    pub fn layers(&self) -> Layers {
        self.planner.layers()
    }
}
