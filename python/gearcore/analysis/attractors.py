# Coexisting attractors of one model: a census over many initial conditions (static state, the
# period-1 orbit, random states in a box); gearcore.basins runs it over a grid of (w3, w3').
"""Attractor census and basins of attraction of one gear model.

A census integrates many initial conditions of one model (one parameter set), classifies each
ending by its Poincare samples at mesh phase 0 (as :func:`gearcore.bifurcation` does), and groups
the endings into distinct attractors: periodic orbits by their Poincare points (up to a cyclic
shift for period n), non-periodic sets (chaotic, quasi-periodic) by the overlap of their Poincare
clouds and by their largest Lyapunov exponent. :func:`basins` does the same over a grid of initial
(w3, w3') at phase 0 and returns the label image (``Attractors.jl``'s ``basins_of_attraction`` is
the model for the output). All quantities are nondimensional (states in units of the half
backlash b, time tau = wn t).
"""

import os

import numpy as np

from .._internal.validate import choice, integer, real
from .._internal.memory import check_request
from .floquet import floquet
from ..model.kinds import resolve
from ..integrate.simulate import METHODS, simulate

from .attractor_result import Attractor, AttractorCensus
from .attractor_census import _box, _census, _default_box, _integrator, _static_state
__all__ = ["Attractor", "AttractorCensus", "attractors"]


# ---------------------------------------------------------------------------------------------
# Argument handling
# ---------------------------------------------------------------------------------------------


def _model_of(model_or_system, rpm):
    return resolve(model_or_system, rpm, name="model_or_system")


def _options(transient, samples, max_period, period_tol, lyapunov_periods, match_tol, threads,
             rtol, atol, method, max_steps, max_step, bound):
    o = dict(transient=integer("transient", transient, minimum=0),
             samples=integer("samples", samples, minimum=2),
             max_period=integer("max_period", max_period, minimum=1),
             period_tol=real("period_tol", period_tol, positive=True),
             lyapunov_periods=integer("lyapunov_periods", lyapunov_periods, minimum=10),
             match_tol=real("match_tol", match_tol, positive=True),
             rtol=real("rtol", rtol, positive=True), atol=real("atol", atol, positive=True),
             method=choice("method", method, METHODS),
             max_steps=integer("max_steps", max_steps, minimum=1),
             max_step=real("max_step", max_step, minimum=0.0),
             bound=real("bound", bound, positive=True, allow_inf=True))
    if o["samples"] < 2 * o["max_period"]:
        raise ValueError(f"samples must be at least 2*max_period = {2 * o['max_period']}, "
                         f"got {o['samples']}")
    if threads is None:
        threads = os.cpu_count() or 1
    o["threads"] = integer("threads", threads, minimum=1)
    return o


