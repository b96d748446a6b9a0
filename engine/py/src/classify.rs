//! `mimic._native.classify`: the trajectory-similarity crate `mimic-classify` from Python.
//!
//! Paths are numpy float64 arrays of shape `(n_points, dim)`. A C-contiguous array is read
//! in place (no copy); any other layout is copied once. Argument problems that Python
//! programmers expect as `ValueError` (not a 2-D array, wrong dtype, NaN / inf, an unknown
//! method or data-set name) raise `ValueError`; everything else the crate rejects (too few
//! points, coincident points, mismatched dimensions, a depth or parameter out of range, a
//! corrupt stored tree) raises `mimic.ClassifyError`. Heavy work runs with the GIL released.

use crate::numpy_util::{F64Array, f64_array, slice_to_2d};
use mimic_classify::baselines::{self, Scratch};
use mimic_classify::dataset::{BASE_SHAPE_NAMES, Dataset, DatasetConfig, PAUSED_BASES};
use mimic_classify::{BasisMethod, ClassifyError as Error, CurvatureTree as Tree, MAX_DEPTH, PathView, TreeConfig};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

pyo3::create_exception!(
    mimic,
    ClassifyError,
    crate::MimicError,
    "An input that mimic-classify rejects: too few points, coincident points, mismatched dimensions or methods, a depth or parameter out of range, a corrupt stored tree."
);

/// A crate error as a Python exception; `what` names the argument it is about, if any.
fn to_py(e: Error, what: Option<&str>) -> PyErr {
    let msg = match what {
        Some(w) => format!("{w}: {e}"),
        None => e.to_string(),
    };
    match e {
        Error::NonFinite { .. } => PyValueError::new_err(msg),
        _ => ClassifyError::new_err(msg),
    }
}

/// A path argument: a float64 array of shape `(n_points, dim)` (read in place when
/// C-contiguous).
struct PathArg<'py> {
    data: F64Array<'py>,
    dim: usize,
}

impl PathArg<'_> {
    fn slice(&self) -> &[f64] {
        self.data.as_slice()
    }

    /// The validated view (finite coordinates); `name` prefixes the error message.
    fn view(&self, name: &str) -> PyResult<PathView<'_>> {
        PathView::new(self.slice(), self.dim).map_err(|e| to_py(e, Some(name)))
    }
}

/// Checks that `obj` is a float64 numpy array of shape `(n_points, dim)`.
fn path_arg<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<PathArg<'py>> {
    let data = f64_array(obj, name, 2, "(n_points, dim)")?;
    let dim = data.shape()[1];
    Ok(PathArg { data, dim })
}

fn parse_method(method: &str) -> PyResult<BasisMethod> {
    match method.to_ascii_lowercase().as_str() {
        "parent" => Ok(BasisMethod::Parent),
        "neighbor" | "neighbour" => Ok(BasisMethod::Neighbor),
        _ => Err(PyValueError::new_err(format!("method '{method}' is unknown: expected 'parent' or 'neighbor'"))),
    }
}

fn method_name(m: BasisMethod) -> &'static str {
    match m {
        BasisMethod::Parent => "parent",
        BasisMethod::Neighbor => "neighbor",
    }
}

fn path_to_numpy<'py>(py: Python<'py>, data: &[f64], dim: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    slice_to_2d(py, data, dim)
}

/// The curvature tree of one path (thesis Sec. 3.8): built once, compared many times.
///
/// `CurvatureTree(path, *, max_depth=5, method="parent")` with `path` a float64 array of
/// shape `(n_points, dim)`, `dim >= 2`, `n_points >= 3`.
#[pyclass(name = "CurvatureTree", module = "mimic.classify", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyCurvatureTree {
    inner: Tree,
}

impl PyCurvatureTree {
    fn default_depth(&self, other: &Self, depth: Option<usize>) -> usize {
        depth.unwrap_or_else(|| self.inner.config().max_depth.min(other.inner.config().max_depth))
    }
}

