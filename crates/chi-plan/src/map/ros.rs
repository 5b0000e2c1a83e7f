//! ROS map_server / nav2 maps: a `.yaml` file naming an image (PGM P5 or P2, or PNG).
//!
//! The yaml keys are map_server's: `image` (relative to the yaml's folder), `resolution`,
//! `origin` [x, y, yaw], `negate` (0 or 1), `occupied_thresh`, `free_thresh`, all required as
//! nav2 requires them, and `mode` (`trinary`, the default; `scale`; `raw`).
//!
//! Each pixel becomes the value map_server would publish in its `nav_msgs/OccupancyGrid`
//! (0–100, or −1 unknown), exactly as nav2's `map_io` computes it: the shade is the mean of
//! the pixel's colour channels on [0, 1] (in trinary mode an alpha channel joins the mean as
//! opacity), p = 1 − shade (shade when `negate` is 1), and
//! * trinary: 100 if p > `occupied_thresh`, 0 if p < `free_thresh`, else −1;
//! * scale: −1 if the pixel is not opaque, else 100 / 0 as trinary, else
//!   `rint((p − free) / (occupied − free) · 100)`;
//! * raw: round(shade · 255) when that is 0–100, else −1.
//!
//! A value is then a cell by [`ros_cell`] with the threshold [`OCCUPIED_VALUE`] (the ROS
//! node's default `occupied_threshold`): in trinary mode, occupied iff p > `occupied_thresh`,
//! free iff p < `free_thresh`, unknown otherwise.
//!
//! Pixel (i, j) — column i, row j from the top — is grid cell (i, H − 1 − j), covering
//! [ox + i·r, ox + (i+1)·r] × [oy + (H−1−j)·r, oy + (H−j)·r]. A yaw other than 0 is refused.

use std::path::Path;

use yaml_rust2::{Yaml, YamlLoader};

use super::{Cell, MapError, OccupancyGrid, check_size};

/// The value (0–100) from which a map_server / `OccupancyGrid` cell is occupied: 65, the ROS
/// node's default `occupied_threshold`.
pub const OCCUPIED_VALUE: i8 = 65;

/// A cell of a ROS `OccupancyGrid` value: −1 (any negative) is unknown, `value` ≥
/// `occupied_threshold` occupied, smaller values free.
#[must_use]
pub fn ros_cell(value: i8, occupied_threshold: i8) -> Cell {
    if value < 0 {
        Cell::Unknown
    } else if value >= occupied_threshold {
        Cell::Occupied
    } else {
        Cell::Free
    }
}

/// How map_server turns shades into values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Trinary,
    Scale,
    Raw,
}

/// The yaml's fields.
#[derive(Debug)]
struct Header {
    image: std::path::PathBuf,
    resolution: f64,
    origin: [f64; 2],
    negate: bool,
    occupied: f64,
    free: f64,
    mode: Mode,
}

/// Reads a map_server yaml (`text` is the file at `path`) and its image.
pub(super) fn read(path: &Path, text: &str) -> Result<OccupancyGrid, MapError> {
    let fail = |line: usize, message: String| MapError {
        file: path.to_path_buf(),
        line,
        message,
    };
    let header = parse_header(text).map_err(|(l, m)| fail(l, m))?;
    let image = match path.parent() {
        Some(dir) if header.image.is_relative() => dir.join(&header.image),
        _ => header.image.clone(),
    };
    let values = map_values(&image, &header)?;
    let (w, h, values) = values;
    let mut g = OccupancyGrid::new(
        vec![w, h],
        header.origin.to_vec(),
        header.resolution,
        Cell::Free,
    );
    for j in 0..h {
        for i in 0..w {
            let c = ros_cell(values[j * w + i], OCCUPIED_VALUE);
            g.set((h - 1 - j) * w + i, c);
        }
    }
    Ok(g)
}

/// The 1-based line on which `key:` starts (0 when not found): yaml nodes carry no line, so
/// the key's line is looked up in the text for messages.
fn line_of(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with(':'))
        })
        .map_or(0, |i| i + 1)
}

