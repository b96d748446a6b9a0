"""The Python bindings of mimic-lte (`mimic.lte`, engine/py/src/lte.rs).

Reference numbers: the helix of Fig. 2.6 (`experiments/trajectory_figures/examples/figures.rs`, n = 400, four
pins), whose E1-E4 the Rust example printed into the table in docs/lte.md (4 significant
digits there; the helix is rebuilt here with numpy's sin/cos, equal to a few ulp).
"""

import threading

import numpy as np
import pytest

import mimic
from mimic import lte

# --- Rust reference: docs/lte.md, "Measured (helix n = 400 ...)" ---------------------------

RUST_FIG26 = {
    "original": (1.557e-05, 9.658e-02, 2.937e-04, 8.524e02),
    "arap": (1.277e-03, 1.746e-05, 1.745e-05, 8.201e02),
    "multires_laplacian": (1.697e-03, 1.638e-04, 1.633e-04, 9.377e02),
    "multires_affine": (1.581e-03, 9.873e-05, 9.485e-05, 9.375e02),
    "multires_nlerp": (1.693e-03, 1.579e-04, 1.573e-04, 9.377e02),
}
PINS = {0: [1.0, 0.0, 0.0], 130: [0.2, 1.6, 1.4], 270: [-1.2, 0.8, 2.2], 399: [1.5, -0.5, 3.0]}


def helix(n=400):
    s = np.arange(n) / (n - 1) * 4.0 * np.pi
    return np.column_stack([np.cos(s), np.sin(s), 0.2 * s + 0.15 * np.sin(3.0 * s)])


def energies(ref, out):
    return (lte.e1(ref, out), lte.e2(ref, out), lte.e3(ref, out), lte.e4(ref, out))


def wave(n=200):
    t = np.linspace(0.0, 1.0, n)
    return np.column_stack([t, np.sin(2 * np.pi * t)])


@pytest.mark.parametrize(
    "name, run",
    [
        ("original", lambda p: lte.deform(p, PINS, omega=None, dt=0.01)),
        ("arap", lambda p: lte.arap(p, PINS, max_iterations=5000, tolerance=1e-11, dt=0.01)),
        ("multires_laplacian", lambda p: lte.multires(p, PINS, support_points=40, dt=0.01)[0]),
        ("multires_affine", lambda p: lte.multires(p, PINS, support_points=40, reconstruction="affine", dt=0.01)[0]),
        ("multires_nlerp", lambda p: lte.multires(p, PINS, support_points=40, reconstruction="nlerp", dt=0.01)[0]),
    ],
)
def test_fig26_energies_equal_rust(name, run):
    ref = helix()
    out = run(ref)
    assert out.shape == ref.shape and out.dtype == np.float64
    for i, c in PINS.items():
        np.testing.assert_allclose(out[i], c, atol=1e-9)
    np.testing.assert_allclose(energies(ref, out), RUST_FIG26[name], rtol=2e-3)


def test_lte_minimises_e1_arap_minimises_e2():
    ref = helix()
    orig = energies(ref, lte.deform(ref, PINS, omega=None))
    full = energies(ref, lte.arap(ref, PINS, max_iterations=5000, tolerance=1e-11))
    assert orig[0] < full[0] and full[1] < orig[1]


def test_docstring_example_of_the_crate():
    # engine/lte/src/lib.rs: a line of 50 points, three pins, replanning the middle one.
    ref = np.column_stack([np.arange(50) * 0.1, np.zeros(50)])
    s = lte.Solver(ref, {0: [0.0, 0.0], 25: [2.5, 1.0], 49: [4.9, 0.0]}, omega=None, dt=0.01)
    assert s.solve()[25].tolist() == [2.5, 1.0]
    s.set_target(25, [2.5, -1.0])
    assert s.solve()[25].tolist() == [2.5, -1.0]
    assert s.indices == [0, 25, 49]


@pytest.mark.parametrize("omega", [1e6, None])
@pytest.mark.parametrize("operator", ["laplacian", "l1", "l2", "l3", [("l1", 1.0), ("l2", 0.5)]])
def test_constraints_met(omega, operator):
    ref = wave()
    cons = {0: ref[0] + [0.0, 0.2], 80: [0.4, 1.4], 199: ref[-1]}
    out = lte.deform(ref, cons, omega=omega, operator=operator)
    tol = 1e-9 if omega is None else 1e-4
    for i, c in cons.items():
        np.testing.assert_allclose(out[i], c, atol=tol)


@pytest.mark.parametrize("omega", [1e6, None])
def test_translation_invariance(omega):
    ref = wave()
    cons = {0: ref[0], 80: [0.4, 1.4], 199: ref[-1]}
    shift = np.array([3.0, -2.0])
    a = lte.deform(ref, cons, omega=omega)
    b = lte.deform(ref + shift, {i: np.asarray(c) + shift for i, c in cons.items()}, omega=omega)
    np.testing.assert_allclose(b - shift, a, atol=1e-9)


