//! `mimic._native.lte`: Laplacian trajectory editing (`mimic-lte`, thesis Sec. 2.4-2.8) from
//! Python.
//!
//! Trajectories are numpy float64 arrays of shape `(n, m)` (copied once into the crate's
//! row-major buffer); constraints are a dict `{index: target_row}` of positional constraints
//! (2.5). `omega` is the weight of (2.4); `None` (or `0`) selects the exact limit
//! `Omega -> infinity` (constraints eliminated). A non-float64 dtype, a wrong shape, NaN / inf
//! or an unknown option name raise `ValueError`; what the crate rejects beyond that (too few
//! points, an index out of range, an underdetermined system, ...) raises `mimic.LteError`
//! with the crate's message. Solves run with the GIL released.

use crate::numpy_util::{f64_array, slice_to_2d, vec_to_2d};
use mimic_lte::bounds::{SplineKind, SplineLte};
use mimic_lte::multires::{MultiresOptions, Reconstruction, RotationInterp, Smoothing};
use mimic_lte::{
    ArapOptions, ConstraintId, EliminatedSolver, LteError as Error, LteProblem, LteSolver, Operator, OperatorSpec, Trajectory, Umbrella,
    WeightedSolver, similarity,
};
use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;

pyo3::create_exception!(
    mimic,
    LteError,
    crate::MimicError,
    "An input that mimic-lte rejects: too few points, an index out of range, an underdetermined or contradictory constraint set, a parameter out of range."
);

/// A crate error as a Python exception: shape and finiteness problems are `ValueError`.
fn to_py(e: Error) -> PyErr {
    match e {
        Error::NonFinite { .. } | Error::ShapeMismatch { .. } | Error::InvalidDimension { .. } => PyValueError::new_err(e.to_string()),
        _ => LteError::new_err(e.to_string()),
    }
}

/// The reference trajectory: `points` `(n, m)` with `times` `(n,)` or equitemporal `dt`.
fn trajectory_arg(points: &Bound<'_, PyAny>, name: &str, times: Option<&Bound<'_, PyAny>>, dt: f64) -> PyResult<Trajectory> {
    let points = f64_array(points, name, 2, "(n, m)")?;
    let m = points.shape()[1];
    let data = points.into_vec();
    match times {
        Some(t) => {
            let t = f64_array(t, "times", 1, "(n,)")?.into_vec();
            Trajectory::new(data, t, m)
        }
        None => Trajectory::equitemporal(data, m, dt),
    }
    .map_err(to_py)
}

fn umbrella_arg(name: &str) -> PyResult<Umbrella> {
    match name.to_ascii_lowercase().as_str() {
        "uniform" => Ok(Umbrella::Uniform),
        "scale" | "scale_dependent" => Ok(Umbrella::ScaleDependent),
        _ => Err(PyValueError::new_err(format!("umbrella '{name}' is unknown: expected 'uniform' or 'scale'"))),
    }
}

/// `"laplacian"` is the graph Laplacian `L_g` (Sec. 2.5); `"l0"`..`"l9"` the finite differences
/// of that order (2.6)-(2.10).
fn operator_arg(name: &str, umbrella: Umbrella) -> PyResult<Operator> {
    let lower = name.to_ascii_lowercase();
    if lower == "laplacian" || lower == "lg" {
        return Ok(Operator::GraphLaplacian(umbrella));
    }
    match lower.strip_prefix('l').and_then(|k| k.parse::<usize>().ok()) {
        Some(order) if order <= 9 => Ok(Operator::FiniteDifference { order }),
        _ => Err(PyValueError::new_err(format!("operator '{name}' is unknown: expected 'laplacian' or 'l0'..'l9' (finite differences)"))),
    }
}

