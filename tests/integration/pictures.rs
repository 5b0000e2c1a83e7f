//! Pictures draw what the planner used: every shipped scene and a map of each format
//! renders (the voxel-skeleton scenes used to fail: the renderer rebuilt primitive
//! skeletons from the scene), and on the city map the pixels of each class's colour lie on
//! that class's path where the JSON puts it, and each path's points are covered by a class
//! colour.

use std::path::{Path, PathBuf};

use chi_cli::render::{self, Picture};
use chi_plan::scene::{self, SceneSpec};
use chi_plan::session::AnyPlanner;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn maps() -> PathBuf {
    root().join("../shared/maps")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("chi-pictures-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Plans `spec` (k as given) and draws it to `file`.
fn draw(spec: &SceneSpec, file: &Path) -> (chi_plan::output::PlanOut, Picture) {
    let (out, mut pictures) = draw_each(spec, &[file]);
    (out, pictures.remove(0))
}

/// Plans once and renders the result to every file (one planning for the SVG and the PNG).
fn draw_each(spec: &SceneSpec, files: &[&Path]) -> (chi_plan::output::PlanOut, Vec<Picture>) {
    let mut planner = AnyPlanner::new(spec).unwrap();
    let out = planner.plan(&spec.start, &spec.goal, &spec.query).unwrap();
    let pictures = files
        .iter()
        .map(|file| {
            let picture = render::render(&planner, &out.classes, file).unwrap();
            assert!(
                std::fs::metadata(file).unwrap().len() > 5_000,
                "{}",
                file.display()
            );
            picture
        })
        .collect();
    (out, pictures)
}

fn map_scene(file: &str, start: &[f64], goal: &[f64], k: usize) -> SceneSpec {
    let text = serde_json::json!({
        "map": {"file": maps().join(file)},
        "start": start, "goal": goal, "query": {"k": k}
    })
    .to_string();
    scene::parse(&text).unwrap()
}

#[test]
fn every_shipped_scene_renders() {
    let dir = scratch("scenes");
    for folder in ["examples/scenes", "tests/scenes/adversarial"] {
        for entry in std::fs::read_dir(root().join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let mut spec = scene::parse(&std::fs::read_to_string(&path).unwrap()).unwrap();
            // A few classes are enough to draw; some adversarial scenes ask for thousands.
            spec.query.k = Some(spec.query.k.unwrap_or(1).min(3));
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let mut planner = AnyPlanner::new(&spec).unwrap();
            // Scenes whose start or goal is refused still draw their obstacles.
            let classes = planner
                .plan(&spec.start, &spec.goal, &spec.query)
                .map(|o| o.classes)
                .unwrap_or_default();
            for ext in ["svg", "png"] {
                let file = dir.join(format!("{name}.{ext}"));
                render::render(&planner, &classes, &file).unwrap_or_else(|e| panic!("{name}: {e}"));
                assert!(std::fs::metadata(&file).unwrap().len() > 1_000, "{name}");
                if ext == "png" {
                    image::open(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
                }
            }
        }
    }
}

#[test]
fn a_map_of_each_format_renders() {
    let dir = scratch("maps");
    for (file, start, goal) in [
        ("movingai/arena.map", vec![3.5, 3.5], vec![45.5, 40.5]),
        (
            "ros/turtlebot3_world.yaml",
            vec![-2.0, -0.5],
            vec![2.0, 0.5],
        ),
        (
            "warframe/Simple.3dmap",
            vec![10.5, 10.5, 10.5],
            vec![90.5, 120.5, 90.5],
        ),
    ] {
        let spec = map_scene(file, &start, &goal, 3);
        let (svg, png) = (dir.join("map.svg"), dir.join("map.png"));
        let (out, _) = draw_each(&spec, &[&svg, &png]);
        assert!(!out.classes.is_empty(), "{file}");
    }
    // The OctoMap scan with unknown space free (its skeleton is smaller than with it
    // blocked), drawn once.
    let text = serde_json::json!({
        "map": {"file": maps().join("octomap/geb079.bt"), "unknown": "free"},
        "start": [0.0, 0.0, 1.0], "goal": [25.0, 2.0, 1.0], "query": {"k": 1}
    })
    .to_string();
    let (out, _) = draw(&scene::parse(&text).unwrap(), &dir.join("geb079.png"));
    assert_eq!(out.classes.len(), 1);
}

/// The colour of the pixel nearest (x, y), if it is in the picture.
#[expect(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "rounded pixel coordinates, checked against the picture's size"
)]
fn pixel(img: &image::RgbImage, x: f64, y: f64) -> Option<[u8; 3]> {
    let (x, y) = (x.round(), y.round());
    (x >= 0.0 && y >= 0.0 && x < f64::from(img.width()) && y < f64::from(img.height()))
        .then(|| img.get_pixel(x as u32, y as u32).0)
}

/// Distance from pixel `p` to the polyline `line` (pixels).
fn distance(p: (f64, f64), line: &[(f64, f64)]) -> f64 {
    line.windows(2)
        .map(|w| {
            let ((ax, ay), (bx, by)) = (w[0], w[1]);
            let (dx, dy) = (bx - ax, by - ay);
            let len2 = dx * dx + dy * dy;
            let t = if len2 == 0.0 {
                0.0
            } else {
                (((p.0 - ax) * dx + (p.1 - ay) * dy) / len2).clamp(0.0, 1.0)
            };
            (p.0 - ax - t * dx).hypot(p.1 - ay - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn city_map_pixels_show_each_class_where_its_path_is() {
    let dir = scratch("city");
    let spec = map_scene(
        "movingai/Berlin_0_256.map",
        &[3.5, 3.5],
        &[250.5, 250.5],
        10,
    );
    let file = dir.join("city.png");
    let (out, picture) = draw(&spec, &file);
    assert_eq!(out.classes.len(), 10);
    let to_pixel = picture.top_view.expect("a 2-D scene has a top view");
    let img = image::open(&file).unwrap().to_rgb8();
    assert_eq!((img.width(), img.height()), picture.size);
    let lines: Vec<Vec<(f64, f64)>> = out
        .classes
        .iter()
        .map(|c| {
            c.path
                .iter()
                .map(|p| to_pixel.to_pixel(p[0], p[1]))
                .collect()
        })
        .collect();
    let colours: Vec<[u8; 3]> = (0..10)
        .map(|i| {
            let c = render::class_colour(i);
            [c.0, c.1, c.2]
        })
        .collect();
    // Classes are drawn side by side, class i (0-based) moved (i − 4.5)·OFFSET_PX pixels
    // across its direction (up to twice that at corners); a 2-pixel stroke adds 1 px.
    let tolerance = |i: usize| 2.0 * (i as f64 - 4.5).abs() * render::OFFSET_PX + 2.0;
    // Every pixel of class i's colour in the plot (left of the legend) lies on its path.
    let plot_width = picture.size.0 - 330;
    let mut seen = [0usize; 10];
    for (x, y, px) in img.enumerate_pixels() {
        if x >= plot_width {
            continue;
        }
        if let Some(i) = colours.iter().position(|c| *c == px.0) {
            let d = distance((f64::from(x), f64::from(y)), &lines[i]);
            assert!(
                d <= tolerance(i),
                "pixel ({x}, {y}) has class {}'s colour {d:.1} px from its path",
                i + 1
            );
            seen[i] += 1;
        }
    }
    assert!(
        seen.iter().all(|&n| n > 0),
        "a class is not drawn at all: {seen:?}"
    );
    // The map raster: away from the paths, an occupied cell's centre is drawn dark grey and a
    // free one white (or with a skeleton's cross, 60 grey, on it).
    let g = chi_plan::map::read(&maps().join("movingai/Berlin_0_256.map")).unwrap();
    let mut checked = 0;
    for y in (0..256).step_by(3) {
        for x in (0..256).step_by(3) {
            let (px, py) = to_pixel.to_pixel(x as f64 + 0.5, y as f64 + 0.5);
            if lines.iter().any(|l| distance((px, py), l) < 25.0) {
                continue;
            }
            let got = pixel(&img, px, py).unwrap();
            let want = match g.get(g.index(&[x, y])) {
                chi_plan::map::Cell::Occupied => [95, 95, 95],
                _ => [255, 255, 255],
            };
            assert!(
                got == want || got == [60, 60, 60],
                "cell ({x}, {y}) drawn {got:?}, expected {want:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 4000, "{checked}");
    // Every path point is covered by the colour of a class whose path passes there.
    for (i, line) in lines.iter().enumerate() {
        for &(x, y) in line {
            let r = tolerance(i).ceil();
            let mut covered = false;
            let mut dx = -r;
            while dx <= r && !covered {
                let mut dy = -r;
                while dy <= r && !covered {
                    covered = pixel(&img, x + dx, y + dy).is_some_and(|c| {
                        colours
                            .iter()
                            .position(|k| *k == c)
                            .is_some_and(|j| distance((x, y), &lines[j]) <= tolerance(j))
                    });
                    dy += 1.0;
                }
                dx += 1.0;
            }
            assert!(
                covered,
                "class {} at pixel ({x:.0}, {y:.0}) is not drawn",
                i + 1
            );
        }
    }
}
