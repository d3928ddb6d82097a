# Basins of attraction of one gear model over a grid of initial (w3, w3') at mesh phase 0: the
# census of gearcore.attractors run on the grid starts, its labels as an image.
"""Basins of attraction (``Attractors.jl``'s ``basins_of_attraction`` is the model)."""

from dataclasses import dataclass, field

import numpy as np

from .._internal.result import ResultMixin
from .._internal.memory import check_request
from .._internal.validate import integer, real
from ..model.kinds import mesh_index
from .attractor_census import _census, _clouds_overlap, _orbit_distance, _static_state
from .attractor_result import Attractor, AttractorCensus
from .attractors import _model_of, _options

__all__ = ["BasinsResult", "basins"]


@dataclass(frozen=True, repr=False)
class BasinsResult(ResultMixin):
    """Basins of attraction over a grid of initial (w3, w3') at mesh phase 0.

    Attributes
    ----------
    w3, dw3 : ndarray (n,), (m,)
        The grid axes (units of b and b wn).
    labels : ndarray (m, n) int
        Attractor index of each grid start (row: w3', column: w3), into ``attractors``;
        -1 diverged, -2 failed.
    attractors : list of Attractor
        With a ``reference`` census its attractors first, in its order (fractions, starts and
        the rest recomputed over the grid), then any new ones.
    census : AttractorCensus
        The census of the grid starts themselves (start i is grid cell ``np.unravel_index(i,
        labels.shape)``); ``labels.ravel()`` is its labels renumbered as ``attractors``.
    settings : dict

    Examples
    --------
    >>> import gearcore
    >>> b = gearcore.basins(gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05), w3=(0, 2, 2), dw3=(-1, 1, 2),
    ...                     transient=30, samples=32, lyapunov_periods=30)
    >>> b.labels.shape, b.fraction(0)
    ((2, 2), 1.0)
    """

    _XARRAY = "basins_to_xarray"

    w3: np.ndarray
    dw3: np.ndarray
    labels: np.ndarray
    attractors: list
    census: AttractorCensus = field(repr=False)
    settings: dict = field(repr=False)

    def fraction(self, label):
        """Fraction of the grid in the basin of attractor ``label``.

        Returns
        -------
        float
            In [0, 1].

        Examples
        --------
        >>> import gearcore
        >>> b = gearcore.basins(gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05), w3=(0, 2, 2), dw3=(-1, 1, 2),
        ...                     transient=30, samples=32, lyapunov_periods=30)
        >>> b.fraction(-1)
        0.0
        """
        return float(np.mean(self.labels == label))




def _axis(name, value):
    try:
        lo, hi, n = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be (lo, hi, n), got {value!r}") from None
    lo = real(f"{name} lo", lo)
    hi = real(f"{name} hi", hi)
    n = integer(f"{name} n", n, minimum=1, maximum=2000)
    if n > 1 and not hi > lo:
        raise ValueError(f"{name} must have hi > lo, got ({lo}, {hi}, {n})")
    return np.linspace(lo, hi, n)


def _same_attractor(a, b, o):
    """Whether two census attractors are one (as the grouping of their endings would judge)."""
    if a.period != b.period:
        return False
    scale = max(a.size, b.size, 1e-12)
    if a.period > 0:
        return _orbit_distance(a.poincare, b.poincare) <= o["match_tol"] * scale + 1e-8
    lyap_tol = max(4.0 * np.hypot(a.lyapunov_error, b.lyapunov_error),
                   0.25 * max(abs(a.lyapunov), abs(b.lyapunov)), 1e-3)
    return abs(a.lyapunov - b.lyapunov) <= lyap_tol and _clouds_overlap(a.poincare, b.poincare, scale)