fn number(y: &Yaml) -> Option<f64> {
    match y {
        Yaml::Real(_) => y.as_f64(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn parse_header(text: &str) -> Result<Header, (usize, String)> {
    let docs = YamlLoader::load_from_str(text)
        .map_err(|e| (e.marker().line(), format!("not valid YAML: {}", e.info())))?;
    let doc = docs.first().filter(|d| matches!(d, Yaml::Hash(_))).ok_or((
        1,
        "expected a YAML mapping with image, resolution, origin, negate, occupied_thresh, free_thresh"
            .to_string(),
    ))?;
    let field = |key: &str| -> Result<&Yaml, (usize, String)> {
        match &doc[key] {
            Yaml::BadValue => Err((0, format!("has no `{key}` (map_server requires it)"))),
            v => Ok(v),
        }
    };
    let at = |key: &str, message: String| (line_of(text, key), message);
    let image = match field("image")? {
        Yaml::String(s) if !s.is_empty() => std::path::PathBuf::from(s),
        _ => return Err(at("image", "`image` must be a file name".into())),
    };
    let resolution = number(field("resolution")?)
        .filter(|r| r.is_finite() && *r > 0.0)
        .ok_or_else(|| {
            at(
                "resolution",
                "`resolution` must be a positive number".into(),
            )
        })?;
    let origin: Vec<f64> = match field("origin")? {
        Yaml::Array(a) => a
            .iter()
            .map(number)
            .collect::<Option<_>>()
            .unwrap_or_default(),
        _ => Vec::new(),
    };
    if origin.len() != 3 || origin.iter().any(|v| !v.is_finite()) {
        return Err(at(
            "origin",
            "`origin` must be three numbers [x, y, yaw]".into(),
        ));
    }
    if origin[2] != 0.0 {
        return Err(at(
            "origin",
            format!(
                "the origin's yaw is {}: rotated maps are not supported yet (re-save the map with yaw 0)",
                origin[2]
            ),
        ));
    }
    let negate = match field("negate")? {
        Yaml::Integer(0) | Yaml::Boolean(false) => false,
        Yaml::Integer(1) | Yaml::Boolean(true) => true,
        _ => return Err(at("negate", "`negate` must be 0 or 1".into())),
    };
    let threshold = |key: &str| -> Result<f64, (usize, String)> {
        number(field(key)?)
            .filter(|t| (0.0..=1.0).contains(t))
            .ok_or_else(|| at(key, format!("`{key}` must be a number in [0, 1]")))
    };
    let occupied = threshold("occupied_thresh")?;
    let free = threshold("free_thresh")?;
    if free > occupied {
        return Err(at(
            "free_thresh",
            format!("`free_thresh` {free} is above `occupied_thresh` {occupied}"),
        ));
    }
    let mode = match &doc["mode"] {
        Yaml::BadValue => Mode::Trinary,
        Yaml::String(s) if s == "trinary" => Mode::Trinary,
        Yaml::String(s) if s == "scale" => Mode::Scale,
        Yaml::String(s) if s == "raw" => Mode::Raw,
        _ => {
            return Err(at("mode", "`mode` must be trinary, scale or raw".into()));
        }
    };
    Ok(Header {
        image,
        resolution,
        origin: [origin[0], origin[1]],
        negate,
        occupied,
        free,
        mode,
    })
}

/// The image's map_server values, row by row from the top: (width, height, values).
fn map_values(image: &Path, h: &Header) -> Result<(usize, usize, Vec<i8>), MapError> {
    let fail = |message: String| MapError {
        file: image.to_path_buf(),
        line: 0,
        message,
    };
    let open = || {
        image::io::Reader::open(image)
            .map_err(|e| fail(format!("cannot read the map's image: {e}")))?
            .with_guessed_format()
            .map_err(|e| fail(format!("cannot read the map's image: {e}")))
    };
    let reader = open()?;
    if reader.format().is_none() {
        return Err(fail(
            "not an image this reader knows (PGM P2/P5, PNG)".into(),
        ));
    }
    // The size from the header first: nothing big is decoded for a map too large.
    let (w, ht) = reader
        .into_dimensions()
        .map_err(|e| fail(format!("cannot decode the map's image: {e}")))?;
    let (w, ht) = (w as usize, ht as usize);
    let cells = check_size(&[w, ht]).map_err(fail)?;
    if cells == 0 {
        return Err(fail(format!("{w} × {ht} pixels: an empty image")));
    }
    let mut reader = open()?;
    let mut limits = image::io::Limits::default();
    // RGBA at 16 bits, as decoded below, and the decoder's own copy.
    limits.max_alloc = Some(u64::try_from(cells.saturating_mul(16)).unwrap_or(u64::MAX));
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| fail(format!("cannot decode the map's image: {e}")))?;
    let alpha = img.color().has_alpha();
    let rgba = img.to_rgba16();
    let values = rgba.pixels().map(|px| value(px.0, alpha, h)).collect();
    Ok((w, ht, values))
}

/// map_server's value of one pixel (16-bit channels; 8-bit ones are scaled by 257, exactly).
fn value(px: [u16; 4], has_alpha: bool, h: &Header) -> i8 {
    const MAX: u64 = 65_535;
    let [r, g, b, a] = px.map(u64::from);
    let (sum, n) = if h.mode == Mode::Trinary && has_alpha {
        (r + g + b + a, 4)
    } else {
        (r + g + b, 3)
    };
    // Exact rationals: p = (n·MAX − sum) / (n·MAX), the shade sum / (n·MAX).
    let full = (n * MAX) as f64;
    let shade = sum as f64 / full;
    let p = if h.negate {
        shade
    } else {
        (n * MAX - sum) as f64 / full
    };
    match h.mode {
        Mode::Trinary => threshold(p, h).unwrap_or(-1),
        Mode::Scale => {
            if has_alpha && a != MAX {
                -1
            } else {
                threshold(p, h).unwrap_or_else(|| {
                    // Strictly between the thresholds, so 0 ≤ the ratio ≤ 1.
                    let v = ((p - h.free) / (h.occupied - h.free) * 100.0).round_ties_even();
                    percent(v)
                })
            }
        }
        Mode::Raw => {
            let v = (shade * 255.0).round();
            if (0.0..=100.0).contains(&v) {
                percent(v)
            } else {
                -1
            }
        }
    }
}

/// A whole number in [0, 100] as a map value (clamped there first).
#[expect(
    clippy::cast_possible_truncation,
    reason = "clamped to [0, 100] and whole"
)]
fn percent(v: f64) -> i8 {
    v.clamp(0.0, 100.0) as i8
}

