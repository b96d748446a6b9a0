//! `mimic._native.mesh`: task-space distance meshes (`mimic-mesh`, thesis Sec. 3.6) from
//! Python: training and evaluating the continuous HMM over `(t, d)`, GMR over time, the
//! importance weights, the cost `c_cf` and the complexity reductions.
//!
//! Arrays are numpy float64 (a C-contiguous array is read in place, any other layout copied
//! once). A demonstration is a pair `(times (T,), meshes (T, m))`. Argument problems (not an
//! array, a wrong dtype or shape, NaN / inf, an empty input, a value out of range) raise
//! `ValueError` naming the argument (and the element, for a non-finite value); a training run
//! that breaks down numerically raises `mimic.MeshError`. Training, log-likelihoods over
//! arrays and batch regressions run with the GIL released.

use crate::numpy_util::{F64Array, f64_array, shape_str, vec_to_2d};
use mimic_mesh::MeshError as Error;
use mimic_mesh::cost::{self, Keep};
use mimic_mesh::gmr::{Gmr, GmrVariance};
use mimic_mesh::hmm::{self, Chmm, ChmmParameters, Demonstration, Topology, TrainOptions};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyTuple};

pyo3::create_exception!(
    mimic,
    MeshError,
    crate::MimicError,
    "A distance-mesh computation that broke down (a training run whose log-likelihood is not finite)."
);

/// A crate error as a Python exception; `what` (the argument) prefixes the message.
fn to_py(e: Error, what: Option<&str>) -> PyErr {
    let msg = match what {
        Some(w) => format!("{w}: {e}"),
        None => e.to_string(),
    };
    match e {
        Error::BadValue { what: "log-likelihood", .. } | Error::Kin(_) => MeshError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

/// `name[i, j]` of the flat index `k` of an array of shape `shape`.
fn index_str(name: &str, k: usize, shape: &[usize]) -> String {
    let mut idx = vec![0; shape.len()];
    let mut rest = k;
    for (d, &n) in shape.iter().enumerate().rev() {
        if n > 0 {
            idx[d] = rest % n;
            rest /= n;
        }
    }
    format!("{name}[{}]", idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", "))
}

/// `ValueError` naming the first non-finite element of `data` (shape `shape`), if any.
fn check_finite(name: &str, data: &[f64], shape: &[usize]) -> PyResult<()> {
    match data.iter().position(|x| !x.is_finite()) {
        Some(k) => Err(PyValueError::new_err(format!("{} = {}: expected a finite value", index_str(name, k, shape), data[k]))),
        None => Ok(()),
    }
}

/// A float64 array argument of `ndim` dimensions, every element finite.
fn finite_array<'py>(obj: &Bound<'py, PyAny>, name: &str, ndim: usize, layout: &str) -> PyResult<F64Array<'py>> {
    let a = f64_array(obj, name, ndim, layout)?;
    check_finite(name, a.as_slice(), a.shape())?;
    Ok(a)
}

/// `ValueError` unless the array `name` has exactly `shape`.
fn check_shape(name: &str, a: &F64Array<'_>, shape: &[usize], layout: &str) -> PyResult<()> {
    if a.shape() != shape {
        return Err(PyValueError::new_err(format!("{name}: expected shape {} {layout}, got {}", shape_str(shape), shape_str(a.shape()))));
    }
    Ok(())
}

/// The number of dimensions of a numpy array argument (`None` for anything else).
fn ndim_of(obj: &Bound<'_, PyAny>) -> Option<usize> {
    obj.cast::<PyUntypedArray>().ok().map(|a| a.ndim())
}

fn parse_topology(s: &str) -> PyResult<Topology> {
    match s.to_ascii_lowercase().replace(['_', ' '], "-").as_str() {
        "left-right" | "leftright" | "bakis" => Ok(Topology::LeftRight),
        "ergodic" => Ok(Topology::Ergodic),
        _ => Err(PyValueError::new_err(format!("topology '{s}' is unknown: expected 'left-right' or 'ergodic'"))),
    }
}

fn parse_variance(s: &str) -> PyResult<GmrVariance> {
    match s.to_ascii_lowercase().replace(['_', ' '], "-").as_str() {
        "calinon" => Ok(GmrVariance::Calinon),
        "total" | "total-variance" => Ok(GmrVariance::TotalVariance),
        _ => Err(PyValueError::new_err(format!("variance '{s}' is unknown: expected 'calinon' or 'total'"))),
    }
}