def basins(model_or_system, *, rpm=None, w3=(-2.0, 4.0, 41), dw3=(-2.0, 2.0, 41), reference=None,
           transient=500, samples=64, max_period=16, period_tol=1e-4, lyapunov_periods=500,
           match_tol=1e-2, threads=None, rtol=1e-10, atol=1e-12, method="dop853",
           max_steps=10_000_000, max_step=0.0, bound=1e6):
    """Basins of attraction over a grid of initial (w3, w3') at mesh phase 0.

    ``basins(model_or_system, *, rpm=None, w3=(-2.0, 4.0, 41), dw3=(-2.0, 2.0, 41),
    reference=None, transient=500, ..., bound=1e6) -> BasinsResult``

    Every grid point is a start at tau = 0 with the other state components at their static
    values (the bearing displacements of the static deflection, velocities zero); the starts
    are run and grouped as by :func:`attractors` (with no static, orbit or random starts), and
    the labels are laid out as an image, like ``basins_of_attraction`` of Attractors.jl.

    Parameters
    ----------
    model_or_system, rpm
        As for :func:`attractors`.
    w3, dw3 : (lo, hi, n)
        Grid axes of the initial transmission error w3 (units of b) and its rate w3' (units of
        b wn): n values from lo to hi inclusive.
    reference : AttractorCensus, optional
        A census of the same model whose attractor numbering the image uses: each attractor of
        the grid that is one of the reference's (same period; orbits within ``match_tol``,
        non-periodic sets overlapping with agreeing exponents) takes its index, new ones follow.
    transient, samples, max_period, period_tol, lyapunov_periods, match_tol, threads
    rtol, atol, method, max_steps, max_step, bound
        As for :func:`attractors`.

    Returns
    -------
    BasinsResult
        ``.labels`` (len(dw3), len(w3)) image, ``.attractors``, ``.census``.

    Raises
    ------
    ValueError
        Bad arguments (a grid that is not (lo, hi, n) with hi > lo, a ``reference`` of another
        model), before any integration.

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.Model(dof=1, c33=0.04, Pm=0.1, Ea=0.1, Omega=0.62)
    >>> b = gearcore.basins(m, w3=(-2, 4, 21), dw3=(-2, 2, 21))
    >>> gearcore.plot_basins(b)  # doctest: +SKIP
    """
    model = _model_of(model_or_system, rpm)
    xs = _axis("w3", w3)
    vs = _axis("dw3", dw3)
    if reference is not None and not isinstance(reference, AttractorCensus):
        raise ValueError(f"reference must be a gearcore AttractorCensus, got {type(reference).__name__}")
    if reference is not None and reference.model != model:
        raise ValueError("reference must be a census of the same model")
    o = _options(transient, samples, max_period, period_tol, lyapunov_periods, match_tol, threads,
                 rtol, atol, method, max_steps, max_step, bound)
    n = xs.size * vs.size
    check_request(f"basins: a {xs.size} x {vs.size} grid", nbytes=3.0 * n * (o["samples"] + 2) * model.dim * 8,
                  periods=float(n) * (o["transient"] + o["samples"] + o["lyapunov_periods"]))
    base = _static_state(model, o)
    X, V = np.meshgrid(xs, vs)
    grid = np.tile(base, (X.size, 1))
    i = mesh_index(model)   # the grid spans the (first) mesh deflection and its velocity
    grid[:, i] = X.ravel()
    grid[:, i + 1] = V.ravel()
    settings = dict(rpm=rpm, w3=tuple(w3), dw3=tuple(dw3), reference=reference is not None, **o)
    box = np.column_stack([grid.min(axis=0), grid.max(axis=0)])
    census = _census(model, grid, ["given"] * len(grid), box, o, settings)
    mapping = {}
    found = []
    if reference is not None:
        found = list(reference.attractors)
    extra = []
    for k, a in enumerate(census.attractors):
        match = next((j for j, r in enumerate(found) if _same_attractor(a, r, o)), None)
        if match is None:
            extra.append(a)
            match = len(found) + len(extra) - 1
        mapping[k] = match
    labels = np.array([mapping.get(int(v), int(v)) if v >= 0 else int(v) for v in census.labels])
    # The image's attractors carry the grid's fractions and starts.
    out = []
    for j in range(len(found) + len(extra)):
        ks = [k for k, v in mapping.items() if v == j]
        if ks:
            a = census.attractors[ks[0]]
            members = np.concatenate([census.attractors[k].starts for k in ks])
            a = Attractor(**{**a.__dict__, "fraction": len(members) / len(grid),
                             "starts": np.sort(members)})
        else:
            r = found[j]
            a = Attractor(**{**r.__dict__, "fraction": 0.0, "starts": np.array([], dtype=int)})
        out.append(a)
    return BasinsResult(w3=xs, dw3=vs, labels=labels.reshape(X.shape), attractors=out, census=census,
                        settings=settings)
