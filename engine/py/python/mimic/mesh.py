"""Task-space distance meshes (thesis Sec. 3.6), from the Rust crate ``mimic-mesh``.

    import numpy as np
    from mimic import mesh

    # demonstrations: (times (T,), meshes (T, m)) pairs, lengths may differ
    demos = [(t, mesh.distance_mesh(points)) for t, points in recordings]   # points (T, n, 3)
    model = mesh.Chmm.train(demos, states=6, topology="left-right", max_iter=100, tol=1e-6)
    model.history                       # total log-likelihood per E-step (non-decreasing)
    model.log_likelihood(t, d)          # forward algorithm on one demonstration
    d_hat, var = model.regress(t)       # GMR over time: (n, m) each for an array t
    w = mesh.weights_from_variance(var, floor=1e-3)        # W_t, one row per time step
    c, g = mesh.cost_cf(d_tilde, d_hat[0], w[0], grad=True)
    kept = mesh.select_largest(w.sum(axis=0), 0.25)        # or mesh.select_springs(...)

The CHMM is the model of the crate: per state ``g`` a temporal Gaussian ``(mu_t, var_t)``
shared by the mesh dimensions and per dimension ``i`` a 2-D Gaussian over ``(t, d_i)``
(``mu_s``, ``cov_ts``, ``var_s``), the dimensions independent given the time; ``prior``,
``transition`` and ``weight`` (the GMR mixing weights) complete ``{pi, a, w, mu, Sigma}``.
:meth:`Chmm.from_parameters` builds a model from those arrays (and is how a model pickles).

A mesh vector is ordered by point pairs ``(i, j)``, ``i < j``, row-major over the strict
upper triangle (:func:`mesh_pairs`), as the crate's ``DistanceMesh``. Arrays are float64
numpy arrays (read in place when C-contiguous). A wrong dtype or shape, NaN / inf, an empty
input or a value out of range raise ``ValueError`` naming the argument (and the element);
a training run that breaks down numerically raises :class:`MeshError`, a
:class:`mimic.MimicError`. Training, batch log-likelihoods and batch regressions release
the GIL.
"""

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ._native import mesh as _m

MeshError = _m.MeshError
Chmm = _m.Chmm
weights_from_variance = _m.weights_from_variance
cost_cf = _m.cost_cf
weighted_residual = _m.weighted_residual
relative_deviation = _m.relative_deviation
select_largest = _m.select_largest
distance_mesh = _m.distance_mesh
mesh_pairs = _m.mesh_pairs


class SpringCost(NamedTuple):
    """The spring-volume cost (3.25) of a selection of mesh elements."""

    c_r: float
    """``sum_i v_i``; ``inf`` when some point is not held in all three directions."""
    singular_points: int
    """The number of points whose energy ellipsoid is unbounded."""
    finite_sum: float
    """``sum v_i`` over the points whose ellipsoid is bounded."""


class SpringSelection(NamedTuple):
    """The result of :func:`select_springs`."""

    kept: npt.NDArray[np.int64]
    """The kept mesh elements, ascending."""
    removal_order: npt.NDArray[np.int64]
    """The removed elements, first removed first."""
    cost: SpringCost
    """The spring-volume cost of ``kept``."""


def train(demos, **options) -> "Chmm":
    """:meth:`Chmm.train` as a function: ``train(demos, states=5, topology="left-right", ...)``."""
    return Chmm.train(demos, **options)


def select_springs(points, w, keep) -> SpringSelection:
    """The spring reduction of the thesis: greedy backward elimination by the spring-energy
    ellipsoid volumes of (3.25) and ``c_r`` down to ``keep`` elements (an int count or a
    float fraction) of the mesh of the reference ``points`` ``(n, 3)`` with weights ``w``
    ``(n(n-1)/2,)`` in mesh order (pass both summed or averaged over time). Runs without
    the GIL."""
    r = _m.select_springs(points, w, keep)
    return SpringSelection(r["kept"], r["removal_order"], SpringCost(r["c_r"], r["singular_points"], r["finite_sum"]))


def spring_cost(points, w, kept) -> SpringCost:
    """``c_r`` of (3.25) for the elements ``kept`` (indices) of the mesh of ``points``
    ``(n, 3)`` with weights ``w`` ``(n(n-1)/2,)``."""
    r = _m.spring_cost(points, w, [int(k) for k in kept])
    return SpringCost(r["c_r"], r["singular_points"], r["finite_sum"])


__all__ = [
    "Chmm",
    "MeshError",
    "SpringCost",
    "SpringSelection",
    "cost_cf",
    "distance_mesh",
    "mesh_pairs",
    "relative_deviation",
    "select_largest",
    "select_springs",
    "spring_cost",
    "train",
    "weighted_residual",
    "weights_from_variance",
]