/// One demonstration, copied out of its arrays (so training may run without the GIL while
/// Python code holds the arrays).
struct OwnedDemo {
    times: Vec<f64>,
    meshes: Vec<f64>,
    dim: usize,
}

impl OwnedDemo {
    fn view(&self) -> Demonstration<'_> {
        Demonstration::new(&self.times, &self.meshes, self.dim).expect("checked when read")
    }
}

/// A demonstration `(times (T,), meshes (T, m))`, checked: shapes agree, `T >= 1`, `m >= 1`
/// (or `m == dim` when given), every value finite. `name` names it in messages.
fn demo_arg(times: &Bound<'_, PyAny>, meshes: &Bound<'_, PyAny>, name: &str, dim: Option<usize>) -> PyResult<OwnedDemo> {
    let tn = format!("{name} times");
    let mn = format!("{name} meshes");
    let t = finite_array(times, &tn, 1, "(T,)")?;
    let d = finite_array(meshes, &mn, 2, "(T, m)")?;
    let (len, m) = (d.shape()[0], d.shape()[1]);
    if t.shape()[0] == 0 {
        return Err(PyValueError::new_err(format!("{tn}: a demonstration needs at least one sample, got shape (0,)")));
    }
    if len != t.shape()[0] {
        return Err(PyValueError::new_err(format!(
            "{mn}: expected {} rows (one mesh per sample time), got shape {}",
            t.shape()[0],
            shape_str(d.shape())
        )));
    }
    match dim {
        Some(k) if k != m => {
            return Err(PyValueError::new_err(format!(
                "{mn}: expected shape ({len}, {k}) (mesh dimension {k}), got {}",
                shape_str(d.shape())
            )));
        }
        _ if m == 0 => return Err(PyValueError::new_err(format!("{mn}: the mesh dimension m is 0 (shape {})", shape_str(d.shape())))),
        _ => {}
    }
    Ok(OwnedDemo { times: t.into_vec(), meshes: d.into_vec(), dim: m })
}

/// The demonstrations argument: a non-empty sequence of `(times, meshes)` pairs of one mesh
/// dimension.
fn demos_arg(demos: &Bound<'_, PyAny>, dim: Option<usize>) -> PyResult<Vec<OwnedDemo>> {
    if demos.is_instance_of::<PyTuple>() && demos.len()? == 2 && ndim_of(&demos.get_item(0)?) == Some(1) {
        return Err(PyValueError::new_err(
            "demos: expected a list of (times, meshes) pairs, got one pair; wrap it in a list: [(times, meshes)]",
        ));
    }
    let items: Vec<Bound<'_, PyAny>> =
        demos.try_iter().map_err(|_| PyValueError::new_err("demos: expected a list of (times, meshes) pairs"))?.collect::<PyResult<_>>()?;
    if items.is_empty() {
        return Err(PyValueError::new_err("demos: no demonstrations given (an empty list)"));
    }
    let mut out: Vec<OwnedDemo> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let name = format!("demos[{i}]");
        let (t, d): (Bound<'_, PyAny>, Bound<'_, PyAny>) =
            item.extract().map_err(|_| PyValueError::new_err(format!("{name}: expected a (times, meshes) pair of numpy arrays")))?;
        let want = dim.or(out.first().map(|d| d.dim));
        out.push(demo_arg(&t, &d, &name, want)?);
    }
    Ok(out)
}

fn arr1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

fn arr2<'py>(py: Python<'py>, v: &[f64], cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    vec_to_2d(py, v.to_vec(), cols)
}

/// A query time: a float, or a 1-D float64 array of times.
enum Times {
    Scalar(f64),
    Array(Vec<f64>),
}

fn times_arg(t: &Bound<'_, PyAny>, name: &str) -> PyResult<Times> {
    match ndim_of(t) {
        Some(0) | None => {
            let v: f64 =
                t.extract().map_err(|_| PyValueError::new_err(format!("{name}: expected a float or a 1-D float64 array of times")))?;
            if !v.is_finite() {
                return Err(PyValueError::new_err(format!("{name} = {v}: expected a finite time")));
            }
            Ok(Times::Scalar(v))
        }
        Some(_) => Ok(Times::Array(finite_array(t, name, 1, "(n,)")?.into_vec())),
    }
}