#[pymethods]
impl PyCurvatureTree {
    #[new]
    #[pyo3(signature = (path, *, max_depth = 5, method = "parent"))]
    fn new(py: Python<'_>, path: &Bound<'_, PyAny>, max_depth: usize, method: &str) -> PyResult<Self> {
        let config = TreeConfig::new(max_depth, parse_method(method)?);
        let arg = path_arg(path, "path")?;
        let view = arg.view("path")?;
        let inner = py.detach(|| Tree::build(view, config)).map_err(|e| to_py(e, Some("path")))?;
        Ok(Self { inner })
    }

    /// `l_f(self, other)` down to `depth` (default: the smaller `max_depth` of the two).
    /// 0 for identical shapes, invariant to rotation, translation and uniform scaling.
    #[pyo3(signature = (other, depth = None))]
    fn similarity(&self, other: PyRef<'_, Self>, depth: Option<usize>) -> PyResult<f64> {
        mimic_classify::similarity(&self.inner, &other.inner, self.default_depth(&other, depth)).map_err(|e| to_py(e, None))
    }

    /// `(l_f(self, other) + l_f(other, self)) / 2`.
    #[pyo3(signature = (other, depth = None))]
    fn similarity_symmetric(&self, other: PyRef<'_, Self>, depth: Option<usize>) -> PyResult<f64> {
        mimic_classify::similarity_symmetric(&self.inner, &other.inner, self.default_depth(&other, depth)).map_err(|e| to_py(e, None))
    }

    /// Dimension of the path.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    /// Number of points of the path.
    #[getter]
    fn n_points(&self) -> usize {
        self.inner.n_points()
    }
    /// Deepest level asked for at build time (comparisons may use any depth up to it).
    #[getter]
    fn max_depth(&self) -> usize {
        self.inner.config().max_depth
    }
    /// Alias of `max_depth`.
    #[getter]
    fn depth(&self) -> usize {
        self.inner.config().max_depth
    }
    /// "parent" or "neighbor".
    #[getter]
    fn method(&self) -> &'static str {
        method_name(self.inner.config().method)
    }
    /// Levels actually stored (fewer than `max_depth` for a short path).
    #[getter]
    fn levels(&self) -> usize {
        self.inner.levels()
    }
    /// Total number of nodes.
    #[getter]
    fn n_nodes(&self) -> usize {
        self.inner.n_nodes()
    }
    /// Values per node, `3 dim - 2`.
    #[getter]
    fn stride(&self) -> usize {
        self.inner.stride()
    }
    /// Alg. 7 mid position `r_m` of every node, shape `(n_nodes,)`.
    #[getter]
    fn r_mid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.r_mid())
    }
    /// Normalized node values, shape `(n_nodes, stride)`; row `i` is
    /// `[l'_2..l'_d, kappa'_2..kappa'_d, lambda'_1..lambda'_d]`.
    #[getter]
    fn features<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = (0..self.inner.n_nodes()).flat_map(|i| self.inner.node_features(i).to_vec()).collect();
        PyArray1::from_vec(py, flat).reshape([self.inner.n_nodes(), self.inner.stride()])
    }
    /// `(start, split, end)` point indices of every node, int64 array of shape `(n_nodes, 3)`.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let flat: Vec<i64> = (0..self.inner.n_nodes()).flat_map(|i| self.inner.segment(i).map(|k| k as i64)).collect();
        PyArray1::from_vec(py, flat).reshape([self.inner.n_nodes(), 3])
    }
    /// `(first, end)` node indices of level `depth` (1-based); `(0, 0)` past the deepest level.
    fn level_range(&self, depth: usize) -> (usize, usize) {
        let r = self.inner.level_range(depth);
        (r.start, r.end)
    }

    /// The tree as JSON (serde), for storage; `CurvatureTree.from_json` reads it back.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| ClassifyError::new_err(format!("cannot serialize the tree: {e}")))
    }

    /// Reads a tree written by `to_json`; a damaged one raises `ClassifyError`.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        serde_json::from_str(text)
            .map(|inner| Self { inner })
            .map_err(|e| ClassifyError::new_err(format!("cannot read a curvature tree from JSON: {e}")))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let ctor = slf.get_type().getattr("from_json")?;
        let args = PyTuple::new(slf.py(), [slf.get().to_json()?])?;
        Ok((ctor, args))
    }

    fn __repr__(&self) -> String {
        format!(
            "CurvatureTree(dim={}, n_points={}, max_depth={}, method='{}', levels={})",
            self.inner.dim(),
            self.inner.n_points(),
            self.inner.config().max_depth,
            method_name(self.inner.config().method),
            self.inner.levels()
        )
    }
}

