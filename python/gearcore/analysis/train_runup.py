# Run-up and coast-down of a gear train (a Drivetrain, or a train in matrix form): the pair's scheme
# of analysis/runup.py with the train's common excitation period in place of the mesh period, each
# period integrated by gearcore.simulate from the state where the previous one ended.
"""Run-ups of trains: :func:`train_runup` (reached through :func:`gearcore.runup`).

The scheme is the pair's (:mod:`gearcore.analysis.runup`) with the train's common period (the
period of all its meshes' excitation, ``train.excitation(rpm)["mesh_periods"]`` mesh periods of the
first mesh; one for the builder's pair, a pinion revolution for the loaded contact of a drive file
with [mesh_relief], [mesh_errors] or [mesh_fault] sections) in place of the mesh period. Period k
spans [t_k, t_k+1], where the ramp's common phase reaches 2 pi k; over it the speed is held at the
period's mean speed and the model is ``train.model(rpm_k)`` (Omega, the load laws' torques, the
transmission errors' Omega^1 and Omega^2 parts all at that speed), the state carried over unchanged.
The speed is thus held over ``mesh_periods`` mesh periods at a time: the approximation is the pair's
as long as the ramp changes the speed little over one common period (a revolution of a contact
train, 79 mesh periods of the two-stage preset), coarser otherwise.

Each period is one call of :func:`gearcore.simulate` (transient 0, one period, the carried state as
y0): Python does not integrate, the C++ core does; the loop's own cost is about 2 ms a period (the
model's reduction, ``train.model``), 23 ms for the loaded contact, against its integration of
0.8 s a revolution (183 TE harmonics).
"""

import math

import numpy as np

from .. import _core
from .._internal.memory import check_memory
from .._internal.validate import vector
from ..integrate.options import integrator_options
from ..integrate.simulate import simulate
from ..model.kinds import mesh_index
from ..model.train_model import TrainModel
from .runup_result import MAX_PERIODS, RunupResult, ramp_arguments

__all__ = ["train_runup"]


def _period_bounds(rate, rpm_from, rpm_to, duration, mesh_periods):
    """Times t_k (s) where the ramp's common phase reaches 2 pi k (``rate``: common periods per
    second per rpm), k = 0 .. N, N whole periods."""
    b = rate * rpm_from
    a = rate * (rpm_to - rpm_from) / (2.0 * duration)
    n = int(math.floor((b * duration + a * duration ** 2) * (1.0 + 1e-14)))
    if n < 1:
        raise ValueError(f"duration = {duration} s is shorter than one period of the train ({mesh_periods} "
                         "mesh periods of its first mesh) at these speeds")
    if n * mesh_periods > MAX_PERIODS:
        raise ValueError(f"duration = {duration} s gives {n * mesh_periods} mesh periods (more than "
                         f"{MAX_PERIODS}): is duration in seconds?")
    k = np.arange(n + 1, dtype=float)
    # a t^2 + b t = k, in the form that keeps precision for a -> 0 and for a < 0 (coast-down).
    return 2.0 * k / (b + np.sqrt(b * b + 4.0 * a * k))


def _natural_frequencies(model, wn):
    """Natural frequencies (Hz) of the train with its meshes at their mean stiffness: the square
    roots of the eigenvalues of the reduced stiffness (the rigid rotation is out of the coordinates)."""
    lam = np.linalg.eigvals(model.linear_matrices()[1]).real
    return np.sort(np.sqrt(lam[lam > 0.0])) * wn / (2.0 * math.pi)


