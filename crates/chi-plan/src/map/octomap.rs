//! OctoMap binary trees (`.bt`): a text header, then the occupancy bits of the tree.
//!
//! The header is `# Octomap OcTree binary file`, then `#` comments and the keywords `id`,
//! `size` (nodes), `res` (the finest voxel edge) and `data`, after which the tree follows
//! depth first, two bytes per inner node (children 1–4, then 5–8), two bits per child i
//! (bit 0 the least significant): bit 2i alone a free leaf, bit 2i + 1 alone an occupied
//! leaf, both an inner node (its own two bytes follow, depth first, after the siblings'
//! bits), neither no child. The `.bt` stream is the same for every tree type (`OcTree`,
//! `ColorOcTree`, …): any `id` is read.
//!
//! Keys follow OctoMap's `OcTreeKey`: 16 levels, the voxel holding coordinate c has key
//! floor(c / res) + 32768, child index bit 0 picks the upper half in x, bit 1 in y, bit 2 in
//! z. A leaf at depth d covers 2^(16 − d) voxels per axis (a pruned leaf stands for all of
//! them). The grid is the voxel grid over the leaves' bounding box (OctoMap's
//! `getMetricMin`/`getMetricMax`); voxels that no leaf covers are unknown.

use super::{Cell, LineError, OccupancyGrid, check_size};

/// The first line of every `.bt` file.
const MAGIC: &str = "# Octomap OcTree binary file";
/// Tree depth and the key of the root's centre.
const DEPTH: u32 = 16;
const CENTRE: i64 = 1 << 15;

/// A leaf: its lowest key per axis, its edge in voxels, and whether it is occupied.
struct Leaf {
    lo: [u32; 3],
    size: u32,
    occupied: bool,
}

/// The header's fields and where the tree begins.
struct Header {
    size: usize,
    res: f64,
    data: usize,
}

/// The lines of `bytes`: (1-based number, text without the line end, offset past it).
fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, String, usize)> + '_ {
    let mut pos = 0;
    let mut n = 0;
    std::iter::from_fn(move || {
        if pos >= bytes.len() {
            return None;
        }
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| pos + i);
        let text = String::from_utf8_lossy(&bytes[pos..end])
            .trim_end_matches('\r')
            .to_string();
        pos = (end + 1).min(bytes.len());
        n += 1;
        Some((n, text, pos))
    })
}

fn parse_header(bytes: &[u8]) -> Result<Header, LineError> {
    let mut lines = lines(bytes);
    match lines.next() {
        Some((_, l, _)) if l.starts_with(MAGIC) => {}
        Some((_, l, _)) => {
            return Err((
                1,
                format!("not an OctoMap binary tree: the first line is {l:?}, expected {MAGIC:?}"),
            ));
        }
        None => return Err((1, "the file is empty".into())),
    }
    let (mut size, mut res) = (None, None);
    let (data_line, data) = loop {
        let Some((n, l, end)) = lines.next() else {
            return Err((
                0,
                "the header ends before its `data` line (truncated file)".into(),
            ));
        };
        let mut words = l.split_whitespace();
        match words.next() {
            Some("data") => break (n, end),
            Some("id") if words.next().is_none() => {
                return Err((n, "`id` names no tree type".into()));
            }
            Some("size") => {
                size = Some(words.next().and_then(|v| v.parse::<usize>().ok()).ok_or((
                    n,
                    format!("`size` must be a whole number of nodes, not {l:?}"),
                ))?);
            }
            Some("res") => {
                res = Some(
                    words
                        .next()
                        .and_then(|v| v.parse::<f64>().ok())
                        .filter(|r| r.is_finite() && *r > 0.0)
                        .ok_or((n, format!("`res` must be a positive number, not {l:?}")))?,
                );
            }
            // Blank lines, `#` comments, `id <type>` (any type's .bt stream is the occupancy
            // bits); OctoMap warns about unknown keywords and reads on.
            _ => {}
        }
    };
    Ok(Header {
        size: size.ok_or((data_line, "the header has no `size` line".to_string()))?,
        res: res.ok_or((data_line, "the header has no `res` line".to_string()))?,
        data,
    })
}