/// `n x n` matrix `M[i, j] = l_f(trees[i], trees[j])` (or the symmetric form), computed
/// without the GIL. `depth` defaults to the smallest `max_depth` of the trees.
#[pyfunction]
#[pyo3(signature = (trees, depth = None, symmetric = false))]
fn similarity_matrix<'py>(
    py: Python<'py>,
    trees: Vec<PyRef<'py, PyCurvatureTree>>,
    depth: Option<usize>,
    symmetric: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let refs: Vec<&Tree> = trees.iter().map(|t| &t.inner).collect();
    let n = refs.len();
    let depth = depth.unwrap_or_else(|| refs.iter().map(|t| t.config().max_depth).min().unwrap_or(1));
    let values = py
        .detach(|| {
            let mut out = Vec::with_capacity(n * n);
            for a in &refs {
                for b in &refs {
                    out.push(if symmetric {
                        mimic_classify::similarity_symmetric(a, b, depth)?
                    } else {
                        mimic_classify::similarity(a, b, depth)?
                    });
                }
            }
            Ok(out)
        })
        .map_err(|e| to_py(e, None))?;
    PyArray1::from_vec(py, values).reshape([n, n])
}

/// Runs a two-path baseline without the GIL.
fn pair<'py, T: Send>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    f: impl FnOnce(PathView<'_>, PathView<'_>, &mut Scratch) -> mimic_classify::Result<T> + Send,
) -> PyResult<T> {
    let (pa, pb) = (path_arg(a, "a")?, path_arg(b, "b")?);
    let (va, vb) = (pa.view("a")?, pb.view("b")?);
    py.detach(|| {
        let mut scratch = Scratch::with_capacity(va.n_points().max(vb.n_points()));
        f(va, vb, &mut scratch)
    })
    .map_err(|e| to_py(e, None))
}

/// Windowed DTW distance, `D(n-1, m-1) / (n + m)`; `window` is a fraction of the longer
/// length in [0, 1] (default 1 = no window).
#[pyfunction]
#[pyo3(signature = (a, b, window = None))]
fn dtw<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>, window: Option<f64>) -> PyResult<f64> {
    let w = window.unwrap_or(1.0);
    pair(py, a, b, move |a, b, s| baselines::dtw(a, b, w, s))
}

/// LCSS distance `1 - LCSS / min(n, m)`: points match within `epsilon` in every
/// coordinate and within `time_window` (fraction of the longer length, default 1) in time.
#[pyfunction]
#[pyo3(signature = (a, b, epsilon, time_window = None))]
fn lcss_distance<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    epsilon: f64,
    time_window: Option<f64>,
) -> PyResult<f64> {
    let tw = time_window.unwrap_or(1.0);
    pair(py, a, b, move |a, b, s| baselines::lcss_distance(a, b, epsilon, tw, s))
}

