"""The Python bindings of mimic-classify (`mimic.classify`, engine/py/src/classify.rs).

Reference numbers were printed by a Rust program calling `mimic_classify` directly on the
same inputs (data-set paths generated in Rust, so the inputs are bit-identical and the
results must agree to rounding of the printout; the analytic curves are built with numpy's
sin/cos, so they agree to a few ulp of the input).
"""

import math
import pickle
import threading

import numpy as np
import pytest

import mimic
from mimic import classify

# --- reference values from Rust ------------------------------------------------------------

# Dataset::{base_3d, six_d}(DatasetConfig { seed: 7, ..Default::default() }), pairs (i, j):
# [l_f parent depth 5, symmetric, l_f neighbor depth 4 (tree max_depth 5), symmetric,
#  dtw(w=0.1), dtw(w=1), frechet, then on center_and_scale'd paths: dtw(w=0.1),
#  lcss_distance(eps=0.25, tw=0.1), lcss_length(same), frechet; l_f(b, a) neighbor, max_depth 3]
RUST = {
    "base_3d": {
        (0, 1): [2.92226173704733527e-1, 2.92226173704733527e-1, 3.28921221061638347e-1, 3.28921221061638347e-1, 2.47881455181192756e-1, 2.37437501008821439e-1, 3.89375749266356097e-1, 2.50728129540764622e-1, 4.95283018867924474e-1, 107, 5.65886708507947644e-1, 2.78318293744178269e-1],
        (0, 5): [2.49329368428966935e0, 2.49329368428966935e0, 1.74424288444081310e0, 1.74424288444081310e0, 1.52024400607075061e-1, 1.33284919846621469e-1, 2.73291641068869107e-1, 6.32566615469608351e-1, 8.97727272727272707e-1, 9, 1.21968517515832975e0, 1.55644580187084869e0],
        (3, 40): [2.37146544909679902e0, 2.37146544909679902e0, 1.93436736007980570e0, 1.93436736007980570e0, 3.68188391129236181e-1, 2.77157871319524907e-1, 5.43810377948112933e-1, 1.24751606334552023e0, 6.59340659340659330e-1, 31, 1.51216084737869760e0, 1.68916560844861019e0],
        (10, 150): [2.02931922047245683e0, 2.02931922047245683e0, 1.82503405014673659e0, 1.82503405014673659e0, 1.69119906325650854e-1, 1.65286742119602842e-1, 4.24812564636814438e-1, 6.44894149700808605e-1, 1.00000000000000000e0, 0, 2.84644651381855418e0, 1.57044068924186209e0],
    },
    "six_d": {
        (0, 1): [2.07291464784392288e0, 2.07291464784392288e0, 1.50286598375928193e0, 1.50286598375928193e0, 3.60230340492160628e-1, 3.60230340492160628e-1, 7.97547391021280361e-1, 2.00762583565513353e-1, 5.55555555555555580e-1, 60, 6.16910822348404664e-1, 1.26234150924804034e0],
        (0, 5): [4.92143287554579789e0, 4.92143287554579789e0, 4.76668433107667688e0, 4.76668433107667688e0, 3.86742882687475698e-1, 3.70810442688962183e-1, 6.98612393258510100e-1, 6.87811299322502068e-1, 1.00000000000000000e0, 0, 1.48598010376159340e0, 4.44945274110676703e0],
        (3, 40): [4.41435643849570791e0, 4.41435643849570791e0, 4.22362523525934463e0, 4.22362523525934463e0, 2.99314992499236099e-1, 2.99314992499236099e-1, 6.60912122796224355e-1, 7.04291221040330928e-1, 1.00000000000000000e0, 0, 1.62225890108919746e0, 3.94199774529058189e0],
        (10, 150): [3.12594397163903182e0, 3.12594397163903182e0, 2.91173430984571624e0, 2.91173430984571624e0, 4.11590438920916457e-1, 3.63909303924114136e-1, 7.42176329557263648e-1, 9.03763453763498759e-1, 1.00000000000000000e0, 0, 2.13602870421567381e0, 2.53111897753594928e0],
    },
}
# (len, n_points of path 0, first point of path 0, left-to-right sum of path 0's buffer)
RUST_SETS = {
    "base_3d": (160, 212, [0.023581168937004737, 0.14915964223181488, 1.8648763573244098], 4.20511098604258166e2),
    "six_d": (160, 152, [0.28989323527101807, 0.14261871962060493, 2.1309746615817966, -0.1925357838312737, -0.24978370381352838, 2.255999899952604], 6.20794857796817269e2),
}