/// A continuous HMM over time and distance mesh (thesis Sec. 3.6), `K` states over an
/// `m`-dimensional mesh, with its training report when it came from `Chmm.train`.
#[pyclass(name = "Chmm", module = "mimic.mesh", frozen)]
pub struct PyChmm {
    inner: Chmm,
    history: Vec<f64>,
    iterations: usize,
    converged: bool,
}

impl PyChmm {
    fn gmr(&self, variance: &str) -> PyResult<Gmr<'_>> {
        Ok(Gmr::new(&self.inner).with_variance(parse_variance(variance)?))
    }
}

/// One parameter array argument of `from_parameters`, checked against its shape.
fn param(obj: &Bound<'_, PyAny>, name: &str, shape: &[usize], layout: &str) -> PyResult<Vec<f64>> {
    let a = finite_array(obj, name, shape.len(), layout)?;
    check_shape(name, &a, shape, layout)?;
    Ok(a.into_vec())
}

#[pymethods]
impl PyChmm {
    /// Trains a CHMM on `demos` (a list of `(times (T,), meshes (T, m))` pairs, lengths may
    /// differ) by Baum-Welch from the equal-time-segment initialisation. Runs without the
    /// GIL. The model's `history` is the total log-likelihood per E-step (non-decreasing).
    #[staticmethod]
    #[pyo3(signature = (demos, *, states = 5, topology = "left-right", max_iter = 100, tol = 1e-6, var_floor_rel = 1e-4, var_floor_abs = 1e-8))]
    #[allow(clippy::too_many_arguments)]
    fn train(
        py: Python<'_>,
        demos: &Bound<'_, PyAny>,
        states: usize,
        topology: &str,
        max_iter: usize,
        tol: f64,
        var_floor_rel: f64,
        var_floor_abs: f64,
    ) -> PyResult<Self> {
        let topology = parse_topology(topology)?;
        if states == 0 {
            return Err(PyValueError::new_err("states: a CHMM needs at least one state, got 0"));
        }
        for (name, v) in [("tol", tol), ("var_floor_rel", var_floor_rel), ("var_floor_abs", var_floor_abs)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PyValueError::new_err(format!("{name} = {v}: expected a finite value >= 0")));
            }
        }
        let owned = demos_arg(demos, None)?;
        if let Some((i, d)) = owned.iter().enumerate().find(|(_, d)| d.times.len() < states) {
            return Err(PyValueError::new_err(format!(
                "demos[{i}]: {} samples, fewer than the {states} states (every state needs a time segment of every demonstration)",
                d.times.len()
            )));
        }
        let opts = TrainOptions { states, topology, max_iter, tol, var_floor_rel, var_floor_abs };
        let (inner, report) = py
            .detach(|| {
                let views: Vec<Demonstration<'_>> = owned.iter().map(OwnedDemo::view).collect();
                hmm::train(&views, &opts)
            })
            .map_err(|e| to_py(e, Some("train")))?;
        Ok(Self { inner, history: report.log_likelihood, iterations: report.iterations, converged: report.converged })
    }

    /// A model from its parameters (shapes `(K,)`, `(K, K)` and `(K, m)` as the properties of
    /// the same names), checked: distributions sum to 1, variances positive, every 2x2
    /// covariance positive definite. Such a model has an empty `history`.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    fn from_parameters(
        prior: &Bound<'_, PyAny>,
        transition: &Bound<'_, PyAny>,
        weight: &Bound<'_, PyAny>,
        mu_t: &Bound<'_, PyAny>,
        var_t: &Bound<'_, PyAny>,
        mu_s: &Bound<'_, PyAny>,
        cov_ts: &Bound<'_, PyAny>,
        var_s: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let pr = finite_array(prior, "prior", 1, "(K,)")?;
        let k = pr.shape()[0];
        if k == 0 {
            return Err(PyValueError::new_err("prior: a CHMM needs at least one state, got shape (0,)"));
        }
        let ms = finite_array(mu_s, "mu_s", 2, "(K, m)")?;
        let m = ms.shape()[1];
        if ms.shape()[0] != k || m == 0 {
            return Err(PyValueError::new_err(format!(
                "mu_s: expected shape ({k}, m) with m >= 1 (K = {k} from prior), got {}",
                shape_str(ms.shape())
            )));
        }
        let p = ChmmParameters {
            prior: pr.into_vec(),
            transition: param(transition, "transition", &[k, k], "(K, K)")?,
            weight: param(weight, "weight", &[k], "(K,)")?,
            mu_t: param(mu_t, "mu_t", &[k], "(K,)")?,
            var_t: param(var_t, "var_t", &[k], "(K,)")?,
            mu_s: ms.into_vec(),
            cov_ts: param(cov_ts, "cov_ts", &[k, m], "(K, m)")?,
            var_s: param(var_s, "var_s", &[k, m], "(K, m)")?,
        };
        let inner = Chmm::from_parameters(p).map_err(|e| to_py(e, Some("from_parameters")))?;
        Ok(Self { inner, history: Vec::new(), iterations: 0, converged: false })
    }

    /// `ln p(x_0, ..., x_{T-1} | model)` of one demonstration `(times (T,), meshes (T, m))`
    /// by the (log-space) forward algorithm.
    fn log_likelihood(&self, py: Python<'_>, times: &Bound<'_, PyAny>, meshes: &Bound<'_, PyAny>) -> PyResult<f64> {
        let d = demo_arg(times, meshes, "demonstration", Some(self.inner.dim()))?;
        let model = &self.inner;
        py.detach(|| model.log_likelihood(&d.view())).map_err(|e| to_py(e, None))
    }

    /// `sum` of `log_likelihood` over a list of `(times, meshes)` pairs (what training
    /// maximises; `history[-1]` on the training demonstrations).
    fn score(&self, py: Python<'_>, demos: &Bound<'_, PyAny>) -> PyResult<f64> {
        let owned = demos_arg(demos, Some(self.inner.dim()))?;
        let model = &self.inner;
        py.detach(|| owned.iter().map(|d| model.log_likelihood(&d.view())).sum::<Result<f64, Error>>()).map_err(|e| to_py(e, None))
    }

    /// `ln b_g(t, d)`: the log emission density of state `g` at the sample `(t, d (m,))`.
    fn log_emission(&self, g: usize, t: f64, d: &Bound<'_, PyAny>) -> PyResult<f64> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!("t = {t}: expected a finite time")));
        }
        let d = finite_array(d, "d", 1, "(m,)")?;
        check_shape("d", &d, &[self.inner.dim()], "(m,)")?;
        self.inner.log_emission(g, t, d.as_slice()).map_err(|e| to_py(e, None))
    }

    /// GMR over time: `(d_hat, var)`, the reference mesh and its variance (the diagonal of
    /// `Sigma_s,t`), each `(m,)` for a float `t` or `(n, m)` for an array of `n` times.
    /// `variance`: "calinon" (`sum h_g^2 sigma_g^2`, the default) or "total" (the variance
    /// of the conditional mixture).
    #[pyo3(signature = (t, *, variance = "calinon"))]
    fn regress<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>, variance: &str) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let gmr = self.gmr(variance)?;
        let m = self.inner.dim();
        match times_arg(t, "t")? {
            Times::Scalar(t) => {
                let (mut d, mut v) = (vec![0.0; m], vec![0.0; m]);
                gmr.regress(t, &mut d, &mut v).map_err(|e| to_py(e, Some("t")))?;
                Ok((PyArray1::from_vec(py, d).into_any(), PyArray1::from_vec(py, v).into_any()))
            }
            Times::Array(ts) => {
                let (d, v) = py
                    .detach(|| {
                        let (mut d, mut v) = (vec![0.0; ts.len() * m], vec![0.0; ts.len() * m]);
                        for (j, &t) in ts.iter().enumerate() {
                            gmr.regress(t, &mut d[j * m..(j + 1) * m], &mut v[j * m..(j + 1) * m])?;
                        }
                        Ok((d, v))
                    })
                    .map_err(|e| to_py(e, Some("t")))?;
                Ok((vec_to_2d(py, d, m)?.into_any(), vec_to_2d(py, v, m)?.into_any()))
            }
        }
    }

    /// The GMR responsibilities `h_g(t) ∝ w_g N(t; mu_t,g, var_t,g)`: `(K,)` for a float,
    /// `(n, K)` for an array of times.
    fn responsibilities<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let gmr = Gmr::new(&self.inner);
        let k = self.inner.states();
        match times_arg(t, "t")? {
            Times::Scalar(t) => {
                let mut h = vec![0.0; k];
                gmr.responsibilities(t, &mut h).map_err(|e| to_py(e, Some("t")))?;
                Ok(PyArray1::from_vec(py, h).into_any())
            }
            Times::Array(ts) => {
                let mut h = vec![0.0; ts.len() * k];
                for (j, &t) in ts.iter().enumerate() {
                    gmr.responsibilities(t, &mut h[j * k..(j + 1) * k]).map_err(|e| to_py(e, Some("t")))?;
                }
                Ok(vec_to_2d(py, h, k)?.into_any())
            }
        }
    }

    /// The number of states `K`.
    #[getter]
    fn states(&self) -> usize {
        self.inner.states()
    }
    /// The mesh dimension `m`.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    /// Initial state probabilities `pi`, `(K,)`.
    #[getter]
    fn prior<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.parameters().prior)
    }
    /// Transition probabilities `a[g, h] = P(h next | g now)`, `(K, K)`.
    #[getter]
    fn transition<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        arr2(py, &self.inner.parameters().transition, self.inner.states())
    }
    /// State weights `w` (the GMR mixing weights), `(K,)`.
    #[getter]
    fn weight<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.parameters().weight)
    }
    /// Temporal means `mu_t`, `(K,)`.
    #[getter]
    fn mu_t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.parameters().mu_t)
    }
    /// Temporal variances `Sigma_t`, `(K,)`.
    #[getter]
    fn var_t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.parameters().var_t)
    }
    /// Spatial means `mu_s`, `(K, m)`.
    #[getter]
    fn mu_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        arr2(py, &self.inner.parameters().mu_s, self.inner.dim())
    }
    /// Temporal-spatial covariances `Sigma_ts`, `(K, m)`.
    #[getter]
    fn cov_ts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        arr2(py, &self.inner.parameters().cov_ts, self.inner.dim())
    }
    /// Spatial variances `Sigma_s`, `(K, m)`.
    #[getter]
    fn var_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        arr2(py, &self.inner.parameters().var_s, self.inner.dim())
    }
    /// The total log-likelihood of the training demonstrations at each E-step (entry 0 the
    /// initial model's, the last this model's); empty for a model made by `from_parameters`.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.history)
    }
    /// The number of Baum-Welch M-steps training did (0 for `from_parameters`).
    #[getter]
    fn iterations(&self) -> usize {
        self.iterations
    }
    /// Whether training met its convergence test (rather than reaching `max_iter`).
    #[getter]
    fn converged(&self) -> bool {
        self.converged
    }

    /// The parameters as a dict of arrays, the keyword arguments of `from_parameters`.
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("prior", self.prior(py))?;
        d.set_item("transition", self.transition(py)?)?;
        d.set_item("weight", self.weight(py))?;
        d.set_item("mu_t", self.mu_t(py))?;
        d.set_item("var_t", self.var_t(py))?;
        d.set_item("mu_s", self.mu_s(py)?)?;
        d.set_item("cov_ts", self.cov_ts(py)?)?;
        d.set_item("var_s", self.var_s(py)?)?;
        Ok(d)
    }

    /// Pickles as `from_parameters` (the training report is not kept).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let ctor = slf.get_type().getattr("from_parameters")?;
        let args = PyTuple::new(
            py,
            [
                me.prior(py).into_any(),
                me.transition(py)?.into_any(),
                me.weight(py).into_any(),
                me.mu_t(py).into_any(),
                me.var_t(py).into_any(),
                me.mu_s(py)?.into_any(),
                me.cov_ts(py)?.into_any(),
                me.var_s(py)?.into_any(),
            ],
        )?;
        Ok((ctor, args))
    }

    fn __repr__(&self) -> String {
        let ll = self.history.last().map(|l| format!(", log_likelihood={l:.6e}")).unwrap_or_default();
        format!("Chmm(states={}, dim={}, iterations={}{ll})", self.inner.states(), self.inner.dim(), self.iterations)
    }
}