/// `operator` is a name or a list of `(name, weight)` pairs, stacked as in (2.11).
fn spec_arg(operator: &Bound<'_, PyAny>, umbrella: &str) -> PyResult<OperatorSpec> {
    let u = umbrella_arg(umbrella)?;
    if let Ok(name) = operator.extract::<String>() {
        return Ok(OperatorSpec::single(operator_arg(&name, u)?));
    }
    let terms: Vec<(String, f64)> = operator
        .extract()
        .map_err(|_| PyValueError::new_err("operator: expected a name such as 'laplacian' or 'l2', or a list of (name, weight) pairs"))?;
    let terms = terms.iter().map(|(n, w)| Ok((operator_arg(n, u)?, *w))).collect::<PyResult<Vec<_>>>()?;
    Ok(OperatorSpec::stacked(terms))
}

/// `{index: target_row}` as sorted pins.
fn pins_arg(constraints: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(usize, Vec<f64>)>> {
    let Some(c) = constraints else {
        return Ok(Vec::new());
    };
    let mut pins = Vec::with_capacity(c.len());
    for (k, v) in c.iter() {
        let index: usize =
            k.extract().map_err(|_| PyValueError::new_err(format!("constraints: key {k} is not a non-negative sample index")))?;
        let target: Vec<f64> =
            v.extract().map_err(|_| PyValueError::new_err(format!("constraints[{index}]: expected a sequence of floats")))?;
        pins.push((index, target));
    }
    pins.sort_by_key(|p| p.0);
    Ok(pins)
}

/// A result trajectory as a new `(n, m)` array that takes over its buffer.
fn to_numpy(py: Python<'_>, traj: Trajectory) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let m = traj.dim();
    vec_to_2d(py, traj.into_parts().0, m)
}

/// Either solver of (2.4).
// One per planner, made once and never moved in a loop: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
enum Inner {
    Weighted(WeightedSolver),
    Eliminated(EliminatedSolver),
}

impl Inner {
    fn solver(&mut self) -> &mut dyn LteSolver {
        match self {
            Inner::Weighted(s) => s,
            Inner::Eliminated(s) => s,
        }
    }
}

/// The problem with its positional constraints and their handles by sample index.
fn problem_of(
    reference: Trajectory,
    spec: OperatorSpec,
    pins: &[(usize, Vec<f64>)],
) -> Result<(LteProblem, BTreeMap<usize, ConstraintId>), Error> {
    let mut problem = LteProblem::new(reference, spec)?;
    let mut ids = BTreeMap::new();
    for (i, c) in pins {
        ids.insert(*i, problem.pin(*i, c)?);
    }
    Ok((problem, ids))
}

/// `operator` (a name or `(name, weight)` pairs) or the graph Laplacian with `umbrella`.
fn spec_or_laplacian(operator: Option<&Bound<'_, PyAny>>, umbrella: &str) -> PyResult<OperatorSpec> {
    match operator {
        Some(o) => spec_arg(o, umbrella),
        None => Ok(OperatorSpec::single(Operator::GraphLaplacian(umbrella_arg(umbrella)?))),
    }
}

/// Builds and factorizes the problem; `omega = None` or `0` gives the eliminated solver.
fn build(
    reference: Trajectory,
    spec: OperatorSpec,
    pins: &[(usize, Vec<f64>)],
    omega: Option<f64>,
) -> Result<(LteProblem, Inner, BTreeMap<usize, ConstraintId>), Error> {
    let (problem, ids) = problem_of(reference, spec, pins)?;
    let inner = match omega {
        Some(w) if w != 0.0 => Inner::Weighted(problem.weighted(w)?),
        _ => Inner::Eliminated(problem.eliminated()?),
    };
    Ok((problem, inner, ids))
}

/// A factorized LTE problem for replanning: `set_target` moves a constraint, `solve` reuses
/// the factorization, `repin` replaces the constraint set and refactorizes in place (thesis
/// Sec. 2.4).
///
/// `Solver(points, constraints, *, omega=1e6, operator="laplacian", umbrella="uniform",
/// times=None, dt=1.0)`.
#[pyclass(name = "Solver", module = "mimic.lte")]
pub struct PySolver {
    /// The problem of the current constraint set (re-pinned in place by `repin`).
    problem: LteProblem,
    inner: Inner,
    ids: BTreeMap<usize, ConstraintId>,
    out: Vec<f64>,
    n: usize,
    m: usize,
}

#[pymethods]
impl PySolver {
    #[new]
    #[pyo3(signature = (points, constraints = None, *, omega = Some(1e6), operator = None, umbrella = "uniform", times = None, dt = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        constraints: Option<&Bound<'_, PyDict>>,
        omega: Option<f64>,
        operator: Option<&Bound<'_, PyAny>>,
        umbrella: &str,
        times: Option<&Bound<'_, PyAny>>,
        dt: f64,
    ) -> PyResult<Self> {
        let reference = trajectory_arg(points, "points", times, dt)?;
        let spec = spec_or_laplacian(operator, umbrella)?;
        let pins = pins_arg(constraints)?;
        let (n, m) = (reference.len(), reference.dim());
        let (problem, inner, ids) = py.detach(|| build(reference, spec, &pins, omega)).map_err(to_py)?;
        Ok(Self { problem, inner, ids, out: vec![0.0; n * m], n, m })
    }

    /// Moves the target of the constraint at sample `index` (it must have been given).
    fn set_target(&mut self, index: usize, row: Vec<f64>) -> PyResult<()> {
        let id = *self.ids.get(&index).ok_or_else(|| {
            LteError::new_err(format!("no constraint at sample {index}; constrained samples: {:?}", self.ids.keys().collect::<Vec<_>>()))
        })?;
        self.inner.solver().set_target(id, &row).map_err(to_py)
    }

    /// Replaces every constraint by `constraints` `{index: target}` (the replanning case where
    /// the pinned samples move or change in number) and refactorizes in place, reusing the
    /// storage: weighted or eliminated as the solver was made. On a bad constraint the solver
    /// is unchanged; if the new set cannot be factorized, the error says why and the solver
    /// refuses to solve until a later `repin` succeeds.
    fn repin(&mut self, py: Python<'_>, constraints: &Bound<'_, PyDict>) -> PyResult<()> {
        let pins = pins_arg(Some(constraints))?;
        let views: Vec<(usize, &[f64])> = pins.iter().map(|(i, t)| (*i, &t[..])).collect();
        self.problem.repin(&views).map_err(to_py)?;
        // the handles follow the problem's constraints: 0.. in ascending sample order
        self.ids = pins.iter().enumerate().map(|(k, (i, _))| (*i, ConstraintId(k))).collect();
        let (problem, inner) = (&self.problem, &mut self.inner);
        py.detach(|| match inner {
            Inner::Weighted(w) => {
                let omega = w.omega();
                w.refactor(problem, omega)
            }
            Inner::Eliminated(e) => e.refactor(problem),
        })
        .map_err(to_py)?;
        Ok(())
    }

    /// Solves with the current targets; returns a new `(n, m)` array.
    fn solve<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (inner, out) = (&mut self.inner, &mut self.out);
        py.detach(|| inner.solver().solve_into(out)).map_err(to_py)?;
        slice_to_2d(py, &self.out, self.m)
    }

    /// ARAP (Sec. 2.5) on this factorization: rotate the Laplacian coordinates, re-solve.
    #[pyo3(signature = (max_iterations = 50, tolerance = 1e-9))]
    fn arap<'py>(&mut self, py: Python<'py>, max_iterations: usize, tolerance: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let inner = &mut self.inner;
        let r = py.detach(|| mimic_lte::arap(inner.solver(), ArapOptions { max_iterations, tolerance })).map_err(to_py)?;
        to_numpy(py, r.trajectory)
    }

    /// The constrained sample indices, ascending.
    #[getter]
    fn indices(&self) -> Vec<usize> {
        self.ids.keys().copied().collect()
    }

    fn __repr__(&self) -> String {
        let kind = match self.inner {
            Inner::Weighted(_) => "weighted",
            Inner::Eliminated(_) => "eliminated",
        };
        format!("Solver(n={}, m={}, {kind}, constraints={})", self.n, self.m, self.ids.len())
    }
}