@pytest.mark.parametrize("umbrella", ["uniform", "scale"])
def test_unconstrained_targets_return_reference(umbrella):
    ref = wave()
    ref[:, 0] = ref[:, 0] ** 2  # uneven spacing, so the umbrella weights matter
    cons = {0: ref[0], 199: ref[-1]}
    out = lte.deform(ref, cons, omega=None, umbrella=umbrella)
    np.testing.assert_allclose(out, ref, atol=1e-10)
    assert lte.e1(ref, out, umbrella=umbrella) < 1e-20
    assert lte.e2(ref, ref) == 0.0


def test_replanning_equals_fresh_solve():
    ref = wave(500)
    s = lte.Solver(ref, {0: ref[0], 250: ref[250], 499: ref[-1]})
    for goal in ([1.2, 0.3], [0.9, -0.5], [1.0, 0.0]):
        s.set_target(499, goal)
        fresh = lte.deform(ref, {0: ref[0], 250: ref[250], 499: goal})
        np.testing.assert_allclose(s.solve(), fresh, atol=1e-10)


@pytest.mark.parametrize("omega", [1e6, None])
def test_repin_equals_fresh_solver_and_keeps_the_old_set_on_bad_input(omega):
    ref = wave(500)
    s = lte.Solver(ref, {0: ref[0], 499: ref[-1]}, omega=omega)
    sets = [
        {0: ref[0], 120: [0.3, 0.9], 499: [1.1, 0.2]},
        {0: ref[0], 120: [0.3, 0.9], 121: [0.31, 0.88], 300: [0.5, -1.2], 499: [1.1, 0.2]},
        {10: ref[10], 499: ref[-1]},
    ]
    for pins in sets:
        s.repin(pins)
        assert s.indices == sorted(pins)
        fresh = lte.Solver(ref, pins, omega=omega).solve()
        out = s.solve()
        np.testing.assert_array_equal(out, fresh)  # same factorization, bit for bit
        for i, c in pins.items():
            np.testing.assert_allclose(out[i], c, atol=1e-5 if omega else 1e-12)
    # set_target addresses the new set
    s.set_target(10, [0.0, 0.5])
    np.testing.assert_allclose(s.solve()[10], [0.0, 0.5], atol=1e-5 if omega else 1e-12)
    before = s.solve()
    with pytest.raises(mimic.LteError, match="out of range"):
        s.repin({0: ref[0], 900: [0.0, 0.0]})
    with pytest.raises(ValueError, match="non-finite"):
        s.repin({0: [np.nan, 0.0]})
    assert s.indices == [10, 499]
    np.testing.assert_array_equal(s.solve(), before)
    # a set that cannot be factorized (L2 needs two pins in the exact limit): the solver refuses
    # to solve until a good set comes
    e = lte.Solver(ref, {0: ref[0], 1: ref[1], 499: ref[-1]}, operator="l2", omega=None)
    with pytest.raises(mimic.LteError, match="determine"):
        e.repin({0: ref[0]})
    with pytest.raises(mimic.LteError, match="no valid factorization"):
        e.solve()
    e.repin({0: ref[0], 1: ref[1], 499: [1.0, 1.0]})
    np.testing.assert_allclose(e.solve()[499], [1.0, 1.0], atol=1e-12)


def test_spline_passes_through_pins_and_solver_arap():
    ref = helix(120)
    pins = {0: ref[0], 60: [0.0, 0.5, 1.0], 119: ref[-1]}
    for kind in ("acceleration", "jerk"):
        out = lte.spline(ref, pins, kind=kind)
        for i, c in pins.items():
            np.testing.assert_allclose(out[i], c, atol=1e-9)
    s = lte.Solver(ref, pins, omega=None)
    lin = s.solve()
    rot = s.arap(max_iterations=100)
    assert lte.e2(ref, rot) < lte.e2(ref, lin)
    np.testing.assert_allclose(s.solve(), lin, atol=1e-12)  # Delta restored after ARAP


def test_times_argument():
    ref = wave(50)
    t = np.cumsum(np.linspace(0.01, 0.03, 50))
    out = lte.deform(ref, {0: ref[0], 49: [1.0, 0.5]}, omega=None, times=t)
    np.testing.assert_allclose(out[49], [1.0, 0.5], atol=1e-12)
    with pytest.raises(mimic.LteError, match="increase strictly"):
        lte.deform(ref, {0: ref[0]}, times=t[::-1].copy())