/// `W_t`: `w[i] = max(min_j var[j] / var[i], floor)`, the inverse GMR variance normalised
/// to a largest weight of 1 with a floor in [0, 1]. `var` is `(m,)`, or `(n, m)` for one
/// weight vector per row (time step).
#[pyfunction]
#[pyo3(signature = (var, floor = 0.0))]
fn weights_from_variance<'py>(py: Python<'py>, var: &Bound<'py, PyAny>, floor: f64) -> PyResult<Bound<'py, PyAny>> {
    if !(0.0..=1.0).contains(&floor) {
        return Err(PyValueError::new_err(format!("floor = {floor}: expected a value in [0, 1]")));
    }
    let two_d = ndim_of(var) == Some(2);
    let a = if two_d { finite_array(var, "var", 2, "(n, m)")? } else { finite_array(var, "var", 1, "(m,)")? };
    let shape = a.shape().to_vec();
    let m = *shape.last().expect("1-D or 2-D");
    if m == 0 {
        return Err(PyValueError::new_err(format!("var: no mesh elements (shape {})", shape_str(&shape))));
    }
    let v = a.as_slice();
    if let Some(k) = v.iter().position(|&x| x <= 0.0) {
        return Err(PyValueError::new_err(format!("{} = {}: expected a variance > 0", index_str("var", k, &shape), v[k])));
    }
    let mut w = vec![0.0; v.len()];
    for (row, out) in v.chunks(m).zip(w.chunks_mut(m)) {
        cost::weights_from_variance(row, floor, out).map_err(|e| to_py(e, Some("var")))?;
    }
    Ok(if two_d { vec_to_2d(py, w, m)?.into_any() } else { PyArray1::from_vec(py, w).into_any() })
}

