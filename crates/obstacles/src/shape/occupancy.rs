//! Occupancy maps (what OctoMap and costmaps hand over): a box of equal cubic voxels, some
//! occupied. A point is inside iff it lies in an occupied voxel's closed box.
//!
//! (Over 600 lines: about 550 are the map and its queries, the rest its tests against
//! brute-force sampling.)

/// Most voxels a map may have (one byte each, plus the list of occupied ones): as many as a
/// lattice may have cells (its vertex ids are 32-bit). What the caller can afford is for it
/// to decide (chi-plan estimates a map's memory before reading it).
pub const MAX_MAP_VOXELS: usize = u32::MAX as usize - 1;

/// An occupancy map, validated on construction.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelMap {
    origin: [f64; 3],
    size: f64,
    dims: [usize; 3],
    occupied: Vec<bool>,
    list: Vec<usize>,
}

/// Why an occupancy map is invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VoxelMapError {
    /// The voxel size is not a positive finite number.
    #[error("voxel_size must be a positive number, not {0}")]
    Size(f64),
    /// The origin is not finite.
    #[error("origin must be finite numbers")]
    Origin,
    /// A dimension is zero, or the map is too large.
    #[error("dims {dims:?} give {why}")]
    Dims {
        /// The dimensions.
        dims: Vec<usize>,
        /// What is wrong.
        why: String,
    },
    /// A flat index beyond the map.
    #[error("occupied[{at}] = {index} is out of range: the map has {count} voxels")]
    Index {
        /// Position in the list.
        at: usize,
        /// The index.
        index: u64,
        /// Number of voxels.
        count: usize,
    },
    /// A run beyond the map.
    #[error("runs[{at}] = [{start}, {length}] ends past the map's {count} voxels")]
    Run {
        /// Position in the list.
        at: usize,
        /// First index.
        start: u64,
        /// Length.
        length: u64,
        /// Number of voxels.
        count: usize,
    },
}

impl VoxelMap {
    /// A map of `dims` voxels of edge `size` from `origin`; `occupied` lists flat indices
    /// (iz·ny + iy)·nx + ix, x fastest.
    ///
    /// ```
    /// use obstacles::shape::occupancy::VoxelMap;
    /// let m = VoxelMap::new([0.0; 3], 0.5, [4, 4, 4], &[0, 21]).unwrap();
    /// assert!(m.contains([0.25, 0.25, 0.25], 0.0));
    /// assert!(m.contains([0.5, 0.5, 0.5], 0.0)); // closed boxes: the shared corner is in
    /// assert!(!m.contains([1.9, 0.1, 0.1], 0.0));
    /// assert!(VoxelMap::new([0.0; 3], 0.5, [4, 4, 4], &[64]).is_err());
    /// ```
    ///
    /// # Errors
    /// A [`VoxelMapError`] for a bad size, origin, dimensions or index.
    pub fn new(
        origin: [f64; 3],
        size: f64,
        dims: [usize; 3],
        occupied: &[u64],
    ) -> Result<Self, VoxelMapError> {
        let mut m = Self::empty(origin, size, dims)?;
        let count = m.occupied.len();
        for (at, &index) in occupied.iter().enumerate() {
            let i = usize::try_from(index)
                .ok()
                .filter(|&i| i < count)
                .ok_or(VoxelMapError::Index { at, index, count })?;
            m.occupied[i] = true;
        }
        m.finish();
        Ok(m)
    }

    /// A map from runs `[start, length]` of occupied flat indices (the run-length form).
    ///
    /// # Errors
    /// As [`VoxelMap::new`], and [`VoxelMapError::Run`] for a run past the end.
    pub fn from_runs(
        origin: [f64; 3],
        size: f64,
        dims: [usize; 3],
        runs: &[[u64; 2]],
    ) -> Result<Self, VoxelMapError> {
        let mut m = Self::empty(origin, size, dims)?;
        let count = m.occupied.len();
        for (at, &[start, length]) in runs.iter().enumerate() {
            let end = start.checked_add(length);
            let range = end
                .and_then(|e| Some(usize::try_from(start).ok()?..usize::try_from(e).ok()?))
                .filter(|r| r.end <= count)
                .ok_or(VoxelMapError::Run {
                    at,
                    start,
                    length,
                    count,
                })?;
            m.occupied[range].fill(true);
        }
        m.finish();
        Ok(m)
    }

