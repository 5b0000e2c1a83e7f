//! Each map format read from a shipped file that nobody here made (../shared/maps), against
//! figures computed independently of chi's readers: character and line counts, a PGM read
//! by the test's own decoder with map_server's thresholds written out again, and OctoMap's
//! own reader (octomap-python, through the fixture `tests/data/octomap/geb079_oracle.json`
//! that `scripts/octomap_oracle.py` writes).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use chi_plan::map::{self, Cell};

fn maps() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/maps")
}

#[test]
fn movingai_maps_count_their_blocked_characters() {
    for name in ["arena", "Berlin_0_256", "16room_001", "random512-10-1"] {
        let file = maps().join(format!("movingai/{name}.map"));
        let text = std::fs::read_to_string(&file).unwrap();
        let rows: Vec<&str> = text.lines().skip(4).collect();
        let blocked: usize = rows
            .iter()
            .map(|r| r.chars().filter(|c| !".GS".contains(*c)).count())
            .sum();
        let g = map::read(&file).unwrap();
        assert_eq!(g.dims, vec![rows[0].len(), rows.len()], "{name}");
        assert_eq!(g.counts()[1], blocked, "{name}");
        // Row y of the file is cell row y (world y + ½), column x world x + ½.
        for (y, row) in rows.iter().enumerate().step_by(7) {
            for (x, ch) in row.chars().enumerate().step_by(5) {
                let want = if ".GS".contains(ch) {
                    Cell::Free
                } else {
                    Cell::Occupied
                };
                assert_eq!(g.get(g.index(&[x, y])), want, "{name} ({x}, {y})");
            }
        }
    }
}

#[test]
fn warframe_maps_hold_each_listed_voxel() {
    for name in ["Simple", "DA1"] {
        let file = maps().join(format!("warframe/{name}.3dmap"));
        let text = std::fs::read_to_string(&file).unwrap();
        let mut lines = text.lines();
        let dims: Vec<usize> = lines
            .next()
            .unwrap()
            .split_whitespace()
            .skip(1)
            .map(|w| w.parse().unwrap())
            .collect();
        let voxels: HashSet<Vec<usize>> = lines
            .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
            .filter(|v: &Vec<usize>| v.len() == 3)
            .collect();
        let g = map::read(&file).unwrap();
        assert_eq!(g.dims, dims, "{name}");
        assert_eq!(g.counts()[1], voxels.len(), "{name}");
        for v in voxels.iter().take(500) {
            assert_eq!(g.get(g.index(v)), Cell::Occupied, "{name} {v:?}");
        }
    }
}

/// A binary PGM (P5, maxval 255, `#` comments in the header): (width, height, pixels).
fn read_p5(path: &Path) -> (usize, usize, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        if bytes[i] == b'#' {
            while bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i].is_ascii_whitespace() {
            i += 1;
        } else {
            let start = i;
            while !bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            fields.push(String::from_utf8(bytes[start..i].to_vec()).unwrap());
        }
    }
    assert_eq!(fields[0], "P5");
    assert_eq!(fields[3], "255");
    let (w, h): (usize, usize) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    let pixels = bytes[i + 1..].to_vec();
    assert_eq!(pixels.len(), w * h);
    (w, h, pixels)
}

#[test]
fn the_ros_map_follows_map_servers_thresholds_and_the_top_row_is_the_largest_y() {
    let yaml = maps().join("ros/turtlebot3_world.yaml");
    let (w, h, px) = read_p5(&maps().join("ros/turtlebot3_world.pgm"));
    // turtlebot3_world.yaml: negate 0, occupied_thresh 0.65, free_thresh 0.196, trinary.
    let g = map::read(&yaml).unwrap();
    assert_eq!(g.dims, vec![w, h]);
    assert!((g.resolution - 0.05).abs() < 1e-15);
    assert_eq!(g.origin, vec![-10.0, -10.0]);
    let mut counts = [0usize; 3];
    for j in 0..h {
        for i in 0..w {
            let p = (255.0 - f64::from(px[j * w + i])) / 255.0;
            let want = if p > 0.65 {
                Cell::Occupied
            } else if p < 0.196 {
                Cell::Free
            } else {
                Cell::Unknown
            };
            counts[want as usize] += 1;
            assert_eq!(g.get(g.index(&[i, h - 1 - j])), want, "pixel ({i}, {j})");
        }
    }
    assert!(counts.iter().all(|&c| c > 500), "{counts:?}");
    // The top-left pixel covers [ox, ox + r] × [oy + (H−1)·r, oy + H·r]: the point just
    // inside its top-left corner lies in grid cell (0, H − 1).
    let (x, y) = (-10.0 + 0.01, -10.0 + 384.0 * 0.05 - 0.01);
    let cell = [
        ((x - g.origin[0]) / g.resolution).floor(),
        ((y - g.origin[1]) / g.resolution).floor(),
    ];
    assert_eq!(
        cell.map(|c| c.to_string()),
        ["0".to_string(), (h - 1).to_string()]
    );
}

