//! Two real maps nobody here made (MovingAI's Dragon Age: Origins set, `tests/data/movingai`),
//! against facts read off the maps by independent code: the number of holes (blocked
//! components that do not touch the edge, by a flood fill here), one class on a map with no
//! hole, and k = 1 costs equal to `pathfinding`'s Dijkstra on the same moves (8-connected,
//! no corner cutting, costs 1 and √2).

use std::path::{Path, PathBuf};

use chi_plan::scene;
use chi_plan::session::AnyPlanner;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/movingai")
        .join(name)
}

/// A MovingAI map's rows, read here (not by the importer): `true` where a cell is blocked.
struct Grid {
    w: i64,
    h: i64,
    blocked: Vec<bool>,
}

impl Grid {
    fn read(name: &str) -> Self {
        let text = std::fs::read_to_string(data(name)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let field = |i: usize| lines[i].split_whitespace().nth(1).unwrap().parse().unwrap();
        let (h, w): (usize, usize) = (field(1), field(2));
        let blocked: Vec<bool> = lines[4..4 + h]
            .iter()
            .flat_map(|row| row.bytes().map(|c| !matches!(c, b'.' | b'G' | b'S')))
            .collect();
        assert_eq!(blocked.len(), w * h);
        let (w, h) = (i64::try_from(w).unwrap(), i64::try_from(h).unwrap());
        Self { w, h, blocked }
    }

    /// The index of cell (x, y), if it is on the map.
    fn index(&self, x: i64, y: i64) -> Option<usize> {
        ((0..self.w).contains(&x) && (0..self.h).contains(&y))
            .then(|| usize::try_from(y * self.w + x).unwrap())
    }

    /// The cell of index i.
    fn cell(&self, i: usize) -> (i64, i64) {
        let i = i64::try_from(i).unwrap();
        (i % self.w, i / self.w)
    }

    fn free(&self, x: i64, y: i64) -> bool {
        self.index(x, y).is_some_and(|i| !self.blocked[i])
    }

    /// Blocked 8-connected components that touch no edge of the map.
    fn holes(&self) -> usize {
        let dims = (
            usize::try_from(self.w).unwrap(),
            usize::try_from(self.h).unwrap(),
        );
        crate::common::blocked_components(dims, &self.blocked)
            .iter()
            .filter(|c| !c.on_edge)
            .count()
    }

    /// The shortest cost from `s` to `g` by `pathfinding::dijkstra`, in nanometres of a
    /// unit cell (the library wants an `Ord` cost): each move is rounded by at most 0.5e-9,
    /// far inside the 1e-9 relative the tests allow.
    fn dijkstra(&self, s: (i64, i64), g: (i64, i64)) -> Option<f64> {
        const UNIT: f64 = 1e9;
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "√2·1e9"
        )]
        let diagonal_cost = (std::f64::consts::SQRT_2 * UNIT).round() as u64;
        let successors = |&(x, y): &(i64, i64)| {
            let mut out = Vec::new();
            for (dx, dy) in (-1..=1).flat_map(|dx| (-1..=1).map(move |dy| (dx, dy))) {
                let diagonal = dx != 0 && dy != 0;
                if (dx, dy) == (0, 0)
                    || !self.free(x + dx, y + dy)
                    || (diagonal && !(self.free(x + dx, y) && self.free(x, y + dy)))
                {
                    continue;
                }
                out.push((
                    (x + dx, y + dy),
                    if diagonal {
                        diagonal_cost
                    } else {
                        1_000_000_000
                    },
                ));
            }
            out
        };
        let (_, c) = pathfinding::prelude::dijkstra(&s, successors, |&n| n == g)?;
        Some(c as f64 / UNIT)
    }

    /// Free cells, every `step`-th in row order.
    fn free_cells(&self, step: usize) -> Vec<(i64, i64)> {
        (0..self.blocked.len())
            .filter(|&i| !self.blocked[i])
            .step_by(step)
            .map(|i| self.cell(i))
            .collect()
    }
}

/// A planner on map `name` (one lattice cell per map cell) for k classes, its query, and the
/// map's hole count as `map-info` reports it.
fn planner(name: &str, k: usize) -> (AnyPlanner, scene::QuerySpec, usize) {
    let file = data(name);
    let text = format!(
        r#"{{"map": {{"file": {:?}}}, "start": [1.5, 1.5], "goal": [1.5, 1.5], "query": {{"k": {k}}}}}"#,
        file.display().to_string()
    );
    let spec = scene::parse(&text).unwrap();
    let holes = chi_cli::map_command::info(&file).unwrap().holes.unwrap();
    (AnyPlanner::new(&spec).unwrap(), spec.query, holes)
}

fn centre((x, y): (i64, i64)) -> Vec<f64> {
    vec![x as f64 + 0.5, y as f64 + 0.5]
}

/// k = 1 from each cell of `starts` to each of `goals` against Dijkstra; returns the pairs.
fn check_costs(name: &str, starts: &[(i64, i64)], goals: &[(i64, i64)]) -> usize {
    let grid = Grid::read(name);
    let (mut planner, query, _) = planner(name, 1);
    let mut pairs = 0;
    for &s in starts {
        for &g in goals {
            let out = planner.plan(&centre(s), &centre(g), &query).unwrap();
            let got = out.classes.first().map(|c| c.cost);
            let want = grid.dijkstra(s, g);
            match (got, want) {
                (Some(a), Some(b)) => assert!(
                    (a - b).abs() <= 1e-9 * b.max(1.0),
                    "{name} {s:?} → {g:?}: k = 1 costs {a}, Dijkstra {b}"
                ),
                (None, None) => {}
                _ => panic!("{name} {s:?} → {g:?}: planner {got:?}, Dijkstra {want:?}"),
            }
            pairs += 1;
        }
    }
    pairs
}

#[test]
fn a_map_without_holes_has_one_class_between_any_two_cells() {
    // isound1: three rooms joined by two doorways, no blocked component inside the map.
    let name = "isound1.map";
    let grid = Grid::read(name);
    let (mut planner, query, holes) = planner(name, 10);
    assert_eq!((grid.holes(), holes), (0, 0));
    let cells = grid.free_cells(97);
    assert!(cells.len() > 25);
    for (&s, &g) in cells.iter().zip(cells.iter().rev()) {
        let out = planner.plan(&centre(s), &centre(g), &query).unwrap();
        assert_eq!(
            out.classes.len(),
            1,
            "{s:?} → {g:?}: {} classes",
            out.classes.len()
        );
        assert_eq!(out.stats.stop.to_string(), "exhausted", "{s:?} → {g:?}");
    }
    assert!(check_costs(name, &cells[..6], &cells[6..]) > 100);
}

#[test]
fn free_cells_on_the_map_edge_plan_like_any_other() {
    // hrt002d: rows 28 and 29 are free in column 0, on the map's edge; two holes.
    let name = "hrt002d.map";
    let grid = Grid::read(name);
    let (_, _, holes) = planner(name, 1);
    assert_eq!((grid.holes(), holes), (2, 2));
    assert!(grid.free(0, 28) && grid.free(0, 29));
    let goals = grid.free_cells(23);
    assert!(check_costs(name, &[(0, 28), (0, 29), (17, 28)], &goals) > 90);
}
