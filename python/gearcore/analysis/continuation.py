# Pseudo-arclength continuation of period-n orbits of the stroboscopic map through folds, with the
# fold, period-doubling, Neimark-Sacker and grazing points located on the branch, and switching.
"""Continuation of periodic orbits in one parameter (``gearcore.continuation``).

The unknowns are the orbit's state x at mesh phase 0 and the parameter p; the branch is the
solution curve of ``F(x, p) = P^n(x; p) - x = 0`` followed by arclength, so it turns back at folds
and follows unstable orbits as well as stable ones. See docs/analysis.md, "Continuation of
periodic orbits", for the method.
"""


import numpy as np

from .._internal.validate import choice, integer, real, vector
from .._internal.memory import check_request
from .floquet import floquet
from .continuation_result import SPECIAL_KINDS, ContinuationResult, SpecialPoint
from .continuation_steps import _run
from ..integrate.errors import diverged_as_solver_error, solver_error
from ..integrate.options import METHODS
from ..model.kinds import mesh_index
from .sweep import model_builder as _model_builder

__all__ = ["ContinuationResult", "SpecialPoint", "continuation", "SPECIAL_KINDS"]


def continuation(model_or_system, param, start, stop, *, n=1, y0=None, rpm=None, step=None,
                 min_step=None, max_step=None, max_steps=500, tol=1e-9, newton_iter=8,
                 locate_tol=1e-7, samples_per_period=128, extrema=True, imag_tol=1e-9,
                 dp_rel=1e-6, param_scale=None, max_amplitude=100.0, method="dop853", rtol=1e-10,
                 atol=1e-12, bound=1e6):
    """Pseudo-arclength continuation of a period-n orbit in one parameter.

    ``continuation(model_or_system, param, start, stop, *, n=1, y0=None, rpm=None, step=None,
    min_step=None, max_step=None, max_steps=500, tol=1e-9, newton_iter=8, locate_tol=1e-7,
    samples_per_period=128, extrema=True, imag_tol=1e-9, dp_rel=1e-6, param_scale=None,
    max_amplitude=100, method="dop853", rtol=1e-10, atol=1e-12, bound=1e6) -> ContinuationResult``

    The orbit at ``start`` is found by Newton shooting (:func:`gearcore.floquet`) and followed
    towards ``stop`` along the solution curve of ``P^n(x; p) - x = 0`` in the scaled unknowns
    z = (x, u), u = (p - start) / param_scale: tangent predictor, Newton corrector on the
    residual and the arclength condition ``t . (z - z_k) = ds`` with the exact monodromy
    ``dP^n/dx`` and ``dP^n/dp`` by central differences. The step adapts to the Newton iteration
    count; a corrector that fails halves it. Between consecutive points, a sign change of a test
    function marks a special point, located by regula falsi on the arclength: the tangent's
    p-component (fold), det(M + I) (period doubling), the count of complex multipliers outside
    the unit circle with their modulus (Neimark-Sacker), w3_min -+ 1 and w3_max -+ 1 (grazing,
    models with backlash only).

    Parameters
    ----------
    model_or_system : gearcore.Model or gearcore.GearSystem
    param : str
        As for :func:`gearcore.bifurcation`: a Model coefficient; for a GearSystem "rpm", "K", a
        numeric field or a model coefficient.
    start, stop : float
        The parameter interval; the branch starts at ``start`` heading towards ``stop`` and ends
        when the parameter leaves the interval (the last point then lies on its boundary).
    n : int
        Period of the orbit in mesh periods.
    y0 : array (2*dof,), optional
        Guess of the orbit at ``start`` (default: :func:`gearcore.floquet`'s own guesses).
    rpm : float
        Pinion speed for a GearSystem continuation in a parameter other than "rpm".
    step, min_step, max_step : float, optional
        First, smallest and largest arclength step, in units of the parameter (defaults
        ``|stop - start|`` / 100, / 1e5 and / 20). For a branch with little change in the state an
        arclength step is a parameter step.
    max_steps : int
        Step limit (the branch stops with ``reason`` "step limit").
    tol : float
        Newton tolerance on ``|P^n(x) - x|_inf / max(1, |x|_inf)``.
    newton_iter : int
        Newton iterations per corrector.
    locate_tol : float
        Special points are located to this distance in the parameter.
    samples_per_period : int
        Samples per mesh period for the extremes of w3 (refined between samples).
    extrema : bool
        Compute w3_min and w3_max (and grazing points); False saves one integration per point.
    imag_tol : float
        Relative imaginary part below which a multiplier counts as real.
    dp_rel : float
        Central-difference step in p, relative to ``|stop - start|``.
    param_scale : float, optional
        The change of the parameter that weighs as much in the arclength as a unit change of the
        state (units of b; default ``|stop - start|``): smaller values stride along the parameter,
        larger ones follow the state more closely.
    max_amplitude : float
        The branch stops when a state component of the orbit passes this value (units of b):
        a branch that runs off to infinite amplitude at a fixed parameter (the edge of a
        parametric resonance of the linear system the impacting one approaches) ends there.
    method, rtol, atol, bound
        Integrator settings as for :func:`gearcore.simulate` (default "dop853").

    Returns
    -------
    ContinuationResult

    Raises
    ------
    ValueError
        Bad arguments, before any integration.
    gearcore.SolverError
        No period-n orbit near the start (Newton shooting did not converge), or the response
        diverged ("diverged ...", ``.flag`` 1).

    Notes
    -----
    Each corrector iteration integrates n periods with the variational equations plus two plain
    runs for dP/dp; a branch point costs 2-4 iterations and one dense run for the extremes.

    Examples
    --------
    >>> r = gearcore.continuation(model, "Omega", 0.7, 1.1)        # doctest: +SKIP
    >>> [(s.kind, s.value) for s in r.special]                     # doctest: +SKIP
    """
    if not isinstance(param, str):
        raise ValueError(f"param must be a parameter name (str), got {param!r}")
    build = _model_builder(model_or_system, param, rpm)
    start = real("start", start)
    stop = real("stop", stop)
    if start == stop:
        raise ValueError(f"stop must differ from start ({start:g})")
    n = integer("n", n, minimum=1, maximum=10000)
    span = abs(stop - start)
    step = span / 100 if step is None else real("step", step, positive=True)
    min_step = span / 1e5 if min_step is None else real("min_step", min_step, positive=True)
    max_step = span / 20 if max_step is None else real("max_step", max_step, positive=True)
    if min_step > max_step:
        raise ValueError(f"min_step ({min_step:g}) must not exceed max_step ({max_step:g})")
    if not min_step <= step <= max_step:
        raise ValueError(f"step must lie in [min_step, max_step] = [{min_step:g}, {max_step:g}], "
                         f"got {step:g}")
    max_steps = integer("max_steps", max_steps, minimum=1)
    tol = real("tol", tol, positive=True)
    newton_iter = integer("newton_iter", newton_iter, minimum=1)
    # Each step: Newton iterations of n-period variational flows (and the extrema's samples).
    check_request(f"continuation: max_steps = {max_steps} of n = {n} periods",
                  periods=float(max_steps) * (newton_iter + 2) * n * 7)
    locate_tol = real("locate_tol", locate_tol, positive=True)
    samples_per_period = integer("samples_per_period", samples_per_period, minimum=4,
                                 maximum=100000)
    if not isinstance(extrema, (bool, np.bool_)):
        raise ValueError(f"extrema must be True or False, got {extrema!r}")
    imag_tol = real("imag_tol", imag_tol, minimum=0.0)
    dp_rel = real("dp_rel", dp_rel, positive=True)
    param_scale = span if param_scale is None else real("param_scale", param_scale,
                                                               positive=True)
    if dp_rel >= 0.1:
        raise ValueError(f"dp_rel must be below 0.1, got {dp_rel:g}")
    max_amplitude = real("max_amplitude", max_amplitude, positive=True)
    choice("method", method, tuple(METHODS))
    rtol = real("rtol", rtol, positive=True)
    atol = real("atol", atol, positive=True)
    bound = real("bound", bound, positive=True, allow_inf=True)
    try:
        first = build(start)
        build(stop)
    except ValueError as e:
        raise ValueError(f"start/stop give an invalid model: {e}") from None
    if y0 is not None:
        y0 = vector("y0", y0, length=first.dim)

    settings = dict(param=param, start=start, stop=stop, n=n, y0=None if y0 is None else
                    y0.tolist(), rpm=rpm, step=step, min_step=min_step, max_step=max_step,
                    max_steps=max_steps, tol=tol, newton_iter=newton_iter, locate_tol=locate_tol,
                    samples_per_period=samples_per_period, extrema=bool(extrema),
                    imag_tol=imag_tol, dp_rel=dp_rel, param_scale=param_scale,
                    max_amplitude=max_amplitude, method=method, rtol=rtol, atol=atol,
                    bound=bound, mesh_index=mesh_index(first))   # where w3 (a train: its first mesh) sits
    ctx = dict(run=_run, build=build, scale=param_scale, span=span, origin=start,
               direction=1.0 if stop > start else -1.0,
               integ=dict(rtol=rtol, atol=atol, method=method, bound=bound),
               # A train's first mesh stands for w3: its dead zone and half width beta.
               backlash=first.meshes[0]["backlash"] if hasattr(first, "meshes") else first.backlash,
               beta=first.meshes[0]["half_backlash"] if hasattr(first, "meshes") else 1.0,
               tol=tol, newton_iter=newton_iter, locate_tol=locate_tol, spp=samples_per_period,
               extrema=bool(extrema), imag_tol=imag_tol, dp_rel=dp_rel,
               lo=min(start, stop), hi=max(start, stop))

    at = f" at {param} = {start:g}"
    with diverged_as_solver_error(at):
        f = floquet(first, n=n, y0=y0, tol=tol, rtol=rtol, atol=atol, method=method, bound=bound)
    if not f.converged:
        raise solver_error(f"no period-{n} orbit found near the start {param} = {start:g}: "
                           f"Newton shooting did not converge ({f.message})")
    z0 = np.concatenate([f.orbit, [0.0]])
    with diverged_as_solver_error(f" continuing {param} from {start:g}"):
        return _run(ctx, settings, z0=z0, t0=None, first_step=step / param_scale,
                    origin_text=f"started at {param} = {start:g}")