def train_runup(train, rpm_from, rpm_to, duration, *, load_steps=(), samples_per_period=16, y0=None,
                method=None, rtol=None, atol=None, integrator=None):
    """Run-up or coast-down of a train over a linear ramp of ``rpm`` (the speed of its first mesh's
    first body), common period by common period (module docstring).

    The arguments are :func:`gearcore.runup`'s: ``samples_per_period`` counts samples per mesh period
    of the first mesh (a common period of ``mesh_periods`` of them holds ``samples_per_period *
    mesh_periods``); ``load_steps`` scale the train's constant torques (its ``f0``), not the harmonic
    ones; ``y0`` is a state of ``train.model(rpm)`` (default: simulate's, the static state at
    rpm_from).

    Returns
    -------
    RunupResult
        The first mesh's deflection as ``te`` (m) and its force (N); every mesh's deflection in
        ``deflections`` (m, columns in the order of ``meshes``); ``period_start`` and ``period_rpm``
        per mesh period of the first mesh (the speed repeated over a common period), ``mesh_periods``
        of them a common period, so that the waterfall is in mesh orders as for the pair.

    Examples
    --------
    >>> import gearcore
    >>> t = gearcore.Drivetrain.from_system(gearcore.presets.paper())
    >>> r = train_runup(t, 1000.0, 1200.0, 0.05, samples_per_period=8)
    >>> r.success, r.mesh_periods, bool(r.period_rpm[0] < r.period_rpm[-1])
    (True, 1, True)
    """
    if isinstance(train, TrainModel):
        raise ValueError("system: a TrainModel has no speed in rpm and no load laws for a ramp to follow; "
                         "give its gearcore.Drivetrain (the run-up rebuilds the model at each period's speed)")
    rpm_from, rpm_to, duration, spp, steps = ramp_arguments(rpm_from, rpm_to, duration, samples_per_period,
                                                            load_steps)
    io = integrator_options(integrator, default_method="dop853", method=method, rtol=rtol, atol=atol)
    ex = train.excitation(rpm_from)
    H = int(ex["mesh_periods"])
    if spp * H > 10**6:
        raise ValueError(f"samples_per_period = {spp} gives {spp * H} samples per period of the train "
                         f"({H} mesh periods); at most 10**6")
    model0 = train.model(rpm_from)
    if y0 is not None:
        y0 = vector("y0", y0, length=model0.dim)
    bounds = _period_bounds(1.0 / (ex["period_s"] * rpm_from), rpm_from, rpm_to, duration, H)
    n = len(bounds) - 1
    check_memory("runup samples", n * H * spp * (model0.dim + 4) * 8.0)
    T = np.diff(bounds)
    prpm = rpm_from * ex["period_s"] / T
    factor = np.ones(n)
    for ts, f in steps:
        factor[bounds[:-1] >= ts] = f
    sc = train.scales()
    ts_, ys, fs, cs = [], [], [], []
    y, status, message = y0, 0, "The run-up finished successfully."
    for k in range(n):
        m = train.model(prpm[k])
        if factor[k] != 1.0:
            m = m.replace(f0=m.f0 * factor[k])
        r = simulate(m, transient=0, periods=1, samples_per_period=spp * H, y0=y, integrator=io)
        ts_.append(bounds[k] + r.t * sc["time"])
        ys.append(r.y)
        fs.append(r.force)
        cs.append(r.contact)
        if r.status != 0:
            status, message = 1, r.message
            break
        y = r.y_final
    done = len(ts_) - (status != 0)
    t = np.concatenate(ts_)
    Y = np.concatenate(ys)
    coords = [2 * mm["coordinate"] for mm in model0.meshes]
    j = np.arange(H) / H
    start = (bounds[:done, None] + T[:done, None] * j).ravel()
    f1 = ex["mesh_frequencies"][0] / (2.0 * math.pi) * 60.0 / rpm_from
    teeth = int(round(f1)) if abs(f1 - round(f1)) < 1e-9 * f1 else f1
    settings = dict(rpm_from=rpm_from, rpm_to=rpm_to, duration=duration, load_steps=steps,
                    samples_per_period=spp, mesh_periods=H, period_s=ex["period_s"], **io.as_dict(),
                    version=_core.__version__)
    return RunupResult(t=t, rpm=np.repeat(prpm[:len(ts_)], spp * H)[: len(t)],
                       te=Y[:, mesh_index(model0)] * sc["length"],
                       force=np.concatenate(fs) * sc["force"], contact=np.concatenate(cs), period_start=start,
                       period_rpm=np.repeat(prpm[:done], H), samples_per_period=spp, teeth=teeth,
                       natural_frequencies=_natural_frequencies(model0, sc["frequency"]), status=status,
                       message=message, y=Y, settings=settings, mesh_periods=H,
                       deflections=Y[:, coords] * sc["length"], meshes=model0.labels[:model0.n_meshes])
