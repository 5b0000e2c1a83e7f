//! Loops that generate the first homology of a voxel set together with the outside of its
//! box, as closed polylines: the general skeleton of 3-D obstacles.
//!
//! By the nerve theorem the union of closed solid voxels has the homotopy type of the clique
//! complex of their 26-adjacency graph (boxes that pairwise meet share a corner). For the
//! face topology ([`Adjacency::Face`]) the complex is the cubical one of face neighbours:
//! edges between face neighbours, a square for each 2 × 2 block of solid voxels. The outside
//! of the box is a ball, so it enters as the cone over the shell voxels: the shell collapses
//! to one vertex ∞, each solid–shell adjacency an edge to ∞ of its own. H₁ over GF(2) is
//! then the cycle space of the graph modulo the boundaries of its triangles:
//!
//! 1. a spanning forest (rooted at ∞) makes each non-tree edge a coordinate of the cycle
//!    space;
//! 2. triangle boundaries, written in those coordinates, are row-reduced;
//! 3. the non-tree edges that are no pivot close the basis loops: each with its tree path.
//!
//! By Alexander duality the linking numbers with these loops are a complete set of
//! invariants of the free space's first homology (H₁ of subsets of R³ has no torsion, so the
//! GF(2) basis is an integral one). A loop runs through voxel centres; a segment between
//! 26-adjacent centres lies in the two closed voxels. Through ∞ it leaves through a shell
//! voxel, runs out to a sphere around the box, along it and back in through another.

use rustc_hash::FxHashMap as HashMap;

use crate::skeleton::voxel::{
    Adjacency, EMPTY, N26, Padded, SHELL, SOLID, Visit, VoxelGrid, offset_within,
};

/// One basis loop: closed polyline vertices (the last joins the first), and the grid index
/// of a solid voxel on it (to name the obstacle it runs through).
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelLoop {
    /// The polyline's vertices.
    pub points: Vec<[f64; 3]>,
    /// A solid voxel of the loop (index into the original grid).
    pub voxel: usize,
}

/// An edge of the complex: two padded voxels; `b` may be a shell voxel (then the edge ends
/// at ∞).
#[derive(Debug, Clone, Copy)]
struct Edge {
    a: usize,
    b: usize,
}

const INF: u32 = 0;

