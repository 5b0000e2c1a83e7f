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
//! Axes are in world units. Obstacles are drawn from the scene, not from the lattice.

use std::path::Path;

use obstacles::{ObstacleSet, Shape, Workspace};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::InputError;
use crate::planner::{ClassOut, obstacle_set};
use crate::scene::SceneSpec;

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
const FONT: &str = "sans-serif";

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
    /// Per obstacle, its wireframe in the base pose.
    wires: Vec<Vec<Vec<[f64; 3]>>>,
    /// Skeleton polylines (closed) or points, with the obstacle they belong to.
    skeletons: Vec<(usize, Vec<[f64; 3]>)>,
    /// Per class: (x, y, z, t) points.
    paths: Vec<Vec<[f64; 4]>>,
    labels: Vec<String>,
}

fn circle(c: [f64; 3], u: [f64; 3], v: [f64; 3], r: f64, n: usize) -> Vec<[f64; 3]> {
    (0..=n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let (s, co) = a.sin_cos();
            std::array::from_fn(|k| c[k] + r * (co * u[k] + s * v[k]))
        })
        .collect()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n == 0.0 { a } else { a.map(|x| x / n) }
}

/// Two unit vectors orthogonal to `a` and to each other.
fn frame(a: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = unit(a);
    let helper = if a[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = unit(cross(a, helper));
    (u, cross(a, u))
}

/// A box's edges (a rectangle in 2-D).
fn box_wire(
    center: [f64; 3],
    half_extents: [f64; 3],
    rotation: [f64; 3],
    sd: usize,
) -> Vec<Vec<[f64; 3]>> {
    let q = nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(rotation));
    let corner = |sx: f64, sy: f64, sz: f64| {
        let local = nalgebra::Vector3::new(
            sx * half_extents[0],
            sy * half_extents[1],
            if sd == 2 { 0.0 } else { sz * half_extents[2] },
        );
        let p = q * local;
        [center[0] + p.x, center[1] + p.y, center[2] + p.z]
    };
    let face = |sz: f64| {
        vec![
            corner(-1.0, -1.0, sz),
            corner(1.0, -1.0, sz),
            corner(1.0, 1.0, sz),
            corner(-1.0, 1.0, sz),
            corner(-1.0, -1.0, sz),
        ]
    };
    let mut out = vec![face(-1.0)];
    if sd == 3 {
        out.push(face(1.0));
        for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            out.push(vec![corner(sx, sy, -1.0), corner(sx, sy, 1.0)]);
        }
    }
    out
}

/// A wireframe of a shape: polylines on its surface.
fn wireframe(shape: &Shape, sd: usize) -> Vec<Vec<[f64; 3]>> {
    const X: [f64; 3] = [1.0, 0.0, 0.0];
    const Y: [f64; 3] = [0.0, 1.0, 0.0];
    const Z: [f64; 3] = [0.0, 0.0, 1.0];
    match shape {
        Shape::Ball { center, radius } => {
            if sd == 2 {
                vec![circle(*center, X, Y, *radius, 48)]
            } else {
                vec![
                    circle(*center, X, Y, *radius, 48),
                    circle(*center, X, Z, *radius, 48),
                    circle(*center, Y, Z, *radius, 48),
                ]
            }
        }
        Shape::Box {
            center,
            half_extents,
            rotation,
        } => box_wire(*center, *half_extents, *rotation, sd),
        Shape::Capsule { a, b, radius } => {
            let d: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
            let (u, v) = if sd == 2 {
                let n = unit([-d[1], d[0], 0.0]);
                (n, unit(d))
            } else {
                frame(d)
            };
            let mut out = vec![circle(*a, u, v, *radius, 32), circle(*b, u, v, *radius, 32)];
            for s in [-1.0, 1.0] {
                out.push(vec![
                    std::array::from_fn(|k| a[k] + s * radius * u[k]),
                    std::array::from_fn(|k| b[k] + s * radius * u[k]),
                ]);
            }
            out
        }
        Shape::Torus {
            center,
            axis,
            major,
            minor,
        } => {
            let (u, v) = frame(*axis);
            let mut out = vec![
                circle(*center, u, v, major + minor, 64),
                circle(*center, u, v, major - minor, 64),
            ];
            for s in [-1.0, 1.0] {
                let c: [f64; 3] = std::array::from_fn(|k| center[k] + s * minor * axis[k]);
                out.push(circle(c, u, v, *major, 64));
            }
            for i in 0..12 {
                let a = f64::from(i) / 12.0 * std::f64::consts::TAU;
                let (s, co) = a.sin_cos();
                let dir: [f64; 3] = std::array::from_fn(|k| co * u[k] + s * v[k]);
                let c: [f64; 3] = std::array::from_fn(|k| center[k] + major * dir[k]);
                out.push(circle(c, dir, *axis, *minor, 16));
            }
            out
        }
        Shape::Tube { radius, .. } => {
            let mut out = Vec::new();
            for (a, b) in shape.tube_segments() {
                let d: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
                let (u, v) = frame(d);
                out.push(circle(a, u, v, *radius, 16));
                for w in [u, v] {
                    for s in [-1.0, 1.0] {
                        out.push(vec![
                            std::array::from_fn(|k| a[k] + s * radius * w[k]),
                            std::array::from_fn(|k| b[k] + s * radius * w[k]),
                        ]);
                    }
                }
            }
            out
        }
        Shape::Mesh {
            vertices,
            triangles,
        } => mesh_wire(vertices, triangles),
        Shape::Convex { points } => obstacles::shape::hull_mesh(points)
            .map(|(v, t)| mesh_wire(&v, &t))
            .unwrap_or_default(),
        Shape::Voxels(m) => voxels_wire(m, sd),
    }
}

