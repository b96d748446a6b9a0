"""The Python bindings of mimic-mesh (`mimic.mesh`, engine/py/src/mesh.rs).

The references are written here in numpy from the model's parameters read back through
Python, independently of the crate: a log-space forward algorithm with the factorised
emission of the CHMM,

    b_g(t, d) = N(t; mu_t, S_t) * prod_i N(d_i; mu_s,i + S_ts,i/S_t (t - mu_t), S_s,i - S_ts,i^2/S_t),

GMR over time as a mixture computed by hand (both variance forms), the weights, the cost
c_cf with its gradient (and finite differences), and the point-set distance mesh.
"""

import pickle
import threading
import time

import numpy as np
import pytest

import mimic
from mimic import mesh

# --- data ----------------------------------------------------------------------------------


def demonstrations(n_demos=4, m=3, seed=7, lengths=(60, 75, 50, 90)):
    """Noisy, slightly time-warped copies of one smooth mesh trajectory of `m` elements
    (positive, like distances), of different lengths."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n_demos):
        T = lengths[k % len(lengths)]
        t = np.linspace(0.0, 2.0, T)
        s = t * (1.0 + 0.05 * rng.standard_normal())
        cols = [1.0 + 0.3 * i + 0.4 * np.sin((i + 1) * s + 0.2 * i) for i in range(m)]
        d = np.column_stack(cols) + 0.02 * rng.standard_normal((T, m))
        out.append((t, d))
    return out


@pytest.fixture(scope="module")
def demos():
    return demonstrations()


@pytest.fixture(scope="module")
def model(demos):
    return mesh.Chmm.train(demos, states=5, topology="left-right", max_iter=60, tol=1e-9)


# --- independent numpy references --------------------------------------------------------


def log_norm_pdf(x, mu, var):
    return -0.5 * (np.log(2.0 * np.pi * var) + (x - mu) ** 2 / var)


def log_emissions(p, times, meshes):
    """ln b_g(t_j, d_j), (T, K), from the parameter dict."""
    mu_t, var_t = p["mu_t"], p["var_t"]  # (K,)
    mu_s, cov_ts, var_s = p["mu_s"], p["cov_ts"], p["var_s"]  # (K, m)
    dt = times[:, None] - mu_t[None, :]  # (T, K)
    lb = log_norm_pdf(times[:, None], mu_t[None, :], var_t[None, :])
    slope = cov_ts / var_t[:, None]
    cvar = var_s - cov_ts**2 / var_t[:, None]
    cmean = mu_s[None, :, :] + slope[None, :, :] * dt[:, :, None]  # (T, K, m)
    lb += log_norm_pdf(meshes[:, None, :], cmean, cvar[None, :, :]).sum(axis=2)
    return lb


def logsumexp(a, axis=None):
    mx = np.max(a, axis=axis, keepdims=True)
    mx = np.where(np.isfinite(mx), mx, 0.0)
    with np.errstate(divide="ignore"):
        out = mx + np.log(np.sum(np.exp(a - mx), axis=axis, keepdims=True))
    return np.squeeze(out, axis=axis) if axis is not None else out.item()


def forward_log_likelihood(p, times, meshes):
    """ln p(X | model) by the forward algorithm in log space."""
    lb = log_emissions(p, times, meshes)
    with np.errstate(divide="ignore"):
        ln_pi, ln_a = np.log(p["prior"]), np.log(p["transition"])
    la = ln_pi + lb[0]
    for j in range(1, len(times)):
        la = logsumexp(la[:, None] + ln_a, axis=0) + lb[j]
    return logsumexp(la)


def gmr_by_hand(p, t, variance="calinon"):
    """d_hat (m,), var (m,) of time-based GMR at the time t."""
    w, mu_t, var_t = p["weight"], p["mu_t"], p["var_t"]
    mu_s, cov_ts, var_s = p["mu_s"], p["cov_ts"], p["var_s"]
    lh = np.log(w) + log_norm_pdf(t, mu_t, var_t)
    h = np.exp(lh - logsumexp(lh))
    means = mu_s + cov_ts / var_t[:, None] * (t - mu_t)[:, None]  # (K, m)
    cvar = var_s - cov_ts**2 / var_t[:, None]
    d_hat = h @ means
    if variance == "calinon":
        var = (h**2) @ cvar
    else:
        var = h @ (cvar + means**2) - d_hat**2
    return d_hat, var, h


# --- training and the forward algorithm ----------------------------------------------------


def test_parameters_have_their_shapes_and_are_distributions(model):
    K, m = model.states, model.dim
    assert (K, m) == (5, 3)
    p = model.parameters()
    shapes = {"prior": (K,), "transition": (K, K), "weight": (K,), "mu_t": (K,), "var_t": (K,), "mu_s": (K, m), "cov_ts": (K, m), "var_s": (K, m)}
    for name, shape in shapes.items():
        assert p[name].shape == shape and p[name].dtype == np.float64, name
        np.testing.assert_array_equal(getattr(model, name), p[name])
    np.testing.assert_allclose(p["prior"].sum(), 1.0, atol=1e-12)
    np.testing.assert_allclose(p["weight"].sum(), 1.0, atol=1e-12)
    np.testing.assert_allclose(p["transition"].sum(axis=1), 1.0, atol=1e-12)
    assert np.all(p["var_t"] > 0)
    assert np.all(p["var_s"] - p["cov_ts"] ** 2 / p["var_t"][:, None] > 0)
    # left-right: starts in state 0, moves only forward by at most one state
    assert p["prior"][0] == 1.0
    assert np.all(np.triu(p["transition"], 2) == 0) and np.all(np.tril(p["transition"], -1) == 0)
    # states ordered in time
    assert np.all(np.diff(p["mu_t"]) > 0)


def test_log_likelihood_matches_a_numpy_forward_algorithm(model, demos):
    p = model.parameters()
    for t, d in demos:
        ref = forward_log_likelihood(p, t, d)
        assert model.log_likelihood(t, d) == pytest.approx(ref, rel=1e-11, abs=1e-9)
    # a demonstration the model was not trained on, of another length
    t, d = demonstrations(n_demos=1, seed=99, lengths=(41,))[0]
    assert model.log_likelihood(t, d) == pytest.approx(forward_log_likelihood(p, t, d), rel=1e-11, abs=1e-9)
    # a non-contiguous view is read (copied) the same
    dd = np.asfortranarray(d)
    assert model.log_likelihood(t, dd) == model.log_likelihood(t, d)


def test_ergodic_model_matches_the_forward_algorithm(demos):
    model = mesh.Chmm.train(demos, states=4, topology="ergodic", max_iter=25)
    p = model.parameters()
    assert np.all(p["transition"] > 0) or model.iterations > 0
    for t, d in demos[:2]:
        assert model.log_likelihood(t, d) == pytest.approx(forward_log_likelihood(p, t, d), rel=1e-11, abs=1e-9)


def test_log_emission_matches_numpy(model, demos):
    p = model.parameters()
    t, d = demos[1]
    lb = log_emissions(p, t, d)
    for j in (0, 17, len(t) - 1):
        for g in range(model.states):
            assert model.log_emission(g, float(t[j]), d[j]) == pytest.approx(lb[j, g], rel=1e-12, abs=1e-10)


@pytest.mark.parametrize("topology", ["left-right", "ergodic"])
@pytest.mark.parametrize("states", [1, 3, 6])
def test_training_history_never_decreases(demos, topology, states):
    model = mesh.Chmm.train(demos, states=states, topology=topology, max_iter=40, tol=0.0)
    h = model.history
    assert h.dtype == np.float64 and h.ndim == 1 and len(h) >= 2
    assert np.all(np.isfinite(h))
    assert np.all(np.diff(h) >= -1e-9 * np.maximum(1.0, np.abs(h[1:]))), np.diff(h)
    if states == 1:
        # one state: the initialisation is already the maximum-likelihood Gaussian
        np.testing.assert_allclose(h, h[0], rtol=1e-12)
    else:
        assert h[-1] > h[0]
    # the returned model is the one of the last entry
    assert model.score(demos) == pytest.approx(h[-1], rel=1e-12)
    assert len(h) == model.iterations + 1


def test_training_report(demos):
    short = mesh.Chmm.train(demos, states=3, max_iter=2, tol=0.0)
    assert len(short.history) == 2 and short.iterations == 1 and not short.converged
    done = mesh.Chmm.train(demos, states=3, max_iter=500, tol=1e-6)
    assert done.converged and done.iterations < 499
    assert "Chmm(states=3, dim=3" in repr(done)


def test_from_parameters_round_trip_and_pickle(model, demos):
    again = mesh.Chmm.from_parameters(**model.parameters())
    assert again.history.shape == (0,) and again.iterations == 0
    t, d = demos[0]
    assert again.log_likelihood(t, d) == model.log_likelihood(t, d)
    loaded = pickle.loads(pickle.dumps(model))
    assert loaded.log_likelihood(t, d) == model.log_likelihood(t, d)
    for name in ("prior", "transition", "mu_s", "var_s"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(model, name))


def test_training_releases_the_gil():
    demos = demonstrations(n_demos=3, m=60, lengths=(400, 450, 500))
    start = time.perf_counter()
    mesh.Chmm.train(demos, states=8, max_iter=40, tol=0.0)
    alone = time.perf_counter() - start
    ticks = 0
    th = threading.Thread(target=lambda: mesh.Chmm.train(demos, states=8, max_iter=40, tol=0.0))
    th.start()
    while th.is_alive():
        ticks += 1
        time.sleep(0.001)
    th.join()
    # with the GIL held the main thread could not tick while the training ran
    # (it ticks about once a millisecond without the GIL; the bound leaves room for a loaded machine)
    assert ticks >= max(5, int(0.05 * alone / 0.001)), (ticks, alone)


# --- GMR -----------------------------------------------------------------------------------


def known_model():
    """Three states over (t, d) in 2 dimensions, parameters chosen by hand."""
    return dict(
        prior=np.array([1.0, 0.0, 0.0]),
        transition=np.array([[0.9, 0.1, 0.0], [0.0, 0.8, 0.2], [0.0, 0.0, 1.0]]),
        weight=np.array([0.3, 0.5, 0.2]),
        mu_t=np.array([0.2, 0.5, 0.9]),
        var_t=np.array([0.01, 0.02, 0.015]),
        mu_s=np.array([[1.0, 2.0], [1.5, 1.8], [0.7, 2.5]]),
        cov_ts=np.array([[0.005, -0.002], [0.0, 0.004], [-0.003, 0.001]]),
        var_s=np.array([[0.01, 0.03], [0.02, 0.01], [0.004, 0.02]]),
    )


@pytest.mark.parametrize("variance", ["calinon", "total"])
def test_gmr_matches_a_mixture_by_hand(variance):
    p = known_model()
    model = mesh.Chmm.from_parameters(**p)
    for t in (0.0, 0.2, 0.35, 0.5, 0.71, 0.9, 1.3):
        d_hat, var = model.regress(t, variance=variance)
        ref_d, ref_v, h = gmr_by_hand(p, t, variance)
        np.testing.assert_allclose(d_hat, ref_d, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(var, ref_v, rtol=1e-10, atol=1e-15)
        np.testing.assert_allclose(model.responsibilities(t), h, rtol=1e-12, atol=1e-15)
    # an array of times gives one row per time, equal to the scalar calls
    ts = np.linspace(-0.2, 1.2, 29)
    D, V = model.regress(ts, variance=variance)
    assert D.shape == V.shape == (29, 2)
    for j, t in enumerate(ts):
        d, v = model.regress(float(t), variance=variance)
        np.testing.assert_array_equal(D[j], d)
        np.testing.assert_array_equal(V[j], v)
    assert model.responsibilities(ts).shape == (29, 3)


def test_gmr_reproduces_a_single_gaussian_conditional_mean():
    # one state: GMR is the conditional of the 2-D Gaussian, d = mu_s + S_ts/S_t (t - mu_t)
    p = dict(
        prior=np.array([1.0]),
        transition=np.array([[1.0]]),
        weight=np.array([1.0]),
        mu_t=np.array([1.0]),
        var_t=np.array([0.25]),
        mu_s=np.array([[3.0, -1.0]]),
        cov_ts=np.array([[0.1, -0.05]]),
        var_s=np.array([[0.2, 0.5]]),
    )
    model = mesh.Chmm.from_parameters(**p)
    d, v = model.regress(1.5)
    np.testing.assert_allclose(d, [3.0 + 0.4 * 0.5, -1.0 - 0.2 * 0.5], rtol=1e-14)
    np.testing.assert_allclose(v, [0.2 - 0.01 / 0.25, 0.5 - 0.0025 / 0.25], rtol=1e-13)


def test_gmr_of_a_trained_model_follows_the_demonstrations(model, demos):
    t = demos[0][0]
    d_hat, var = model.regress(t, variance="total")
    mean = np.mean([np.interp(t, tt, dd[:, i]) for tt, dd in demos for i in range(1)], axis=0)
    assert np.max(np.abs(d_hat[:, 0] - mean)) < 0.15
    assert np.all(var > 0)
    ref_d, ref_v, _ = gmr_by_hand(model.parameters(), float(t[10]), "total")
    np.testing.assert_allclose(d_hat[10], ref_d, rtol=1e-12)
    np.testing.assert_allclose(var[10], ref_v, rtol=1e-9)


# --- weights, cost, reductions, point meshes ----------------------------------------------


def test_weights_from_variance():
    var = np.array([0.04, 0.01, 0.2, 1.0])
    np.testing.assert_allclose(mesh.weights_from_variance(var), var.min() / var, rtol=1e-15)
    np.testing.assert_allclose(mesh.weights_from_variance(var, floor=0.1), np.maximum(var.min() / var, 0.1), rtol=1e-15)
    rows = np.array([[0.04, 0.01, 0.2], [1.0, 2.0, 0.5]])
    w = mesh.weights_from_variance(rows, 0.0)
    assert w.shape == (2, 3)
    np.testing.assert_allclose(w, rows.min(axis=1, keepdims=True) / rows, rtol=1e-15)


def test_cost_cf_and_gradient():
    rng = np.random.default_rng(3)
    d_hat = rng.uniform(0.5, 2.0, 10)
    d_tilde = d_hat * (1 + 0.1 * rng.standard_normal(10))
    w = rng.uniform(0.0, 1.0, 10)
    w[3] = 0.0
    rel = (d_tilde - d_hat) / d_hat
    c = mesh.cost_cf(d_tilde, d_hat, w)
    assert c == pytest.approx(np.sum(w * rel**2), rel=1e-14)
    c2, g = mesh.cost_cf(d_tilde, d_hat, w, grad=True)
    assert c2 == c
    np.testing.assert_allclose(g, 2 * w * rel / d_hat, rtol=1e-14)
    eps = 1e-6
    fd = [(mesh.cost_cf(d_tilde + eps * e, d_hat, w) - mesh.cost_cf(d_tilde - eps * e, d_hat, w)) / (2 * eps) for e in np.eye(10)]
    np.testing.assert_allclose(g, fd, rtol=1e-6, atol=1e-9)
    # a weight-0 element may have d_hat = 0
    d_hat0 = d_hat.copy()
    d_hat0[3] = 0.0
    assert mesh.cost_cf(d_tilde, d_hat0, w) == pytest.approx(c, rel=1e-14)
    r, s = mesh.weighted_residual(d_tilde, d_hat, w)
    assert np.sum(r**2) == pytest.approx(c, rel=1e-13)
    np.testing.assert_allclose(s, np.sqrt(w) / d_hat, rtol=1e-14)
    np.testing.assert_allclose(mesh.relative_deviation(d_tilde, d_hat), rel, rtol=1e-14)


def test_distance_mesh_of_points():
    rng = np.random.default_rng(5)
    pts = rng.standard_normal((6, 3))
    d = mesh.distance_mesh(pts)
    pairs = mesh.mesh_pairs(6)
    assert d.shape == (15,) and pairs.shape == (15, 2) and pairs.dtype == np.int64
    assert pairs[0].tolist() == [0, 1] and pairs[5].tolist() == [1, 2] and pairs[-1].tolist() == [4, 5]
    np.testing.assert_allclose(d, np.linalg.norm(pts[pairs[:, 0]] - pts[pairs[:, 1]], axis=1), rtol=1e-15)
    frames = rng.standard_normal((4, 6, 3))
    D = mesh.distance_mesh(frames)
    assert D.shape == (4, 15)
    for k in range(4):
        np.testing.assert_array_equal(D[k], mesh.distance_mesh(frames[k]))


def test_select_largest():
    w = np.array([0.1, 0.9, 0.5, 0.9, 0.0, 0.3])
    assert mesh.select_largest(w, 3).tolist() == [1, 2, 3]
    assert mesh.select_largest(w, 0.5).tolist() == [1, 2, 3]
    assert mesh.select_largest(w, np.int64(2)).tolist() == [1, 3]
    assert mesh.select_largest(w, 0).tolist() == []


def test_select_springs():
    rng = np.random.default_rng(11)
    pts = rng.standard_normal((6, 3))
    M = 15
    w = rng.uniform(0.2, 1.0, M)
    sel = mesh.select_springs(pts, w, 10)
    assert isinstance(sel, mesh.SpringSelection)
    assert len(sel.kept) == 10 and np.all(np.diff(sel.kept) > 0)
    assert sorted(sel.kept.tolist() + sel.removal_order.tolist()) == list(range(M))
    assert sel.cost == mesh.spring_cost(pts, w, sel.kept)
    full = mesh.spring_cost(pts, w, range(M))
    assert np.isfinite(full.c_r) and full.singular_points == 0
    # one spring per point is not enough to hold anything
    assert mesh.spring_cost(pts, w, [0]).c_r == np.inf


# --- errors --------------------------------------------------------------------------------


def test_mesh_error_is_a_mimic_error():
    assert issubclass(mesh.MeshError, mimic.MimicError) and mimic.MeshError is mesh.MeshError


def bad_train(demos, **kw):
    with pytest.raises(ValueError) as e:
        mesh.Chmm.train(demos, **kw)
    return str(e.value)


def test_train_rejects_bad_input(demos):
    t, d = demos[0]
    assert "no demonstrations" in bad_train([])
    assert "wrap it in a list" in bad_train((t, d))
    msg = bad_train([(t, d[:-1])])
    assert "demos[0] meshes" in msg and str(len(t)) in msg
    bad = d.copy()
    bad[4, 2] = np.nan
    assert "demos[1] meshes[4, 2] = NaN" in bad_train([demos[0], (t, bad)])
    tb = t.copy()
    tb[7] = np.inf
    assert "demos[0] times[7] = inf" in bad_train([(tb, d)])
    assert "demos[1] meshes" in bad_train([demos[0], (demos[1][0], demos[1][1][:, :2])])
    assert "at least one sample" in bad_train([(np.zeros(0), np.zeros((0, 3)))])
    assert "mesh dimension m is 0" in bad_train([(t, np.zeros((len(t), 0)))])
    assert "fewer than the 5 states" in bad_train([(t[:3], d[:3])], states=5)
    assert "states" in bad_train(demos, states=0)
    assert "topology 'sideways' is unknown" in bad_train(demos, topology="sideways")
    assert "tol" in bad_train(demos, tol=-1.0)
    assert "float64" in bad_train([(t, d.astype(np.float32))])
    assert "(times, meshes) pair" in bad_train([t])
    with pytest.raises(TypeError):
        mesh.Chmm.train([(t.tolist(), d)])


def test_evaluation_rejects_bad_input(model, demos):
    t, d = demos[0]
    with pytest.raises(ValueError, match=r"shape \(60, 3\).*got \(60, 2\)"):
        model.log_likelihood(t, d[:, :2])
    with pytest.raises(ValueError, match=r"meshes\[0, 0\] = NaN"):
        model.log_likelihood(t, np.full_like(d, np.nan))
    with pytest.raises(ValueError, match="expected 59 rows"):
        model.log_likelihood(t[:-1], d)
    with pytest.raises(ValueError, match="finite time"):
        model.regress(np.nan)
    with pytest.raises(ValueError, match=r"t\[1\] = NaN"):
        model.regress(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="variance 'exact' is unknown"):
        model.regress(0.5, variance="exact")
    with pytest.raises(ValueError, match="CHMM state"):
        model.log_emission(model.states, 0.0, d[0])
    with pytest.raises(ValueError, match=r"d: expected shape \(3,\)"):
        model.log_emission(0, 0.0, d[0, :2])


def test_from_parameters_rejects_bad_parameters():
    p = known_model()
    with pytest.raises(ValueError, match="prior.*summing to 1"):
        mesh.Chmm.from_parameters(**{**p, "prior": np.array([0.5, 0.0, 0.0])})
    with pytest.raises(ValueError, match=r"transition: expected shape \(3, 3\)"):
        mesh.Chmm.from_parameters(**{**p, "transition": np.eye(2)})
    with pytest.raises(ValueError, match=r"var_s\[1, 0\] = NaN"):
        vs = p["var_s"].copy()
        vs[1, 0] = np.nan
        mesh.Chmm.from_parameters(**{**p, "var_s": vs})
    with pytest.raises(ValueError, match="positive definite"):
        mesh.Chmm.from_parameters(**{**p, "var_s": np.full((3, 2), 1e-6)})
    with pytest.raises(ValueError, match="var_t"):
        mesh.Chmm.from_parameters(**{**p, "var_t": np.array([0.01, -1.0, 0.01])})


def test_cost_functions_reject_bad_input():
    d = np.array([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"d_hat: expected shape \(3,\)"):
        mesh.cost_cf(d, d[:2], d)
    with pytest.raises(ValueError, match=r"w: expected shape \(3,\)"):
        mesh.cost_cf(d, d, np.ones(4))
    with pytest.raises(ValueError, match=r"w\[1\] = NaN"):
        mesh.cost_cf(d, d, np.array([1.0, np.nan, 1.0]))
    with pytest.raises(ValueError, match="mesh weight"):
        mesh.cost_cf(d, d, np.array([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="reference mesh element"):
        mesh.cost_cf(d, np.array([1.0, 0.0, 1.0]), np.ones(3))
    with pytest.raises(ValueError, match="floor"):
        mesh.weights_from_variance(d, floor=2.0)
    with pytest.raises(ValueError, match=r"var\[1\] = 0"):
        mesh.weights_from_variance(np.array([1.0, 0.0]))
    with pytest.raises(ValueError, match=r"var\[1, 0\] = -1"):
        mesh.weights_from_variance(np.array([[1.0, 2.0], [-1.0, 1.0]]))
    with pytest.raises(ValueError, match="no mesh elements"):
        mesh.weights_from_variance(np.zeros(0))
    with pytest.raises(ValueError, match="fraction"):
        mesh.select_largest(d, 1.5)
    with pytest.raises(ValueError, match="bool"):
        mesh.select_largest(d, True)
    with pytest.raises(ValueError, match="count"):
        mesh.select_largest(d, 4)
    with pytest.raises(ValueError, match="n >= 2"):
        mesh.distance_mesh(np.zeros((1, 3)))
    pts = np.random.default_rng(0).standard_normal((4, 3))
    with pytest.raises(ValueError, match=r"w: expected shape \(6,\)"):
        mesh.select_springs(pts, np.ones(5), 3)
    with pytest.raises(ValueError, match=r"points: expected shape \(n, 3\)"):
        mesh.select_springs(pts[:, :2], np.ones(6), 3)
    with pytest.raises(ValueError, match="kept mesh element"):
        mesh.spring_cost(pts, np.ones(6), [7])
