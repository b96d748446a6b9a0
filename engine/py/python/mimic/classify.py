"""Model-free trajectory similarity (thesis Sec. 3.8), from the Rust crate ``mimic-classify``.

    import numpy as np
    from mimic import classify

    a = np.random.default_rng(0).standard_normal((100, 3)).cumsum(axis=0)
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    b = 2.0 * a @ R.T + 1.0                             # rotated, scaled, shifted copy
    ta = classify.CurvatureTree(a, max_depth=5, method="parent")
    tb = classify.CurvatureTree(b, max_depth=5, method="parent")
    ta.similarity(tb)                                   # ~1e-15: l_f ignores pose and scale
    classify.dtw(a, b, window=0.1)                      # baselines compare raw coordinates

Paths are float64 arrays of shape ``(n_points, dim)``. Wrong dtype, wrong number of
dimensions and NaN / inf raise ``ValueError``; what the crate rejects beyond that (too few
points, coincident points, mismatched dimensions, depth out of range, ...) raises
:class:`ClassifyError`, a :class:`mimic.MimicError`. Trees pickle (through JSON).
"""

from ._native import classify as _c

ClassifyError = _c.ClassifyError
CurvatureTree = _c.CurvatureTree
similarity_matrix = _c.similarity_matrix
dtw = _c.dtw
lcss_distance = _c.lcss_distance
lcss_length = _c.lcss_length
frechet = _c.frechet
center_and_scale = _c.center_and_scale
dataset = _c.dataset
MAX_DEPTH: int = _c.MAX_DEPTH
BASE_SHAPE_NAMES: list[str] = _c.BASE_SHAPE_NAMES
PAUSED_BASES: list[int] = _c.PAUSED_BASES

__all__ = [
    "BASE_SHAPE_NAMES",
    "ClassifyError",
    "CurvatureTree",
    "MAX_DEPTH",
    "PAUSED_BASES",
    "center_and_scale",
    "dataset",
    "dtw",
    "frechet",
    "lcss_distance",
    "lcss_length",
    "similarity_matrix",
]
