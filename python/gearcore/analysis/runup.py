# Run-up and coast-down of a GearSystem: a speed ramp (and load steps) cut into mesh periods whose
# boundaries lie where the ramp's integrated mesh phase reaches 2 pi k; the C++ core integrates them.
# A train's run-up is dispatched to train_runup.py (its common period in place of the mesh period).
"""Run-ups and coast-downs (:func:`runup`) and their order spectrum over speed (waterfall).

The scheme: the mesh phase of the continuous ramp rpm(t) is phi(t) = 2 pi Z1 / 60 * int rpm dt. Mesh
period k spans [t_k, t_k+1] with phi(t_k) = 2 pi k exactly; over it the speed is held at that
period's mean speed 60 / (Z1 (t_k+1 - t_k)) and the model (Omega, Pm) is the steady one at that
speed, the state carried over from the previous period unchanged. So the phase advances by exactly
2 pi per period and agrees with the ramp's at every period boundary; within a period the speed is a
step function of time. The term of the angular acceleration in the equation of motion (the inertia of
the ramp itself) is left out: it is of order (d rpm / dt) / (rpm Omega) relative to the mesh forcing.
"""

import math

import numpy as np

from .. import _core
from .._internal.memory import check_memory
from .._internal.validate import vector
from ..integrate.options import integrator_options
from ..model.kinds import SYSTEMS
from ..model.system import GearSystem
from ..model.train_model import TrainModel
from .modes import _system, modes
from .runup_result import MAX_PERIODS, RunupResult, ramp_arguments

__all__ = ["RunupResult", "runup"]


def _period_bounds(system, rpm_from, rpm_to, duration):
    """Times t_k (s) where the linear ramp's mesh phase reaches 2 pi k, k = 0 .. N (N whole periods)."""
    b = system.Z1 * rpm_from / 60.0
    a = system.Z1 * (rpm_to - rpm_from) / (120.0 * duration)
    cycles = b * duration + a * duration ** 2
    n = int(math.floor(cycles * (1.0 + 1e-14)))
    if n < 1:
        raise ValueError(f"duration = {duration} s is shorter than one mesh period at these speeds")
    if n > MAX_PERIODS:
        raise ValueError(f"duration = {duration} s gives {n} mesh periods (more than {MAX_PERIODS}): "
                         "is duration in seconds?")
    k = np.arange(n + 1, dtype=float)
    # a t^2 + b t = k, in the form that keeps precision for a -> 0 and for a < 0 (coast-down).
    return 2.0 * k / (b + np.sqrt(b * b + 4.0 * a * k))


def runup(system, rpm_from, rpm_to, duration, *, load_steps=(), samples_per_period=16, y0=None,
          method=None, rtol=None, atol=None, integrator=None):
    """Run-up (rpm_to > rpm_from) or coast-down (rpm_to < rpm_from) over a linear speed ramp.

    Parameters
    ----------
    system : gearcore.GearSystem, drive, gearcore.Drivetrain or a train in matrix form
        A train (``Drivetrain``, ``Drivetrain.from_matrices``, a drive file's loaded-contact train
        ``Drive.dynamics()``) runs period by period of its common period
        (:func:`gearcore.analysis.train_runup.train_runup`); a ``TrainModel`` is refused (it has
        no speed in rpm nor load laws).
    rpm_from, rpm_to : float
        Pinion speed (rpm) at the start and the end of the ramp (equal: a dwell at one speed); for a
        train the speed of its first mesh's first body.
    duration : float
        Length of the ramp (s).
    load_steps : sequence of (float, float)
        ``(time in s, factor)``: from that time on, the drive's torques (motor and load, so the mean
        mesh force) are ``factor`` times the steady ones at the current speed.
    samples_per_period : int
        Uniform samples in each mesh period (phase 0 included); of the first mesh for a train.
    y0 : array (2*dof,), optional
        Nondimensional initial state (a train's: of ``train.model(rpm)``); default: at rest with the
        static mesh deflection at rpm_from.
    method, rtol, atol, integrator
        The integrator, as in :func:`gearcore.simulate`; default "dop853" (the propagator would
        rebuild its table for every period's speed).

    Returns
    -------
    RunupResult
        TE (m), mesh force (N), speed over time; :meth:`RunupResult.waterfall` gives the order
        spectrum over speed. A diverging run ends early with ``status = 1``.

    Notes
    -----
    Mesh period by mesh period, each at its own steady speed (module docstring): the period
    boundaries fall where the ramp's mesh phase is 2 pi k, the speed is held within a period. A ramp
    of one speed reproduces :func:`gearcore.simulate` at that speed (tested to 1e-9). A train holds
    the speed over its common period (``mesh_periods`` mesh periods of its first mesh: one for the
    builder's pair, whose run-up is the pair's to 1e-13; a pinion revolution for a loaded contact).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.runup(gearcore.presets.paper(), 1000.0, 1200.0, 0.05, samples_per_period=8)
    >>> r.success, bool(r.period_rpm[0] < r.period_rpm[-1])
    (True, True)
    >>> t = gearcore.Drivetrain.from_system(gearcore.presets.paper())    # the same pair as a train
    >>> gearcore.runup(t, 1000.0, 1200.0, 0.05, samples_per_period=8).mesh_periods
    1
    """
    if isinstance(system, SYSTEMS + (TrainModel,)) and not isinstance(system, GearSystem):
        # A train (or a TrainModel, which train_runup refuses in one line): its own module.
        from .train_runup import train_runup
        return train_runup(system, rpm_from, rpm_to, duration, load_steps=load_steps,
                           samples_per_period=samples_per_period, y0=y0, method=method, rtol=rtol, atol=atol,
                           integrator=integrator)
    s = _system(system)
    rpm_from, rpm_to, duration, spp, steps = ramp_arguments(rpm_from, rpm_to, duration, samples_per_period,
                                                            load_steps)
    io = integrator_options(integrator, default_method="dop853", method=method, rtol=rtol, atol=atol)
    model = s.model(rpm_from)
    if y0 is not None:
        y0 = vector("y0", y0, length=model.dim)
    bounds = _period_bounds(s, rpm_from, rpm_to, duration)
    n = len(bounds) - 1
    check_memory("runup samples", n * spp * (model.dim + 4) * 8.0)
    T = np.diff(bounds)
    prpm = 60.0 / (s.Z1 * T)
    wn, force_unit = s.natural_frequency, s.backlash * s.mean_mesh_stiffness
    Omega = s.Z1 * 2.0 * np.pi * prpm / 60.0 / wn
    factor = np.ones(n)
    for ts, f in steps:
        factor[bounds[:-1] >= ts] = f
    Pm = np.array([s.mean_mesh_force(r) for r in prpm]) / force_unit * factor
    r = _core.runup(model._core, Omega.tolist(), Pm.tolist(), spp, [] if y0 is None else y0.tolist(), io.to_core())
    done = int(r["periods"])
    tscale = 1.0 / wn
    t = r["t"] * tscale
    w3 = r["y"][:, model.dim - 2]
    settings = dict(rpm_from=rpm_from, rpm_to=rpm_to, duration=duration, load_steps=steps,
                    samples_per_period=spp, **io.as_dict(), version=_core.__version__)
    return RunupResult(t=t, rpm=np.repeat(prpm[:done], spp)[: len(t)], te=w3 * s.backlash,
                       force=r["force"] * force_unit, contact=r["contact"], period_start=bounds[:done],
                       period_rpm=prpm[:done], samples_per_period=spp, teeth=s.Z1,
                       natural_frequencies=modes(s).frequencies, status=int(r["status"]),
                       message=r["message"], y=r["y"], settings=settings)
