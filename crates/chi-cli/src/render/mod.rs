//! Pictures of a plan (plotters; SVG or PNG by the file extension).
//!
//! * 3-D scenes: an oblique projection and the three axis-aligned views (top x–y, front x–z,
//!   side y–z), obstacles as wireframes, their skeletons dashed, each class's path in its own
//!   colour, and a legend with rank, cost and class key.
//! * 2-D scenes: the top view.
//! * Space-time scenes: a filmstrip of six time slices (obstacles posed at that time, each
//!   path's position as a dot with its trail so far) and the x–t and y–t views, where classes
//!   that pass an obstacle at different times separate.
//!
//! Axes are in world units. Obstacles are drawn from the planner's lowered scene as wireframes; the
//! skeletons and the map are the planner's own ([`chi_plan::layers::Layers`]): the singularities its keys
//! count, whichever skeletoniser made them, and the map it read as a raster (2-D: the
//! occupancy image with unknown cells shaded; 3-D: the occupied voxels projected along each
//! axis view, darker where more lie behind).

use std::path::Path;

use obstacles::{ObstacleSet, Workspace};
use plotters::coord::Shift;
use plotters::prelude::*;

use chi_plan::InputError;
use chi_plan::output::ClassOut;
use chi_plan::session::AnyPlanner;

mod geometry;
mod raster;
mod wire;

use geometry::{AXIS, View, chain, clip, inside, offset_polyline, pieces, workspace_edges};

/// Ten colours that stay distinguishable (Tableau 10), cycled past ten classes.
const PALETTE: [RGBColor; 10] = [
    RGBColor(78, 121, 167),
    RGBColor(242, 142, 43),
    RGBColor(225, 87, 89),
    RGBColor(118, 183, 178),
    RGBColor(89, 161, 79),
    RGBColor(237, 201, 72),
    RGBColor(176, 122, 161),
    RGBColor(255, 157, 167),
    RGBColor(156, 117, 95),
    RGBColor(186, 176, 172),
];
const OBSTACLE: RGBColor = RGBColor(150, 150, 150);
const SKELETON: RGBColor = RGBColor(60, 60, 60);
/// Skeletons of scenes with more than [`MANY_SKELETONS`] components.
const SKELETON_FAINT: RGBColor = RGBColor(150, 150, 175);
const MANY_SKELETONS: usize = 50;
const FONT: &str = "sans-serif";
/// A path's stroke, in pixels.
const PATH_WIDTH: u32 = 2;
/// How far apart (pixels) classes are drawn side by side in whole-path views: class i of n
/// is moved (i − (n − 1)/2)·`OFFSET_PX` across its direction, so classes sharing a corridor
/// stay visible.
pub const OFFSET_PX: f64 = 2.0;
/// The legend's column, in pixels.
const LEGEND_WIDTH: u32 = 330;

/// The colour of class `i` (0-based rank).
#[must_use]
pub fn class_colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Everything a picture needs, in world coordinates (3-D points; z = 0 in 2-D).
struct Scene {
    sd: usize,
    time: Option<(f64, f64)>,
    ws: Workspace,
    set: ObstacleSet,
    /// Per obstacle, its wireframe in the base pose (none for the map: it is a raster).
    wires: Vec<Vec<Vec<[f64; 3]>>>,
    /// The planner's singularity components: per component, its simplices' vertices
    /// (x, y, z, t).
    skeletons: Vec<Vec<Vec<[f64; 4]>>>,
    /// The map and whether its unknown cells are blocked.
    map: Option<(std::sync::Arc<chi_plan::map::OccupancyGrid>, bool)>,
    /// Per class: (x, y, z, t) points.
    paths: Vec<Vec<[f64; 4]>>,
    labels: Vec<String>,
}