/// The three 1-D mesh arguments of the cost, checked: same shape `(m,)`, finite.
fn cost_args<'py>(
    d_tilde: &Bound<'py, PyAny>,
    d_hat: &Bound<'py, PyAny>,
    w: &Bound<'py, PyAny>,
) -> PyResult<(F64Array<'py>, F64Array<'py>, F64Array<'py>)> {
    let dt = finite_array(d_tilde, "d_tilde", 1, "(m,)")?;
    let m = dt.shape()[0];
    let dh = finite_array(d_hat, "d_hat", 1, "(m,)")?;
    check_shape("d_hat", &dh, &[m], "(m,) like d_tilde")?;
    let w = finite_array(w, "w", 1, "(m,)")?;
    check_shape("w", &w, &[m], "(m,) like d_tilde")?;
    Ok((dt, dh, w))
}

/// `c_cf = sum_i w[i] ((d_tilde[i] - d_hat[i]) / d_hat[i])^2`; with `grad=True` the pair
/// `(c_cf, dc_cf/dd_tilde)`. Elements of weight 0 take no part (and may have `d_hat = 0`).
#[pyfunction]
#[pyo3(signature = (d_tilde, d_hat, w, *, grad = false))]
fn cost_cf<'py>(
    py: Python<'py>,
    d_tilde: &Bound<'py, PyAny>,
    d_hat: &Bound<'py, PyAny>,
    w: &Bound<'py, PyAny>,
    grad: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let (dt, dh, w) = cost_args(d_tilde, d_hat, w)?;
    if grad {
        let mut g = vec![0.0; w.as_slice().len()];
        let c = cost::cost_cf(dt.as_slice(), dh.as_slice(), w.as_slice(), Some(&mut g)).map_err(|e| to_py(e, None))?;
        Ok(PyTuple::new(py, [PyFloat::new(py, c).into_any(), PyArray1::from_vec(py, g).into_any()])?.into_any())
    } else {
        let c = cost::cost_cf(dt.as_slice(), dh.as_slice(), w.as_slice(), None).map_err(|e| to_py(e, None))?;
        Ok(PyFloat::new(py, c).into_any())
    }
}

