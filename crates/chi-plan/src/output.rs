//! What a plan returns: [`PlanOut`] (its classes and statistics, the JSON output), the stop
//! reason in words, and the formats besides JSON: a summary table, CSV of the paths, and poses
//! with time stamps (the shape of a ROS `nav_msgs/Path`).

use std::fmt::Write;

use serde::Serialize;

use chi_graph::prelude::{Query, StopReason};

/// One returned class, as written to the output.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct ClassOut {
    /// Path cost: the sum of its moves' lattice weights (the length of the smoothed path
    /// when `query.smooth` is on).
    pub cost: f64,
    /// χ per component.
    pub chi: Vec<f64>,
    /// Integer class key.
    pub class: Vec<i64>,
    /// Cell centres from start to goal (the smoothed path's points when smoothed).
    pub path: Vec<Vec<f64>>,
    /// Smoothed classes only: the cost of the lattice path the search found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice_cost: Option<f64>,
    /// Smoothed classes only: the class's place (from 0) in the search's order, by lattice
    /// cost; smoothed classes are sorted by their smoothed `cost`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice_rank: Option<usize>,
}

/// Search statistics, as written to the output.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StatsOut {
    /// Why the search stopped: `found_k`, `exhausted`, `max_cost`, `max_expansions`,
    /// `memory_cap`, `time_limit`.
    pub stop: &'static str,
    /// The same in words.
    pub reason: String,
    /// States expanded.
    pub expansions: usize,
    /// States stored.
    pub states: usize,
    /// Approximate bytes held by the search and the returned classes.
    pub bytes: usize,
    /// The part of `bytes` the class keys take (see `key_bytes` of the search's stats).
    pub key_bytes: usize,
    /// The part of `bytes` the returned classes take: their paths, χ and keys.
    pub class_bytes: usize,
    /// Bytes the edge memo gained during the search (deltas of edges met for the first
    /// time, kept for later queries).
    pub memo_bytes: usize,
    /// Bytes the heuristic holds: its table, or what the lazy backward search has stored
    /// (kept for later queries to the same goal). `max_bytes` caps
    /// `bytes + memo_bytes + heuristic_bytes`.
    pub heuristic_bytes: usize,
    /// Distinct class keys seen.
    pub keys: usize,
    /// Edges skipped because they touch a singularity.
    pub blocked_edges: usize,
    /// Free cells (graph vertices) and edges of the lattice.
    pub vertices: usize,
    /// Edges of the lattice.
    pub edges: usize,
    /// The obstacle each χ component belongs to.
    pub components: Vec<usize>,
    /// Components left out of the keys by `skeleton.min_size` or `skeleton.ignore` (absent
    /// when none were).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dropped: Vec<crate::holes::DroppedOut>,
}

/// The output of `chi-plan plan`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PlanOut {
    /// Classes in nondecreasing cost.
    pub classes: Vec<ClassOut>,
    /// Statistics.
    pub stats: StatsOut,
}

/// The stop reason's name and a sentence for the output.
pub(crate) fn describe_stop(
    stop: Option<StopReason>,
    query: &Query,
    found: usize,
    components: usize,
) -> (&'static str, String) {
    // The planner runs every search to its end; one still running has given what was asked.
    let stop = stop.unwrap_or(StopReason::FoundK);
    let filtered = query.filters.is_active();
    let reason = match stop {
        StopReason::Exhausted if found == 0 && !filtered => {
            "the goal cannot be reached from the start: every state reachable from the start was expanded without meeting it (they lie in separate parts of the free space)".to_string()
        }
        StopReason::FoundK => "the requested number of classes was found".to_string(),
        StopReason::Exhausted if components == 0 && !filtered => {
            "there is one class, returned: no obstacle leaves a hole that class keys count (a hole in 2-D, a handle in 3-D), so every path is in it".to_string()
        }
        StopReason::Exhausted => {
            "no further classes exist that the filters admit (every reachable state was expanded, or same_class_as names a class the other filters refuse)".to_string()
        }
        StopReason::MaxCost => format!("no further classes cost at most {}", query.limits.max_cost),
        StopReason::MaxExpansions => format!(
            "the expansion limit of {} was reached",
            query.limits.max_expansions
        ),
        StopReason::MemoryCap => format!(
            "the memory cap was reached (max_states {}, max_bytes {})",
            query.limits.max_states, query.limits.max_bytes
        ),
        StopReason::TimeLimit => format!(
            "the time limit of {} s was reached",
            query.limits.max_time.map_or(0.0, |t| t.as_secs_f64())
        ),
    };
    (stop.as_str(), reason)
}