/// Deforms `points` `(n, m)` so that `constraints` `{index: target}` hold while the local path
/// properties are kept: `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]` (2.4). A one-shot batch
/// solve (`LteProblem::solve_weighted` / `solve_exact`: in closed form for the uniform
/// Laplacian and finite differences with pins, nothing is factorized for later); use `Solver`
/// to replan. `out`: a float64 C-contiguous `(n, m)` array to write the result into (and
/// return), as numpy's `out=`: a caller that repeats the batch allocates nothing per call.
#[pyfunction]
#[pyo3(signature = (points, constraints = None, *, omega = Some(1e6), operator = None, umbrella = "uniform", times = None, dt = 1.0, out = None))]
#[allow(clippy::too_many_arguments)]
fn deform<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    constraints: Option<&Bound<'py, PyDict>>,
    omega: Option<f64>,
    operator: Option<&Bound<'py, PyAny>>,
    umbrella: &str,
    times: Option<&Bound<'py, PyAny>>,
    dt: f64,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let reference = reused_trajectory_arg(points, times, dt)?;
    let (n, m) = (reference.len(), reference.dim());
    let spec = spec_or_laplacian(operator, umbrella)?;
    let pins = pins_arg(constraints)?;
    // A second handle on the reference's buffers (shared, not copied): once the problem is
    // dropped it is their only owner and hands them back for the next call.
    let keep = reference.clone();
    let solve = |problem: &LteProblem, buf: &mut [f64]| match omega {
        Some(w) if w != 0.0 => problem.solve_weighted_into(w, buf),
        _ => problem.solve_exact_into(buf),
    };
    let result = match out {
        Some(out) => {
            let arr = out_array(out, n, m)?;
            {
                let mut rw = arr.try_readwrite().map_err(|e| PyValueError::new_err(format!("out: {e}")))?;
                let buf = rw.as_slice_mut().map_err(|e| PyValueError::new_err(format!("out: {e}")))?;
                py.detach(|| problem_of(reference, spec, &pins).and_then(|(problem, _)| solve(&problem, buf))).map_err(to_py)?;
            }
            Ok(arr)
        }
        None => py
            .detach(|| {
                let (problem, _) = problem_of(reference, spec, &pins)?;
                let mut buf = vec![0.0; n * m];
                solve(&problem, &mut buf)?;
                Ok::<_, Error>(buf)
            })
            .map_err(to_py)
            .and_then(|buf| vec_to_2d(py, buf, m)),
    };
    let (p, t) = keep.into_parts();
    DEFORM_INPUT.with_borrow_mut(|(bp, bt)| (*bp, *bt) = (p, t));
    result
}

