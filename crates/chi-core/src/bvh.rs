//! A bounding-volume hierarchy of axis-aligned boxes in R^D, for "which items may touch this
//! box" queries. Built once by median splits along the widest axis of the box centres.

/// An axis-aligned box (lower, upper); infinite bounds are allowed (rays to infinity).
pub type Aabb<const D: usize> = ([f64; D], [f64; D]);

#[derive(Debug, Clone)]
struct Node<const D: usize> {
    lo: [f64; D],
    hi: [f64; D],
    /// Leaf: first item in `order`; the left child of an inner node follows it directly.
    start: u32,
    /// Items in a leaf; 0 for an inner node.
    count: u32,
    /// Index of the right child of an inner node.
    right: u32,
}

/// The hierarchy. Item indices are those of the boxes passed to [`Bvh::new`].
///
/// ```
/// use chi_core::details::Bvh;
/// let boxes = vec![([0.0, 0.0], [1.0, 1.0]), ([5.0, 5.0], [6.0, 6.0])];
/// let bvh = Bvh::new(&boxes);
/// let mut hits = vec![];
/// bvh.query(&([0.5, 0.5], [0.6, 0.6]), |i| hits.push(i));
/// assert_eq!(hits, vec![0]);
/// ```
#[derive(Debug, Clone)]
pub struct Bvh<const D: usize> {
    nodes: Vec<Node<D>>,
    order: Vec<u32>,
    boxes: Vec<Aabb<D>>,
}

const LEAF: usize = 4;

fn overlaps<const D: usize>(a: &Aabb<D>, lo: &[f64; D], hi: &[f64; D]) -> bool {
    (0..D).all(|k| a.0[k] <= hi[k] && lo[k] <= a.1[k])
}

impl<const D: usize> Bvh<D> {
    /// Builds the hierarchy over `boxes`.
    #[must_use]
    pub fn new(boxes: &[Aabb<D>]) -> Self {
        let mut order: Vec<u32> = (0..u32::try_from(boxes.len()).unwrap_or(u32::MAX)).collect();
        let centres: Vec<[f64; D]> = boxes
            .iter()
            .map(|(lo, hi)| {
                std::array::from_fn(|k| {
                    0.5 * (lo[k].clamp(-1e300, 1e300) + hi[k].clamp(-1e300, 1e300))
                })
            })
            .collect();
        let mut bvh = Self {
            nodes: Vec::new(),
            order: Vec::new(),
            boxes: boxes.to_vec(),
        };
        if !boxes.is_empty() {
            bvh.build(&mut order, 0, &centres);
        }
        bvh.order = order;
        bvh
    }

    fn build(&mut self, order: &mut [u32], start: usize, centres: &[[f64; D]]) -> usize {
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for &i in order.iter() {
            let b = &self.boxes[i as usize];
            for k in 0..D {
                lo[k] = lo[k].min(b.0[k]);
                hi[k] = hi[k].max(b.1[k]);
            }
        }
        let id = self.nodes.len();
        let to_u32 = |x: usize| u32::try_from(x).unwrap_or(u32::MAX);
        self.nodes.push(Node {
            lo,
            hi,
            start: to_u32(start),
            count: to_u32(order.len()),
            right: 0,
        });
        if order.len() <= LEAF {
            return id;
        }
        // Split at the median centre along the widest spread of centres.
        let mut clo = [f64::INFINITY; D];
        let mut chi = [f64::NEG_INFINITY; D];
        for &i in order.iter() {
            for k in 0..D {
                clo[k] = clo[k].min(centres[i as usize][k]);
                chi[k] = chi[k].max(centres[i as usize][k]);
            }
        }
        let axis = (0..D)
            .max_by(|&a, &b| (chi[a] - clo[a]).total_cmp(&(chi[b] - clo[b])))
            .unwrap_or(0);
        // A partition at the median is all a split needs (a full sort made the build
        // O(n log² n): 16 694 holes' boxes took a few milliseconds).
        let mid = order.len() / 2;
        order.select_nth_unstable_by(mid, |&a, &b| {
            centres[a as usize][axis].total_cmp(&centres[b as usize][axis])
        });
        let (left, right) = order.split_at_mut(mid);
        self.nodes[id].count = 0;
        self.build(left, start, centres);
        let r = self.build(right, start + mid, centres);
        self.nodes[id].right = to_u32(r);
        id
    }

    /// Calls `f` with every item whose box overlaps `query` (closed boxes).
    pub fn query(&self, query: &Aabb<D>, mut f: impl FnMut(usize)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let id = stack[top] as usize;
            let node = &self.nodes[id];
            if !overlaps(query, &node.lo, &node.hi) {
                continue;
            }
            if node.count > 0 {
                for &i in &self.order[node.start as usize..(node.start + node.count) as usize] {
                    let b = &self.boxes[i as usize];
                    if overlaps(query, &b.0, &b.1) {
                        f(i as usize);
                    }
                }
            } else {
                stack[top] = u32::try_from(id + 1).unwrap_or(0);
                stack[top + 1] = node.right;
                top += 2;
            }
        }
    }

    /// Number of items.
    #[must_use]
    pub fn len(&self) -> usize {
        self.boxes.len()
    }

    /// True when there are no items.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }
}