/// Symmetric difference of two sorted lists.
fn xor(a: &[u32], b: &[u32]) -> Vec<u32> {
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::with_capacity(a.len() + b.len());
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

fn adjacent(a: usize, b: usize) -> bool {
    let (ca, cb) = (Padded::coords(a), Padded::coords(b));
    (0..3).all(|k| ca[k].abs_diff(cb[k]) <= 1)
}

/// The H₁ basis loops of the (thinned) solid voxels of `p` plus the outside.
pub(crate) fn loops(g: &VoxelGrid, p: &Padded, adjacency: Adjacency) -> Vec<VoxelLoop> {
    // Vertices: ∞ and the solid voxels.
    let solid: Vec<usize> = p
        .initial_solid()
        .iter()
        .copied()
        .filter(|&i| p.get(i) == SOLID)
        .collect();
    let vertex: HashMap<usize, u32> = solid
        .iter()
        .enumerate()
        .map(|(k, &i)| (i, u32::try_from(k + 1).expect("fewer than 2³² voxels")))
        .collect();
    let vid = |i: usize| -> u32 { if p.get(i) == SHELL { INF } else { vertex[&i] } };
    let neighbours = |i: usize| {
        N26.iter()
            .filter(move |&&o| adjacency.joins(o))
            .filter_map(move |&o| p.step(i, o))
            .filter(|&j| p.get(j) != EMPTY)
    };
    // Edges, keyed by their padded ends (solid first for solid–shell).
    let mut edges: Vec<Edge> = Vec::new();
    let mut edge_id: HashMap<(usize, usize), u32> = HashMap::default();
    for &a in &solid {
        for b in neighbours(a) {
            if p.get(b) == SHELL || b > a {
                edge_id.insert((a, b), u32::try_from(edges.len()).expect("small"));
                edges.push(Edge { a, b });
            }
        }
    }
    let find_edge = |x: usize, y: usize| -> Option<u32> {
        match (p.get(x) == SHELL, p.get(y) == SHELL) {
            (true, true) => None, // collapsed into ∞
            (false, true) => Some(edge_id[&(x, y)]),
            (true, false) => Some(edge_id[&(y, x)]),
            (false, false) => Some(edge_id[&(x.min(y), x.max(y))]),
        }
    };
    // Spanning forest by breadth-first search from ∞, then from any vertex left.
    let nv = solid.len() + 1;
    let mut adj: Vec<Vec<(u32, u32)>> = vec![Vec::new(); nv];
    for (e, edge) in edges.iter().enumerate() {
        let (u, v) = (vid(edge.a), vid(edge.b));
        let e = u32::try_from(e).expect("small");
        adj[u as usize].push((v, e));
        adj[v as usize].push((u, e));
    }
    let mut parent: Vec<Option<(u32, u32)>> = vec![None; nv];
    let mut depth = vec![usize::MAX; nv];
    let mut tree = vec![false; edges.len()];
    for root in 0..nv {
        if depth[root] != usize::MAX {
            continue;
        }
        depth[root] = 0;
        let mut queue = std::collections::VecDeque::from([root]);
        while let Some(u) = queue.pop_front() {
            for &(v, e) in &adj[u] {
                if depth[v as usize] == usize::MAX {
                    depth[v as usize] = depth[u] + 1;
                    parent[v as usize] = Some((u32::try_from(u).expect("small"), e));
                    tree[e as usize] = true;
                    queue.push_back(v as usize);
                }
            }
        }
    }
    // Cycle-space coordinates: the non-tree edges.
    let mut column = vec![u32::MAX; edges.len()];
    let mut cotree = Vec::new();
    for e in 0..edges.len() {
        if !tree[e] {
            column[e] = u32::try_from(cotree.len()).expect("small");
            cotree.push(e);
        }
    }
    let pivot = reduce_cells(p, &solid, adjacency, |x, y| {
        find_edge(x, y)
            .map(|e| column[e as usize])
            .filter(|&c| c != u32::MAX)
    });
    // The free columns close the basis loops.
    (0..cotree.len())
        .filter(|c| !pivot.contains_key(&u32::try_from(*c).expect("small")))
        .map(|c| {
            let e = cotree[c];
            trace(g, p, &solid, &edges, &parent, &depth, e, &vid)
        })
        .collect()
}

/// The 2-cells of the complex, each once (from its smallest solid member), as lists of
/// their boundary edges' ends: triangles of pairwise 26-adjacent voxels, or squares of
/// 2 × 2 blocks for the face topology.
fn cells_2d(p: &Padded, a: usize, adjacency: Adjacency) -> Vec<Vec<(usize, usize)>> {
    let first = |members: &[usize]| members.iter().all(|&m| p.get(m) == SHELL || m >= a);
    let mut out = Vec::new();
    match adjacency {
        Adjacency::Closed => {
            let nb: Vec<usize> = N26
                .iter()
                .filter_map(|&o| p.step(a, o))
                .filter(|&j| p.get(j) != EMPTY)
                .collect();
            for (x, &b) in nb.iter().enumerate() {
                for &c in &nb[x + 1..] {
                    if first(&[b, c]) && adjacent(b, c) {
                        out.push(vec![(a, b), (a, c), (b, c)]);
                    }
                }
            }
        }
        Adjacency::Face => {
            for (u, w) in [(0, 1), (0, 2), (1, 2)] {
                for (su, sw) in [(-1, -1), (-1, 1), (1, -1), (1, 1)] {
                    let mut du = [0i8; 3];
                    let mut dw = [0i8; 3];
                    du[u] = su;
                    dw[w] = sw;
                    let mut duw = du;
                    duw[w] = sw;
                    let (Some(b), Some(c), Some(d)) =
                        (p.step(a, du), p.step(a, dw), p.step(a, duw))
                    else {
                        continue;
                    };
                    if [b, c, d].iter().all(|&m| p.get(m) != EMPTY) && first(&[b, c, d]) {
                        out.push(vec![(a, b), (a, c), (b, d), (c, d)]);
                    }
                }
            }
        }
    }
    out
}

/// The 2-cell boundaries in cycle-space coordinates, row-reduced: pivot (largest column)
/// → row. `column(x, y)` is the coordinate of the edge between padded voxels x and y, if it
/// has one (tree edges and collapsed shell–shell pairs have none).
fn reduce_cells(
    p: &Padded,
    solid: &[usize],
    adjacency: Adjacency,
    column: impl Fn(usize, usize) -> Option<u32>,
) -> HashMap<u32, Vec<u32>> {
    let mut pivot: HashMap<u32, Vec<u32>> = HashMap::default();
    for &a in solid {
        for cell in cells_2d(p, a, adjacency) {
            let mut v: Vec<u32> = cell.iter().filter_map(|&(x, y)| column(x, y)).collect();
            v.sort_unstable();
            while let Some(&top) = v.last() {
                if let Some(row) = pivot.get(&top) {
                    v = xor(&v, row);
                } else {
                    pivot.insert(top, v);
                    break;
                }
            }
        }
    }
    pivot
}

/// The closed polyline of the fundamental cycle of non-tree edge `e`.
#[expect(
    clippy::too_many_arguments,
    reason = "the pieces of one spanning forest, read together"
)]
fn trace(
    g: &VoxelGrid,
    p: &Padded,
    solid: &[usize],
    edges: &[Edge],
    parent: &[Option<(u32, u32)>],
    depth: &[usize],
    e: usize,
    vid: &impl Fn(usize) -> u32,
) -> VoxelLoop {
    let (u, v) = (vid(edges[e].a), vid(edges[e].b));
    // Walk both ends up to their lowest common ancestor.
    let (mut x, mut y) = (u, v);
    let (mut up_x, mut up_y) = (Vec::new(), Vec::new()); // (edge, vertex reached)
    while x != y {
        if depth[x as usize] >= depth[y as usize] {
            let (px, pe) = parent[x as usize].expect("not a root");
            up_x.push((pe, px));
            x = px;
        } else {
            let (py, pe) = parent[y as usize].expect("not a root");
            up_y.push((pe, py));
            y = py;
        }
    }
    // The cycle as (edge taken, vertex reached), starting at u: u → v, v ↑ lca, lca ↓ u.
    let mut steps: Vec<(u32, u32)> = vec![(u32::try_from(e).expect("small"), v)];
    steps.extend(up_y.iter().copied());
    // Down from the lca to u: reverse x's climb.
    let mut prev = u;
    let mut down = Vec::new();
    for &(pe, px) in &up_x {
        down.push((pe, prev));
        prev = px;
    }
    steps.extend(down.into_iter().rev());
    // Start at a solid vertex.
    let mut at = u;
    if at == INF {
        let k = steps
            .iter()
            .position(|&(_, w)| w != INF)
            .expect("a solid vertex");
        at = steps[k].1;
        steps.rotate_left(k + 1);
    }
    // The padded voxel of a solid vertex.
    let voxel = |w: u32| solid[w as usize - 1];
    let sphere = Sphere::around(g);
    let start = voxel(at);
    let mut pts = vec![p.centre(g, start)];
    let mut exit: Option<[f64; 3]> = None;
    let mut cur = at;
    for &(edge, w) in &steps {
        let ed = &edges[edge as usize];
        if w == INF {
            let s = p.centre(g, ed.b);
            pts.push(s);
            let out = sphere.project(s);
            pts.push(out);
            exit = Some(out);
        } else if cur == INF {
            let s = p.centre(g, ed.b);
            let entry = sphere.project(s);
            pts.extend(sphere.arc(exit.expect("left through the shell"), entry));
            pts.push(s);
            pts.push(p.centre(g, voxel(w)));
        } else {
            pts.push(p.centre(g, voxel(w)));
        }
        cur = w;
    }
    pts.pop(); // back at the start
    VoxelLoop {
        points: straighten(pts),
        voxel: p.original(g, start),
    }
}