impl Scene {
    fn new(planner: &AnyPlanner, classes: &[ClassOut]) -> Self {
        let (scene, layers) = (planner.scene(), planner.layers());
        let sd = scene.space_dim;
        let at =
            |v: &[f64]| -> [f64; 3] { std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0)) };
        let time = scene.time.map(|t| (t.span.first, t.span.last));
        let paths = classes
            .iter()
            .map(|c| {
                c.path
                    .iter()
                    .map(|p| {
                        let sp = at(&p[..sd.min(p.len())]);
                        let t = if time.is_some() {
                            p.get(sd).copied().unwrap_or(0.0)
                        } else {
                            0.0
                        };
                        [sp[0], sp[1], sp[2], t]
                    })
                    .collect()
            })
            .collect();
        let labels = classes
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let key = chi_plan::output::compact_key(&c.class, 3);
                format!("#{}  cost {:.2}  class {key}", i + 1, c.cost)
            })
            .collect();
        let set = scene.obstacles.clone();
        let wires = set
            .obstacles()
            .iter()
            .enumerate()
            .map(|(i, o)| {
                if Some(i) == layers.map_obstacle {
                    Vec::new()
                } else {
                    wire::wireframe(o.shape(), sd)
                }
            })
            .collect();
        Self {
            sd,
            time,
            ws: scene.workspace,
            set,
            wires,
            skeletons: layers
                .skeletons
                .iter()
                .map(|k| k.simplices.clone())
                .collect(),
            map: layers.map.clone(),
            paths,
            labels,
        }
    }

    fn posed(&self, obstacle: usize, p: [f64; 3], t: f64) -> [f64; 3] {
        self.set.motion(obstacle).apply(p, t)
    }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// How a panel's plane coordinates map to the picture's pixels: linear per axis, through
/// two corners of the panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelMap {
    world: [(f64, f64); 2],
    pixel: [(i32, i32); 2],
}

impl PixelMap {
    /// The pixel (column, row from the top) of plane point (x, y).
    #[must_use]
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        let [(wx0, wy0), (wx1, wy1)] = self.world;
        let [(px0, py0), (px1, py1)] = self.pixel;
        (
            f64::from(px0) + (x - wx0) / (wx1 - wx0) * f64::from(px1 - px0),
            f64::from(py0) + (y - wy0) / (wy1 - wy0) * f64::from(py1 - py0),
        )
    }
}

/// One panel: the map, obstacles (posed at `t`), skeletons, paths (up to time `t` as trails
/// with a dot at their position then, or whole when `t` is `None`). Returns where its plane
/// lies in the picture.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    view: View,
    t: Option<f64>,
    caption: &str,
) -> Result<PixelMap, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut box_pts = Vec::new();
    for e in workspace_edges(&scene.ws, scene.sd) {
        box_pts.extend(e.into_iter().map(|p| view.project(p)));
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in &box_pts {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    // Equal scales on both axes: pad the shorter range to the panel's aspect.
    let (w, h) = area.dim_in_pixel();
    let (pw, ph) = (
        f64::from(w.saturating_sub(64)).max(1.0),
        f64::from(h.saturating_sub(76)).max(1.0),
    );
    let (sx, sy) = ((x1 - x0) / pw, (y1 - y0) / ph);
    let s = sx.max(sy) * 1.04;
    let (cx, cy) = (f64::midpoint(x0, x1), f64::midpoint(y0, y1));
    let (x0, x1, y0, y1) = (
        cx - s * pw / 2.0,
        cx + s * pw / 2.0,
        cy - s * ph / 2.0,
        cy + s * ph / 2.0,
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 16))
        .margin(6)
        .x_label_area_size(40)
        .y_label_area_size(52)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_labels(6)
        .y_labels(6)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16));
    if let View::Axes(a, b) = view {
        mesh.x_desc(AXIS[a]).y_desc(AXIS[b]);
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw()?;
    let line =
        |pts: &[[f64; 3]]| -> Vec<(f64, f64)> { pts.iter().map(|p| view.project(*p)).collect() };
    for e in workspace_edges(&scene.ws, scene.sd) {
        chart.draw_series(LineSeries::new(line(&e), RGBColor(210, 210, 210)))?;
    }
    if let (Some((g, unknown_blocked)), View::Axes(a, b)) = (&scene.map, view) {
        let rects = if scene.sd == 2 {
            raster::image_2d(g, *unknown_blocked)
        } else {
            raster::projection_3d(g, a, b)
        };
        chart.draw_series(rects.iter().map(|r| {
            Rectangle::new([(r.lo[0], r.lo[1]), (r.hi[0], r.hi[1])], r.colour.filled())
        }))?;
    }
    let tt = t.unwrap_or(0.0);
    for (i, wires) in scene.wires.iter().enumerate() {
        for wire in wires {
            let posed: Vec<[f64; 3]> = wire.iter().map(|p| scene.posed(i, *p, tt)).collect();
            chart.draw_series(LineSeries::new(line(&posed), OBSTACLE.stroke_width(1)))?;
        }
    }
    draw_skeletons(&mut chart, scene, view, t)?;
    draw_paths(&mut chart, scene, view, t, s)?;
    // Two far-apart points, so the rounding of a pixel is a tiny part of the span.
    let (wa, wb) = ((x0, y0), (x1, y1));
    Ok(PixelMap {
        world: [wa, wb],
        pixel: [chart.backend_coord(&wa), chart.backend_coord(&wb)],
    })
}