    /// A map from a per-voxel occupancy mask in flat order (what map files give).
    ///
    /// # Errors
    /// As [`VoxelMap::new`], and [`VoxelMapError::Dims`] when the mask's length is not the
    /// number of voxels.
    pub fn from_mask(
        origin: [f64; 3],
        size: f64,
        dims: [usize; 3],
        mask: Vec<bool>,
    ) -> Result<Self, VoxelMapError> {
        let mut m = Self::empty(origin, size, [1, 1, 1])?;
        let total = dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d));
        if total != Some(mask.len()) || mask.is_empty() {
            return Err(VoxelMapError::Dims {
                dims: dims.to_vec(),
                why: format!(
                    "{} voxels, but the mask has {}",
                    total.map_or_else(|| "more than 2⁶⁴".into(), |t| t.to_string()),
                    mask.len()
                ),
            });
        }
        if mask.len() > MAX_MAP_VOXELS {
            return Err(VoxelMapError::Dims {
                dims: dims.to_vec(),
                why: format!("more than the {MAX_MAP_VOXELS} voxels supported"),
            });
        }
        m.dims = dims;
        m.occupied = mask;
        m.finish();
        Ok(m)
    }

    fn empty(origin: [f64; 3], size: f64, dims: [usize; 3]) -> Result<Self, VoxelMapError> {
        if !(size.is_finite() && size > 0.0) {
            return Err(VoxelMapError::Size(size));
        }
        if origin.iter().any(|x| !x.is_finite()) {
            return Err(VoxelMapError::Origin);
        }
        let total = dims
            .iter()
            .try_fold(1usize, |n, &d| n.checked_mul(d))
            .filter(|&n| n <= MAX_MAP_VOXELS);
        let total = match total {
            Some(0) => {
                return Err(VoxelMapError::Dims {
                    dims: dims.to_vec(),
                    why: "no voxels: every dimension must be at least 1".into(),
                });
            }
            Some(n) => n,
            None => {
                return Err(VoxelMapError::Dims {
                    dims: dims.to_vec(),
                    why: format!("more than the {MAX_MAP_VOXELS} voxels supported"),
                });
            }
        };
        Ok(Self {
            origin,
            size,
            dims,
            occupied: vec![false; total],
            list: Vec::new(),
        })
    }

    fn finish(&mut self) {
        self.list = (0..self.occupied.len())
            .filter(|&i| self.occupied[i])
            .collect();
    }

    /// For every voxel of the map, whether its centre lies within `grow` of an occupied
    /// voxel's closed box — [`VoxelMap::contains`] at each voxel centre, computed from the
    /// occupied voxels outwards (time proportional to them, not to the map): the blocked
    /// cells of a lattice whose cells are the map's voxels.
    #[must_use]
    pub fn blocked_centres(&self, grow: f64) -> Vec<bool> {
        // Zeroed pages stay untouched (and out of the resident set) where nothing is blocked:
        // most of a Warframe map.
        let mut out = vec![false; self.occupied.len()];
        // Another voxel's centre is half a voxel or more from an occupied voxel's box, so
        // below a quarter voxel (far from any rounding of that half) only the occupied
        // voxels' own centres are blocked.
        if (0.0..0.25 * self.size).contains(&grow) {
            for &i in &self.list {
                out[i] = true;
            }
            return out;
        }
        let reach = if grow.is_finite() {
            (grow / self.size).ceil().max(0.0) + 1.0
        } else {
            f64::INFINITY
        };
        for &i in &self.list {
            let c = self.coords(i);
            let window: [(usize, usize); 3] = std::array::from_fn(|k| {
                let top = self.dims[k] - 1;
                #[expect(
                    clippy::cast_possible_truncation,
                    clippy::cast_sign_loss,
                    reason = "clamped to 0 … dims − 1"
                )]
                let r = reach.min(top as f64) as usize;
                (c[k].saturating_sub(r), (c[k] + r).min(top))
            });
            for z in window[2].0..=window[2].1 {
                for y in window[1].0..=window[1].1 {
                    for x in window[0].0..=window[0].1 {
                        let j = (z * self.dims[1] + y) * self.dims[0] + x;
                        if !out[j] && self.box_distance(self.centre([x, y, z]), c) <= grow {
                            out[j] = true;
                        }
                    }
                }
            }
        }
        out
    }

    /// The centre of voxel `c`.
    fn centre(&self, c: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.origin[k] + (c[k] as f64 + 0.5) * self.size)
    }

    /// The lower corner.
    #[must_use]
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// The voxel edge.
    #[must_use]
    pub fn voxel_size(&self) -> f64 {
        self.size
    }

    /// Voxels per axis.
    #[must_use]
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// The occupied flat indices, ascending.
    #[must_use]
    pub fn occupied(&self) -> &[usize] {
        &self.list
    }

    /// The map moved by `d`.
    #[must_use]
    pub fn translated(&self, d: [f64; 3]) -> Self {
        let mut m = self.clone();
        m.origin = std::array::from_fn(|k| self.origin[k] + d[k]);
        m
    }

    fn coords(&self, i: usize) -> [usize; 3] {
        let (nx, ny) = (self.dims[0], self.dims[1]);
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }

    /// Distance from `p` to the closed box of voxel `c`.
    fn box_distance(&self, p: [f64; 3], c: [usize; 3]) -> f64 {
        (0..3)
            .map(|k| {
                let lo = self.origin[k] + c[k] as f64 * self.size;
                let hi = lo + self.size;
                (lo - p[k]).max(p[k] - hi).max(0.0).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Whether `p` lies within `grow` of an occupied voxel (closed boxes: exact, no
    /// sampling). Only the voxels whose boxes meet the cube of half-side `grow` around `p`
    /// are read — or the occupied list, when that is shorter.
    #[must_use]
    pub fn contains(&self, p: [f64; 3], grow: f64) -> bool {
        let mut lo = [0usize; 3];
        let mut hi = [0usize; 3];
        let mut cells = 1.0_f64;
        for k in 0..3 {
            // One voxel more each side: a box that only touches the window's edge counts.
            let a = ((p[k] - grow - self.origin[k]) / self.size).floor() - 1.0;
            let b = ((p[k] + grow - self.origin[k]) / self.size).floor() + 1.0;
            let top = (self.dims[k] - 1) as f64;
            if !(b >= 0.0 && a <= top) {
                return false; // NaN, or the window misses the map
            }
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "clamped to 0 … dims − 1"
            )]
            {
                lo[k] = a.max(0.0) as usize;
                hi[k] = b.min(top) as usize;
            }
            cells *= (hi[k] - lo[k] + 1) as f64;
        }
        if cells > self.list.len() as f64 {
            return self
                .list
                .iter()
                .any(|&i| self.box_distance(p, self.coords(i)) <= grow);
        }
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    let i = (z * self.dims[1] + y) * self.dims[0] + x;
                    if self.occupied[i] && self.box_distance(p, [x, y, z]) <= grow {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The centres of the occupied voxels whose boxes meet the box [lo, hi]: those in its
    /// index window, or from the occupied list when that is shorter.
    #[must_use]
    pub fn voxels_meeting(
        &self,
        lo: [f64; 3],
        hi: [f64; 3],
    ) -> Box<dyn Iterator<Item = [f64; 3]> + '_> {
        let mut a = [0usize; 3];
        let mut b = [0usize; 3];
        let mut cells = 1.0_f64;
        for k in 0..3 {
            let x = ((lo[k] - self.origin[k]) / self.size).floor() - 1.0;
            let y = ((hi[k] - self.origin[k]) / self.size).floor() + 1.0;
            let top = (self.dims[k] - 1) as f64;
            if !(y >= 0.0 && x <= top) {
                return Box::new(std::iter::empty());
            }
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "clamped to 0 … dims − 1"
            )]
            {
                a[k] = x.max(0.0) as usize;
                b[k] = y.min(top) as usize;
            }
            cells *= (b[k] - a[k] + 1) as f64;
        }
        let centre = move |c: [usize; 3]| -> [f64; 3] {
            std::array::from_fn(|k| self.origin[k] + (c[k] as f64 + 0.5) * self.size)
        };
        if cells > self.list.len() as f64 {
            return Box::new(
                self.list
                    .iter()
                    .map(move |&i| self.coords(i))
                    .filter(move |c| (0..3).all(|k| (a[k]..=b[k]).contains(&c[k])))
                    .map(centre),
            );
        }
        Box::new(
            (a[2]..=b[2])
                .flat_map(move |z| {
                    (a[1]..=b[1]).flat_map(move |y| (a[0]..=b[0]).map(move |x| [x, y, z]))
                })
                .filter(move |c| self.occupied[(c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]])
                .map(centre),
        )
    }

    /// Whether the segment a–b passes within `grow` of an occupied voxel's closed box (the
    /// robot ball of radius `grow` swept along it meets the map), exactly: each candidate
    /// voxel's distance is the minimum of a convex piecewise quadratic, found in closed form
    /// ([`segment_box_distance_sq`]). Only the voxels of the segment's corridor are read: per
    /// slab of voxels across the segment's longest axis, the window around the piece of the
    /// segment within `grow` of that slab, one voxel wider each side. The time is
    /// proportional to the segment's length in voxels times (1 + 2·grow / voxel)^(d − 1),
    /// whatever the map's size.
    ///
    /// ```
    /// use obstacles::shape::occupancy::VoxelMap;
    /// // One occupied voxel, the unit box [1, 2] × [1, 2] × [0, 1].
    /// let m = VoxelMap::new([0.0; 3], 1.0, [4, 4, 1], &[5]).unwrap();
    /// assert!(m.segment_within([0.5, 0.5, 0.5], [2.5, 2.5, 0.5], 0.0)); // through it
    /// assert!(m.segment_within([0.5, 0.5, 0.5], [1.5, 0.5, 0.5], 0.5)); // touches the face
    /// assert!(!m.segment_within([0.5, 0.5, 0.5], [3.5, 0.5, 0.5], 0.49));
    /// ```
    #[must_use]
    pub fn segment_within(&self, a: [f64; 3], b: [f64; 3], grow: f64) -> bool {
        let d: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
        if !(grow.is_finite() && a.iter().chain(&b).all(|x| x.is_finite())) {
            // An infinite reach (or a point at infinity) meets any occupied voxel.
            return !self.list.is_empty();
        }
        let m = (0..3)
            .max_by(|&i, &j| d[i].abs().total_cmp(&d[j].abs()))
            .unwrap_or(0);
        let index_range = |lo: f64, hi: f64, k: usize| -> Option<(usize, usize)> {
            let x = ((lo - self.origin[k]) / self.size).floor() - 1.0;
            let y = ((hi - self.origin[k]) / self.size).floor() + 1.0;
            let top = (self.dims[k] - 1) as f64;
            if !(y >= 0.0 && x <= top) {
                return None;
            }
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "clamped to 0 … dims − 1"
            )]
            Some((x.max(0.0) as usize, y.min(top) as usize))
        };
        let Some((s0, s1)) = index_range(a[m].min(b[m]) - grow, a[m].max(b[m]) + grow, m) else {
            return false;
        };
        let at = |t: f64| -> [f64; 3] { std::array::from_fn(|k| a[k] + d[k] * t) };
        for slab in s0..=s1 {
            // The part of the segment within `grow` of this slab (one voxel wider each side).
            let x0 = self.origin[m] + (slab as f64 - 1.0) * self.size - grow;
            let x1 = self.origin[m] + (slab as f64 + 2.0) * self.size + grow;
            let (t0, t1) = if d[m] == 0.0 {
                (0.0, 1.0)
            } else {
                let (u, w) = ((x0 - a[m]) / d[m], (x1 - a[m]) / d[m]);
                (u.min(w).max(0.0), u.max(w).min(1.0))
            };
            if t0 > t1 {
                continue;
            }
            let (p, q) = (at(t0), at(t1));
            let mut win = [(0usize, 0usize); 3];
            let mut empty = false;
            for (k, w) in win.iter_mut().enumerate() {
                if k == m {
                    *w = (slab, slab);
                    continue;
                }
                match index_range(p[k].min(q[k]) - grow, p[k].max(q[k]) + grow, k) {
                    Some(r) => *w = r,
                    None => empty = true,
                }
            }
            if empty {
                continue;
            }
            for z in win[2].0..=win[2].1 {
                for y in win[1].0..=win[1].1 {
                    for x in win[0].0..=win[0].1 {
                        if !self.occupied[(z * self.dims[1] + y) * self.dims[0] + x] {
                            continue;
                        }
                        let lo: [f64; 3] = std::array::from_fn(|k| {
                            self.origin[k] + [x, y, z][k] as f64 * self.size
                        });
                        let hi: [f64; 3] = std::array::from_fn(|k| lo[k] + self.size);
                        if segment_box_distance_sq(a, b, lo, hi) <= grow * grow {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// Distance from `p` to the occupied voxels (0 inside; infinite for an empty map).
    #[must_use]
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        self.list
            .iter()
            .map(|&i| self.box_distance(p, self.coords(i)))
            .fold(f64::INFINITY, f64::min)
    }
}

/// The squared distance from the segment a–b to the closed box [lo, hi]. The squared
/// distance from the point a + t·(b − a) to the box is Σₖ max(0, loₖ − xₖ(t), xₖ(t) − hiₖ)²,
/// a convex piecewise quadratic in t whose pieces end where a coordinate crosses a face
/// plane; its minimum over [0, 1] is at an end of a piece or at a piece's stationary point,
/// and the function is evaluated at each of those (at most 14) directly.
#[must_use]
pub fn segment_box_distance_sq(a: [f64; 3], b: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    let d: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
    let f = |t: f64| -> f64 {
        (0..3)
            .map(|k| {
                let x = a[k] + d[k] * t;
                (lo[k] - x).max(x - hi[k]).max(0.0).powi(2)
            })
            .sum()
    };
    let mut ts = [0.0f64; 8];
    let mut n = 0;
    ts[n] = 0.0;
    n += 1;
    ts[n] = 1.0;
    n += 1;
    for k in 0..3 {
        if d[k] != 0.0 {
            for plane in [lo[k], hi[k]] {
                let t = (plane - a[k]) / d[k];
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    let ts = &mut ts[..n];
    ts.sort_unstable_by(f64::total_cmp);
    let mut best = ts.iter().map(|&t| f(t)).fold(f64::INFINITY, f64::min);
    for w in ts.windows(2) {
        // On this piece the axes outside their slab stay outside on the same side: the
        // quadratic Σ (aₖ + dₖ t − planeₖ)² over them is least at its stationary point.
        let mid = 0.5 * (w[0] + w[1]);
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..3 {
            let x = a[k] + d[k] * mid;
            let plane = if x < lo[k] {
                lo[k]
            } else if x > hi[k] {
                hi[k]
            } else {
                continue;
            };
            num += d[k] * (plane - a[k]);
            den += d[k] * d[k];
        }
        if den > 0.0 {
            best = best.min(f((num / den).clamp(w[0], w[1])));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_and_indices_agree_and_growth_is_exact() {
        let a = VoxelMap::new([1.0, 2.0, 3.0], 0.5, [4, 3, 2], &[1, 2, 3, 13]).unwrap();
        let b = VoxelMap::from_runs([1.0, 2.0, 3.0], 0.5, [4, 3, 2], &[[1, 3], [13, 1]]).unwrap();
        assert_eq!(a, b);
        // Voxel 13 = (1, 0, 1): box [1.5, 2] × [2, 2.5] × [3.5, 4].
        let p = [1.75, 2.25, 4.3];
        assert!(!a.contains(p, 0.29));
        assert!(a.contains(p, 0.3 + 1e-12));
        assert!((a.distance(p) - 0.3).abs() < 1e-12);
        // A huge radius reads the occupied list, not 10¹⁸ voxels.
        assert!(a.contains([1e6, 0.0, 0.0], 1e9));
    }

    #[test]
    fn bad_maps_are_named() {
        assert_eq!(
            VoxelMap::new([0.0; 3], 0.0, [2, 2, 2], &[]),
            Err(VoxelMapError::Size(0.0))
        );
        assert!(matches!(
            VoxelMap::new([0.0; 3], 1.0, [2, 0, 2], &[]),
            Err(VoxelMapError::Dims { .. })
        ));
        assert!(matches!(
            VoxelMap::new([0.0; 3], 1.0, [2, 2, 2], &[3, 8]),
            Err(VoxelMapError::Index {
                at: 1,
                index: 8,
                count: 8
            })
        ));
        assert!(matches!(
            VoxelMap::from_runs([0.0; 3], 1.0, [2, 2, 2], &[[6, 3]]),
            Err(VoxelMapError::Run { at: 0, .. })
        ));
        assert!(matches!(
            VoxelMap::from_runs([0.0; 3], 1.0, [2, 2, 2], &[[u64::MAX, 3]]),
            Err(VoxelMapError::Run { .. })
        ));
        assert!(matches!(
            VoxelMap::new([0.0; 3], 1.0, [1 << 20, 1 << 20, 1 << 20], &[]),
            Err(VoxelMapError::Dims { .. })
        ));
    }
}

#[cfg(test)]
mod blocked_centres_tests {
    use super::*;

    /// The dilation from the occupied voxels equals `contains` at every voxel centre, for
    /// random maps and radii (0, within a voxel, across several).
    #[test]
    fn blocked_centres_equal_contains_at_every_centre() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for round in 0..12 {
            let dims = [7, 5, 1 + round % 4];
            let n = dims[0] * dims[1] * dims[2];
            let occupied: Vec<u64> = (0..n as u64).filter(|_| next() % 10 == 0).collect();
            let m = VoxelMap::new([0.5, -1.0, 2.0], 0.7, dims, &occupied).unwrap();
            for grow in [0.0, 0.17, 0.2, 0.35, 0.7, 1.3, 2.9] {
                let mask = m.blocked_centres(grow);
                for (i, &b) in mask.iter().enumerate() {
                    let c = m.coords(i);
                    assert_eq!(b, m.contains(m.centre(c), grow), "voxel {c:?}, grow {grow}");
                }
            }
        }
    }
}

#[cfg(test)]
mod segment_tests {
    use super::*;
    use parry3d_f64::math::{Pose, Vector};
    use parry3d_f64::shape::{Cuboid, Segment};

    /// parry's GJK distance from the segment to every occupied voxel (the brute force).
    fn parry_distance(m: &VoxelMap, a: [f64; 3], b: [f64; 3]) -> f64 {
        let v = |p: [f64; 3]| Vector::new(p[0], p[1], p[2]);
        let seg = Segment::new(v(a), v(b));
        let cube = Cuboid::new(Vector::splat(m.voxel_size() / 2.0));
        m.occupied()
            .iter()
            .map(|&i| {
                let c = m.centre(m.coords(i));
                parry3d_f64::query::distance(
                    &Pose::identity(),
                    &seg,
                    &Pose::from_translation(v(c)),
                    &cube,
                )
                .unwrap()
                .distance
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The corridor walk with the closed-form distance agrees with parry's distance to every
    /// occupied voxel, on random maps, segments (long, short, axis-parallel, points) and
    /// radii, wherever parry's distance is not within 1e-9 of the radius (a tie either may
    /// round).
    #[test]
    fn segment_within_agrees_with_parry_over_every_voxel() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let mut checked = [0usize; 2];
        for round in 0..40 {
            let dims = [9, 7, if round % 3 == 0 { 1 } else { 5 }];
            let n = dims[0] * dims[1] * dims[2];
            let occupied: Vec<u64> = (0..n as u64).filter(|_| unit() < 0.08).collect();
            let m = VoxelMap::new([0.5, -1.0, 2.0], 0.7, dims, &occupied).unwrap();
            for case in 0..60 {
                let mut pt = || -> [f64; 3] {
                    std::array::from_fn(|k| {
                        m.origin[k] - 1.0 + unit() * (dims[k] as f64 * 0.7 + 2.0)
                    })
                };
                let a = pt();
                let mut b = match case % 4 {
                    0 => a,
                    1 => {
                        let mut b = a;
                        b[case % 3] = pt()[case % 3];
                        b
                    }
                    _ => pt(),
                };
                if dims[2] == 1 {
                    b[2] = a[2];
                }
                let grow = [0.0, 0.1, 0.35, 0.9, 2.0][case % 5];
                let exact = parry_distance(&m, a, b);
                if (exact - grow).abs() < 1e-9 {
                    continue;
                }
                assert_eq!(
                    m.segment_within(a, b, grow),
                    exact <= grow,
                    "round {round} case {case}: {a:?} → {b:?}, grow {grow}, parry {exact}"
                );
                checked[usize::from(exact <= grow)] += 1;
            }
        }
        // Both answers were met many times.
        assert!(checked.iter().all(|&c| c > 300), "{checked:?}");
    }

    /// The closed-form distance equals parry's on random segments and boxes.
    #[test]
    fn segment_box_distance_equals_parry() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
        };
        let v = |p: [f64; 3]| Vector::new(p[0], p[1], p[2]);
        for _ in 0..20_000 {
            let a: [f64; 3] = std::array::from_fn(|_| next());
            let b: [f64; 3] = std::array::from_fn(|_| next());
            let c: [f64; 3] = std::array::from_fn(|_| next() / 3.0);
            let h: [f64; 3] = std::array::from_fn(|_| next().abs() / 3.0 + 0.01);
            let lo: [f64; 3] = std::array::from_fn(|k| c[k] - h[k]);
            let hi: [f64; 3] = std::array::from_fn(|k| c[k] + h[k]);
            let ours = segment_box_distance_sq(a, b, lo, hi).sqrt();
            let theirs = parry3d_f64::query::distance(
                &Pose::identity(),
                &Segment::new(v(a), v(b)),
                &Pose::from_translation(v(c)),
                &Cuboid::new(v(h)),
            )
            .unwrap()
            .distance;
            assert!(
                (ours - theirs).abs() < 1e-9,
                "{a:?} {b:?} box {lo:?} {hi:?}: {ours} vs {theirs}"
            );
        }
    }
}