/// Two 1-D arrays (the residual and its row scales).
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// `c_cf` as a least-squares residual: `(r, scale)` with `r[i] = sqrt(w[i]) (d_tilde[i] -
/// d_hat[i]) / d_hat[i]` (so `c_cf = |r|^2`) and `scale[i] = sqrt(w[i]) / d_hat[i] =
/// dr[i]/dd_tilde[i]`; both 0 where `w[i] = 0`.
#[pyfunction]
fn weighted_residual<'py>(
    py: Python<'py>,
    d_tilde: &Bound<'py, PyAny>,
    d_hat: &Bound<'py, PyAny>,
    w: &Bound<'py, PyAny>,
) -> PyResult<ArrayPair<'py>> {
    let (dt, dh, w) = cost_args(d_tilde, d_hat, w)?;
    let m = w.as_slice().len();
    let (mut r, mut s) = (vec![0.0; m], vec![0.0; m]);
    cost::weighted_residual(dt.as_slice(), dh.as_slice(), w.as_slice(), &mut r, &mut s).map_err(|e| to_py(e, None))?;
    Ok((PyArray1::from_vec(py, r), PyArray1::from_vec(py, s)))
}

/// The relative deviation `(d_tilde - d_hat) / d_hat`, `(m,)`.
#[pyfunction]
fn relative_deviation<'py>(py: Python<'py>, d_tilde: &Bound<'py, PyAny>, d_hat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let dt = finite_array(d_tilde, "d_tilde", 1, "(m,)")?;
    let dh = finite_array(d_hat, "d_hat", 1, "(m,)")?;
    check_shape("d_hat", &dh, dt.shape(), "(m,) like d_tilde")?;
    let mut out = vec![0.0; dt.as_slice().len()];
    cost::relative_deviation(dt.as_slice(), dh.as_slice(), &mut out).map_err(|e| to_py(e, Some("d_hat")))?;
    Ok(PyArray1::from_vec(py, out))
}