/// Spatial length of a path (time excluded when `time` is set). Summed from +0.0: `f64`'s
/// `Sum` starts from −0.0, which the table printed as "-0.000" for a start that is the goal.
fn length(c: &ClassOut, sd: usize) -> f64 {
    c.path
        .windows(2)
        .map(|w| {
            (0..sd)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, |a, b| a + b)
}

fn key(c: &ClassOut, sep: &str) -> String {
    let k: Vec<String> = c.class.iter().map(ToString::to_string).collect();
    k.join(sep)
}

/// Scenes with more components than this show keys in the table by their non-zero
/// entries (`{component: count, …}`) and χ only for those components.
pub const TABLE_FULL_KEYS: usize = 8;

/// The non-zero entries of a long key, at most `TABLE_ENTRIES` of them.
const TABLE_ENTRIES: usize = 6;

/// A class key for a label: `[a, b, …]` up to [`TABLE_FULL_KEYS`] components, else its
/// non-zero entries `{component: count, …}`, at most `entries` of them.
#[must_use]
pub fn compact_key(class: &[i64], entries: usize) -> String {
    if class.len() <= TABLE_FULL_KEYS {
        let k: Vec<String> = class.iter().map(ToString::to_string).collect();
        return format!("[{}]", k.join(", "));
    }
    let nonzero: Vec<String> = (0..class.len())
        .filter(|&j| class[j] != 0)
        .map(|j| format!("{j}: {}", class[j]))
        .collect();
    let more = if nonzero.len() > entries { ", …" } else { "" };
    format!(
        "{{{}{more}}}",
        nonzero[..nonzero.len().min(entries)].join(", ")
    )
}

/// The class and χ cells of the table for class `c`.
fn key_cells(c: &ClassOut) -> (String, String) {
    if c.class.len() <= TABLE_FULL_KEYS {
        let chi: Vec<String> = c.chi.iter().map(|x| format!("{x:.3}")).collect();
        return (
            format!("[{}]", key(c, ", ")),
            format!("[{}]", chi.join(", ")),
        );
    }
    let nonzero: Vec<usize> = (0..c.class.len()).filter(|&j| c.class[j] != 0).collect();
    let more = if nonzero.len() > TABLE_ENTRIES {
        ", …"
    } else {
        ""
    };
    let shown = &nonzero[..nonzero.len().min(TABLE_ENTRIES)];
    let k: Vec<String> = shown
        .iter()
        .map(|&j| format!("{j}: {}", c.class[j]))
        .collect();
    let x: Vec<String> = shown
        .iter()
        .map(|&j| format!("{j}: {:.3}", c.chi[j]))
        .collect();
    (
        format!("{{{}{more}}}", k.join(", ")),
        format!("{{{}{more}}}", x.join(", ")),
    )
}

/// `text` padded with spaces to `width` characters, on the left (`right` aligned) or right.
fn pad(text: &str, width: usize, right: bool) -> String {
    let fill = " ".repeat(width.saturating_sub(text.chars().count()));
    if right {
        format!("{fill}{text}")
    } else {
        format!("{text}{fill}")
    }
}

/// A short human-readable table: rank, cost, class key, χ, spatial length, steps, then the
/// stop reason. `sd` is the number of spatial coordinates. With more than
/// [`TABLE_FULL_KEYS`] components, keys and χ show the key's non-zero entries only.
#[must_use]
pub fn table(out: &PlanOut, sd: usize) -> String {
    let rows: Vec<[String; 6]> = out
        .classes
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (class, chi) = key_cells(c);
            [
                (i + 1).to_string(),
                format!("{:.4}", c.cost),
                class,
                chi,
                format!("{:.3}", length(c, sd)),
                c.path.len().saturating_sub(1).to_string(),
            ]
        })
        .collect();
    let head = ["rank", "cost", "class", "chi", "length", "steps"];
    let width: Vec<usize> = (0..6)
        .map(|k| {
            rows.iter()
                .map(|r| r[k].chars().count())
                .chain(std::iter::once(head[k].len()))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut s = String::new();
    let line = |s: &mut String, cells: [&str; 6]| {
        for (k, c) in cells.iter().enumerate() {
            // Text columns (class, chi) align left, numbers right. (Padded by hand: a
            // format width must fit 16 bits, and a key of 16 000 components does not.)
            let _ = write!(s, "{}  ", pad(c, width[k], k != 2 && k != 3));
        }
        let trimmed = s.trim_end().len();
        s.truncate(trimmed);
        s.push('\n');
    };
    line(&mut s, head);
    for r in &rows {
        line(&mut s, [&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]]);
    }
    let _ = writeln!(
        s,
        "{} classes; {} ({} expansions)",
        out.classes.len(),
        out.stats.reason,
        out.stats.expansions
    );
    s
}