/// The boxes of a map's occupied voxels, up to a few thousand; beyond, the map's bounds.
fn voxels_wire(m: &obstacles::voxel_map::VoxelMap, sd: usize) -> Vec<Vec<[f64; 3]>> {
    let (o, s, d) = (m.origin(), m.voxel_size(), m.dims());
    let voxel_box = |lo: [f64; 3], size: [f64; 3]| {
        let c: [f64; 3] = std::array::from_fn(|k| lo[k] + size[k] / 2.0);
        box_wire(c, size.map(|x| x / 2.0), [0.0; 3], sd)
    };
    if m.occupied().len() > 4096 {
        return voxel_box(o, std::array::from_fn(|k| s * d[k] as f64));
    }
    m.occupied()
        .iter()
        .flat_map(|&i| {
            let c = [i % d[0], (i / d[0]) % d[1], i / (d[0] * d[1])];
            voxel_box(std::array::from_fn(|k| o[k] + c[k] as f64 * s), [s; 3])
        })
        .collect()
}

/// A mesh's edges, each once.
fn mesh_wire(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<Vec<[f64; 3]>> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            if seen.insert((a, b)) {
                out.push(vec![vertices[a as usize], vertices[b as usize]]);
            }
        }
    }
    out
}

impl Scene {
    fn new(spec: &SceneSpec, classes: &[ClassOut]) -> Result<Self, InputError> {
        let set = obstacle_set(spec)?;
        let sd = spec.workspace.min.len();
        let at =
            |v: &[f64]| -> [f64; 3] { std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0)) };
        let ws = Workspace {
            min: at(&spec.workspace.min),
            max: at(&spec.workspace.max),
        };
        let h = (0..sd)
            .map(|k| (ws.max[k] - ws.min[k]) / spec.grid.cells.get(k).copied().unwrap_or(1) as f64)
            .fold(f64::INFINITY, f64::min);
        let skeletons: Vec<(usize, Vec<[f64; 3]>)> = if sd == 2 {
            set.skeletons_2d(&ws, h)
                .map_err(|e| InputError::new("obstacles", e))?
                .into_iter()
                .map(|(i, s)| {
                    let p = s.simplices()[0].vertices()[0];
                    (i, vec![[p[0], p[1], 0.0]])
                })
                .collect()
        } else {
            set.skeletons_3d(&ws, h)
                .map_err(|e| InputError::new("obstacles", e))?
                .into_iter()
                .map(|(i, s)| {
                    let mut pts: Vec<[f64; 3]> = s
                        .simplices()
                        .iter()
                        .map(|e| {
                            let v = e.vertices()[0];
                            [v[0], v[1], v[2]]
                        })
                        .collect();
                    pts.push(pts[0]);
                    (i, pts)
                })
                .collect()
        };
        let time = spec
            .time
            .map(|t| (0.0, (t.steps.saturating_sub(1)) as f64 * t.dt));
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
                let key: Vec<String> = c.class.iter().map(ToString::to_string).collect();
                format!("#{}  cost {:.2}  class [{}]", i + 1, c.cost, key.join(", "))
            })
            .collect();
        let wires = set
            .obstacles()
            .iter()
            .map(|o| wireframe(o.shape(), sd))
            .collect();
        Ok(Self {
            sd,
            time,
            ws,
            set,
            wires,
            skeletons,
            paths,
            labels,
        })
    }

    fn posed(&self, obstacle: usize, p: [f64; 3], t: f64) -> [f64; 3] {
        self.set.motion(obstacle).apply(p, t)
    }
}

/// A view: a projection of world points to the plane.
#[derive(Clone, Copy)]
enum View {
    /// Cabinet-style oblique: x right, z up, y receding at 30°, halved.
    Oblique,
    /// Two world axes.
    Axes(usize, usize),
}