/// A panel's chart: world coordinates of the view's plane.
type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The planner's skeletons in a panel: points as crosses, edges as dashed lines (space-time
/// scenes: their slice at `t`), clipped to the workspace.
fn draw_skeletons<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    scene: &Scene,
    view: View,
    t: Option<f64>,
) -> DrawResult<DB> {
    let line =
        |pts: &[[f64; 3]]| -> Vec<(f64, f64)> { pts.iter().map(|p| view.project(*p)).collect() };
    let (mut points, mut segments) = (Vec::new(), Vec::new());
    for simplex in scene.skeletons.iter().flatten() {
        let piece = pieces(simplex, t.filter(|_| scene.time.is_some()));
        match piece.len() {
            0 => {}
            1 => points.push(piece[0]),
            _ => segments.extend(
                piece
                    .windows(2)
                    .filter_map(|w| clip(w[0], w[1], &scene.ws, scene.sd)),
            ),
        }
    }
    points.retain(|p| inside(*p, &scene.ws, scene.sd));
    // Many components (a scanned map's loops) are drawn fainter, so the paths stay readable.
    let (colour, width) = if scene.skeletons.len() > MANY_SKELETONS {
        (SKELETON_FAINT, 1)
    } else {
        (SKELETON, 2)
    };
    chart.draw_series(
        points
            .iter()
            .map(|p| Cross::new(view.project(*p), 5, colour.stroke_width(width))),
    )?;
    for polyline in chain(segments) {
        chart.draw_series(DashedLineSeries::new(
            line(&polyline),
            6,
            4,
            colour.stroke_width(width),
        ))?;
    }
    Ok(())
}

/// Each class's path in a panel (up to `t` with a dot at its end, or whole, side by side),
/// then the start and goal. `s` is the panel's world units per pixel.
fn draw_paths<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    scene: &Scene,
    view: View,
    t: Option<f64>,
    s: f64,
) -> DrawResult<DB> {
    let line =
        |pts: &[[f64; 3]]| -> Vec<(f64, f64)> { pts.iter().map(|p| view.project(*p)).collect() };
    for (ci, path) in scene.paths.iter().enumerate() {
        let colour = class_colour(ci);
        let shown: Vec<[f64; 3]> = path
            .iter()
            .filter(|p| t.is_none_or(|t| p[3] <= t + 1e-9))
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        // Classes that share a corridor would hide each other: in whole-path views each is
        // drawn beside the others, offset across its direction like lines on a transit map.
        let offset = if t.is_none() {
            (ci as f64 - (scene.paths.len() - 1) as f64 / 2.0) * OFFSET_PX * s
        } else {
            0.0
        };
        chart.draw_series(LineSeries::new(
            offset_polyline(&line(&shown), offset),
            colour.stroke_width(PATH_WIDTH),
        ))?;
        if let (Some(_), Some(last)) = (t, shown.last()) {
            chart.draw_series(std::iter::once(Circle::new(
                view.project(*last),
                5,
                colour.filled(),
            )))?;
        }
    }
    // The start and goal (every path's ends), in black: a ring and a square.
    if let (None, Some(path)) = (t, scene.paths.first())
        && let (Some(a), Some(b)) = (path.first(), path.last())
    {
        let (a, b) = (
            view.project([a[0], a[1], a[2]]),
            view.project([b[0], b[1], b[2]]),
        );
        chart.draw_series(std::iter::once(Circle::new(a, 6, BLACK.stroke_width(2))))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at(b) + Rectangle::new([(-5, -5), (5, 5)], BLACK.stroke_width(2)),
        ))?;
    }
    Ok(())
}

