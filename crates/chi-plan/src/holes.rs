//! Which skeleton components carry class keys: `skeleton.min_size` drops holes too small to
//! matter (measured as the blocked component a component lies in), `skeleton.ignore` the
//! components of listed obstacles. Dropped holes still block cells; paths around them on
//! either side are one class.

use chi_core::prelude::Singularity;
use obstacles::skeleton::voxel::VoxelGrid;
use serde::Serialize;

use crate::InputError;
use crate::build::adjacency_of;
use crate::lower::Scene;

/// A skeleton component that carries no class key: its obstacle, its hole's size (area in
/// 2-D, volume in 3-D, of the blocked component it lies in, when measured) and why.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct DroppedOut {
    /// The obstacle (scene index; the map is the last).
    pub obstacle: usize,
    /// The hole's size, if measured.
    pub size: Option<f64>,
    /// `min_size` or `ignore`.
    pub reason: String,
}

/// The skeleton components that carry class keys: those of obstacles not in
/// `skeleton.ignore` whose hole is at least `skeleton.min_size` (the blocked component a
/// component's first vertex lies in, or touches, measured in cells × cell size; components
/// whose hole cannot be found are kept). Returns the kept owners and components and the
/// dropped ones.
#[expect(
    clippy::type_complexity,
    reason = "the three parts the planner keeps, named at the call"
)]
pub(crate) fn holes_that_count<const D: usize>(
    scene: &Scene,
    obstacles: usize,
    owners: Vec<usize>,
    sings: Vec<Singularity<D>>,
    voxels: Option<&VoxelGrid>,
) -> Result<(Vec<usize>, Vec<Singularity<D>>, Vec<DroppedOut>), InputError> {
    let choice = &scene.skeleton;
    if let Some((i, o)) = choice
        .ignore
        .iter()
        .enumerate()
        .find(|(_, o)| **o >= obstacles)
    {
        return Err(InputError::new(
            format!("skeleton.ignore[{i}]"),
            format!("obstacle {o} does not exist: the scene has {obstacles} (the map is the last)"),
        ));
    }
    if choice.min_size == 0.0 && choice.ignore.is_empty() {
        return Ok((owners, sings, Vec::new()));
    }
    let measured = if choice.min_size > 0.0 {
        let Some(g) = voxels.filter(|_| scene.time.is_none()) else {
            return Err(InputError::new(
                "skeleton.min_size",
                "holes are measured in static scenes only",
            ));
        };
        let (labels, n) =
            obstacles::skeleton::voxel::betti::solid_components(g, adjacency_of(scene.collision));
        let mut count = vec![0usize; n];
        for &l in labels.iter().filter(|&&l| l != u32::MAX) {
            count[l as usize] += 1;
        }
        let sd = if g.is_planar() { 2 } else { 3 };
        let cell_size: f64 = g.size[..sd].iter().product();
        Some((g, labels, count, cell_size))
    } else {
        None
    };
    let size_of = |s: &Singularity<D>| -> Option<f64> {
        let (g, labels, count, cell_size) = measured.as_ref()?;
        let v = s.simplices().first()?.vertices().first()?;
        let sd = if g.is_planar() { 2 } else { 3 };
        let cell = |k: usize| -> usize {
            if k >= sd.min(D) {
                return 0;
            }
            let x = ((v[k] - g.min[k]) / g.size[k]).floor().max(0.0);
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "non-negative, clamped to the grid below"
            )]
            let c = x as usize;
            c.min(g.dims[k] - 1)
        };
        let c = [cell(0), cell(1), cell(2)];
        // The voxel holding the vertex, else the nearest solid neighbour.
        let mut order: Vec<[isize; 3]> = (-1..=1)
            .flat_map(|x| (-1..=1).flat_map(move |y| (-1..=1).map(move |z| [x, y, z])))
            .filter(|o: &[isize; 3]| sd == 3 || o[2] == 0)
            .collect();
        order.sort_by_key(|o| o.iter().map(|x| x.abs()).sum::<isize>());
        order.into_iter().find_map(|o| {
            let q = [
                c[0].checked_add_signed(o[0])?,
                c[1].checked_add_signed(o[1])?,
                c[2].checked_add_signed(o[2])?,
            ];
            if (0..3).any(|k| q[k] >= g.dims[k]) {
                return None;
            }
            let l = labels[g.index(q)];
            (l != u32::MAX).then(|| count[l as usize] as f64 * cell_size)
        })
    };
    let (mut kept_owners, mut kept, mut dropped) = (Vec::new(), Vec::new(), Vec::new());
    for (o, s) in owners.into_iter().zip(sings) {
        let size = size_of(&s);
        let reason = if choice.ignore.contains(&o) {
            Some("ignore")
        } else if size.is_some_and(|z| z < choice.min_size) {
            Some("min_size")
        } else {
            None
        };
        if let Some(r) = reason {
            dropped.push(DroppedOut {
                obstacle: o,
                size,
                reason: r.into(),
            });
        } else {
            kept_owners.push(o);
            kept.push(s);
        }
    }
    Ok((kept_owners, kept, dropped))
}
