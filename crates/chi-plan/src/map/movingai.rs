//! MovingAI benchmark maps: 2-D octile `.map` files and Warframe `.3dmap` voxel files.

use super::{Cell, LineError, OccupancyGrid, check_size};

/// `key value` at line `n` (1-based) of `lines`, the value parsed as a count.
fn header_count(lines: &[&str], n: usize, key: &str) -> Result<usize, LineError> {
    let line = lines
        .get(n - 1)
        .ok_or_else(|| (n, format!("the file ends before its `{key}` line")))?;
    let mut words = line.split_whitespace();
    match (words.next(), words.next(), words.next()) {
        (Some(k), Some(v), None) if k == key => {
            v.parse::<usize>().ok().filter(|&v| v > 0).ok_or_else(|| {
                (
                    n,
                    format!("`{key}` must be a positive whole number, not {v:?}"),
                )
            })
        }
        _ => Err((n, format!("expected `{key} <number>`, found {line:?}"))),
    }
}

/// A MovingAI octile map.
pub(super) fn parse_movingai(text: &str) -> Result<OccupancyGrid, LineError> {
    let lines: Vec<&str> = text.lines().collect();
    match lines
        .first()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
    {
        Some(w) if w == ["type", "octile"] => {}
        Some(_) => return Err((1, format!("expected `type octile`, found {:?}", lines[0]))),
        None => return Err((1, "the file is empty: expected `type octile`".into())),
    }
    // `height` then `width`, as the format says; some copies give them the other way.
    let swapped = lines
        .get(1)
        .is_some_and(|l| l.split_whitespace().next() == Some("width"));
    let (h, w) = if swapped {
        (
            header_count(&lines, 3, "height")?,
            header_count(&lines, 2, "width")?,
        )
    } else {
        (
            header_count(&lines, 2, "height")?,
            header_count(&lines, 3, "width")?,
        )
    };
    if lines.get(3).map(|l| l.trim()) != Some("map") {
        return Err((4, "expected the line `map` before the rows".into()));
    }
    check_size(&[w, h]).map_err(|m| (2, m))?;
    let rows = &lines[4..];
    if rows.len() < h {
        return Err((
            4 + rows.len() + 1,
            format!("the file ends after {} of its {h} rows", rows.len()),
        ));
    }
    let mut g = OccupancyGrid::new(vec![w, h], vec![0.0, 0.0], 1.0, Cell::Free);
    for (y, row) in rows.iter().take(h).enumerate() {
        // A line ending in \r\n, or trailing blanks: no map character is white space.
        let row = row.trim_end();
        if row.len() != w {
            return Err((
                5 + y,
                format!("row {y} has {} characters, expected {w}", row.len()),
            ));
        }
        for (x, ch) in row.bytes().enumerate() {
            if !matches!(ch, b'.' | b'G' | b'S') {
                g.set(y * w + x, Cell::Occupied);
            }
        }
    }
    if let Some((i, extra)) = rows
        .iter()
        .enumerate()
        .skip(h)
        .find(|(_, r)| !r.trim().is_empty())
    {
        return Err((
            5 + i,
            format!("more rows than the height {h} says: {extra:?}"),
        ));
    }
    Ok(g)
}

/// A Warframe voxel map.
pub(super) fn parse_warframe(text: &str) -> Result<OccupancyGrid, LineError> {
    let mut lines = text.lines().enumerate();
    let (_, head) = lines
        .next()
        .ok_or_else(|| (1, "the file is empty: expected `voxel X Y Z`".to_string()))?;
    let words: Vec<&str> = head.split_whitespace().collect();
    let dims: Vec<usize> = match words.as_slice() {
        ["voxel", x, y, z] => [x, y, z]
            .iter()
            .map(|v| v.parse::<usize>().ok().filter(|&v| v > 0))
            .collect::<Option<_>>()
            .ok_or_else(|| {
                (
                    1,
                    format!("voxel counts must be positive whole numbers: {head:?}"),
                )
            })?,
        _ => return Err((1, format!("expected `voxel X Y Z`, found {head:?}"))),
    };
    check_size(&dims).map_err(|m| (1, m))?;
    let mut g = OccupancyGrid::new(dims.clone(), vec![0.0; 3], 1.0, Cell::Free);
    for (n, line) in lines {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let mut c = [0usize; 3];
        let mut words = line.split_whitespace();
        for (k, slot) in c.iter_mut().enumerate() {
            let v = words
                .next()
                .and_then(|w| w.parse::<usize>().ok())
                .ok_or_else(|| {
                    (
                        n + 1,
                        format!("expected three voxel coordinates `x y z`, found {line:?}"),
                    )
                })?;
            if v >= dims[k] {
                return Err((
                    n + 1,
                    format!("voxel {line:?} lies outside the map's {dims:?} voxels"),
                ));
            }
            *slot = v;
        }
        if words.next().is_some() {
            return Err((
                n + 1,
                format!("expected three voxel coordinates `x y z`, found {line:?}"),
            ));
        }
        let i = g.index(&c);
        g.set(i, Cell::Occupied);
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_octile_map_reads_row_by_row() {
        let g = parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@.\nT.G\n").unwrap();
        assert_eq!(g.dims, vec![3, 2]);
        let blocked: Vec<usize> = (0..6).filter(|&i| g.get(i) == Cell::Occupied).collect();
        assert_eq!(blocked, vec![1, 3]);
        assert_eq!(
            parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@.\n")
                .unwrap_err()
                .0,
            6
        );
        assert_eq!(
            parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@\nT.G\n")
                .unwrap_err()
                .0,
            5
        );
    }

    /// Copies of MovingAI maps met elsewhere: `width` before `height`, rows ending in
    /// `\r\n` or trailing blanks. A map 3 wide and 2 high is read the same from each.
    #[test]
    fn octile_maps_with_swapped_header_lines_or_trailing_blanks_read_alike() {
        let plain = parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@.\nT.G\n").unwrap();
        for text in [
            "type octile\nwidth 3\nheight 2\nmap\n.@.\nT.G\n",
            "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@.\r\nT.G\r\n",
            "type octile\nheight 2\nwidth 3\nmap\n.@.  \nT.G\t\n\n",
        ] {
            let g = parse_movingai(text).unwrap();
            assert_eq!(g.dims, plain.dims, "{text:?}");
            assert!((0..6).all(|i| g.get(i) == plain.get(i)), "{text:?}");
        }
        // Still refused: a header naming neither, and a row one short.
        assert_eq!(
            parse_movingai("type octile\nwidth 3\nwidth 2\nmap\n.@.\nT.G\n")
                .unwrap_err()
                .0,
            3
        );
        assert_eq!(
            parse_movingai("type octile\nwidth 3\nheight 2\nmap\n.@\nT.G\n")
                .unwrap_err()
                .0,
            5
        );
    }

    #[test]
    fn a_small_voxel_map_reads_voxel_by_voxel() {
        let g = parse_warframe("voxel 2 3 4\n1 2 3\n0 0 0\n").unwrap();
        assert_eq!(g.counts(), [22, 2, 0]);
        assert_eq!(g.get(g.index(&[1, 2, 3])), Cell::Occupied);
        assert_eq!(parse_warframe("voxel 2 3 4\n2 0 0\n").unwrap_err().0, 2);
        assert_eq!(parse_warframe("voxel 2 3\n").unwrap_err().0, 1);
    }
}
