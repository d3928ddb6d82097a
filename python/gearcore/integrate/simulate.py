# gearcore.simulate: one response of the model, integrated in C++ (CVODE) past a transient, with
# uniform samples and the Poincare section at mesh phase 0.
"""Time integration of one response."""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._internal.result import ResultMixin
from .._internal.memory import check_request
from .._internal.validate import integer, real, vector
from ..model.kinds import mesh_index, resolve
from ..model.model import Model
from ..model.modal import settle_transient
from ..model.system import GearSystem
from ..model.units import SIResponse
from .options import DEFAULT_METHOD, METHODS as _METHODS, integrator_options

__all__ = ["simulate", "simulate_system", "SimulationResult", "METHODS"]

# The names of the integration methods (gearcore.METHODS describes each), sorted.
METHODS = tuple(sorted(_METHODS))

# The most samples one call records (about 24 GB for dof=3): more would exhaust memory.
MAX_SAMPLES = 500_000_000


@dataclass(frozen=True, repr=False)
class SimulationResult(ResultMixin):
    """The recorded part of a response (nondimensional units).

    Attributes
    ----------
    t : ndarray (N,)
        Sample times tau, uniform, ``samples_per_period`` per mesh period, starting at phase 0 of
        the first recorded period.
    y : ndarray (N, 2*dof)
        State at each sample, order (w1, w1', w2, w2', w3, w3') or (w3, w3').
    force : ndarray (N,)
        Nondimensional mesh force c33 w3' + kbar f(w3) (units of b k_mean).
    contact : ndarray (N,) int8
        Contact branch: +1 drive flank, 0 teeth separated, -1 back flank.
    poincare : ndarray (periods, 2*dof)
        State at mesh phase 0 of each recorded period (the stroboscopic map).
    y_final : ndarray (2*dof,)
        State at the end of the run (to continue from).
    status : int
        0 success, 1 the response diverged (``|state|`` passed ``bound``; arrays hold what was
        recorded before).
    message : str
    stats : dict
        Integrator counters (steps, rhs_evals, jac_evals, restarts), ``impacts`` (contact-branch
        changes over the whole run, transient included: a count of integrator events, unlike
        ``BifurcationResult.impacts``, which counts the recorded periods only; for the recorded
        response count the changes of ``contact``), ``stops`` (restarts at stiffness jumps),
        ``backend``.
    settings : dict
        The arguments used, with the gearcore and SUNDIALS versions.
    system, rpm : GearSystem and float, or None
        Set when the response came from a GearSystem (``gearcore.simulate(system, rpm=...)`` or
        :func:`gearcore.simulate_system`): the drive and pinion speed the model came from, which
        give the SI view :attr:`si`.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), transient=10, periods=4)
    >>> r.y.shape[1], r.poincare.shape[0]
    (2, 4)
    """

    _XARRAY = "simulation_to_xarray"

    t: np.ndarray
    y: np.ndarray
    force: np.ndarray
    contact: np.ndarray
    poincare: np.ndarray
    y_final: np.ndarray
    status: int
    message: str
    stats: dict
    settings: dict
    model: Model = field(repr=False)
    system: object = field(default=None, repr=False)
    rpm: float = None

    @property
    def si(self):
        """:class:`gearcore.model.units.SIResponse`: the arrays in SI units (s, m, N); only for a result
        of a GearSystem (ValueError for one of a bare Model)."""
        if self.system is None:
            raise ValueError("this result has no GearSystem (it was simulated from a bare Model): SI views "
                             "need gearcore.simulate(system, rpm=...) or gearcore.simulate_system(system, rpm)")
        return SIResponse(self, self.system, self.rpm)

    @property
    def success(self):
        return self.status == 0

    @property
    def w3(self):
        """Dynamic transmission error w3 at each sample."""
        return self.y[:, mesh_index(self.model)]