/// LCSS length (number of matched pairs), same parameters as `lcss_distance`.
#[pyfunction]
#[pyo3(signature = (a, b, epsilon, time_window = None))]
fn lcss_length<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    epsilon: f64,
    time_window: Option<f64>,
) -> PyResult<usize> {
    let tw = time_window.unwrap_or(1.0);
    pair(py, a, b, move |a, b, s| baselines::lcss_length(a, b, epsilon, tw, s))
}

/// Discrete Fréchet distance (Eiter and Mannila).
#[pyfunction]
fn frechet<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>) -> PyResult<f64> {
    pair(py, a, b, baselines::discrete_frechet)
}

/// The path translated to its centroid and divided by its RMS distance to it (what the
/// evaluation applies before the baselines).
#[pyfunction]
fn center_and_scale<'py>(py: Python<'py>, path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let arg = path_arg(path, "path")?;
    let view = arg.view("path")?;
    let out = py.detach(|| baselines::center_and_scale(view)).map_err(|e| to_py(e, Some("path")))?;
    path_to_numpy(py, out.as_slice(), out.dim())
}

/// The paths of a data set as numpy arrays and their labels.
type PathsAndLabels<'py> = (Vec<Bound<'py, PyArray2<f64>>>, Vec<usize>);

/// A generated gesture data set: `(paths, labels)` with `paths` a list of float64 arrays
/// `(n_points, dim)` and `labels` the class of each. `name`: "base_3d" (32 classes),
/// "with_pauses" (40), "six_d" (32, 6-D) or "noisy" (base_3d plus Gaussian noise `sigma_m`).
#[pyfunction]
#[pyo3(signature = (name, seed = 2012, *, samples_per_class = 5, sigma_m = 0.002))]
fn dataset<'py>(py: Python<'py>, name: &str, seed: u64, samples_per_class: usize, sigma_m: f64) -> PyResult<PathsAndLabels<'py>> {
    let cfg = DatasetConfig { seed, samples_per_class, ..DatasetConfig::default() };
    let build: fn(DatasetConfig, f64) -> mimic_classify::Result<Dataset> = match name {
        "base_3d" => |c, _| Dataset::base_3d(c),
        "with_pauses" => |c, _| Dataset::with_pauses(c),
        "six_d" => |c, _| Dataset::six_d(c),
        "noisy" => Dataset::noisy,
        _ => {
            return Err(PyValueError::new_err(format!(
                "data set '{name}' is unknown: expected 'base_3d', 'with_pauses', 'six_d' or 'noisy'"
            )));
        }
    };
    let set = py.detach(|| build(cfg, sigma_m)).map_err(|e| to_py(e, None))?;
    let paths = set.paths.iter().map(|p| path_to_numpy(py, p.as_slice(), p.dim())).collect::<PyResult<_>>()?;
    Ok((paths, set.labels))
}

/// Adds the `classify` submodule to `_native` (and `ClassifyError` to `_native` itself).
pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = parent.py();
    let m = PyModule::new(py, "classify")?;
    m.add_class::<PyCurvatureTree>()?;
    m.add_function(wrap_pyfunction!(similarity_matrix, &m)?)?;
    m.add_function(wrap_pyfunction!(dtw, &m)?)?;
    m.add_function(wrap_pyfunction!(lcss_distance, &m)?)?;
    m.add_function(wrap_pyfunction!(lcss_length, &m)?)?;
    m.add_function(wrap_pyfunction!(frechet, &m)?)?;
    m.add_function(wrap_pyfunction!(center_and_scale, &m)?)?;
    m.add_function(wrap_pyfunction!(dataset, &m)?)?;
    m.add("ClassifyError", py.get_type::<ClassifyError>())?;
    m.add("MAX_DEPTH", MAX_DEPTH)?;
    m.add("BASE_SHAPE_NAMES", BASE_SHAPE_NAMES.to_vec())?;
    m.add("PAUSED_BASES", PAUSED_BASES.to_vec())?;
    parent.add("ClassifyError", py.get_type::<ClassifyError>())?;
    parent.add_submodule(&m)?;
    Ok(())
}
