# gearcore.bifurcation: the attractor at each value of one swept parameter (the paper's Figs. 6, 11),
# on the sweep driver (sweep.py), and its result, BifurcationResult.
"""Bifurcation sweeps over one parameter."""

from dataclasses import dataclass, field

import numpy as np

from .._internal.result import ResultMixin
from .._internal.validate import choice, integer, vector
from ..model.kinds import mesh_index
from ..model.modal import settle_transient
from .classify import REFINE_FACTOR, refine_lyapunov
from .sweep import (REGIMES, STARTS, STATUS, _settings, check_sweep, model_builder, run_sweep,
                    sweep_settings_of)

__all__ = ["BifurcationResult", "REGIMES", "bifurcation"]


@dataclass(frozen=True, repr=False)
class BifurcationResult(ResultMixin):
    """A bifurcation sweep: the attractor at each parameter value (nondimensional states).

    Attributes
    ----------
    param : str
        The swept parameter.
    values : ndarray (npoints,)
        Its values, in the order given.
    poincare : ndarray (npoints, samples, 2*dof)
        States at mesh phase 0 of the recorded periods; NaN at failed and diverged points.
    period : ndarray (npoints,) int
        Period of the attractor in mesh periods (1 .. max_period), 0 not periodic (chaotic,
        quasi-periodic, or of a period above max_period), -1 failed or diverged.
    regime : ndarray (npoints,) int
        Contact regime over the recorded periods (see :data:`REGIMES`): 0 no tooth separation,
        1 single-sided impacts (separation, back flank never hit), 2 double-sided impacts,
        -1 failed or diverged.
    status : ndarray (npoints,) str
        "ok", "diverged" (a state component passed ``bound`` or became non-finite) or "failed"
        (the integrator failed); ``reason`` says why.
    reason : ndarray (npoints,) str
        Empty for ok points.
    impacts : ndarray (npoints,) int
        Contact-branch changes over the recorded periods (the transient left out, unlike
        ``SimulationResult.stats["impacts"]``, which counts the whole run).
    y_final : ndarray (npoints, 2*dof)
        State at the end of the recorded periods (what a continuation passes on).
    size : ndarray (npoints,)
        Attractor size (largest range of a state component over the recorded trajectory), the
        scale of the period tolerance.
    period_distance : ndarray (npoints,)
        Largest distance of samples ``period`` apart, / size (for period 0: the least such
        distance over all candidate periods): how clear-cut the classification is.
    lyapunov, lyapunov_error : ndarray (npoints,) or None
        Largest Lyapunov exponent (per unit tau) and its convergence estimate (std of 10 block
        averages / sqrt(10)), if asked, over ``lyapunov_periods``.
    lyapunov_refined, lyapunov_refined_error : ndarray (npoints,) or None
        The same where the first estimate was undecided (a non-periodic point whose exponent lies
        inside ``CHAOS_MARGIN`` error bars of zero, :func:`gearcore.analysis.classify.lyapunov_decided`)
        run again over ``lyapunov_refine`` times the periods from the point's final state; equal to
        ``lyapunov`` elsewhere. The classes (:func:`gearcore.analysis.classify.classes_of`) use these.
    lyapunov_refined_mask : ndarray (npoints,) bool or None
        The points that were run again.
    floquet_max : ndarray (npoints,) or None
        Largest multiplier modulus of the continued period-n orbit, if asked (NaN where Newton
        did not converge).
    floquet_multipliers : ndarray (npoints, 2*dof) complex or None
        NaN where Newton did not converge.
    floquet_bifurcation : ndarray (npoints,) str or None
        As :attr:`FloquetResult.bifurcation`; "unknown" where Newton did not converge.
    floquet_converged : ndarray (npoints,) bool or None
    floquet_status : ndarray (npoints,) str or None
        "ok", "loose" (accepted within the integrator's achievable accuracy) or "failed" per
        point, as :attr:`FloquetResult.status` (with its CVODE Adams retry), after the pass back
        down the sweep.
    floquet_reason : ndarray (npoints,) str or None
        The shooting's message per point: why it failed, or how it converged.
    floquet_orbit : ndarray (npoints, 2*dof) or None
        The orbit at phase 0; NaN where Newton did not converge.
    floquet_seed : ndarray (npoints,) int or None
        The index of the point whose orbit was the guess that converged at each point (the one
        before it in the sweep's order, or after it on the pass back down): a continuation step
        from one to the other. -1 where the orbit was found from the point's own final or start
        state (it may lie on another branch than its neighbours') or not at all.
        :func:`gearcore.plotting.plot_floquet_max` joins points only along these links.
    settings : dict
        Every argument used, with the gearcore and SUNDIALS versions.
    models : list of Model
    method : ndarray (npoints,) str
        The backend that integrated each point's attractor: the method asked for, or "dop853"
        where the default "propagator" refused the point's model and fell back (the settings'
        ``propagator_fallback``).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.bifurcation(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), "Omega", [0.8, 1.2],
    ...                          transient=50, samples=32)
    >>> r.values.tolist(), r.poincare.shape[:2]
    ([0.8, 1.2], (2, 32))
    """

    _XARRAY = "bifurcation_to_xarray"

    param: str
    values: np.ndarray
    poincare: np.ndarray
    period: np.ndarray
    regime: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    impacts: np.ndarray
    y_final: np.ndarray
    size: np.ndarray
    period_distance: np.ndarray
    lyapunov: np.ndarray
    lyapunov_error: np.ndarray
    floquet_max: np.ndarray
    floquet_multipliers: np.ndarray
    floquet_bifurcation: np.ndarray
    floquet_converged: np.ndarray
    floquet_orbit: np.ndarray
    settings: dict
    models: list = field(repr=False)
    floquet_status: np.ndarray = None
    floquet_reason: np.ndarray = None
    method: np.ndarray = None
    floquet_seed: np.ndarray = None
    lyapunov_refined: np.ndarray = None
    lyapunov_refined_error: np.ndarray = None
    lyapunov_refined_mask: np.ndarray = None

    @property
    def ok(self):
        """Mask of the points that completed (the only ones to plot as data)."""
        return self.status == "ok"

    def floquet_summary(self):
        """One line on the Floquet shooting of the sweep: how many points are "ok", "loose" and
        "failed", and the first failure's point and reason ("" without ``floquet=True``).

        Returns
        -------
        str
            The counts, then the first failure's reason (at most 300 characters).

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05)
        >>> r = gearcore.bifurcation(m, "Omega", [0.8, 0.9], transient=50, samples=32, floquet=True)
        >>> r.floquet_summary()
        "Floquet: 2 ok, 0 loose (within the integrator's accuracy), 0 failed"
        """
        st = self.floquet_status
        if st is None:
            return ""
        failed, loose = int((st == "failed").sum()), int((st == "loose").sum())
        text = (f"Floquet: {st.size - failed - loose} ok, {loose} loose (within the integrator's "
                f"accuracy), {failed} failed")
        if failed:
            i = int((st == "failed").argmax())
            text += f" (first at {self.param} = {self.values[i]:g}: {self.floquet_reason[i][:300]})"
        return text

    def coordinate(self, coord="w3"):
        """Index of a state coordinate ("w3", "w3'", "w1", ...) in the state vector.

        Returns
        -------
        int
            Column of ``coord`` in the state vector (and in ``poincare``).

        Examples
        --------
        >>> import gearcore
        >>> r = gearcore.bifurcation(gearcore.Model(dof=1), "Omega", [1.0], transient=10, samples=32)
        >>> r.coordinate("w3"), r.coordinate("w3'")
        (0, 1)
        """
        dim = self.poincare.shape[2]
        names = ["w3", "w3'"] if dim == 2 else ["w1", "w1'", "w2", "w2'", "w3", "w3'"]
        m = self.models[0] if self.models else None
        if hasattr(m, "state_labels"):   # a train: its coordinates' names; "w3" the first mesh
            names = m.state_labels
            if coord in ("w3", "w3'"):
                return mesh_index(m) + (coord == "w3'")
        if coord not in names:
            raise ValueError(f"coord must be one of {names}, got {coord!r}")
        return names.index(coord)

    def points(self, coord="w3"):
        """(x, y) of every Poincare sample of the ok points, flattened for a scatter plot.

        Returns
        -------
        x, y : ndarray
            Parameter value and ``coord`` of each sample (flat arrays of equal length).

        Examples
        --------
        >>> import gearcore
        >>> r = gearcore.bifurcation(gearcore.Model(dof=1), "Omega", [0.9, 1.1], transient=10, samples=32)
        >>> x, y = r.points()
        >>> x.shape == y.shape == (64,)
        True
        """
        i = self.coordinate(coord)
        ok = self.ok
        s = self.poincare.shape[1]
        x = np.repeat(self.values[ok], s)
        y = self.poincare[ok, :, i].ravel()
        return x, y


