//! Topological thinning of a 3-D voxel set: solid voxels are removed one at a time while
//! their removal keeps the homotopy type of the union of closed solid voxels, until none can
//! be. What is left is (nearly) one voxel wide and has the same loops and cavities.
//!
//! A voxel is *simple* (Bertrand & Malandain's characterisation for (26, 6) topology) iff
//! * its solid 26-neighbours form exactly one 26-connected set, and
//! * its empty 18-neighbours that are 6-adjacent to it lie in exactly one 6-connected set
//!   within the 18-neighbourhood.
//!
//! For (6, 26) topology ([`Adjacency::Face`]) the roles swap: its solid 18-neighbours that
//! are 6-adjacent to it lie in one 6-connected set within the 18-neighbourhood, and its empty
//! 26-neighbours form one 26-connected set.
//!
//! Removing a simple voxel is a collapse of its closed box onto the rest, so the union keeps
//! its homotopy type; the test reads only the 3 × 3 × 3 neighbourhood. Thinning is
//! sequential (a voxel is tested at the moment it would be removed) and deterministic; when
//! it stops, no voxel is simple, because every removal re-queues its neighbours. The shell
//! (the padded grid's outside layer) is never removed: solid touching the outside thins onto it.

use crate::skeleton::voxel::{Adjacency, EMPTY, N26, Padded, SOLID};

/// Position of offset (dx, dy, dz) ∈ {-1, 0, 1}³ in a 3 × 3 × 3 block (the centre is 13).
#[expect(clippy::cast_sign_loss, reason = "each term is 0, 1 or 2")]
const fn pos(o: [i8; 3]) -> usize {
    ((o[0] + 1) + 3 * (o[1] + 1) + 9 * (o[2] + 1)) as usize
}

const CENTRE: usize = 13;

/// Per block position, the other positions 26-adjacent to it (centre excluded).
const ADJ26: [u32; 27] = adjacency(false);
/// Per block position, the positions 6-adjacent to it within the 18-neighbourhood.
const ADJ6: [u32; 27] = adjacency(true);
/// The 18-neighbourhood (faces and edges, not corners, not the centre).
const N18: u32 = {
    let mut m = 0u32;
    let mut i = 0;
    while i < 27 {
        let (x, y, z) = (i % 3, (i / 3) % 3, i / 9);
        let off = (x != 1) as u32 + (y != 1) as u32 + (z != 1) as u32;
        if off == 1 || off == 2 {
            m |= 1 << i;
        }
        i += 1;
    }
    m
};
/// The six face neighbours.
const N6: u32 = {
    let mut m = 0u32;
    let mut i = 0;
    while i < 27 {
        let (x, y, z) = (i % 3, (i / 3) % 3, i / 9);
        let off = (x != 1) as u32 + (y != 1) as u32 + (z != 1) as u32;
        if off == 1 {
            m |= 1 << i;
        }
        i += 1;
    }
    m
};

#[expect(
    clippy::cast_possible_truncation,
    clippy::cast_possible_wrap,
    reason = "block coordinates are 0, 1 or 2"
)]
const fn adjacency(six: bool) -> [u32; 27] {
    let mut out = [0u32; 27];
    let mut a = 0;
    while a < 27 {
        let mut b = 0;
        while b < 27 {
            let d = [
                (a % 3) as i32 - (b % 3) as i32,
                ((a / 3) % 3) as i32 - ((b / 3) % 3) as i32,
                (a / 9) as i32 - (b / 9) as i32,
            ];
            let (x, y, z) = (d[0].abs(), d[1].abs(), d[2].abs());
            let joined = if six {
                x + y + z == 1
            } else {
                x <= 1 && y <= 1 && z <= 1 && x + y + z > 0
            };
            if a != b && a != CENTRE && b != CENTRE && joined {
                out[a] |= 1 << b;
            }
            b += 1;
        }
        a += 1;
    }
    if six {
        // Within the 18-neighbourhood only.
        let mut i = 0;
        while i < 27 {
            out[i] &= N18;
            i += 1;
        }
    }
    out
}

/// Number of connected parts of `set` under `adj` that meet `seeds`.
fn parts(set: u32, adj: &[u32; 27], seeds: u32) -> u32 {
    let mut left = set;
    let mut count = 0;
    while left & seeds != 0 {
        let start = (left & seeds).trailing_zeros();
        let mut part = 1u32 << start;
        let mut frontier = part;
        while frontier != 0 {
            let b = frontier.trailing_zeros() as usize;
            frontier &= frontier - 1;
            let grow = adj[b] & left & !part;
            part |= grow;
            frontier |= grow;
        }
        left &= !part;
        count += 1;
    }
    count
}

/// Whether the centre of a block whose solid positions are `solid` (bit i = position i;
/// the centre bit is ignored) is a simple voxel.
#[must_use]
pub fn is_simple(solid: u32) -> bool {
    is_simple_with(solid, Adjacency::Closed)
}