def test_bad_input_errors():
    ref = wave(50)
    with pytest.raises(ValueError, match="float64"):
        lte.deform(ref.astype(np.float32), {0: ref[0]})
    with pytest.raises(ValueError, match="2-D"):
        lte.deform(ref[:, 0], {0: [0.0]})
    with pytest.raises(TypeError):
        lte.deform([[0.0, 1.0]], {0: [0.0, 1.0]})
    bad = ref.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        lte.deform(bad, {0: ref[0]})
    with pytest.raises(ValueError, match="non-finite"):
        lte.deform(ref, {0: [np.inf, 0.0]})
    with pytest.raises(ValueError, match="length 3"):
        lte.deform(ref, {0: [0.0, 0.0, 0.0]})
    with pytest.raises(ValueError, match="operator"):
        lte.deform(ref, {0: ref[0]}, operator="l99")
    with pytest.raises(ValueError, match="umbrella"):
        lte.deform(ref, {0: ref[0]}, umbrella="cotan")
    with pytest.raises(mimic.LteError, match="out of range") as err:
        lte.deform(ref, {50: [0.0, 0.0]})
    assert isinstance(err.value, mimic.MimicError) and mimic.LteError is lte.LteError
    with pytest.raises(mimic.LteError, match="weight"):
        lte.deform(ref, {0: ref[0]}, omega=-1.0)
    with pytest.raises(mimic.LteError, match="determine"):
        lte.deform(ref, {0: ref[0]}, operator="l2", omega=None)
    s = lte.Solver(ref, {0: ref[0]})
    with pytest.raises(mimic.LteError, match="no constraint at sample 7"):
        s.set_target(7, [0.0, 0.0])
    with pytest.raises(ValueError, match="shape|length"):
        lte.e2(ref, ref[:10].copy())


def test_non_contiguous_input_and_gil_released():
    ref = np.asfortranarray(helix(2000))
    pins = {0: ref[0], 1000: [0.0, 0.0, 3.0], 1999: ref[-1]}
    expect = lte.deform(np.ascontiguousarray(ref), pins)
    results = [None] * 4

    def work(k):
        results[k] = lte.deform(ref, pins)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        np.testing.assert_array_equal(r, expect)


def test_lte_planner_scenario_through_the_python_registry():
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[2]
    assert "lte_planner" in [k for k, _ in mimic.kinds()]
    rec = mimic.System.load(str(root / "scenarios" / "lte_replan.toml")).run()["recordings"]["planner.csv"]
    ref = np.loadtxt(root / "scenarios" / "data" / "lte_reach.csv", delimiter=",", comments="#", skiprows=2)
    t, q = rec["time"], np.column_stack([rec["planner.q[0]"], rec["planner.q[1]"]])
    before = t < 0.6 - 1e-9  # no input change yet: the plan is the reference
    expect = np.column_stack([np.interp(t[before], ref[:, 0], ref[:, k]) for k in (1, 2)])
    np.testing.assert_allclose(q[before], expect, atol=1e-6)
    np.testing.assert_allclose(q[np.argmin(np.abs(t - 1.2))], [0.45, 0.45], atol=1e-5)  # via point
    np.testing.assert_allclose(q[-1], [0.8, -0.2], atol=1e-5)  # moved goal
    assert rec["planner.replans"][-1] == 2


# --- deform(out=...) and the closed form --------------------------------------------------


def _helix(n=400):
    s = np.linspace(0.0, 4.0 * np.pi, n)
    return np.ascontiguousarray(np.stack([np.cos(s), np.sin(s), 0.2 * s], axis=1))


@pytest.mark.parametrize("omega", [1e6, None])
def test_deform_writes_into_out_and_returns_it(omega):
    p = _helix()
    out = np.full_like(p, np.nan)
    got = lte.deform(p, PINS, omega=omega, out=out)
    assert got is out
    np.testing.assert_array_equal(out, lte.deform(p, PINS, omega=omega))
    # the same answer as the factorizing solvers (closed form vs banded QR)
    ref = lte.Solver(p, PINS, omega=omega).solve()
    assert np.abs(out - ref).max() < 1e-9


def test_deform_out_of_the_wrong_shape_dtype_or_layout_is_refused_by_name():
    p = _helix()
    for bad in (np.zeros((399, 3)), np.zeros((400, 3), dtype=np.float32), np.zeros((3, 400)).T, [[0.0] * 3] * 400):
        with pytest.raises(ValueError, match="out"):
            lte.deform(p, PINS, out=bad)


def test_repeated_deform_calls_of_changing_sizes_stay_correct():
    # The input buffers are reused between calls: sizes shrink and grow, answers stay right.
    for n in (400, 50, 400, 1000):
        p = _helix(n)
        pins = {0: [1.0, 0.0, 0.0], n // 2: [0.0, 1.0, 1.0], n - 1: [1.0, -1.0, 3.0]}
        a = lte.deform(p, pins, omega=None)
        b = lte.Solver(p, pins, omega=None).solve()
        assert np.abs(a - b).max() < 1e-9, n