def bifurcation(model_or_system, param, values, *, rpm=None, transient=300, samples=64,
                threads=None, y0=None, start="fresh", max_period=16, period_tol=1e-4,
                range_samples=16, lyapunov=False, lyapunov_periods=500, renormalize=1,
                floquet=False, floquet_n=1, floquet_tol=1e-10, floquet_max_iter=40,
                imag_tol=1e-9, rtol=None, atol=None, method=None, max_steps=None,
                max_step=None, bound=None, integrator=None, progress=False, max_memory=None,
                lyapunov_refine=REFINE_FACTOR):
    """Bifurcation sweep of the attractor over the values of one parameter.

    ``bifurcation(model_or_system, param, values, *, rpm=None, transient=300, samples=64,
    threads=None, y0=None, start="fresh", max_period=16, period_tol=1e-4, range_samples=16,
    lyapunov=False, lyapunov_periods=500, renormalize=1, floquet=False, floquet_n=1,
    floquet_tol=1e-10, floquet_max_iter=40, imag_tol=1e-9, rtol=None, atol=None, method=None,
    max_steps=None, max_step=None, bound=None, integrator=None, progress=False, max_memory=None,
    lyapunov_refine=8) -> BifurcationResult``

    (``None`` integrator settings are those of :class:`gearcore.IntegratorOptions`: rtol 1e-10,
    atol 1e-12, max_steps 10_000_000, max_step 0, bound 1e6; method None is "propagator".)

    For each value one Model is built (so any parameter works) and integrated for ``transient``
    mesh periods, then ``samples`` periods are recorded with the Poincare section at mesh phase 0.

    Parameters
    ----------
    model_or_system : gearcore.Model or gearcore.GearSystem
    param : str
        For a Model: any coefficient of :data:`gearcore.PARAMETERS` (Omega, Pm, Ea, c33, k22, ...).
        For a GearSystem: "rpm" (pinion speed), "K" (support stiffness ratio k2/k1, k1 kept, the
        paper's section 4.2), any numeric GearSystem field (SI units) or a model coefficient (an
        override of :meth:`GearSystem.model`).
    values : array
        The parameter values, any order; results come back in this order.
    rpm : float
        Pinion speed for a GearSystem sweep of any param other than "rpm".
    transient, samples : int
        Periods discarded, then periods recorded, at each point. ``transient="auto"``: the longest
        that any point's slowest linear mode needs to decay by 1e-6 (at least 300,
        :func:`gearcore.model.modal.settle_transient`), the CLI's default.
    threads : int, optional
        OpenMP threads for ``start="fresh"`` (default: all cores). The result of a point depends
        only on its own inputs, so it is bitwise the same for any thread count.
    y0 : array (2*dof,), optional
        Start state (default: each model's static deflection at rest).
    start : {"fresh", "up", "down"}
        "fresh": every point from y0 (in parallel). "up" / "down": a serial continuation in
        increasing / decreasing parameter value, each point starting from the final state of the
        one before (from y0 again after a failed or diverged point); the two reveal coexisting
        attractors and jumps.
    max_period, period_tol, range_samples
        Period classification: the smallest n <= max_period with every pair of Poincare samples n
        apart within ``period_tol * size`` (sup norm over the state), size the largest range of a
        state component over the recorded trajectory sampled ``range_samples`` times a period;
        distances below the integrator's noise level 100 (``rtol |y|max + atol``) count as zero.
        No such n: 0 (not periodic). ``samples`` must be at least 2 max_period.
    lyapunov : bool
        Also the largest Lyapunov exponent at each point, over ``lyapunov_periods`` periods from
        the end of the recorded ones (QR every ``renormalize`` periods).
    lyapunov_refine : int
        At the non-periodic points whose exponent is inside its error bar, the exponent is run
        again over this many times ``lyapunov_periods`` before the point is classed
        (``lyapunov_refined``); 0: never.
    floquet : bool
        Also the Floquet multipliers of the period-``floquet_n`` orbit at each point, continued
        from value to value (in the order of ``start``; ascending for "fresh"): the guesses are
        the previous point's orbit, then this point's final state, then its start state; Newton
        with ``floquet_tol``, ``floquet_max_iter``, ``imag_tol`` as in :func:`floquet`. The orbit
        is followed where it is unstable too (the paper's Figs. 17 and 19). A point where no guess
        converges is tried once more on a pass back down the sweep, from the next point's orbit
        (a branch that folds away below it); its ``floquet_reason`` then says so.
    rtol, atol, method, max_steps, max_step
        Integrator settings, as for :func:`gearcore.simulate`. Sweeps default to "propagator"
        (:data:`gearcore.integrate.options.SWEEP_METHOD`: precomputed transition matrices per contact
        branch, about 5x faster than "dop853" per point on the paper preset, see BENCHMARKS.md),
        with the precomputation at ``rtol``/``atol``; a point whose model the propagator refuses
        (a stiffness waveform too rough for its series, docs/analysis.md) is integrated with
        "dop853" instead, and ``method`` of the result says so. An explicit ``method="propagator"``
        never falls back (such a point is "failed" with the refusal as its reason); "dop853" is
        the explicit one-step backend, "adams" / "bdf" select CVODE.
    bound : float
        A state component beyond this magnitude marks the point "diverged".
    integrator : gearcore.IntegratorOptions, optional
        The integrator settings in one object, instead of rtol ... bound.
    max_memory : float or str, optional
        Limit on the estimated memory of the results (bytes, or "8G"): a larger request is
        refused with its estimate before any work (default: ``GEARCORE_MAX_MEMORY`` or 4 GiB,
        :func:`gearcore._internal.memory.max_memory`).
    progress : bool or callable
        True: a progress bar on stderr (plain periodic lines when stderr is not a terminal); a
        callable: called as ``progress(done, total)`` from the calling thread while the sweep runs
        (a unit of work is one point's attractor, and with ``floquet=True`` also one point's
        shooting). Reported from C++ where the interrupt is polled; the results are bitwise the
        same with or without it.

    Returns
    -------
    gearcore.BifurcationResult
        The attractor at each value, with its period, regime, status and (on request) exponent and
        Floquet multipliers.

    Notes
    -----
    Failures: A point whose integration fails (gearcore.SolverError) is "failed", one that diverges
    is "diverged"; both carry their reason, have NaN samples and period -1, and the rest of the
    sweep completes. Ctrl-C stops the whole sweep within a fraction of a second
    (KeyboardInterrupt).

    Performance: Points run in parallel with one integrator (one Flow) per thread (near-linear
    speed-up with the cores, bench/bench_sweep.cpp); "up"/"down" are serial. The Floquet
    continuation is serial but cheap (a few Newton iterations of floquet_n periods per point).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.bifurcation(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), "Omega", [0.8, 1.0, 1.2],
    ...                          transient=50, samples=32)
    >>> r.status.tolist()
    ['ok', 'ok', 'ok']
    """
    if not isinstance(param, str):
        raise ValueError(f"param must be a parameter name (str), got {param!r}")
    build = model_builder(model_or_system, param, rpm)
    lyapunov_refine = integer("lyapunov_refine", lyapunov_refine, minimum=0)
    if isinstance(transient, str) and transient == "auto":
        transient = max(settle_transient(build(float(v))) for v in vector("values", values, min_length=1))
    values = vector("values", values, min_length=1)
    nthreads = 0 if threads is None else integer("threads", threads, minimum=1)
    choice("start", start, STARTS)
    settings = sweep_settings_of(locals())
    check_sweep(f"bifurcation: {values.size} values x {settings.samples} samples", values.size, settings,
                2 * getattr(model_or_system, "dof", 3), max_memory=max_memory, keyword=True)
    models = []
    for i, v in enumerate(values):
        try:
            models.append(build(float(v)))
        except ValueError as e:
            raise ValueError(f"values[{i}] = {v:g} gives an invalid model: {e}") from None
    dim = models[0].dim
    if y0 is not None:
        y0 = vector("y0", y0, length=dim)

    ascending = np.argsort(values, kind="stable")
    order = ascending[::-1] if start == "down" else ascending
    label = f"{param} sweep"
    r = run_sweep(models, settings, y0=y0, continuation=start != "fresh", order=order,
                  threads=nthreads, progress=progress, label=label)
    record = _settings(param=param, rpm=rpm, threads=int(r["threads"]), threads_requested=threads,
                       y0=None if y0 is None else y0.tolist(), start=start, lyapunov_refine=lyapunov_refine,
                       **settings.as_dict())
    if hasattr(model_or_system, "excitation"):   # a train: its common period at each speed
        ex = [model_or_system.excitation(float(v)) for v in values]
        record.update(period_s=[e["period_s"] for e in ex], mesh_periods=ex[0]["mesh_periods"])
    fq = r.get("floquet")
    npts = values.size
    fmax = fmult = fbif = fconv = forbit = fstatus = freason = fseed = None
    if fq is not None:
        fstatus = np.array([f["status"] for f in fq], dtype=str)
        freason = np.array([f["message"] for f in fq], dtype=str)
        # Only converged orbits carry data: the best iterate of a failed Newton run is no orbit.
        fconv = np.array([f["converged"] for f in fq], dtype=bool)
        fmax = np.where(fconv, [f["max_modulus"] for f in fq], np.nan)
        fmult = np.array([f["multipliers"] for f in fq], dtype=complex).reshape(npts, dim)
        fmult[~fconv] = np.nan
        fbif = np.where(fconv, [f["bifurcation"] for f in fq], "unknown")
        forbit = np.array([f["orbit"] for f in fq], dtype=float).reshape(npts, dim)
        forbit[~fconv] = np.nan
        fseed = np.array([f["seed"] for f in fq], dtype=int)
    status = STATUS[np.asarray(r["status"], dtype=int)]
    period = np.asarray(r["period"], dtype=int)
    lref = lref_err = lref_mask = None
    if settings.lyapunov:
        if lyapunov_refine:
            lref, lref_err, lref_mask = refine_lyapunov(
                models, period, status, r["lyapunov"], r["lyapunov_error"], r["y_final"],
                periods=settings.lyapunov_periods, factor=lyapunov_refine, integrator=settings.integrator,
                threads=nthreads or None)
        else:
            lref, lref_err = np.array(r["lyapunov"]), np.array(r["lyapunov_error"])
            lref_mask = np.zeros(npts, dtype=bool)
    return BifurcationResult(
        param=param, values=values.copy(), poincare=r["poincare"],
        period=period, regime=np.asarray(r["regime"], dtype=int),
        status=status, reason=np.array(r["reason"], dtype=str),
        impacts=np.asarray(r["impacts"], dtype=int), y_final=r["y_final"], size=r["size"],
        period_distance=r["period_distance"],
        lyapunov=r["lyapunov"] if settings.lyapunov else None,
        lyapunov_error=r["lyapunov_error"] if settings.lyapunov else None,
        floquet_max=fmax, floquet_multipliers=fmult, floquet_bifurcation=fbif,
        floquet_converged=fconv, floquet_orbit=forbit, settings=record, models=models,
        floquet_status=fstatus, floquet_reason=freason, floquet_seed=fseed,
        method=np.array(r["method"], dtype=str) if "method" in r else None,
        lyapunov_refined=lref, lyapunov_refined_error=lref_err, lyapunov_refined_mask=lref_mask)