/// `out=` of [`deform`]: a float64, C-contiguous, writeable `(n, m)` array.
fn out_array<'py>(out: &Bound<'py, PyAny>, n: usize, m: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let Ok(arr) = out.cast::<PyArray2<f64>>() else {
        return Err(PyValueError::new_err(format!("out: expected a float64 numpy array of shape ({n}, {m})")));
    };
    if arr.shape() != [n, m] || !arr.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "out: expected a C-contiguous array of shape ({n}, {m}), got shape {:?}{}",
            arr.shape(),
            if arr.is_c_contiguous() { "" } else { " (not C-contiguous)" }
        )));
    }
    Ok(arr.clone())
}

thread_local! {
    /// The input buffers of the last `deform` call on this thread (points, times), reused by
    /// the next, so a repeated batch does not fault fresh pages in for its input copy.
    static DEFORM_INPUT: std::cell::RefCell<(Vec<f64>, Vec<f64>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// [`trajectory_arg`] into the thread's reused buffers (same checks, same trajectory).
fn reused_trajectory_arg(points: &Bound<'_, PyAny>, times: Option<&Bound<'_, PyAny>>, dt: f64) -> PyResult<Trajectory> {
    let points = f64_array(points, "points", 2, "(n, m)")?;
    let (n, m) = (points.shape()[0], points.shape()[1]);
    let (mut p, mut t) = DEFORM_INPUT.with_borrow_mut(std::mem::take);
    p.clear();
    p.extend_from_slice(points.as_slice());
    t.clear();
    match times {
        Some(times) => t.extend_from_slice(f64_array(times, "times", 1, "(n,)")?.as_slice()),
        None => {
            if !(dt.is_finite() && dt > 0.0 && (n.saturating_sub(1) as f64 * dt).is_finite()) {
                // equitemporal's own error for the step
                return Trajectory::equitemporal(p, m, dt).map_err(to_py);
            }
            t.extend((0..n).map(|i| i as f64 * dt));
        }
    }
    Trajectory::new(p, t, m).map_err(to_py)
}

/// The full ARAP optimisation (Sec. 2.5, minimises E2): operator L1, constraints exact.
#[pyfunction]
#[pyo3(signature = (points, constraints, *, max_iterations = 50, tolerance = 1e-9, times = None, dt = 1.0))]
fn arap<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    constraints: &Bound<'py, PyDict>,
    max_iterations: usize,
    tolerance: f64,
    times: Option<&Bound<'py, PyAny>>,
    dt: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let reference = trajectory_arg(points, "points", times, dt)?;
    let pins = pins_arg(Some(constraints))?;
    let r = py
        .detach(|| {
            let mut p = LteProblem::new(reference, OperatorSpec::laplacian())?;
            for (i, c) in &pins {
                p.pin(*i, c)?;
            }
            mimic_lte::arap_problem(&p, ArapOptions { max_iterations, tolerance })
        })
        .map_err(to_py)?;
    to_numpy(py, r.trajectory)
}

/// Multiresolution LTE (Sec. 2.7): ARAP on `support_points` support points, reconstruction of
/// the rest. `smoothing`: None, "sma" (moving average, `half_window`) or "fourier" (`keep`);
/// `reconstruction`: "slerp", "nlerp" or "affine" (3D). Returns `(trajectory, support)`.
#[pyfunction]
#[pyo3(signature = (points, constraints, *, support_points = 50, smoothing = Some("sma"), half_window = 2, keep = 0.1, reconstruction = "slerp", max_iterations = 200, tolerance = 1e-10, times = None, dt = 1.0))]
#[allow(clippy::too_many_arguments)]
fn multires<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    constraints: &Bound<'py, PyDict>,
    support_points: usize,
    smoothing: Option<&str>,
    half_window: usize,
    keep: f64,
    reconstruction: &str,
    max_iterations: usize,
    tolerance: f64,
    times: Option<&Bound<'py, PyAny>>,
    dt: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<usize>)> {
    let reference = trajectory_arg(points, "points", times, dt)?;
    let pins = pins_arg(Some(constraints))?;
    let smoothing = match smoothing.map(str::to_ascii_lowercase).as_deref() {
        None | Some("none") => Smoothing::None,
        Some("sma") | Some("moving_average") => Smoothing::MovingAverage { half_window },
        Some("fourier") | Some("fft") => Smoothing::Fourier { keep },
        Some(o) => {
            return Err(PyValueError::new_err(format!("smoothing '{o}' is unknown: expected None, 'sma' or 'fourier'")));
        }
    };
    let reconstruction = match reconstruction.to_ascii_lowercase().as_str() {
        "slerp" => Reconstruction::Laplacian(RotationInterp::Slerp),
        "nlerp" => Reconstruction::Laplacian(RotationInterp::Nlerp),
        "affine" => Reconstruction::Affine,
        o => {
            return Err(PyValueError::new_err(format!("reconstruction '{o}' is unknown: expected 'slerp', 'nlerp' or 'affine'")));
        }
    };
    let opts = MultiresOptions {
        support_points,
        smoothing,
        reconstruction,
        arap: ArapOptions { max_iterations, tolerance },
        condition_weights: None,
    };
    let r = py.detach(|| mimic_lte::multires::multires(&reference, &pins, &opts)).map_err(to_py)?;
    Ok((to_numpy(py, r.trajectory)?, r.support))
}

