# The dynamic factor of every mesh of a gear train over speed (issue 29): each mesh's largest dynamic
# force over its static force, from the steady response of Drivetrain.model at each speed.
"""Dynamic factors of a :class:`gearcore.Drivetrain`, per mesh: :func:`train_dynamic_factor`."""

from dataclasses import dataclass, field

import numpy as np

from .._core import SolverError
from .._internal.validate import choice, integer, speeds, vector
from ..integrate.simulate import simulate

__all__ = ["TrainDynamicFactorResult", "train_dynamic_factor"]

_STARTS = ("up", "down", "fresh")


@dataclass(frozen=True, repr=False)
class TrainDynamicFactorResult:
    """Dynamic factor of each mesh of a train at each speed.

    Attributes
    ----------
    rpm : ndarray (n,)
        Speeds of the first mesh's first body (min^-1), in the order given.
    Omega : ndarray (n,)
        Nondimensional excitation frequencies (2 pi / period over wn).
    meshes : list of str
        The meshes ("mesh a-b"), the columns of the arrays below.
    kv : ndarray (n, p)
        Kv of each mesh: largest dynamic mesh force / static mesh force over the recorded periods
        (forces taken on the flank the static load presses).
    static_force, max_force : ndarray (n, p)
        Static and largest dynamic mesh force (N), signed as the static force.
    separation_fraction : ndarray (n, p)
        Fraction of the samples with the teeth of that mesh apart.
    period_s : ndarray (n,)
        The common excitation period (s); ``mesh_periods`` periods of the first mesh.
    mesh_periods : int
    status, reason : ndarray (n,) str
        "ok", "diverged" or "failed" and why; non-ok speeds hold NaN.
    y_final : ndarray (n, 2 N)
        Final state (nondimensional) at each speed.
    settings : dict

    Examples
    --------
    >>> import gearcore
    >>> t = gearcore.Drivetrain.from_system(gearcore.presets.paper())
    >>> r = gearcore.dynamic_factor(t, [1500.0], transient=100, periods=10)
    >>> r.kv.shape, bool(r.kv[0, 0] >= 1.0)
    ((1, 1), True)
    """

    rpm: np.ndarray
    Omega: np.ndarray
    meshes: list
    kv: np.ndarray
    static_force: np.ndarray
    max_force: np.ndarray
    separation_fraction: np.ndarray
    period_s: np.ndarray
    mesh_periods: int
    status: np.ndarray
    reason: np.ndarray
    y_final: np.ndarray = field(repr=False)
    settings: dict = field(repr=False)

    @property
    def ok(self):
        """Mask of the speeds that completed."""
        return self.status == "ok"

    def __repr__(self):
        ok = self.ok
        peak = np.nanmax(self.kv[ok], axis=0) if ok.any() else np.full(len(self.meshes), np.nan)
        text = ", ".join(f"{m} {v:.3f}" for m, v in zip(self.meshes, peak))
        return f"TrainDynamicFactorResult({self.rpm.size} speeds, {int(ok.sum())} ok; peak Kv: {text})"


def _static_forces(model):
    """Each mesh's static force (nondimensional) at the model's static state."""
    y = model.static_state()
    out = []
    for m in model.meshes:
        w, beta = y[2 * m["coordinate"]], m["half_backlash"] if m["backlash"] else 0.0
        f = w - beta if w > beta else (w + beta if w < -beta else 0.0)
        out.append(m["stiffness"].mean * f)
    return np.array(out), y


def train_dynamic_factor(train, rpm, *, start="up", y0=None, transient=300, periods=50, samples_per_period=64,
                         method="dop853", rtol=1e-10, atol=1e-12, max_steps=10_000_000, bound=1e6):
    """Dynamic factor of each mesh of ``train`` (a :class:`gearcore.Drivetrain`) at each speed
    ``rpm`` (of the first mesh's first body); :func:`gearcore.dynamic_factor` calls it for a
    Drivetrain.

    ``start`` "up" / "down": each speed (in increasing / decreasing order) from the final state of
    the one before, shifted by the change of the static state; "fresh": each from its static state
    (or ``y0``). ``transient`` and ``periods`` count common excitation periods; the other options
    as :func:`gearcore.simulate`.

    Returns
    -------
    TrainDynamicFactorResult

    Examples
    --------
    >>> import gearcore
    >>> t = gearcore.Drivetrain.from_system(gearcore.presets.paper())
    >>> gearcore.analysis.train_dynamic_factor.train_dynamic_factor(t, [1500.0], transient=50, periods=5).meshes
    ['mesh pinion-gear']
    """
    rpm = speeds("rpm", rpm)
    choice("start", start, _STARTS)
    transient = integer("transient", transient, minimum=0, maximum=10**9)
    periods = integer("periods", periods, minimum=1, maximum=10**6)
    samples_per_period = integer("samples_per_period", samples_per_period, minimum=4, maximum=10**5)
    models = [train.model(float(v)) for v in rpm]
    statics = [_static_forces(m) for m in models]
    for v, (f, _) in zip(rpm, statics):
        if not np.all(np.abs(f) > 0.0):
            raise ValueError(f"rpm = {v:g}: a mesh of the train transmits no load (static mesh force 0): "
                             "its Kv is undefined")
    dim, p = models[0].dim, models[0].n_meshes
    if y0 is not None:
        y0 = vector("y0", y0, length=dim)
    scale = train.scales()["force"]
    order = np.arange(rpm.size)
    if start != "fresh":
        order = np.argsort(rpm if start == "up" else -rpm, kind="stable")
    n = rpm.size
    kv, fmax, sep = (np.full((n, p), np.nan) for _ in range(3))
    fstat = np.array([f for f, _ in statics]) * scale
    status = np.full(n, "failed", dtype=object)
    reason = np.full(n, "", dtype=object)
    y_final = np.full((n, dim), np.nan)
    prev = None
    for k in order:
        model, (f0, eq) = models[k], statics[k]
        x0 = prev[0] + (eq - prev[1]) if (start != "fresh" and prev is not None) else (eq if y0 is None else y0)
        try:
            r = simulate(model, transient=transient, periods=periods, samples_per_period=samples_per_period, y0=x0,
                         rtol=rtol, atol=atol, method=method, max_steps=max_steps, bound=bound)
        except SolverError as e:
            reason[k], prev = f"solver failure: {e}", None
            continue
        if r.status != 0 or not np.all(np.isfinite(r.y)):
            status[k], reason[k], prev = "diverged", r.message or "the state left the bound", None
            continue
        status[k], y_final[k], prev = "ok", r.y_final, (r.y_final, eq)
        force = np.asarray(r.force).reshape(r.t.size, p)
        s = np.sign(f0)
        kv[k] = (force * s).max(axis=0) / np.abs(f0)
        fmax[k] = kv[k] * f0 * scale
        sep[k] = np.mean(np.asarray(r.contact).reshape(r.t.size, p) == 0, axis=0)
    ex = [train.excitation(float(v)) for v in rpm]
    return TrainDynamicFactorResult(
        rpm=rpm, Omega=np.array([m.Omega for m in models]), meshes=list(models[0].labels[:p]), kv=kv,
        static_force=fstat, max_force=fmax, separation_fraction=sep,
        period_s=np.array([e["period_s"] for e in ex]), mesh_periods=int(ex[0]["mesh_periods"]),
        status=status, reason=reason, y_final=y_final,
        settings=dict(start=start, transient=transient, periods=periods, samples_per_period=samples_per_period,
                      method=method, rtol=rtol, atol=atol, y0=None if y0 is None else y0.tolist()))