/// The leaves of the tree in `stream`, and the number of nodes read.
fn leaves(stream: &[u8]) -> Result<(Vec<Leaf>, usize), String> {
    let mut out = Vec::new();
    let mut pos = 0;
    let mut nodes = 1;
    // Inner nodes still to read, depth first: (lowest key, depth).
    let mut stack = vec![([0u32; 3], 0u32)];
    while let Some((lo, depth)) = stack.pop() {
        let Some(bits) = stream.get(pos..pos + 2) else {
            return Err(format!(
                "the tree stream ends at byte {} of the data, inside a node at depth {depth} (truncated file)",
                stream.len()
            ));
        };
        pos += 2;
        let bits = u16::from(bits[0]) | (u16::from(bits[1]) << 8);
        let half = 1u32 << (DEPTH - depth - 1);
        let mut inner = Vec::new();
        for i in 0..8u32 {
            let child = [
                lo[0] + if i & 1 != 0 { half } else { 0 },
                lo[1] + if i & 2 != 0 { half } else { 0 },
                lo[2] + if i & 4 != 0 { half } else { 0 },
            ];
            match (bits >> (2 * i)) & 3 {
                0 => {}
                code @ (1 | 2) => {
                    nodes += 1;
                    out.push(Leaf {
                        lo: child,
                        size: half,
                        occupied: code == 2,
                    });
                }
                _ => {
                    nodes += 1;
                    if depth + 1 == DEPTH {
                        return Err(format!(
                            "a node at byte {} has children below depth {DEPTH}",
                            pos - 2
                        ));
                    }
                    inner.push((child, depth + 1));
                }
            }
        }
        // Children are read in order 0..8: push them reversed onto the stack.
        stack.extend(inner.into_iter().rev());
    }
    Ok((out, nodes))
}

/// Reads a `.bt` file's bytes into the voxel grid over its leaves' box.
pub(super) fn parse(bytes: &[u8]) -> Result<OccupancyGrid, LineError> {
    let header = parse_header(bytes)?;
    if header.size == 0 {
        return Err((0, "the tree is empty (size 0): no map".into()));
    }
    let (leaves, nodes) = leaves(&bytes[header.data..]).map_err(|m| (0, m))?;
    if nodes != header.size {
        return Err((
            0,
            format!(
                "the tree stream has {nodes} nodes, the header's `size` says {}",
                header.size
            ),
        ));
    }
    if leaves.is_empty() {
        return Err((0, "the tree has no leaves: no map".into()));
    }
    let mut lo = [u32::MAX; 3];
    let mut hi = [0u32; 3];
    for l in &leaves {
        for k in 0..3 {
            lo[k] = lo[k].min(l.lo[k]);
            hi[k] = hi[k].max(l.lo[k] + l.size);
        }
    }
    let dims: Vec<usize> = (0..3).map(|k| (hi[k] - lo[k]) as usize).collect();
    check_size(&dims).map_err(|m| {
        (
            0,
            format!("the tree's box (pruned leaves at coarse depth cover all their voxels): {m}"),
        )
    })?;
    let origin = lo
        .iter()
        .map(|&k| (i64::from(k) - CENTRE) as f64 * header.res)
        .collect();
    let mut g = OccupancyGrid::new(dims.clone(), origin, header.res, Cell::Unknown);
    for l in &leaves {
        let c = if l.occupied {
            Cell::Occupied
        } else {
            Cell::Free
        };
        let at = |k: usize| (l.lo[k] - lo[k]) as usize;
        let s = l.size as usize;
        for z in at(2)..at(2) + s {
            for y in at(1)..at(1) + s {
                let row = (z * dims[1] + y) * dims[0];
                for x in at(0)..at(0) + s {
                    g.set(row + x, c);
                }
            }
        }
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(stream: &[u8], size: usize) -> Vec<u8> {
        let mut f =
            format!("{MAGIC}\n# a comment\nid OcTree\nsize {size}\nres 0.5\ndata\n").into_bytes();
        f.extend_from_slice(stream);
        f
    }

    #[test]
    fn two_leaves_make_a_box_of_their_voxels() {
        // The root has child 0 inner; it has child 7 inner; … down to depth 16 is long, so use
        // pruned leaves: root child 0 (lower octant) a free leaf would be 32768³ voxels.
        // Instead: a chain of inner nodes to depth 15, whose children 0 (free) and 7
        // (occupied) are single voxels.
        let mut stream = Vec::new();
        // Root: child 7 (upper in x, y, z) is inner: bits 14, 15 → byte 2 = 0b1100_0000.
        // Then depth 1 .. 14: child 0 inner: byte 1 = 0b11. Depth 15: child 0 free (0b01),
        // child 7 occupied (bit 15 → 0b1000_0000 in the second byte).
        stream.extend_from_slice(&[0x00, 0xC0]);
        for _ in 1..15 {
            stream.extend_from_slice(&[0x03, 0x00]);
        }
        stream.extend_from_slice(&[0x01, 0x80]);
        let g = parse(&file(&stream, 1 + 15 + 2)).unwrap();
        assert_eq!(g.dims, vec![2, 2, 2]);
        // Voxel key 32768 in each axis is coordinate 0: the origin.
        assert_eq!(g.origin, vec![0.0, 0.0, 0.0]);
        assert_eq!(g.counts(), [1, 1, 6]);
        assert_eq!(g.get(g.index(&[1, 1, 1])), Cell::Occupied);
        assert_eq!(g.get(g.index(&[0, 0, 0])), Cell::Free);
        // A truncated stream, a wrong size, a bad first line.
        assert!(
            parse(&file(&stream[..20], 18))
                .unwrap_err()
                .1
                .contains("truncated")
        );
        assert!(parse(&file(&stream, 17)).unwrap_err().1.contains("size"));
        assert_eq!(parse(b"# Octomap\n").unwrap_err().0, 1);
    }
}