def attractors(model_or_system, *, rpm=None, starts=64, seed=0, box=None, initial=None,
               static=True, orbit=True, transient=500, samples=64, max_period=16, period_tol=1e-4,
               lyapunov_periods=500, match_tol=1e-2, threads=None, rtol=1e-10, atol=1e-12,
               method="dop853", max_steps=10_000_000, max_step=0.0, bound=1e6):
    """Census of the coexisting attractors of one model from many initial conditions.

    ``attractors(model_or_system, *, rpm=None, starts=64, seed=0, box=None, initial=None,
    static=True, orbit=True, transient=500, samples=64, max_period=16, period_tol=1e-4,
    lyapunov_periods=500, match_tol=1e-2, threads=None, rtol=1e-10, atol=1e-12,
    method="dop853", max_steps=10_000_000, max_step=0.0, bound=1e6) -> AttractorCensus``

    The starts, all at tau = 0 (mesh phase 0), in this order: the static deflection at rest
    (``static``), the period-1 orbit found by Newton shooting from the default guesses of
    :func:`gearcore.floquet` (``orbit``; stable or not, left out when Newton fails), the rows of
    ``initial``, then random states drawn uniformly from ``box`` up to ``starts`` in all.

    Each start is integrated for ``transient`` mesh periods and ``samples`` Poincare samples are
    recorded and classified exactly as one point of :func:`gearcore.bifurcation` (the smallest
    period n <= max_period whose samples repeat within ``period_tol`` times the attractor size;
    0 for none). Non-periodic endings get their largest Lyapunov exponent over
    ``lyapunov_periods`` further periods. Endings are then grouped:

    - two periodic endings are one attractor when their periods agree and their last ``period``
      Poincare points agree, up to a cyclic shift, within ``match_tol`` times the attractor size;
    - two non-periodic endings are one attractor when their Poincare clouds overlap (the median
      distance of the points of each to the other cloud is within 3 times the median
      nearest-neighbour spacing inside a cloud) and their exponents agree within 4 combined
      standard errors or 25 %.

    Each periodic group is refined by Newton shooting (:func:`gearcore.floquet` with
    ``n = period`` from its Poincare point) and reduced to the least period of the refined orbit;
    groups that refine to one orbit are merged. This matters for weakly damped models, where an
    ending still settling (a slowly decaying bearing mode on top of a period-1 orbit) can pass the
    period test as period 4 or 5, or fail it. A non-periodic group with a clearly negative exponent
    (exponent + 3 standard errors < 0) whose cloud lies within ``match_tol`` of a stable orbit is
    merged into it for the same reason. The refined orbit gives the attractor's state,
    stability and exponent.

    Parameters
    ----------
    model_or_system : gearcore.Model or gearcore.GearSystem
    rpm : float
        Pinion speed (rev/min), required with a GearSystem (the model is ``system.model(rpm)``).
    starts : int
        Number of starts in all (at least those from ``static``, ``orbit`` and ``initial``).
    seed : int
        Seed of the random starts (numpy's default_rng): the census is deterministic for a seed.
    box : array (2*dof, 2), optional
        Lower and upper bound of each state component of the random starts (units of b and b wn).
        Default: centred on the period-1 orbit (else the static state), half-widths
        max(2, 3 size) for displacements and Omega times that for velocities, size the orbit's
        largest range of a component over one period.
    initial : array (k, 2*dof), optional
        Further starts (e.g. the state of a continuation sweep).
    static, orbit : bool
        Whether to include the static state and the Newton period-1 orbit.
    transient, samples, max_period, period_tol
        As for :func:`gearcore.bifurcation` (mesh periods discarded and recorded per start).
    lyapunov_periods : int
        Averaging window of the exponent of non-periodic endings (mesh periods).
    match_tol : float
        Relative tolerance for two periodic endings to be one orbit.
    threads : int, optional
        Starts integrated at once (default: all cores). Results do not depend on it.
    rtol, atol, method, max_steps, max_step, bound
        Integrator settings, as for :func:`gearcore.bifurcation` (default backend "dop853").

    Returns
    -------
    AttractorCensus
        ``.attractors`` (each with ``.period``, ``.fraction``, ``.lyapunov``, ``.state``,
        ``.regime``, ``.poincare``), ``.labels`` per start, ``.starts``.

    Raises
    ------
    ValueError
        Bad arguments, before any integration.

    Notes
    -----
    Starts that diverge or fail are labelled -1 and -2 and count in ``.diverged`` and
    ``.failed``; the attractors' fractions and these sum to 1. A census samples basins: an
    attractor with a small basin may be missed, and a long chaotic transient shorter than
    ``transient`` is not told apart from its final attractor. The cost is about ``starts``
    times one point of a bifurcation sweep (plus the Lyapunov window for non-periodic endings),
    divided by ``threads``. Ctrl-C raises KeyboardInterrupt once the starts already running have
    finished (each is one sweep point; the queued ones are dropped).

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.Model(dof=1, c33=0.04, Pm=0.1, Ea=0.1, Omega=0.62)
    >>> c = gearcore.attractors(m, starts=32)
    >>> [a.period for a in c.attractors]
    [1, 1]
    """
    model = _model_of(model_or_system, rpm)
    nst = integer("starts", starts, minimum=1)
    seed = integer("seed", seed, minimum=0)
    o = _options(transient, samples, max_period, period_tol, lyapunov_periods, match_tol, threads,
                 rtol, atol, method, max_steps, max_step, bound)
    # Each start keeps its Poincare tail (samples x dim) and is integrated for the transient, the
    # samples and (the chaotic ones) the Lyapunov periods: refused before the starts are drawn.
    check_request(f"attractors: {nst} starts", nbytes=3.0 * nst * (o["samples"] + 2) * model.dim * 8,
                  periods=float(nst) * (o["transient"] + o["samples"] + o["lyapunov_periods"]))
    if not isinstance(static, (bool, np.bool_)):
        raise ValueError(f"static must be True or False, got {static!r}")
    if not isinstance(orbit, (bool, np.bool_)):
        raise ValueError(f"orbit must be True or False, got {orbit!r}")
    dim = model.dim
    given = np.empty((0, dim))
    if initial is not None:
        given = np.asarray(initial, dtype=float)
        if given.ndim == 1 and given.size == dim:
            given = given[None, :]
        if given.ndim != 2 or given.shape[1] != dim or not np.all(np.isfinite(given)):
            raise ValueError(f"initial must be an array (k, {dim}) of finite states")
    nfixed = int(bool(static)) + int(bool(orbit)) + len(given)
    if nfixed > nst:
        raise ValueError(f"starts must be at least the {nfixed} given, static and orbit starts, got {nst}")
    if box is not None:
        box = _box(box, dim)
    settings = dict(rpm=rpm, starts=nst, seed=seed, static=bool(static), orbit=bool(orbit),
                    initial=int(len(given)), **o)

    fixed, kinds = [], []
    static_state = _static_state(model, o)
    if static:
        fixed.append(static_state)
        kinds.append("static")
    centre, orbit_size = static_state, 0.0
    if orbit or box is None:
        fr = floquet(model, n=1, **_integrator(o))
        if fr.converged:
            centre = fr.orbit
            traj = simulate(model, transient=0, periods=1, samples_per_period=64, y0=fr.orbit,
                            **_integrator(o))
            orbit_size = float(np.max(np.ptp(traj.y, axis=0)[0::2]))
            if orbit:
                fixed.append(fr.orbit.copy())
                kinds.append("orbit")
    fixed += list(given)
    kinds += ["given"] * len(given)
    if box is None:
        box = _default_box(model, centre, orbit_size)
    rng = np.random.default_rng(seed)
    nrand = nst - len(fixed)
    rand = box[:, 0] + (box[:, 1] - box[:, 0]) * rng.random((nrand, dim))
    all_starts = np.vstack([np.array(fixed).reshape(-1, dim), rand])
    kinds += ["random"] * nrand
    return _census(model, all_starts, kinds, box, o, settings)