/// Drops vertices where the polyline runs straight on (same direction), cyclically.
fn straighten(pts: Vec<[f64; 3]>) -> Vec<[f64; 3]> {
    let n = pts.len();
    if n < 4 {
        return pts;
    }
    let keep: Vec<bool> = (0..n)
        .map(|i| {
            let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            let d1: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
            let d2: [f64; 3] = std::array::from_fn(|k| c[k] - b[k]);
            let cross = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            let dot: f64 = (0..3).map(|k| d1[k] * d2[k]).sum();
            let n1: f64 = d1.iter().map(|x| x * x).sum::<f64>().sqrt();
            let n2: f64 = d2.iter().map(|x| x * x).sum::<f64>().sqrt();
            let sin = cross.iter().map(|x| x * x).sum::<f64>().sqrt();
            !(dot > 0.0 && sin <= 1e-12 * n1 * n2)
        })
        .collect();
    let out: Vec<[f64; 3]> = (0..n).filter(|&i| keep[i]).map(|i| pts[i]).collect();
    if out.len() >= 3 { out } else { pts }
}

/// A sphere around the padded box: the outside part of a loop through ∞ runs on it.
struct Sphere {
    centre: [f64; 3],
    radius: f64,
}

impl Sphere {
    fn around(g: &VoxelGrid) -> Self {
        let centre = std::array::from_fn(|k| g.min[k] + g.size[k] * g.dims[k] as f64 / 2.0);
        // Half the diagonal of the box padded by one voxel: shell centres lie within it.
        let half: f64 = (0..3)
            .map(|k| (g.size[k] * (g.dims[k] as f64 + 2.0) / 2.0).powi(2))
            .sum::<f64>()
            .sqrt();
        Self {
            centre,
            radius: 1.5 * half,
        }
    }