/// Spline LTE (Theorem 1): the minimum-acceleration (`kind="acceleration"`, cubic, L2) or
/// minimum-jerk (`"jerk"`, quintic, L3) deformation through `constraints`, sampled at the
/// reference times.
#[pyfunction]
#[pyo3(signature = (points, constraints, *, kind = "acceleration", times = None, dt = 1.0))]
fn spline<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    constraints: &Bound<'py, PyDict>,
    kind: &str,
    times: Option<&Bound<'py, PyAny>>,
    dt: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let reference = trajectory_arg(points, "points", times, dt)?;
    let pins = pins_arg(Some(constraints))?;
    let kind = match kind.to_ascii_lowercase().as_str() {
        "acceleration" | "cubic" => SplineKind::MinAcceleration,
        "jerk" | "quintic" => SplineKind::MinJerk,
        o => {
            return Err(PyValueError::new_err(format!("kind '{o}' is unknown: expected 'acceleration' or 'jerk'")));
        }
    };
    let t = py.detach(|| SplineLte::new(&reference, kind, &pins).map(|s| s.trajectory())).map_err(to_py)?;
    to_numpy(py, t)
}

/// The two trajectories of a similarity measure (same shape).
fn pair(a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<(Trajectory, Trajectory)> {
    Ok((trajectory_arg(a, "reference", None, 1.0)?, trajectory_arg(b, "deformed", None, 1.0)?))
}

/// E1 = `||L P_s - Delta||_F^2` (2.18), the change of the Laplacian coordinates (what LTE minimises).
#[pyfunction]
#[pyo3(signature = (reference, deformed, *, operator = None, umbrella = "uniform"))]
fn e1(reference: &Bound<'_, PyAny>, deformed: &Bound<'_, PyAny>, operator: Option<&Bound<'_, PyAny>>, umbrella: &str) -> PyResult<f64> {
    let spec = match operator {
        Some(o) => spec_arg(o, umbrella)?,
        None => OperatorSpec::single(Operator::GraphLaplacian(umbrella_arg(umbrella)?)),
    };
    let (r, d) = pair(reference, deformed)?;
    similarity::e1(&r, &d, &spec).map_err(to_py)
}

/// E2: the ARAP energy, edges against their best-rotated reference edges (Sec. 2.5).
#[pyfunction]
#[pyo3(signature = (reference, deformed, *, umbrella = "uniform"))]
fn e2(reference: &Bound<'_, PyAny>, deformed: &Bound<'_, PyAny>, umbrella: &str) -> PyResult<f64> {
    let u = umbrella_arg(umbrella)?;
    let (r, d) = pair(reference, deformed)?;
    similarity::e2(&r, &d, u).map_err(to_py)
}

/// E3: E2 with the best per-point scale as in (2.17).
#[pyfunction]
#[pyo3(signature = (reference, deformed, *, umbrella = "uniform"))]
fn e3(reference: &Bound<'_, PyAny>, deformed: &Bound<'_, PyAny>, umbrella: &str) -> PyResult<f64> {
    let u = umbrella_arg(umbrella)?;
    let (r, d) = pair(reference, deformed)?;
    similarity::e3(&r, &d, u).map_err(to_py)
}

/// E4 = `sum_i ||p_(i,s) - p_i||^2` (2.19).
#[pyfunction]
fn e4(reference: &Bound<'_, PyAny>, deformed: &Bound<'_, PyAny>) -> PyResult<f64> {
    let (r, d) = pair(reference, deformed)?;
    similarity::e4(&r, &d).map_err(to_py)
}

/// Adds the `lte` submodule to `_native` (and `LteError` to `_native` itself).
pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = parent.py();
    let m = PyModule::new(py, "lte")?;
    m.add_class::<PySolver>()?;
    m.add_function(wrap_pyfunction!(deform, &m)?)?;
    m.add_function(wrap_pyfunction!(arap, &m)?)?;
    m.add_function(wrap_pyfunction!(multires, &m)?)?;
    m.add_function(wrap_pyfunction!(spline, &m)?)?;
    m.add_function(wrap_pyfunction!(e1, &m)?)?;
    m.add_function(wrap_pyfunction!(e2, &m)?)?;
    m.add_function(wrap_pyfunction!(e3, &m)?)?;
    m.add_function(wrap_pyfunction!(e4, &m)?)?;
    m.add("LteError", py.get_type::<LteError>())?;
    parent.add("LteError", py.get_type::<LteError>())?;
    parent.add_submodule(&m)?;
    Ok(())
}