/// 100 or 0 when `p` is past a threshold, `None` between them.
fn threshold(p: f64, h: &Header) -> Option<i8> {
    if p > h.occupied {
        Some(100)
    } else if p < h.free {
        Some(0)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(mode: Mode, negate: bool) -> Header {
        Header {
            image: "x.pgm".into(),
            resolution: 0.05,
            origin: [0.0, 0.0],
            negate,
            occupied: 0.65,
            free: 0.196,
            mode,
        }
    }

    fn grey(v: u16) -> [u16; 4] {
        let v = v * 257;
        [v, v, v, 65_535]
    }

    #[test]
    fn trinary_values_follow_the_thresholds_on_the_255_scale() {
        let h = header(Mode::Trinary, false);
        // p = (255 − v)/255: v = 0 → 1 (occupied), 254 → 0.004 (free), 205 → 0.196 (unknown:
        // not below 0.196), 89 → 0.651 (occupied), 90 → 0.647 (unknown).
        assert_eq!(value(grey(0), false, &h), 100);
        assert_eq!(value(grey(254), false, &h), 0);
        assert_eq!(value(grey(205), false, &h), -1);
        assert_eq!(value(grey(89), false, &h), 100);
        assert_eq!(value(grey(90), false, &h), -1);
        let n = header(Mode::Trinary, true);
        assert_eq!(value(grey(0), false, &n), 0);
        assert_eq!(value(grey(255), false, &n), 100);
    }

    #[test]
    fn scale_and_raw_values_are_map_servers() {
        let s = header(Mode::Scale, false);
        // v = 150: p = 0.41176…, (p − 0.196)/(0.454)·100 = 47.52… → 48.
        assert_eq!(value(grey(150), false, &s), 48);
        assert_eq!(value([0, 0, 0, 1000], true, &s), -1);
        let r = header(Mode::Raw, false);
        assert_eq!(value(grey(37), false, &r), 37);
        assert_eq!(value(grey(101), false, &r), -1);
    }

    #[test]
    fn header_errors_name_the_line() {
        let ok = "image: m.pgm\nresolution: 0.05\norigin: [-1, 2.5, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
        let h = parse_header(ok).unwrap();
        assert!((h.origin[0] + 1.0).abs() < 1e-12 && (h.origin[1] - 2.5).abs() < 1e-12);
        let rotated = ok.replace("0.0]", "0.3]");
        assert_eq!(parse_header(&rotated).unwrap_err().0, 3);
        let bad = ok.replace("0.65", "1.5");
        assert_eq!(parse_header(&bad).unwrap_err().0, 5);
        let missing = ok.replace("image: m.pgm\n", "");
        assert!(parse_header(&missing).unwrap_err().1.contains("image"));
    }
}