    /// The point of the sphere on the ray from the centre through `p` (`p` outside the box,
    /// so the segment from `p` stays outside: the box is convex and holds the centre).
    fn project(&self, p: [f64; 3]) -> [f64; 3] {
        let d: [f64; 3] = std::array::from_fn(|k| p[k] - self.centre[k]);
        let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        std::array::from_fn(|k| self.centre[k] + d[k] / n * self.radius)
    }

    /// Points along the great-circle arc from `a` (excluded) to `b` (included).
    fn arc(&self, a: [f64; 3], b: [f64; 3]) -> Vec<[f64; 3]> {
        use chi_core::prelude::Point;
        crate::skeleton::primitive::outside_arc(
            Point::<3>::from(self.centre),
            self.radius,
            Point::<3>::from(a),
            Point::<3>::from(b),
        )
        .into_iter()
        .map(|p| [p.x, p.y, p.z])
        .collect()
    }
}

/// The planar case: one point per 8-connected part of the solid voxels that does not meet
/// the shell (each bounded part is a hole of the free space, by duality), at the centre of
/// its first voxel; with that voxel's grid index. Marks the solid voxels of `p` as it goes.
pub(crate) fn points_2d(
    g: &VoxelGrid,
    p: &mut Padded,
    adjacency: Adjacency,
) -> Vec<([f64; 3], usize)> {
    // The in-plane offsets that join solid voxels, chosen once (not per voxel visited).
    let offsets: Vec<[i8; 3]> = N26
        .iter()
        .filter(|o| o[2] == 0 && adjacency.joins(**o))
        .copied()
        .collect();
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for k in 0..p.initial_solid().len() {
        let i = p.initial_solid()[k];
        if p.marked(i) {
            continue;
        }
        p.mark(i, true);
        stack.push(i);
        let mut bounded = true;
        while let Some(a) = stack.pop() {
            let c = Padded::coords(a);
            for o in &offsets {
                if let Some(n) = offset_within(c, *o, p.dims) {
                    match p.mark_if_solid_at(n) {
                        Visit::Shell => bounded = false,
                        Visit::Marked => stack.push(Padded::id(n)),
                        Visit::Other => {}
                    }
                }
            }
        }
        if bounded {
            out.push((p.centre(g, i), p.original(g, i)));
        }
    }
    out
}
