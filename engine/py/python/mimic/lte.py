"""Laplacian trajectory editing (thesis Sec. 2.4-2.8), from the Rust crate ``mimic-lte``.

    import numpy as np
    from mimic import lte

    t = np.linspace(0.0, 1.0, 200)
    ref = np.column_stack([t, np.sin(2 * np.pi * t)])          # (n, m) float64
    out = lte.deform(ref, {0: ref[0], 100: [0.5, 1.5], 199: ref[-1]}, omega=None)
    s = lte.Solver(ref, {0: ref[0], 199: ref[-1]})              # factorized once
    s.set_target(199, [1.2, 0.3]); moved = s.solve()            # replanning: reuse
    s.repin({0: ref[0], 50: moved[50], 199: [1.2, 0.3]})        # new set, storage reused
    lte.e2(ref, moved)                                          # ARAP energy E2

Trajectories are float64 arrays of shape ``(n, m)``; constraints are ``{index: target_row}``.
``omega`` weights the constraints as in (2.4); ``omega=None`` solves the exact limit
(constraints eliminated). ``deform`` is a one-shot batch solve (nothing is kept; the result
array takes over the solver's buffer); ``Solver`` keeps the factorization for replanning: ``set_target`` moves a constraint,
``repin`` replaces the whole set (refactorized in place).
Input arrays are read in place when C-contiguous, copied once otherwise. Wrong dtype or shape, NaN / inf and unknown option names raise
``ValueError``; what the crate rejects beyond that raises :class:`LteError`, a
:class:`mimic.MimicError`. Solves release the GIL.
"""

from ._native import lte as _l

LteError = _l.LteError
Solver = _l.Solver
deform = _l.deform
arap = _l.arap
multires = _l.multires
spline = _l.spline
e1 = _l.e1
e2 = _l.e2
e3 = _l.e3
e4 = _l.e4

__all__ = ["LteError", "Solver", "arap", "deform", "e1", "e2", "e3", "e4", "multires", "spline"]