/// `keep`: an int (a count) or a float in [0, 1] (a fraction).
fn keep_arg(keep: &Bound<'_, PyAny>) -> PyResult<Keep> {
    const WANT: &str = "keep: expected an int (a count) or a float in [0, 1] (a fraction)";
    if keep.is_instance_of::<PyBool>() {
        return Err(PyValueError::new_err(format!("{WANT}, got a bool")));
    }
    if keep.is_instance_of::<PyFloat>() {
        return Ok(Keep::Fraction(keep.extract()?));
    }
    // Python ints and numpy integers (through __index__).
    let n: i64 = keep.extract().map_err(|_| PyValueError::new_err(WANT))?;
    usize::try_from(n).map(Keep::Count).map_err(|_| PyValueError::new_err(format!("keep = {n}: expected a count >= 0")))
}

fn index_array<'py>(py: Python<'py>, idx: &[usize]) -> Bound<'py, PyArray1<i64>> {
    PyArray1::from_vec(py, idx.iter().map(|&i| i as i64).collect())
}

/// The indices (ascending, int64) of the `keep` largest weights of `w` `(M,)` (ties: the
/// lower index). `keep` is a count or a fraction of `M`.
#[pyfunction]
fn select_largest<'py>(py: Python<'py>, w: &Bound<'py, PyAny>, keep: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let w = finite_array(w, "w", 1, "(M,)")?;
    let keep = keep_arg(keep)?;
    let idx = cost::select_largest(w.as_slice(), keep).map_err(|e| to_py(e, Some("select_largest")))?;
    Ok(index_array(py, &idx))
}

/// The point pairs `(i, j)`, `i < j`, of the elements of the mesh of `n` points in mesh
/// order (row-major over the strict upper triangle).
fn pairs_of(n: usize) -> Vec<(u32, u32)> {
    (0..n as u32).flat_map(|i| (i + 1..n as u32).map(move |j| (i, j))).collect()
}

/// The reference points, the element pairs and the weights of a spring reduction.
type SpringArgs = (Vec<Vector3<f64>>, Vec<(u32, u32)>, Vec<f64>);

/// The reference points `(n, 3)` and weights `(n(n-1)/2,)` of a spring reduction.
fn springs_args(points: &Bound<'_, PyAny>, w: &Bound<'_, PyAny>) -> PyResult<SpringArgs> {
    let p = finite_array(points, "points", 2, "(n, 3)")?;
    if p.shape()[1] != 3 || p.shape()[0] < 2 {
        return Err(PyValueError::new_err(format!("points: expected shape (n, 3) with n >= 2, got {}", shape_str(p.shape()))));
    }
    let n = p.shape()[0];
    let pts: Vec<Vector3<f64>> = p.as_slice().chunks(3).map(Vector3::from_column_slice).collect();
    let w = finite_array(w, "w", 1, "(M,)")?;
    let mm = n * (n - 1) / 2;
    check_shape("w", &w, &[mm], &format!("(one weight per element of the mesh of {n} points, n(n-1)/2 = {mm})"))?;
    Ok((pts, pairs_of(n), w.into_vec()))
}

fn spring_cost_dict<'py>(py: Python<'py>, c: &cost::SpringCost) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("c_r", c.c_r)?;
    d.set_item("singular_points", c.singular_points)?;
    d.set_item("finite_sum", c.finite_sum)?;
    Ok(d)
}

/// The spring reduction (thesis (3.25), `c_r`): greedy backward elimination down to `keep`
/// elements of the mesh of `points` `(n, 3)` (the reference points) with weights `w`
/// `(n(n-1)/2,)` in mesh order. A dict with `kept`, `removal_order` (int64 arrays), `c_r`,
/// `singular_points`, `finite_sum`. Runs without the GIL.
#[pyfunction]
fn select_springs<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    w: &Bound<'py, PyAny>,
    keep: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (pts, pairs, w) = springs_args(points, w)?;
    let keep = keep_arg(keep)?;
    let sel = py.detach(|| cost::select_springs(&pts, &pairs, &w, keep)).map_err(|e| to_py(e, Some("select_springs")))?;
    let d = spring_cost_dict(py, &sel.cost)?;
    d.set_item("kept", index_array(py, &sel.kept))?;
    d.set_item("removal_order", index_array(py, &sel.removal_order))?;
    Ok(d)
}