impl View {
    fn project(self, p: [f64; 3]) -> (f64, f64) {
        match self {
            View::Oblique => {
                let (s, c) = (std::f64::consts::PI / 6.0).sin_cos();
                (p[0] + 0.5 * c * p[1], p[2] + 0.5 * s * p[1])
            }
            View::Axes(a, b) => (p[a], p[b]),
        }
    }

    fn name(self) -> String {
        match self {
            View::Oblique => "oblique view".into(),
            View::Axes(a, b) => format!("{}–{} view", AXIS[a], AXIS[b]),
        }
    }
}

const AXIS: [&str; 3] = ["x", "y", "z"];

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The workspace box's edges (3-D) or rectangle (2-D).
fn workspace_edges(ws: &Workspace, sd: usize) -> Vec<Vec<[f64; 3]>> {
    let (lo, hi) = (ws.min, ws.max);
    let c = |i: usize| -> [f64; 3] {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    let mut out = Vec::new();
    let corners = if sd == 2 { 4 } else { 8 };
    for i in 0..corners {
        for bit in [1, 2, 4] {
            if i & bit == 0 && i | bit < corners {
                out.push(vec![c(i), c(i | bit)]);
            }
        }
    }
    out
}

/// One panel: obstacles (posed at `t`), skeletons, paths (up to time `t` as trails with a dot
/// at their position then, or whole when `t` is `None`).
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    view: View,
    t: Option<f64>,
    caption: &str,
) -> DrawResult<DB> {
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
    let tt = t.unwrap_or(0.0);
    for (i, wires) in scene.wires.iter().enumerate() {
        for wire in wires {
            let posed: Vec<[f64; 3]> = wire.iter().map(|p| scene.posed(i, *p, tt)).collect();
            chart.draw_series(LineSeries::new(line(&posed), OBSTACLE.stroke_width(1)))?;
        }
    }
    for (i, sk) in &scene.skeletons {
        let posed: Vec<[f64; 3]> = sk.iter().map(|p| scene.posed(*i, *p, tt)).collect();
        if posed.len() == 1 {
            let (x, y) = view.project(posed[0]);
            chart.draw_series(std::iter::once(Cross::new(
                (x, y),
                5,
                SKELETON.stroke_width(2),
            )))?;
        } else {
            chart.draw_series(DashedLineSeries::new(
                line(&posed),
                6,
                4,
                SKELETON.stroke_width(2),
            ))?;
        }
    }
    for (ci, path) in scene.paths.iter().enumerate() {
        let colour = class_colour(ci);
        let shown: Vec<[f64; 3]> = path
            .iter()
            .filter(|p| t.is_none_or(|t| p[3] <= t + 1e-9))
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        chart.draw_series(LineSeries::new(line(&shown), colour.stroke_width(3)))?;
        if let (Some(_), Some(last)) = (t, shown.last()) {
            chart.draw_series(std::iter::once(Circle::new(
                view.project(*last),
                5,
                colour.filled(),
            )))?;
        }
    }
    Ok(())
}

/// An x–t (axis = 0) or y–t (axis = 1) view of the paths, with each obstacle's centre track.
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
    area.draw(&Text::new("skeleton (singularity)", (48, y + 22), style))?;
    Ok(())
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, scene: &Scene) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (main, side) = root.split_horizontally(w.saturating_sub(300));
    legend(&side.margin(20, 10, 10, 10), scene)?;
    match (scene.sd, scene.time) {
        (2, None) => panel(&main, scene, View::Axes(0, 1), None, "top view (x–y)"),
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
            Ok(())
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
            time_panel(&halves[1], scene, 1)
        }
    }
}

/// Renders the classes of a plan on its scene to `file`: SVG if it ends in `.svg`, PNG if
/// `.png`.
///
/// # Errors
/// An [`InputError`] for another extension, a scene that cannot be drawn, or a failed write.
pub fn render(spec: &SceneSpec, classes: &[ClassOut], file: &Path) -> Result<(), InputError> {
    let scene = Scene::new(spec, classes)?;
    let size = if scene.time.is_some() {
        (1800, 1150)
    } else if scene.sd == 2 {
        (1250, 900)
    } else {
        (1700, 1200)
    };
    let fail = |e: &dyn std::fmt::Display| InputError::new(file.display().to_string(), e);
    match file.extension().and_then(|e| e.to_str()) {
        Some("svg") => {
            let root = SVGBackend::new(file, size).into_drawing_area();
            draw(&root, &scene).map_err(|e| fail(&e))?;
            root.present().map_err(|e| fail(&e))
        }
        Some("png") => {
            let root = BitMapBackend::new(file, size).into_drawing_area();
            draw(&root, &scene).map_err(|e| fail(&e))?;
            root.present().map_err(|e| fail(&e))
        }
        _ => Err(InputError::new(
            file.display().to_string(),
            "pictures are .svg or .png",
        )),
    }
}