/// [`is_simple`] for the topology `adjacency` names.
#[must_use]
pub fn is_simple_with(solid: u32, adjacency: Adjacency) -> bool {
    let all = ((1u32 << 27) - 1) & !(1 << CENTRE);
    match adjacency {
        Adjacency::Closed => {
            let fg = solid & all;
            let bg = !solid & N18;
            parts(fg, &ADJ26, fg) == 1 && parts(bg, &ADJ6, N6) == 1
        }
        Adjacency::Face => {
            let fg = solid & N18;
            let bg = !solid & all;
            parts(fg, &ADJ6, N6) == 1 && parts(bg, &ADJ26, bg) == 1
        }
    }
}

/// The solid mask of the block around padded voxel `i` (the shell counts as solid, and so
/// does anything beyond the padded grid, which only the shell borders).
fn block(p: &Padded, i: usize) -> u32 {
    let mut m = 1u32 << CENTRE;
    for (o, state) in N26.iter().zip(p.neighbourhood(i)) {
        if state != EMPTY {
            m |= 1 << pos(*o);
        }
    }
    m
}

/// Thins the solid (not shell) voxels of `p` in place: removes simple voxels until none is
/// left. Returns how many were removed. Only solid voxels are visited (a voxel's mark says
/// it is queued), so the work follows the solid voxels, not the box.
pub(crate) fn thin(p: &mut Padded, adjacency: Adjacency) -> usize {
    let mut queue = std::collections::VecDeque::new();
    // Start from the border: solid voxels with an empty neighbour (a voxel with none is
    // never simple: removing it would open a cavity).
    for k in 0..p.initial_solid().len() {
        let i = p.initial_solid()[k];
        let border = p.neighbourhood(i).contains(&EMPTY);
        if border {
            p.mark(i, true);
            queue.push_back(i);
        }
    }
    let mut removed = 0;
    while let Some(i) = queue.pop_front() {
        p.mark(i, false);
        if p.get(i) != SOLID || !is_simple_with(block(p, i), adjacency) {
            continue;
        }
        p.set(i, EMPTY);
        removed += 1;
        for o in N26 {
            if let Some(j) = p.step(i, o)
                && p.get(j) == SOLID
                && !p.marked(j)
            {
                p.mark(j, true);
                queue.push_back(j);
            }
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mask(positions: &[[i8; 3]]) -> u32 {
        positions.iter().fold(1 << CENTRE, |m, &o| m | 1 << pos(o))
    }

    #[test]
    fn simple_points_by_hand() {
        // Isolated voxel: removing it deletes a component — not simple.
        assert!(!is_simple(mask(&[])));
        // End of a line: simple.
        assert!(is_simple(mask(&[[1, 0, 0]])));
        // Middle of a line: removal splits it — not simple.
        assert!(!is_simple(mask(&[[1, 0, 0], [-1, 0, 0]])));
        // A corner turn (diagonal neighbours) is still two ends: not simple.
        assert!(!is_simple(mask(&[[1, 1, 0], [-1, 0, 0]])));
        // Fully surrounded: removal opens a cavity — not simple.
        assert!(!is_simple(mask(&N26)));
        // One face of a full block missing: a bump on a flat wall — simple.
        let wall: Vec<[i8; 3]> = N26.iter().copied().filter(|o| o[2] != 1).collect();
        assert!(is_simple(mask(&wall)));
        // A voxel in the middle of a one-voxel-thick plate: removal punches a hole through
        // it (the empty sides above and below join) — not simple.
        let plate: Vec<[i8; 3]> = N26.iter().copied().filter(|o| o[2] == 0).collect();
        assert!(!is_simple(mask(&plate)));
    }

    #[test]
    fn face_topology_by_hand() {
        let f = |m| is_simple_with(m, Adjacency::Face);
        // End of a line of face neighbours: simple; middle: not.
        assert!(f(mask(&[[1, 0, 0]])));
        assert!(!f(mask(&[[1, 0, 0], [-1, 0, 0]])));
        // A diagonal neighbour alone does not join in (6, 26): the voxel is isolated.
        assert!(!f(mask(&[[1, 1, 0]])));
        // Two face neighbours joined through the edge voxel between them: one set — simple.
        assert!(f(mask(&[[1, 0, 0], [0, 1, 0], [1, 1, 0]])));
        // Without that edge voxel they are two sets: not simple (in (26, 6) they touch).
        assert!(!f(mask(&[[1, 0, 0], [0, 1, 0]])));
        assert!(is_simple(mask(&[[1, 0, 0], [0, 1, 0]])));
    }

    #[test]
    fn neighbourhood_tables_have_the_right_sizes() {
        assert_eq!(N18.count_ones(), 18);
        assert_eq!(N6.count_ones(), 6);
        assert_eq!(ADJ26[0].count_ones(), 6); // a corner of the block: 7 others, less the centre
        assert_eq!(ADJ6[pos([1, 0, 0])].count_ones(), 4); // a face centre: 4 edge cells
    }
}