def as_model(model, rpm=None):
    """The :class:`Model` of ``model``: a Model as it is (``rpm`` must then be None), or a
    :class:`gearcore.GearSystem` at pinion speed ``rpm`` (required then), i.e. ``model.model(rpm)``.

    Raises
    ------
    ValueError
        Neither a Model nor a GearSystem, a GearSystem without ``rpm``, or a Model with ``rpm``.
    """
    if isinstance(model, GearSystem):
        if rpm is None:
            raise ValueError("rpm (pinion speed, rpm) is required with a GearSystem")
        speed = real("rpm", rpm, positive=True) * math.pi / 30.0 * model.R1
        if speed > 500.0:  # no gear survives such a pitch-line speed (a unit slip: --rpm 1e9)
            raise ValueError(f"rpm = {rpm:g} gives a base-circle speed of {speed:.3g} m/s, beyond any gear "
                             "(below 40 m/s usual for spur gears, 500 at most)")
        return model.model(rpm)
    # A Drivetrain at rpm, a TrainModel or a Model as it is (gearcore.model.kinds).
    return resolve(model, rpm)


def simulate(model, *, rpm=None, transient=200, periods=100, samples_per_period=32, y0=None, rtol=None,
             atol=None, method=None, max_steps=None, max_step=None, bound=None, integrator=None):
    """Integrate ``model`` past a transient and record its response.

    ``simulate(model, *, transient=200, periods=100, samples_per_period=32, y0=None, rtol=1e-10,
    atol=1e-12, method="dop853", max_steps=10_000_000, max_step=0.0, bound=1e6, integrator=None)``

    Parameters
    ----------
    model : gearcore.Model or gearcore.GearSystem
        The model; a GearSystem is taken at pinion speed ``rpm``.
    rpm : float, optional
        Pinion speed (rpm), with a GearSystem only.
    transient : int or "auto"
        Mesh periods (T = 2 pi / Omega) integrated and discarded; "auto": chosen for the model, long
        enough for its slowest linear mode to decay by 1e-6 (at least 300,
        :func:`gearcore.model.modal.settle_transient`), the CLI's default.
    periods : int
        Mesh periods recorded.
    samples_per_period : int
        Uniform samples per recorded period.
    y0 : array (2*dof,), optional
        Initial state at tau = 0 (phase 0); default: at rest with the mean static mesh deflection,
        w3 = 1 + Pm / mean(kbar) (Pm / mean(kbar) without backlash).
    rtol, atol : float
        Relative and absolute tolerances of the integrator (per step, on every component).
    method : {"dop853", "adams", "bdf", "propagator"}
        The integration backend (default ``gearcore.integrate.options.DEFAULT_METHOD``, "dop853", as in the
        sweeps): CVODE's linear multistep families "adams" and
        "bdf" (for stiff variants), or "dop853", the explicit Dormand-Prince 8(5,3) method with
        Hairer's step-size control and 7th-order dense output, on which the outputs are
        interpolated and the crossings of w3 = +-1 located. For this non-stiff model "dop853" is
        about 100 times faster than "adams" at equal accuracy (BENCHMARKS.md); the two agree to
        their tolerances. "propagator" precomputes the transition matrices of each contact branch
        over sub-intervals of the mesh period (by "dop853" at rtol/atol) and steps by matrix
        products, locating crossings on Chebyshev series (docs/analysis.md, "The propagator").
    max_steps : int
        Step limit per integration call (CVODE's mxstep; step attempts for "dop853").
    max_step : float
        Largest step (0: no limit).
    bound : float
        A state component beyond this magnitude ends the run with ``status = 1`` (diverged).
    integrator : gearcore.IntegratorOptions, optional
        All of rtol, atol, method, max_steps, max_step and bound in one object (instead of those
        keywords).

    Returns
    -------
    gearcore.SimulationResult
        The recorded response (nondimensional), its Poincare samples and the solver's statistics.

    Raises
    ------
    ValueError
        Bad arguments, before any integration.
    gearcore.SolverError
        The integrator failed; ``.flag`` is its return flag (CVODE's flags; "dop853" uses
        CVODE's numbers for the same failures: -1 too much work, -3 step size too small).

    Notes
    -----
    Numerics: The contact branch is held fixed within each step and switched only at a crossing of
    w3 = +-1 located by the backend's root finder; the integrator also stops and restarts at every
    jump of the mesh stiffness, so each smooth piece is integrated on its own. The GIL is released
    while the C++ code runs; Ctrl-C interrupts it (KeyboardInterrupt).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.Model(dof=1, Omega=1.2, Pm=0.1, Ea=0.1), transient=20, periods=8)
    >>> r.success, r.poincare.shape
    (True, (8, 2))
    """
    system = model if isinstance(model, GearSystem) else None   # the SI view is the pair's
    # A train says its common period (s) and how many periods of its first mesh that is.
    excitation = model.excitation(rpm) if hasattr(model, "excitation") and rpm is not None else None
    model = as_model(model, rpm)
    if isinstance(transient, str) and transient == "auto":
        transient = settle_transient(model)
    transient = integer("transient", transient, minimum=0, maximum=10**12)
    periods = integer("periods", periods, minimum=1, maximum=10**9)
    samples_per_period = integer("samples_per_period", samples_per_period, minimum=1, maximum=10**6)
    if periods * samples_per_period > MAX_SAMPLES:
        raise ValueError(f"periods * samples_per_period = {periods * samples_per_period} exceeds "
                         f"{MAX_SAMPLES} samples; record fewer periods or samples_per_period")
    # t, y, force, contact: (dim + 3) doubles a sample, held twice (C++ and numpy).
    check_request(f"simulate: transient {transient} + {periods} periods x {samples_per_period} samples",
                  nbytes=2.0 * periods * samples_per_period * (model.dim + 3) * 8, periods=transient + periods)
    if y0 is not None:
        y0 = vector("y0", y0, length=model.dim)
    io = integrator_options(integrator, default_method=DEFAULT_METHOD, method=method, rtol=rtol,
                            atol=atol, max_steps=max_steps, max_step=max_step, bound=bound)
    o = _core.SimulationOptions()
    o.transient, o.periods, o.samples_per_period, o.y0 = transient, periods, samples_per_period, y0
    o.integrator = io.to_core()
    r = _core.simulate(model._core, o)
    stats = {k: r[k] for k in ("steps", "rhs_evals", "jac_evals", "restarts", "impacts", "stops", "backend")}
    settings = dict(transient=transient, periods=periods, samples_per_period=samples_per_period,
                    y0=None if y0 is None else y0.tolist(), **io.as_dict(),
                    version=_core.__version__, sundials=_core.sundials_version)
    if excitation is not None:
        settings.update(period_s=excitation["period_s"], mesh_periods=excitation["mesh_periods"])
    return SimulationResult(t=r["t"], y=r["y"], force=r["force"], contact=r["contact"],
                            poincare=r["poincare"], y_final=r["y_final"], status=r["status"],
                            message=r["message"], stats=stats, settings=settings, model=model,
                            system=system, rpm=None if system is None else float(rpm))


def simulate_system(system, rpm, **options):
    """Simulate a GearSystem at pinion speed ``rpm``; the result carries its SI view ``.si``.

    Parameters
    ----------
    system : gearcore.GearSystem
    rpm : float
        Pinion speed (min^-1).
    **options
        Any argument of :func:`gearcore.simulate` (transient, periods, samples_per_period, y0,
        rtol, atol, method, ...), in its nondimensional units.

    Returns
    -------
    gearcore.SimulationResult
        The same nondimensional arrays as ``gearcore.simulate(system.model(rpm), **options)``,
        with ``system`` and ``rpm`` set, so that ``result.si`` is its :class:`SIResponse`.

    Raises
    ------
    ValueError
        ``system`` not a GearSystem, a bad ``rpm`` or option, before any integration.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate_system(gearcore.presets.paper(), 1500.0, transient=50, periods=5,
    ...                              method="dop853")
    >>> r.si.mesh_force.shape == r.force.shape
    True
    """
    if not isinstance(system, GearSystem):
        raise ValueError(f"system must be a gearcore.GearSystem, got {type(system).__name__}")
    r = simulate(system.model(rpm), **options)
    return dataclasses.replace(r, system=system, rpm=float(rpm))