/// The spring-volume cost (3.25) of the elements `kept` (int indices) of the mesh of
/// `points` `(n, 3)` with weights `w`: a dict with `c_r` (inf when a point is not held in
/// all three directions), `singular_points` and `finite_sum`.
#[pyfunction]
fn spring_cost<'py>(py: Python<'py>, points: &Bound<'py, PyAny>, w: &Bound<'py, PyAny>, kept: Vec<usize>) -> PyResult<Bound<'py, PyDict>> {
    let (pts, pairs, w) = springs_args(points, w)?;
    let c = cost::spring_cost(&pts, &pairs, &w, &kept).map_err(|e| to_py(e, Some("kept")))?;
    spring_cost_dict(py, &c)
}

/// The distance mesh of a point set: `points` `(n, dim)` gives `d` `(n(n-1)/2,)`, the
/// distances of the pairs `(i, j)`, `i < j`, in row-major order over the strict upper
/// triangle (the order of the crate's `DistanceMesh`); `points` `(T, n, dim)` gives one mesh
/// per row, `(T, n(n-1)/2)`.
#[pyfunction]
fn distance_mesh<'py>(py: Python<'py>, points: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let three_d = ndim_of(points) == Some(3);
    let p = if three_d { finite_array(points, "points", 3, "(T, n, dim)")? } else { finite_array(points, "points", 2, "(n, dim)")? };
    let shape = p.shape().to_vec();
    let (n, dim) = (shape[shape.len() - 2], shape[shape.len() - 1]);
    if n < 2 || dim == 0 {
        return Err(PyValueError::new_err(format!(
            "points: a distance mesh needs n >= 2 points of dim >= 1, got shape {}",
            shape_str(&shape)
        )));
    }
    let pairs = pairs_of(n);
    let mm = pairs.len();
    let data = p.as_slice();
    let mut d = Vec::with_capacity(data.len() / (n * dim) * mm);
    for frame in data.chunks(n * dim) {
        for &(i, j) in &pairs {
            let (a, b) = (&frame[i as usize * dim..(i as usize + 1) * dim], &frame[j as usize * dim..(j as usize + 1) * dim]);
            d.push(a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt());
        }
    }
    Ok(if three_d { vec_to_2d(py, d, mm)?.into_any() } else { PyArray1::from_vec(py, d).into_any() })
}

/// The point pairs `(i, j)` of the elements of the mesh of `n` points, int64 `(n(n-1)/2, 2)`.
#[pyfunction]
fn mesh_pairs(py: Python<'_>, n: usize) -> PyResult<Bound<'_, PyArray2<i64>>> {
    let flat: Vec<i64> = pairs_of(n).iter().flat_map(|&(i, j)| [i as i64, j as i64]).collect();
    let rows = flat.len() / 2;
    PyArray1::from_vec(py, flat).reshape([rows, 2])
}

/// Adds the `mesh` submodule to `_native` (and `MeshError` to `_native` itself).
pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = parent.py();
    let m = PyModule::new(py, "mesh")?;
    m.add_class::<PyChmm>()?;
    m.add_function(wrap_pyfunction!(weights_from_variance, &m)?)?;
    m.add_function(wrap_pyfunction!(cost_cf, &m)?)?;
    m.add_function(wrap_pyfunction!(weighted_residual, &m)?)?;
    m.add_function(wrap_pyfunction!(relative_deviation, &m)?)?;
    m.add_function(wrap_pyfunction!(select_largest, &m)?)?;
    m.add_function(wrap_pyfunction!(select_springs, &m)?)?;
    m.add_function(wrap_pyfunction!(spring_cost, &m)?)?;
    m.add_function(wrap_pyfunction!(distance_mesh, &m)?)?;
    m.add_function(wrap_pyfunction!(mesh_pairs, &m)?)?;
    m.add("MeshError", py.get_type::<MeshError>())?;
    parent.add("MeshError", py.get_type::<MeshError>())?;
    parent.add_submodule(&m)?;
    Ok(())
}