/// An x–t (axis = 0) or y–t (axis = 1) view of the paths, with each obstacle's extent over
/// time as a band and the planner's space-time skeletons.
fn time_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    axis: usize,
) -> DrawResult<DB> {
    let (t0, t1) = scene.time.unwrap_or((0.0, 1.0));
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{}–t view", AXIS[axis]), (FONT, 16))
        .margin(6)
        .x_label_area_size(40)
        .y_label_area_size(52)
        .build_cartesian_2d(t0..t1, scene.ws.min[axis]..scene.ws.max[axis])?;
    chart
        .configure_mesh()
        .disable_mesh()
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .x_desc("t")
        .y_desc(AXIS[axis])
        .draw()?;
    // Each obstacle's extent along the axis over time, as a band of its wireframe's range.
    let steps = 80;
    for (i, wires) in scene.wires.iter().enumerate() {
        let band: Vec<(f64, f64, f64)> = (0..=steps)
            .map(|j| {
                let t = t0 + (t1 - t0) * f64::from(j) / f64::from(steps);
                let (lo, hi) = wires
                    .iter()
                    .flatten()
                    .fold((f64::MAX, f64::MIN), |(lo, hi), p| {
                        let q = scene.posed(i, *p, t)[axis];
                        (lo.min(q), hi.max(q))
                    });
                (t, lo, hi)
            })
            .collect();
        chart.draw_series(band.windows(2).map(|w| {
            Polygon::new(
                vec![
                    (w[0].0, w[0].1),
                    (w[1].0, w[1].1),
                    (w[1].0, w[1].2),
                    (w[0].0, w[0].2),
                ],
                RGBColor(225, 225, 225).filled(),
            )
        }))?;
    }
    // The planner's space-time skeletons seen along the other axes: their edges in (t, axis).
    let mut edges = Vec::new();
    for simplex in scene.skeletons.iter().flatten() {
        for i in 0..simplex.len() {
            for j in i + 1..simplex.len() {
                edges.push(vec![simplex[i], simplex[j]]);
            }
        }
    }
    // Clipped to the panel's (t, axis) box: skeletons touching the boundary close outside.
    let plane = Workspace {
        min: [t0, scene.ws.min[axis], 0.0],
        max: [t1, scene.ws.max[axis], 0.0],
    };
    for e in edges {
        let (a, b) = ([e[0][3], e[0][axis], 0.0], [e[1][3], e[1][axis], 0.0]);
        if let Some(seg) = clip(a, b, &plane, 2) {
            chart.draw_series(LineSeries::new(
                seg.iter().map(|p| (p[0], p[1])),
                SKELETON.stroke_width(1),
            ))?;
        }
    }
    for (ci, path) in scene.paths.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            path.iter().map(|p| (p[3], p[axis])),
            class_colour(ci).stroke_width(3),
        ))?;
    }
    Ok(())
}

fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, scene: &Scene) -> DrawResult<DB> {
    let style = (FONT, 15).into_font();
    area.draw(&Text::new("classes", (10, 14), (FONT, 17).into_font()))?;
    for (i, label) in scene.labels.iter().enumerate() {
        let y = 44 + i32::try_from(i).unwrap_or(0) * 22;
        area.draw(&PathElement::new(
            vec![(10, y + 7), (40, y + 7)],
            class_colour(i).stroke_width(4),
        ))?;
        area.draw(&Text::new(label.clone(), (48, y), style.clone()))?;
    }
    let y = 44 + i32::try_from(scene.labels.len()).unwrap_or(0) * 22 + 16;
    area.draw(&PathElement::new(
        vec![(10, y + 7), (40, y + 7)],
        OBSTACLE.stroke_width(1),
    ))?;
    area.draw(&Text::new("obstacle", (48, y), style.clone()))?;
    area.draw(&PathElement::new(
        vec![(10, y + 29), (40, y + 29)],
        SKELETON.stroke_width(2),
    ))?;
    area.draw(&Text::new(
        "skeleton (singularity)",
        (48, y + 22),
        style.clone(),
    ))?;
    if let Some((g, unknown_blocked)) = &scene.map {
        let swatch =
            |y: i32, colour: RGBColor| Rectangle::new([(10, y + 1), (40, y + 14)], colour.filled());
        area.draw(&swatch(y + 44, raster::OCCUPIED))?;
        let text = if scene.sd == 2 {
            "map: occupied"
        } else {
            "map: occupied (darker: deeper)"
        };
        area.draw(&Text::new(text, (48, y + 44), style.clone()))?;
        if scene.sd == 2 && g.counts()[2] > 0 {
            let (colour, text) = if *unknown_blocked {
                (raster::UNKNOWN_BLOCKED, "map: unknown (blocked)")
            } else {
                (raster::UNKNOWN_FREE, "map: unknown (free)")
            };
            area.draw(&swatch(y + 66, colour))?;
            area.draw(&Text::new(text, (48, y + 66), style))?;
        }
    }
    Ok(())
}