#[derive(serde::Deserialize)]
struct Oracle {
    resolution: f64,
    metric_min: Vec<f64>,
    dims: Vec<usize>,
    occupied_per_layer: Vec<Vec<usize>>,
    free_per_layer: Vec<Vec<usize>>,
    samples: Vec<(usize, usize, usize, String)>,
}

#[test]
fn the_octomap_decoder_agrees_with_octomaps_own_reader() {
    let oracle: Oracle = serde_json::from_str(
        &std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/octomap/geb079_oracle.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let g = map::read(&maps().join("octomap/geb079.bt")).unwrap();
    assert_eq!(g.dims, oracle.dims);
    assert!((g.resolution - oracle.resolution).abs() < 1e-15);
    for k in 0..3 {
        assert!(
            (g.origin[k] - oracle.metric_min[k]).abs() < 1e-9,
            "{:?}",
            g.origin
        );
    }
    // Occupied and free voxels per layer along each axis.
    let d = &g.dims;
    let mut occ: Vec<Vec<usize>> = d.iter().map(|&n| vec![0; n]).collect();
    let mut free = occ.clone();
    for z in 0..d[2] {
        for y in 0..d[1] {
            for x in 0..d[0] {
                let layers = match g.get(g.index(&[x, y, z])) {
                    Cell::Occupied => &mut occ,
                    Cell::Free => &mut free,
                    Cell::Unknown => continue,
                };
                layers[0][x] += 1;
                layers[1][y] += 1;
                layers[2][z] += 1;
            }
        }
    }
    assert_eq!(occ, oracle.occupied_per_layer);
    assert_eq!(free, oracle.free_per_layer);
    for (x, y, z, state) in &oracle.samples {
        let want = match state.as_str() {
            "occupied" => Cell::Occupied,
            "free" => Cell::Free,
            _ => Cell::Unknown,
        };
        assert_eq!(g.get(g.index(&[*x, *y, *z])), want, "voxel ({x}, {y}, {z})");
    }
}

#[test]
fn map_info_counts_cells_and_the_holes_the_maps_are_known_to_have() {
    // Berlin_0_256 has 18 holes (shared/maps/README.md); the TurtleBot3 world is an arena
    // with a 3 × 3 grid of pillars: 9 holes inside its walls (unknown space outside blocked).
    for (file, holes) in [
        ("movingai/Berlin_0_256.map", 18),
        ("ros/turtlebot3_world.yaml", 9),
    ] {
        let info = chi_cli::map_command::info(&maps().join(file)).unwrap();
        let g = map::read(&maps().join(file)).unwrap();
        let [free, occupied, unknown] = g.counts();
        assert_eq!(
            (info.free, info.occupied, info.unknown),
            (free, occupied, unknown),
            "{file}"
        );
        assert_eq!(info.holes, Some(holes), "{file}: {}", info.holes_note);
        assert!(
            info.text().contains(&format!("holes      {holes} ")),
            "{}",
            info.text()
        );
    }
}

#[test]
fn a_ros_map_may_be_a_png_with_alpha_in_scale_mode() {
    // 3 × 1 RGBA: opaque black (occupied), opaque white (free), transparent black (unknown
    // in scale mode, as nav2's map_io says).
    let dir = std::env::temp_dir().join(format!("chi-png-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let img = image::RgbaImage::from_raw(3, 1, vec![0, 0, 0, 255, 255, 255, 255, 255, 0, 0, 0, 0])
        .unwrap();
    img.save(dir.join("m.png")).unwrap();
    std::fs::write(
        dir.join("m.yaml"),
        "image: m.png\nmode: scale\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let g = map::read(&dir.join("m.yaml")).unwrap();
    let cells: Vec<Cell> = (0..3).map(|i| g.get(i)).collect();
    assert_eq!(cells, vec![Cell::Occupied, Cell::Free, Cell::Unknown]);
}
