//! The native half of the `chi_plan` Python package (`chi_plan._native`): a thin layer over
//! chi-plan that speaks JSON strings, so the Python half (`python/chi_plan/__init__.py`) can
//! build numpy arrays and keep this crate free of numpy bindings.

use chi_plan::InputError;
use chi_plan::scene::QuerySpec;
use chi_plan::session::Session;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _native,
    ChiError,
    PyValueError,
    "Bad input to chi: the message is the chi-plan command line's (`path: what is wrong`)."
);

fn err(e: &InputError) -> PyErr {
    ChiError::new_err(e.to_string())
}

/// A planner for one scene (JSON text), reused across queries.
#[pyclass(name = "_Planner", module = "chi_plan._native")]
struct Planner {
    session: Session,
}

#[pymethods]
impl Planner {
    /// Builds the planner with the GIL released (large scenes take a while). A relative
    /// `"map"` file resolves against `base` (the scene file's folder), else the working
    /// directory.
    #[new]
    #[pyo3(signature = (scene_json, base=None))]
    fn new(py: Python<'_>, scene_json: &str, base: Option<&str>) -> PyResult<Self> {
        let spec = chi_plan::scene::parse_with_base(scene_json, base.map(std::path::Path::new))
            .map_err(|e| err(&e))?;
        let session = py.detach(|| Session::new(spec)).map_err(|e| err(&e))?;
        Ok(Self { session })
    }

    /// A planner on an occupancy grid in memory: `codes` in flat order, x fastest (0 free,
    /// 1 occupied, 2 unknown), `dims` [nx, ny(, nz)]; `scene_json` holds the rest of the
    /// scene (no `"map"`, `"workspace"` or `grid.cells`: the grid sets them).
    #[staticmethod]
    #[pyo3(signature = (scene_json, dims, origin, resolution, codes, unknown_blocked))]
    fn from_grid(
        py: Python<'_>,
        scene_json: &str,
        dims: Vec<usize>,
        origin: Vec<f64>,
        resolution: f64,
        codes: &[u8],
        unknown_blocked: bool,
    ) -> PyResult<Self> {
        let grid =
            chi_plan::map::OccupancyGrid::from_codes(dims, origin, resolution, codes.to_vec())
                .map_err(|e| err(&InputError::new("grid", e)))?;
        let unknown = if unknown_blocked {
            chi_plan::scene::UnknownSpec::Blocked
        } else {
            chi_plan::scene::UnknownSpec::Free
        };
        let spec =
            chi_plan::scene::parse_with_grid(scene_json, grid, unknown).map_err(|e| err(&e))?;
        let session = py.detach(|| Session::new(spec)).map_err(|e| err(&e))?;
        Ok(Self { session })
    }

    /// Plans; `start`/`goal` default to the scene's; `query_json` overrides the scene's query
    /// fields it names. Returns the plan as JSON. The GIL is released while planning, so
    /// planners on other threads run in parallel.
    #[pyo3(signature = (start=None, goal=None, query_json=None))]
    fn plan(
        &mut self,
        py: Python<'_>,
        start: Option<Vec<f64>>,
        goal: Option<Vec<f64>>,
        query_json: Option<&str>,
    ) -> PyResult<String> {
        let over: QuerySpec = match query_json {
            None => QuerySpec::default(),
            Some(text) => chi_plan::parse_json(text).map_err(|e| {
                err(&InputError::new(
                    format!("query.{}", e.path).trim_end_matches('.'),
                    e.message,
                ))
            })?,
        };
        let session = &mut self.session;
        let out = py
            .detach(move || session.plan(start.as_deref(), goal.as_deref(), &over))
            .map_err(|e| err(&e))?;
        serde_json::to_string(&out).map_err(|e| err(&InputError::new("output", e)))
    }

    /// Moves obstacle `index` (see `chi_plan.Planner.set_obstacle_pose`) and rebuilds.
    #[expect(
        clippy::needless_pass_by_value,
        reason = "PyO3 extracts Python sequences into owned vectors"
    )]
    fn set_obstacle_pose(
        &mut self,
        index: usize,
        translation: Vec<f64>,
        rotation: [f64; 3],
    ) -> PyResult<()> {
        self.session
            .set_obstacle_pose(index, &translation, rotation)
            .map_err(|e| err(&e))
    }

    /// Coordinates of a path point (space, plus time in space-time scenes).
    #[getter]
    fn dim(&self) -> usize {
        self.session.dim()
    }

    /// Coordinates of a start or goal point (space only).
    #[getter]
    fn point_dim(&self) -> usize {
        self.session.point_dim()
    }
}

/// χ of chains against singularities: the `chi-plan chi` input as JSON in, its output out.
#[pyfunction]
fn chi_json(input_json: &str) -> PyResult<String> {
    let input = chi_plan::chi_command::parse(input_json).map_err(|e| err(&e))?;
    let out = chi_plan::chi_command::run(&input, &chi_core::prelude::ChiOptions::default())
        .map_err(|e| err(&e))?;
    serde_json::to_string(&out).map_err(|e| err(&InputError::new("output", e)))
}

/// A map as `read_map` returns it: dims, origin, resolution, the cell codes.
type MapParts = (Vec<usize>, Vec<f64>, f64, Py<pyo3::types::PyBytes>);

/// Reads a map file (`.map`, `.3dmap`, `.yaml`, `.bt`): its cells per axis, the lower
/// corner, the cell edge, the file's name and its cells in flat order (x fastest), one byte
/// each (0 free, 1 occupied, 2 unknown).
#[pyfunction]
fn read_map(py: Python<'_>, path: &str) -> PyResult<MapParts> {
    let g = py
        .detach(|| chi_plan::map::read(std::path::Path::new(path)))
        .map_err(|e| err(&InputError::new("map", e)))?;
    let bytes = pyo3::types::PyBytes::new(py, g.codes()).unbind();
    Ok((g.dims.clone(), g.origin.clone(), g.resolution, bytes))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Planner>()?;
    m.add_function(wrap_pyfunction!(chi_json, m)?)?;
    m.add_function(wrap_pyfunction!(read_map, m)?)?;
    m.add("ChiError", m.py().get_type::<ChiError>())?;
    Ok(())
}
