# The dynamic factor Kv of a GearSystem over speed, from the steady nonlinear response (a
# continuation from speed to speed), beside ISO 6336-1 method B; its figure.
"""Dynamic factor of a gear drive: :func:`dynamic_factor`, :class:`DynamicFactorResult`,
:func:`plot_dynamic_factor`."""

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._internal.docstrings import figure_doc
from .._internal.result import ResultMixin, plot_of
from .._internal.progress import progress_callback
from .._internal.memory import check_request
from .._internal.validate import choice, integer, real, speeds, vector
from .._core import SolverError
from ..geometry.gear import GearPair
from ..integrate.simulate import simulate
from ..model.drivetrain import Drivetrain
from ..model.system import GearSystem
from ..model.units import static_state
from .iso6336_kv import iso6336_dynamic_factor
from .train_dynamic_factor import train_dynamic_factor

__all__ = ["DynamicFactorResult", "dynamic_factor", "resonance_omegas"]

_STARTS = ("up", "down", "fresh")


@dataclass(frozen=True, repr=False)
class DynamicFactorResult(ResultMixin):
    """Dynamic factor and the response in SI units at each pinion speed.

    Attributes
    ----------
    rpm : ndarray (n,)
        Pinion speeds (min^-1), in the order given.
    Omega : ndarray (n,)
        Nondimensional mesh frequencies w_mesh / wn.
    kv : ndarray (n,)
        Kv = largest dynamic mesh force / static mesh force over the recorded periods.
    kv_iso : ndarray (n,)
        ISO 6336-1 method B dynamic factor (NaN without a GearPair); details in ``iso``.
    static_force : ndarray (n,)
        Static mesh force Fm (N).
    max_force : ndarray (n,)
        Largest dynamic mesh force (N).
    dte_rms, dte_ptp : ndarray (n,)
        Dynamic transmission error (the mesh deflection q = b w3): rms about its mean and
        peak-to-peak (um).
    bearing_force1, bearing_force2 : ndarray (n,)
        Largest ``|k y + c y'|`` on the pinion and gear supports (N); for dof=1 (rigid supports)
        the largest ``|mesh force|``.
    separation_fraction, back_contact_fraction : ndarray (n,)
        Fraction of the recorded samples with the teeth apart, and in back-flank contact
        (resolution 1 / (periods samples_per_period)).
    impact_velocity : ndarray (n,)
        Largest ``|dq/dt|`` at re-contact (m/s), at the crossings of w3 = +-1 into contact located by
        cubic Hermite interpolation of the samples; 0 where the teeth never separate.
    impacts : ndarray (n,) int
        Contact-branch changes over the recorded periods.
    status : ndarray (n,) str
        "ok", "growing" (the response still grew over the recorded periods: no steady state),
        "diverged" or "failed"; ``reason`` says why. Non-ok points hold NaN.
    reason : ndarray (n,) str
    resonance_rpm : ndarray
        Pinion speeds at which the mesh frequency meets a natural frequency of the linearised
        model in contact (mean stiffness): one per mode.
    iso_resonance_rpm : float
        ISO's resonance speed n_E1 (NaN without a GearPair).
    iso : dict or None
        The output of :func:`gearcore.analysis.iso6336_kv.iso6336_dynamic_factor` (N, ranges, B factors,
        the assumed accuracy grade, f_pb and f_fa).
    y_final : ndarray (n, 2*dof)
        Final state at each speed (nondimensional).
    settings : dict

    Examples
    --------
    >>> import gearcore
    >>> kv = gearcore.dynamic_factor(gearcore.presets.paper_drive(), [1500.0], transient=100, periods=10)
    >>> kv.kv.shape, bool(kv.kv[0] >= 1.0)
    ((1,), True)
    """

    _XARRAY = "dynamic_factor_to_xarray"

    rpm: np.ndarray
    Omega: np.ndarray
    kv: np.ndarray
    kv_iso: np.ndarray
    static_force: np.ndarray
    max_force: np.ndarray
    dte_rms: np.ndarray
    dte_ptp: np.ndarray
    bearing_force1: np.ndarray
    bearing_force2: np.ndarray
    separation_fraction: np.ndarray
    back_contact_fraction: np.ndarray
    impact_velocity: np.ndarray
    impacts: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    resonance_rpm: np.ndarray
    iso_resonance_rpm: float
    iso: dict = field(repr=False)
    y_final: np.ndarray = field(repr=False)
    settings: dict = field(repr=False)

    @property
    def ok(self):
        """Mask of the speeds that completed."""
        return self.status == "ok"

    def peak(self):
        """(rpm, Kv) of the largest Kv among the ok speeds.

        Returns
        -------
        rpm, kv : float
            Pinion speed (min-1) and Kv of the largest dynamic factor.

        Examples
        --------
        >>> import gearcore
        >>> kv = gearcore.dynamic_factor(gearcore.presets.paper_drive(), [1400.0, 1500.0], transient=100,
        ...                              periods=10)
        >>> kv.peak()[0] in (1400.0, 1500.0)
        True
        """
        kv = np.where(self.ok, self.kv, -np.inf)
        i = int(np.argmax(kv))
        return float(self.rpm[i]), float(self.kv[i])

    def table(self):
        """The result as a Markdown table (one row per speed).

        Returns
        -------
        str
            Markdown, a header row and one row per speed.

        Examples
        --------
        >>> import gearcore
        >>> kv = gearcore.dynamic_factor(gearcore.presets.paper_drive(), [1500.0], transient=100, periods=10)
        >>> len(kv.table().splitlines()) >= 3
        True
        """
        rows = ["| rpm | Omega | Kv | Kv ISO | max force (kN) | DTE rms (um) | DTE p-p (um) | "
                "bearing 1 (kN) | bearing 2 (kN) | apart | back flank | impact (m/s) | status |",
                "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
        for i in range(self.rpm.size):
            rows.append(
                f"| {self.rpm[i]:.0f} | {self.Omega[i]:.3f} | {self.kv[i]:.3f} | {self.kv_iso[i]:.3f} | "
                f"{self.max_force[i] / 1e3:.1f} | {self.dte_rms[i]:.2f} | {self.dte_ptp[i]:.2f} | "
                f"{self.bearing_force1[i] / 1e3:.1f} | {self.bearing_force2[i] / 1e3:.1f} | "
                f"{self.separation_fraction[i]:.3f} | {self.back_contact_fraction[i]:.3f} | "
                f"{self.impact_velocity[i]:.3g} | {self.status[i]} |")
        return "\n".join(rows)

    @figure_doc(">>> import gearcore",
                ">>> kv = gearcore.dynamic_factor(gearcore.presets.paper_drive(), [1500.0], transient=100, periods=10)",
                ">>> fig = kv.plot()")
    def plot(self, ax=None):
        """:func:`gearcore.plotting.plot_dynamic_factor` of this result; returns the figure."""
        return plot_of(self)(self, ax=ax)


def resonance_omegas(model):
    """Nondimensional natural frequencies of the model linearised in drive-flank contact.

    Parameters
    ----------
    model : gearcore.Model

    Returns
    -------
    ndarray
        Undamped natural frequencies (units of wn) at the mean stiffness, ascending: one for
        dof=1 (sqrt(mean kbar)), three for dof=3 (bearing modes with zero stiffness give 0 and
        are dropped). Omega equal to one of them is a primary resonance of the mesh excitation.

    Examples
    --------
    >>> import gearcore
    >>> resonance_omegas(gearcore.Model(dof=1)).tolist()
    [1.0]
    """
    k = model.stiffness.mean
    if model.dof == 1:
        return np.array([math.sqrt(k)])
    r1, r2, k11, k22 = model.mass_ratio1, model.mass_ratio2, model.k11, model.k22
    # x'' = -A x on (w1, w2, w3) with Fn = k w3 (docs/model.md, linear part).
    A = np.array([[k11, 0.0, r1 * k],
                  [0.0, k22, -r2 * k],
                  [k11, -k22, k * (1.0 + r1 + r2)]])
    ev = np.linalg.eigvals(A)
    ev = np.sort(np.sqrt(np.clip(ev.real, 0.0, None)))
    return ev[ev > 0.0]


def _impact_velocity(result, model):
    """Largest |w3'| at the crossings of w3 = +-1 into contact, by cubic Hermite interpolation
    between the samples on either side (w3 is C2 there: f is continuous at the boundary)."""
    c = result.contact.astype(int)
    dim = result.y.shape[1]
    w, v = result.y[:, dim - 2], result.y[:, dim - 1]
    # Entries into contact: from separation, or from the other flank across the whole gap
    # within one sample interval.
    i = np.nonzero((c[1:] != c[:-1]) & (c[1:] != 0))[0]
    if i.size == 0:
        return 0.0
    h = result.t[1] - result.t[0]
    level = np.where(c[i + 1] > 0, 1.0, -1.0)
    p0, p1, m0, m1 = w[i] - level, w[i + 1] - level, h * v[i], h * v[i + 1]

    def H(s):
        s2, s3 = s * s, s * s * s
        return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1

    def dH(s):
        s2 = s * s
        return ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h

    lo, hi = np.zeros(i.size), np.ones(i.size)
    bracket = np.sign(H(lo)) != np.sign(H(hi))
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        left = np.sign(H(mid)) != np.sign(H(lo))
        hi = np.where(left, mid, hi)
        lo = np.where(left, lo, mid)
    vel = np.where(bracket, dH(0.5 * (lo + hi)), v[i + 1])
    return float(np.max(np.abs(vel)))


def _growth(result, eq, periods, blocks=8):
    """How far the peak |w3 - static w3| has risen over the recorded periods, and how far it would
    rise in all: ``(grown, projected)``, both ratios to the peak over the first of ``blocks`` equal
    parts of the record; ``(1, 1)`` unless the peak rises from every part to the next.

    A response still growing (a parametric instability, a slow run-away) rises through every part;
    the block peaks of a bounded chaotic response rise through all 8 by chance with probability
    about 1/8! = 2.5e-5. A response still settling rises too, by increments that shrink: the
    projection adds the geometric series of the increments (their ratio per part measured from the
    first and last three), and is infinite when they do not shrink. The projection, not the rise seen
    so far, decides: a run-away can rise by only a few per cent over a short record."""
    if periods < blocks:
        return 1.0, 1.0
    dim = result.y.shape[1]
    dev = np.abs(result.y[:, dim - 2] - eq[dim - 2])
    q = np.array([blk.max() for blk in np.array_split(dev, blocks)])
    d = np.diff(q)
    if not (q[0] > 0 and np.all(d > 0)):
        return 1.0, 1.0
    grown = float(q[-1] / q[0])
    ratio = (d[-3:].sum() / d[:3].sum()) ** (1.0 / (blocks - 4))
    if ratio >= 1.0:
        return grown, math.inf
    return grown, float((q[-1] + d[-1] * ratio / (1.0 - ratio)) / q[0])


def dynamic_factor(system, rpm, *, pair=None, start="up", y0=None, transient=300, periods=50,
                   samples_per_period=64, method="dop853", rtol=1e-10, atol=1e-12,
                   max_steps=10_000_000, bound=1e6, growth_tol=1.05, accuracy_grade=7, f_pb=None,
                   f_fa=None, running_in=None, tip_relief=0.0, application_factor=1.0,
                   reduced_mass="system", progress=False):
    """Dynamic factor Kv and the dynamic response in SI units over pinion speed.

    Parameters
    ----------
    system : gearcore.GearSystem, gearcore.config.Drive or gearcore.Drivetrain
        The drive (a Drive also gives its GearPair for ``kv_iso``); a Drivetrain gives one Kv per
        mesh (:func:`gearcore.analysis.train_dynamic_factor.train_dynamic_factor`, the options
        that concern the pair, ISO 6336 and progress not used).
    rpm : array
        Pinion speeds (min^-1), positive; results come back in this order.
    pair : gearcore.GearPair, optional
        The gear pair for ISO 6336-1 (default: the Drive's pair, or the pair the GearSystem was
        built from, ``system.pair``; a system built by hand without one has ``kv_iso`` NaN, with a
        warning that says so).
    start : {"up", "down", "fresh"}
        "up" (default) / "down": a continuation in increasing / decreasing speed, each speed
        started from the final state of the one before, shifted by the change of the static
        deflection between the two speeds (from ``y0`` again after a failed point); "fresh":
        every speed from ``y0``.
    y0 : array (2*dof,), optional
        Start state (nondimensional, at mesh phase 0); default: the static equilibrium of the
        first speed (:func:`gearcore.model.units.static_state`).
    transient, periods, samples_per_period : int
        Mesh periods discarded, mesh periods recorded, uniform samples per recorded period.
    method, rtol, atol, max_steps, bound
        As :func:`gearcore.simulate` (default "dop853").
    progress : bool or callable
        True: a progress bar on stderr (one unit a speed); a callable: ``progress(done, total)``.
    growth_tol : float
        A speed whose peak deflection rises from each eighth of the recorded periods to the next,
        and would rise by more than this factor in all (the increments extrapolated as a geometric
        series: infinite when they do not shrink), gets status "growing" (no steady response yet)
        and NaN results; the continuation restarts from the static state after it. Needs
        periods >= 8.
    accuracy_grade, f_pb, f_fa, running_in, tip_relief, application_factor, reduced_mass
        Assumptions of ISO 6336-1 method B, see
        :func:`gearcore.analysis.iso6336_kv.iso6336_dynamic_factor` (defaults: grade 7, f_pb and f_fa
        from ISO 1328-1 at that grade, running-in of case-hardened steel, no tip relief, K_A = 1,
        the reduced mass of the drive's inertias).

    Returns
    -------
    DynamicFactorResult

    Raises
    ------
    ValueError
        Bad arguments (before any integration), or a speed at which the drive transmits no load
        (the static force is 0 and Kv undefined).

    Notes
    -----
    The static mesh force is Fm of :meth:`GearSystem.mean_mesh_force` (Pm b k_mean); the dynamic
    mesh force is F = k(t) g(q) + c_m q' (the damping part included) at the uniform samples, so
    the maxima are sampled: with 64 samples a mesh period the sampled peak of a smooth response
    is within about 0.1 % of the true one. An integration failure or divergence at a speed gives
    that speed status "failed" or "diverged" and NaN results; the sweep goes on.

    Examples
    --------
    >>> import gearcore, numpy as np
    >>> drive = gearcore.presets.paper_drive()
    >>> r = gearcore.dynamic_factor(drive, np.array([1000.0, 1500.0]), transient=100, periods=20)
    >>> bool(np.all(r.kv >= 1.0))
    True
    """
    if isinstance(system, Drivetrain):   # a train: one Kv per mesh
        return train_dynamic_factor(system, rpm, start=start, y0=y0, transient=transient, periods=periods,
                                    samples_per_period=samples_per_period, method=method, rtol=rtol, atol=atol,
                                    max_steps=max_steps, bound=bound)
    # A Drive (gearcore.load_drive) is recognised by what it carries: the drive-file stage comes
    # after this one and is not imported here.
    if not isinstance(system, GearSystem) and hasattr(system, "system") and hasattr(system, "pair"):
        pair = system.pair if pair is None else pair
        system = system.system
    if not isinstance(system, GearSystem):
        raise ValueError(f"system must be a gearcore.GearSystem or Drive, got {type(system).__name__}")
    if pair is None:
        pair = system.pair
    if pair is not None and not isinstance(pair, GearPair):
        raise ValueError(f"pair must be a gearcore.GearPair, got {type(pair).__name__}")
    rpm = speeds("rpm", rpm)
    choice("start", start, _STARTS)
    transient = integer("transient", transient, minimum=0, maximum=10**9)
    periods = integer("periods", periods, minimum=1, maximum=10**6)
    samples_per_period = integer("samples_per_period", samples_per_period, minimum=4, maximum=10**5)
    growth_tol = real("growth_tol", growth_tol, minimum=1.0)
    if f_pb is None or f_fa is None:
        integer("accuracy_grade", accuracy_grade, minimum=1, maximum=12)
    check_request(f"dynamic_factor: {rpm.size} speeds x (transient {transient} + {periods} periods)",
                  nbytes=2.0 * periods * samples_per_period * 9 * 8 + rpm.size * 64 * 8,
                  periods=float(rpm.size) * (transient + periods))
    models = [system.model(float(n)) for n in rpm]
    for n, m in zip(rpm, models):
        if not m.Pm > 0.0:
            raise ValueError(f"rpm = {n:g}: the drive transmits no load (static mesh force 0): "
                             "Kv is undefined")
    dim = models[0].dim
    if y0 is not None:
        y0 = vector("y0", y0, length=dim)
    iso = None
    kv_iso = np.full(rpm.size, np.nan)
    iso_res = math.nan
    if pair is not None:
        iso = iso6336_dynamic_factor(system, pair, rpm, accuracy_grade=accuracy_grade, f_pb=f_pb,
                                     f_fa=f_fa, running_in=running_in, tip_relief=tip_relief,
                                     application_factor=application_factor, reduced_mass=reduced_mass)
        kv_iso = iso["kv"]
        iso_res = float(np.median(iso["n_E1"]))
    else:
        warnings.warn("dynamic_factor: kv_iso is NaN: ISO 6336-1's Kv needs the gear pair, and this "
                      "GearSystem has none (pass pair=GearPair(...), or build the system from a drive file)",
                      stacklevel=2)
    sc = system.scales
    b, wn = sc["length"], sc["frequency"]
    order = np.arange(rpm.size)
    if start == "up":
        order = np.argsort(rpm, kind="stable")
    elif start == "down":
        order = np.argsort(-rpm, kind="stable")
    n = rpm.size
    names = ("kv", "static_force", "max_force", "dte_rms", "dte_ptp", "bearing_force1",
             "bearing_force2", "separation_fraction", "back_contact_fraction", "impact_velocity")
    out = {k: np.full(n, np.nan) for k in names}
    impacts = np.zeros(n, dtype=np.int64)
    status = np.full(n, "failed", dtype=object)
    reason = np.full(n, "", dtype=object)
    y_final = np.full((n, dim), np.nan)
    prev = None   # (final state, static state) of the previous speed of a continuation
    with progress_callback(progress, "dynamic factor", unit="speeds") as report:
        for i, k in enumerate(order):
            if report is not None:
                report(i, n)
            model = models[k]
            eq = static_state(model)
            if start != "fresh" and prev is not None:
                start_state = prev[0] + (eq - prev[1])
            else:
                start_state = eq if y0 is None else y0
            fm = system.mean_mesh_force(float(rpm[k]))
            out["static_force"][k] = fm
            try:
                r = simulate(model, transient=transient, periods=periods,
                             samples_per_period=samples_per_period, y0=start_state, rtol=rtol, atol=atol,
                             method=method, max_steps=max_steps, bound=bound)
            except SolverError as e:
                reason[k] = f"solver failure (flag {getattr(e, 'flag', '?')}): {e}"
                prev = None
                continue
            if r.status != 0 or not np.all(np.isfinite(r.y)):
                status[k], reason[k] = "diverged", r.message or "the state left the bound"
                prev = None
                continue
            grown, projected = _growth(r, eq, periods)
            if projected > growth_tol:
                status[k] = "growing"
                trend = ("and does not level off" if math.isinf(projected)
                         else f"and would reach {projected:.3g} times its start")
                reason[k] = (f"the peak deflection grew by a factor {grown:.3g} over the recorded periods {trend}: "
                             "not a steady response (a parametric instability, or raise transient)")
                prev = None
                continue
            status[k] = "ok"
            y_final[k] = r.y_final
            prev = (r.y_final, eq)
            force = r.force * sc["force"]
            q_um = r.w3 * b * 1e6
            out["max_force"][k] = force.max()
            out["kv"][k] = r.force.max() / model.Pm
            out["dte_rms"][k] = float(np.sqrt(np.mean((q_um - q_um.mean()) ** 2)))
            out["dte_ptp"][k] = float(q_um.max() - q_um.min())
            if dim == 6:
                f1 = system.k1 * r.y[:, 0] * b + system.c1 * r.y[:, 1] * b * wn
                f2 = system.k2 * r.y[:, 2] * b + system.c2 * r.y[:, 3] * b * wn
                out["bearing_force1"][k], out["bearing_force2"][k] = np.abs(f1).max(), np.abs(f2).max()
            else:
                out["bearing_force1"][k] = out["bearing_force2"][k] = np.abs(force).max()
            out["separation_fraction"][k] = float(np.mean(r.contact == 0))
            out["back_contact_fraction"][k] = float(np.mean(r.contact == -1))
            out["impact_velocity"][k] = _impact_velocity(r, model) * sc["velocity"]
            impacts[k] = r.stats["impacts"]
        if report is not None:
            report(n, n)
    res = np.array([system.rpm(o) for o in resonance_omegas(models[0])])
    settings = dict(start=start, y0=None if y0 is None else y0.tolist(), transient=transient,
                    periods=periods, samples_per_period=samples_per_period, growth_tol=growth_tol,
                    method=method, rtol=rtol, atol=atol, max_steps=max_steps, bound=bound, accuracy_grade=accuracy_grade,
                    f_pb=f_pb, f_fa=f_fa, running_in=running_in, tip_relief=tip_relief,
                    application_factor=application_factor, reduced_mass=reduced_mass,
                    system=system.to_dict())
    return DynamicFactorResult(
        rpm=rpm, Omega=np.array([m.Omega for m in models]), kv_iso=kv_iso, impacts=impacts,
        status=status.astype(str), reason=reason.astype(str), resonance_rpm=res,
        iso_resonance_rpm=iso_res, iso=iso, y_final=y_final, settings=settings, **out)