def helix(n=40):
    t = np.arange(n) / (n - 1) * math.pi
    return np.column_stack([(1 + t) * np.cos(t), (1 + t) * np.sin(t), 0.1 * t])


def eight(n=57):
    t = np.arange(n) / (n - 1) * 2 * math.pi
    return np.column_stack([np.sin(2 * t), np.sin(t), 0.3 * np.cos(t)])


def rotation(axis, angle):
    """Rodrigues' formula: a proper rotation matrix about `axis`."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def naive_dtw(a, b, window=1.0):
    """The crate's definition (Sakoe-Chiba band along the diagonal, / (n + m)), written
    out with a full cost matrix."""
    if len(a) > len(b):
        a, b = b, a
    n, m = len(a), len(b)
    slope = (m - 1) / (n - 1) if n > 1 else float(m - 1)
    w = max(window * m, slope, 1.0)
    cost = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    D = np.full((n, m), np.inf)
    for i in range(n):
        for j in range(m):
            if abs(j - i * slope) > w:
                continue
            if i == 0 and j == 0:
                best = 0.0
            else:
                best = min(
                    D[i - 1, j] if i > 0 else np.inf,
                    D[i, j - 1] if j > 0 else np.inf,
                    D[i - 1, j - 1] if i > 0 and j > 0 else np.inf,
                )
            D[i, j] = cost[i, j] + best
    return D[n - 1, m - 1] / (n + m)


def naive_frechet(a, b):
    cost = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    n, m = cost.shape
    c = np.zeros((n, m))
    for i in range(n):
        for j in range(m):
            if i == 0 and j == 0:
                reach = 0.0
            elif i == 0:
                reach = c[0, j - 1]
            elif j == 0:
                reach = c[i - 1, 0]
            else:
                reach = min(c[i - 1, j], c[i - 1, j - 1], c[i, j - 1])
            c[i, j] = max(cost[i, j], reach)
    return c[n - 1, m - 1]


# --- equality with the Rust results ----------------------------------------------------------


@pytest.mark.parametrize("name", ["base_3d", "six_d"])
def test_dataset_matches_rust(name):
    paths, labels = classify.dataset(name, 7)
    n, n0, first, total = RUST_SETS[name]
    assert len(paths) == len(labels) == n
    assert labels[:6] == [0, 0, 0, 0, 0, 1]
    assert all(p.dtype == np.float64 and p.ndim == 2 and p.shape[1] == len(first) for p in paths)
    assert paths[0].shape == (n0, len(first))
    assert paths[0][0].tolist() == first
    assert sum(paths[0].ravel().tolist()) == pytest.approx(total, rel=1e-15)


@pytest.mark.parametrize("name", ["base_3d", "six_d"])
def test_measures_match_rust(name):
    paths, _ = classify.dataset(name, 7)
    for (i, j), ref in RUST[name].items():
        a, b = paths[i], paths[j]
        ta5 = classify.CurvatureTree(a, max_depth=5, method="parent")
        tb5 = classify.CurvatureTree(b, max_depth=5, method="parent")
        na5 = classify.CurvatureTree(a, max_depth=5, method="neighbor")
        nb5 = classify.CurvatureTree(b, max_depth=5, method="neighbor")
        ca, cb = classify.center_and_scale(a), classify.center_and_scale(b)
        got = [
            ta5.similarity(tb5),  # depth defaults to max_depth = 5
            ta5.similarity_symmetric(tb5, depth=5),
            na5.similarity(nb5, depth=4),
            na5.similarity_symmetric(nb5, 4),
            classify.dtw(a, b, window=0.1),
            classify.dtw(a, b),
            classify.frechet(a, b),
            classify.dtw(ca, cb, 0.1),
            classify.lcss_distance(ca, cb, 0.25, time_window=0.1),
            classify.lcss_length(ca, cb, epsilon=0.25, time_window=0.1),
            classify.frechet(ca, cb),
            classify.CurvatureTree(b, max_depth=3, method="neighbor").similarity(
                classify.CurvatureTree(a, max_depth=3, method="neighbor")
            ),
        ]
        assert got == pytest.approx(ref, rel=1e-15, abs=0), (name, i, j)
        assert isinstance(got[9], int)


def test_analytic_curves_match_rust():
    a, b = helix(), eight()
    ta = classify.CurvatureTree(a, max_depth=4)
    tb = classify.CurvatureTree(b, max_depth=4)
    assert (ta.levels, tb.levels) == (4, 4)
    assert ta.similarity(tb) == pytest.approx(3.77322785551130968, rel=1e-9)
    assert tb.similarity(ta) == pytest.approx(3.77322785551130968, rel=1e-9)
    assert classify.dtw(a, b, window=0.2) == pytest.approx(1.38135547938845260, rel=1e-12)
    assert classify.frechet(a, b) == pytest.approx(4.14161685734743479, rel=1e-12)
    assert classify.lcss_distance(a, b, 0.5, 0.3) == pytest.approx(0.8, rel=1e-12)


# --- invariants ------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["parent", "neighbor"])
def test_theorem5_rotation_scaling_translation(method):
    rng = np.random.default_rng(5)
    paths, _ = classify.dataset("base_3d", 11, samples_per_class=1)
    t = np.linspace(0, 1, 80)
    zigzag = classify.CurvatureTree(np.column_stack([t, t**2, np.sin(5 * t)]), max_depth=5, method=method)
    # eight()[:-1]: the closed figure eight starts and ends in the same point, which leaves
    # the root's S_2 direction to rounding noise, so Theorem 5 is only tested on open paths
    for a in [helix(), eight()[:-1], paths[2], paths[17], rng.standard_normal((150, 3)).cumsum(axis=0)]:
        R = rotation(rng.standard_normal(3), rng.uniform(0, 2 * math.pi))
        b = rng.uniform(0.1, 10.0) * a @ R.T + rng.uniform(-5, 5, size=3)
        ta = classify.CurvatureTree(a, max_depth=5, method=method)
        tb = classify.CurvatureTree(b, max_depth=5, method=method)
        for depth in range(1, ta.levels + 1):
            assert ta.similarity(tb, depth) < 1e-9
            assert tb.similarity(ta, depth) < 1e-9
        # the raw-coordinate baselines do see the motion
        assert classify.dtw(a, b) > 1e-3
        # and a different shape is far away
        assert ta.similarity(zigzag) > 0.1 and tb.similarity(zigzag) == pytest.approx(ta.similarity(zigzag), abs=1e-9)


def test_self_similarity_and_matrix():
    paths, labels = classify.dataset("with_pauses", 3, samples_per_class=2)
    assert len(paths) == 80 and max(labels) == 39
    trees = [classify.CurvatureTree(p, max_depth=4) for p in paths[:12]]
    M = classify.similarity_matrix(trees)
    S = classify.similarity_matrix(trees, depth=3, symmetric=True)
    assert M.shape == S.shape == (12, 12)
    assert np.all(np.diag(M) == 0.0) and np.all(M >= 0)
    for i in (0, 5, 11):
        for j in (1, 6, 10):
            assert M[i, j] == trees[i].similarity(trees[j], 4)
            assert S[i, j] == trees[i].similarity_symmetric(trees[j], 3)
    np.testing.assert_array_equal(S, S.T)


@pytest.mark.parametrize("window", [1.0, 0.3, 0.05, 0.0])
def test_dtw_against_naive_numpy(window):
    rng = np.random.default_rng(int(window * 100))
    for n, m, d in [(17, 23, 3), (30, 12, 2), (1, 9, 4), (20, 20, 6)]:
        a, b = rng.standard_normal((n, d)), rng.standard_normal((m, d))
        assert classify.dtw(a, b, window) == pytest.approx(naive_dtw(a, b, window), rel=1e-12)
        assert classify.dtw(b, a, window) == pytest.approx(classify.dtw(a, b, window), rel=1e-15)
    assert classify.dtw(a, a, window) == 0.0


def test_frechet_and_lcss_against_numpy():
    rng = np.random.default_rng(9)
    a, b = rng.standard_normal((25, 3)), rng.standard_normal((31, 3))
    assert classify.frechet(a, b) == pytest.approx(naive_frechet(a, b), rel=1e-12)
    assert classify.frechet(a, a) == 0.0
    assert classify.lcss_distance(a, a, 1e-9) == 0.0
    assert classify.lcss_length(a, a, 1e-9) == 25
    assert classify.lcss_distance(a, a + 10.0, 1.0) == 1.0


def test_layouts_are_read_correctly():
    a = helix(60)
    ref = classify.CurvatureTree(a, max_depth=5)
    fortran = np.asfortranarray(a)
    strided = np.repeat(a, 2, axis=0)[::2]  # non-contiguous view with the same values
    assert not fortran.flags.c_contiguous and not strided.flags.c_contiguous
    assert classify.CurvatureTree(fortran, max_depth=5) == ref
    assert classify.CurvatureTree(strided, max_depth=5) == ref
    assert classify.dtw(fortran, eight()) == classify.dtw(a, eight())
    ro = a.copy()
    ro.flags.writeable = False
    assert classify.CurvatureTree(ro, max_depth=5) == ref


# --- tree object -----------------------------------------------------------------------------


def test_tree_properties():
    t = classify.CurvatureTree(helix(40), max_depth=5, method="neighbor")
    assert (t.dim, t.n_points, t.max_depth, t.depth, t.method) == (3, 40, 5, 5, "neighbor")
    assert t.levels == 5 and t.n_nodes == 31 and t.stride == 7
    assert t.level_range(1) == (0, 1) and t.level_range(3) == (3, 7) and t.level_range(9) == (0, 0)
    assert t.features.shape == (31, 7) and np.all((t.features >= 0) & (t.features <= 1))
    assert t.r_mid.shape == (31,) and t.r_mid[0] == 0.5
    seg = t.segments
    assert seg.shape == (31, 3) and seg[0].tolist()[0] == 0 and seg[0].tolist()[2] == 39
    assert np.all(seg[:, 0] < seg[:, 1]) and np.all(seg[:, 1] < seg[:, 2])
    assert "CurvatureTree(dim=3, n_points=40, max_depth=5, method='neighbor', levels=5)" == repr(t)
    short = classify.CurvatureTree(helix(9), max_depth=6)
    assert short.max_depth == 6 and short.levels == 4  # a short path stores fewer levels
    assert short.n_nodes == short.level_range(4)[1] and short.level_range(5) == (0, 0)


def test_json_and_pickle_round_trip():
    t = classify.CurvatureTree(eight(), max_depth=4, method="neighbor")
    text = t.to_json()
    back = classify.CurvatureTree.from_json(text)
    assert back == t and back.to_json() == text
    p = pickle.loads(pickle.dumps(t))
    assert p == t and type(p) is classify.CurvatureTree
    other = classify.CurvatureTree(helix(), max_depth=4, method="neighbor")
    assert p.similarity(other) == t.similarity(other)
    with pytest.raises(mimic.ClassifyError, match="corrupt|JSON"):
        classify.CurvatureTree.from_json(text.replace('"dim":3', '"dim":4', 1))
    with pytest.raises(mimic.ClassifyError, match="JSON"):
        classify.CurvatureTree.from_json("{not json")


def test_gil_released_threads_agree():
    paths, _ = classify.dataset("base_3d", 1, samples_per_class=1)
    results = {}

    def work(k):
        results[k] = classify.dtw(paths[k], paths[k + 1], 0.2)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert results == {k: classify.dtw(paths[k], paths[k + 1], 0.2) for k in range(8)}


# --- bad input -------------------------------------------------------------------------------


def test_exception_hierarchy():
    assert mimic.ClassifyError is classify.ClassifyError
    assert issubclass(mimic.ClassifyError, mimic.MimicError)
    assert mimic.classify is classify


def test_bad_arrays_raise_value_error():
    a = helix()
    with pytest.raises(ValueError, match=r"path: expected dtype float64, got float32"):
        classify.CurvatureTree(a.astype(np.float32))
    with pytest.raises(ValueError, match=r"b: expected dtype float64, got int64"):
        classify.dtw(a, np.arange(12).reshape(4, 3))
    with pytest.raises(ValueError, match=r"expected a 2-D array .* got a 1-D array of shape \(40,\)"):
        classify.CurvatureTree(a[:, 0].copy())
    with pytest.raises(ValueError, match=r"a: expected a 2-D array .* got a 3-D array of shape \(2, 20, 3\)"):
        classify.frechet(a.reshape(2, 20, 3), a)
    nan = a.copy()
    nan[7, 2] = np.nan
    with pytest.raises(ValueError, match=r"path: coordinate 2 of point 7 is NaN"):
        classify.CurvatureTree(nan)
    inf = a.copy()
    inf[3, 0] = np.inf
    with pytest.raises(ValueError, match=r"a: coordinate 0 of point 3 is inf"):
        classify.lcss_distance(inf, a, 0.1)
    with pytest.raises(TypeError, match=r"expected a numpy.ndarray .* got list"):
        classify.CurvatureTree(a.tolist())
    with pytest.raises(ValueError, match=r"method 'child' is unknown"):
        classify.CurvatureTree(a, method="child")
    with pytest.raises(ValueError, match=r"data set 'mnist' is unknown"):
        classify.dataset("mnist", 1)


def test_rejected_paths_raise_classify_error():
    a = helix()
    with pytest.raises(mimic.ClassifyError, match=r"path: path has 2 points: expected at least 3"):
        classify.CurvatureTree(a[:2])
    with pytest.raises(mimic.ClassifyError, match=r"all 5 points coincide"):
        classify.CurvatureTree(np.ones((5, 3)))
    with pytest.raises(mimic.ClassifyError, match=r"dimension 1 is too small"):
        classify.CurvatureTree(a[:, :1].copy())
    with pytest.raises(mimic.ClassifyError, match=r"depth 0 is out of range"):
        classify.CurvatureTree(a, max_depth=0)
    with pytest.raises(mimic.ClassifyError, match=r"depth 21 is out of range: expected 1..=20"):
        classify.CurvatureTree(a, max_depth=classify.MAX_DEPTH + 1)
    t3 = classify.CurvatureTree(a, max_depth=3)
    with pytest.raises(mimic.ClassifyError, match=r"depth 4 is out of range: expected 1..=3"):
        t3.similarity(classify.CurvatureTree(eight(), max_depth=5), depth=4)
    with pytest.raises(mimic.ClassifyError, match=r"3-dimensional .* 2-dimensional"):
        t3.similarity(classify.CurvatureTree(a[:, :2].copy()))
    with pytest.raises(mimic.ClassifyError, match=r"Parent method .* Neighbor method"):
        t3.similarity(classify.CurvatureTree(a, max_depth=3, method="neighbor"))
    with pytest.raises(mimic.ClassifyError, match=r"parameter `window` = 1.5 is out of range"):
        classify.dtw(a, a, window=1.5)
    with pytest.raises(mimic.ClassifyError, match=r"parameter `epsilon` = 0 is out of range"):
        classify.lcss_distance(a, a, 0.0)
    with pytest.raises(mimic.ClassifyError, match=r"path has 0 points"):
        classify.frechet(np.empty((0, 3)), a)
    with pytest.raises(mimic.ClassifyError, match=r"sigma_m"):
        classify.dataset("noisy", 1, sigma_m=-1.0)