/// The class column of the CSV: the key's entries separated by `;`, or, for keys of more
/// than [`TABLE_FULL_KEYS`] components (a map's thousands of holes), every non-zero entry
/// as `component:count`, separated by `;` (empty for the zero key) — each row repeats it,
/// and a dense key of 16 000 entries made a 10-class CSV 176 MB.
fn csv_key(c: &ClassOut) -> String {
    if c.class.len() <= TABLE_FULL_KEYS {
        return key(c, ";");
    }
    let nonzero: Vec<String> = c
        .class
        .iter()
        .enumerate()
        .filter(|&(_, &n)| n != 0)
        .map(|(j, n)| format!("{j}:{n}"))
        .collect();
    nonzero.join(";")
}

/// CSV of the paths: `rank,cost,class,step,x,y[,z][,t]`, one row per path point; the class
/// key's entries are separated by `;` (for more than [`TABLE_FULL_KEYS`] components, its
/// non-zero entries as `component:count`).
#[must_use]
pub fn csv(out: &PlanOut, coords: &[&str]) -> String {
    let mut s = format!("rank,cost,class,step,{}\n", coords.join(","));
    for (i, c) in out.classes.iter().enumerate() {
        let class = csv_key(c);
        for (j, p) in c.path.iter().enumerate() {
            let xs: Vec<String> = p.iter().map(ToString::to_string).collect();
            let _ = writeln!(s, "{},{},{},{},{}", i + 1, c.cost, class, j, xs.join(","));
        }
    }
    s
}

/// A position.
#[derive(Debug, Serialize)]
pub struct Position {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z (0 in 2-D).
    pub z: f64,
}

/// A unit quaternion.
#[derive(Debug, Serialize)]
pub struct Orientation {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// One stamped pose.
#[derive(Debug, Serialize)]
pub struct Pose {
    /// Seconds from the start.
    pub stamp: f64,
    /// Where.
    pub position: Position,
    /// Heading: the yaw of the next move (of the last move at the end; identity if none).
    pub orientation: Orientation,
}

/// One class as a path of stamped poses.
#[derive(Debug, Serialize)]
pub struct PosePath {
    /// 1-based rank.
    pub rank: usize,
    /// Cost.
    pub cost: f64,
    /// Class key.
    pub class: Vec<i64>,
    /// The poses.
    pub poses: Vec<Pose>,
}

/// All classes as stamped pose paths in one frame.
#[derive(Debug, Serialize)]
pub struct Poses {
    /// The frame the positions are in.
    pub frame_id: String,
    /// The classes, cheapest first.
    pub classes: Vec<PosePath>,
}

/// Poses with time stamps: in a space-time scene the stamp is each point's time; otherwise the
/// path is timed at `speed` world units per second along its length. The heading is the yaw of
/// the next move in the x–y plane.
#[must_use]
pub fn poses(out: &PlanOut, sd: usize, time: bool, speed: f64, frame_id: &str) -> Poses {
    let classes = out
        .classes
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let n = c.path.len();
            let mut travelled = 0.0;
            let poses = (0..n)
                .map(|j| {
                    let p = &c.path[j];
                    if j > 0 {
                        let q = &c.path[j - 1];
                        travelled += (0..sd).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt();
                    }
                    let (a, b) = if j + 1 < n {
                        (j, j + 1)
                    } else {
                        (j.saturating_sub(1), j)
                    };
                    let (dx, dy) = (c.path[b][0] - c.path[a][0], c.path[b][1] - c.path[a][1]);
                    let yaw = if dx == 0.0 && dy == 0.0 {
                        0.0
                    } else {
                        dy.atan2(dx)
                    };
                    let (s, co) = (yaw / 2.0).sin_cos();
                    Pose {
                        stamp: if time { p[sd] } else { travelled / speed },
                        position: Position {
                            x: p[0],
                            y: p[1],
                            z: if sd == 3 { p[2] } else { 0.0 },
                        },
                        orientation: Orientation {
                            x: 0.0,
                            y: 0.0,
                            z: s,
                            w: co,
                        },
                    }
                })
                .collect();
            PosePath {
                rank: i + 1,
                cost: c.cost,
                class: c.class.clone(),
                poses,
            }
        })
        .collect();
    Poses {
        frame_id: frame_id.into(),
        classes,
    }
}