/// Draws the whole picture; returns the top view's pixel map for 2-D static scenes.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
) -> Result<Option<PixelMap>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (main, side) = root.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    legend(&side.margin(20, 10, 10, 10), scene)?;
    match (scene.sd, scene.time) {
        (2, None) => panel(&main, scene, View::Axes(0, 1), None, "top view (x–y)").map(Some),
        (_, None) => {
            let cells = main.split_evenly((2, 2));
            panel(&cells[0], scene, View::Oblique, None, &View::Oblique.name())?;
            for (cell, (a, b)) in cells[1..].iter().zip([(0, 1), (0, 2), (1, 2)]) {
                panel(
                    cell,
                    scene,
                    View::Axes(a, b),
                    None,
                    &View::Axes(a, b).name(),
                )?;
            }
            Ok(None)
        }
        (sd, Some((t0, t1))) => {
            let (_, h) = main.dim_in_pixel();
            let (strip, bottom) = main.split_vertically(h * 2 / 3);
            let slices = strip.split_evenly((2, 3));
            let view = if sd == 2 {
                View::Axes(0, 1)
            } else {
                View::Oblique
            };
            for (j, cell) in slices.iter().enumerate() {
                let t = t0 + (t1 - t0) * j as f64 / (slices.len() - 1) as f64;
                panel(cell, scene, view, Some(t), &format!("t = {t:.1}"))?;
            }
            let halves = bottom.split_evenly((1, 2));
            time_panel(&halves[0], scene, 0)?;
            time_panel(&halves[1], scene, 1)?;
            Ok(None)
        }
    }
}

/// What [`render`] drew.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Picture {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// 2-D static scenes: where world (x, y) lies in the picture.
    pub top_view: Option<PixelMap>,
}

/// Renders the classes of a plan on the planner's scene to `file`: SVG if it ends in `.svg`,
/// PNG if `.png`. What is drawn is the planner's: its obstacles, skeletons and map
/// ([`AnyPlanner::layers`]). The picture is drawn to a temporary file beside `file` and
/// renamed over it only when complete.
///
/// # Errors
/// An [`InputError`] for another extension, a scene that cannot be drawn, or a failed write.
pub fn render(
    planner: &AnyPlanner,
    classes: &[ClassOut],
    file: &Path,
) -> Result<Picture, InputError> {
    let scene = Scene::new(planner, classes);
    let size = if scene.time.is_some() {
        (1800, 1150)
    } else if scene.sd == 2 {
        (1250, 900)
    } else {
        (1700, 1200)
    };
    let fail = |e: &dyn std::fmt::Display| InputError::new(file.display().to_string(), e);
    let ext = file.extension().and_then(|e| e.to_str());
    if !matches!(ext, Some("svg" | "png")) {
        return Err(InputError::new(
            file.display().to_string(),
            "pictures are .svg or .png",
        ));
    }
    let name = file
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let partial = file.with_file_name(format!(".{name}.partial.{}", ext.unwrap_or_default()));
    let drawn = if ext == Some("svg") {
        let root = SVGBackend::new(&partial, size).into_drawing_area();
        draw(&root, &scene)
            .map_err(|e| fail(&e))
            .and_then(|m| root.present().map(|()| m).map_err(|e| fail(&e)))
    } else {
        let root = BitMapBackend::new(&partial, size).into_drawing_area();
        draw(&root, &scene)
            .map_err(|e| fail(&e))
            .and_then(|m| root.present().map(|()| m).map_err(|e| fail(&e)))
    };
    match drawn {
        Ok(top_view) => {
            std::fs::rename(&partial, file).map_err(|e| fail(&e))?;
            Ok(Picture { size, top_view })
        }
        Err(e) => {
            let _ = std::fs::remove_file(&partial);
            Err(e)
        }
    }
}
