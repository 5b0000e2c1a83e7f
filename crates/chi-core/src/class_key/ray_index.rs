//! Parallel rays (the D = 2 spanning chains) indexed by their offset along the common
//! normal, so the few an edge can cross are found by binary search.

use super::cone::ConeSimplex;

/// Parallel rays in D = 2, indexed by p·n for their common normal n.
#[derive(Debug, Clone)]
pub(super) struct RayIndex {
    normal: [f64; 2],
    /// The rays' common direction d.
    dir: [f64; 2],
    /// (p·n, p·d, cone index), ascending in p·n.
    sorted: Vec<(f64, f64, usize)>,
    /// The largest |p·n| and |p·d|, for the filter's rounding margin.
    reach: f64,
}

impl RayIndex {
    /// The index of `cones` if they are rays (D = 2) along one direction.
    pub(super) fn of<const D: usize>(cones: &[ConeSimplex<D>]) -> Option<Self> {
        if D != 2 || cones.is_empty() {
            return None;
        }
        // Row 0 of a ray is its direction (homogeneous weight 0), row 1 its point.
        // Compared bit for bit: one direction means the very same numbers.
        let dir = |c: &ConeSimplex<D>| {
            [
                c.plane.rows()[0].to_bits(),
                c.plane.rows()[1].to_bits(),
                c.plane.rows()[2].to_bits(),
            ]
        };
        let d0 = dir(&cones[0]);
        if d0[2] != 0.0f64.to_bits()
            || cones
                .iter()
                .any(|c| c.plane.rows().len() != 6 || dir(c) != d0)
        {
            return None;
        }
        let d0 = [cones[0].plane.rows()[0], cones[0].plane.rows()[1]];
        let normal = [-d0[1], d0[0]];
        let mut sorted: Vec<(f64, f64, usize)> = cones
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let p = [c.plane.rows()[3], c.plane.rows()[4]];
                (
                    p[0] * normal[0] + p[1] * normal[1],
                    p[0] * d0[0] + p[1] * d0[1],
                    i,
                )
            })
            .collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        let reach = sorted
            .iter()
            .map(|r| r.0.abs().max(r.1.abs()))
            .fold(0.0, f64::max);
        Some(Self {
            normal,
            dir: d0,
            sorted,
            reach,
        })
    }

    /// The candidate window of the points `pts` (a segment's ends, a box's corners): the
    /// range of offsets across the rays and the furthest position along them, widened by
    /// `margin` and by `slack` times the rounding allowance of one segment's projections.
    #[inline]
    fn window(&self, pts: &[[f64; 2]], margin: f64, slack: f64) -> (f64, f64, f64) {
        let (mut smin, mut smax, mut tmax, mut size) =
            (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0f64);
        for c in pts {
            let s = c[0] * self.normal[0] + c[1] * self.normal[1];
            let t = c[0] * self.dir[0] + c[1] * self.dir[1];
            smin = smin.min(s);
            smax = smax.max(s);
            tmax = tmax.max(t);
            size = size.max(s.abs()).max(t.abs());
        }
        let round = slack * 16.0 * f64::EPSILON * (size + self.reach + 1.0);
        (
            smin - margin - round,
            smax + margin + round,
            tmax + margin + round,
        )
    }

    /// Whether [`RayIndex::query`] could report a ray for some segment inside the box
    /// `lo`–`hi` (2-D) with this `margin`: the box's corners bound every such segment's
    /// projections, and the rounding allowance is twice a segment's (which covers the
    /// rounding of both projections), so no candidate here means none for any segment in
    /// the box.
    pub(super) fn any_in(&self, lo: &[f64], hi: &[f64], margin: f64) -> bool {
        let corners = [
            [lo[0], lo[1]],
            [hi[0], lo[1]],
            [lo[0], hi[1]],
            [hi[0], hi[1]],
        ];
        let (lo, hi, ahead) = self.window(&corners, margin, 2.0);
        if !(lo.is_finite() && hi.is_finite() && ahead.is_finite()) {
            return true;
        }
        let start = self.sorted.partition_point(|r| r.0 < lo);
        self.sorted[start..]
            .iter()
            .take_while(|r| r.0 <= hi)
            .any(|r| r.1 <= ahead)
    }

    /// Calls `f` with every ray whose offset is within the segment a b's range of offsets
    /// and whose point does not lie beyond both ends along the rays' direction (such a ray
    /// starts past the segment and cannot meet it), both widened by `margin` and by the
    /// rounding of the projections: a conservative filter, the exact predicates decide.
    pub(super) fn query(&self, a: &[f64], b: &[f64], margin: f64, mut f: impl FnMut(usize)) {
        let (lo, hi, ahead) = self.window(&[[a[0], a[1]], [b[0], b[1]]], margin, 1.0);
        let start = self.sorted.partition_point(|r| r.0 < lo);
        for &(s, t, i) in &self.sorted[start..] {
            if s > hi {
                break;
            }
            if t <= ahead {
                f(i);
            }
        }
    }
}
