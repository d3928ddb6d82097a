# The one sweep driver: a sweep's settings validated once (SweepSettings), the C++ sweep
# (cpp/analysis/sweep.cpp) run with progress reported from C++, and the model of each swept value.
# bifurcation() (bifurcation.py) and the regime maps (gearcore.regime_map) run on it.
"""The sweep driver: settings, the models of a swept parameter, the C++ sweep."""

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import _core
from .._internal.validate import flag, integer, real
from .._internal.memory import check_request
from ..model.model import PARAMETERS, Model
from ..integrate.options import SWEEP_METHOD, IntegratorOptions, integrator_options
from .._internal.progress import progress_callback
from ..model.system import GearSystem
from ..model.drivetrain import Drivetrain
from ..model.kinds import speed_parameter
from ..model.train_matrices import MatrixTrain
from ..model.train_model import TrainModel

__all__ = ["REGIMES", "STATUS", "STARTS", "SweepSettings", "model_builder", "run_sweep", "sweep_settings",
           "sweep_settings_of"]

# Contact regime codes of BifurcationResult.regime.
REGIMES = {
    -1: "failed or diverged",
    0: "no tooth separation",
    1: "single-sided impacts",
    2: "double-sided impacts",
}
STATUS = np.array(["ok", "diverged", "failed"])
STARTS = ("fresh", "up", "down")


def _settings(**kw):
    kw.update(version=_core.__version__, sundials=_core.sundials_version)
    return kw


def floquet_args(n, tol, max_iter, imag_tol):
    """Shooting settings checked (ValueError naming the argument)."""
    n = integer("n", n, minimum=1)
    if n > 10000:
        raise ValueError(f"n must be at most 10000 mesh periods, got {n}")
    tol = real("tol", tol, positive=True)
    max_iter = integer("max_iter", max_iter, minimum=1)
    imag_tol = real("imag_tol", imag_tol, minimum=0.0)
    return n, tol, max_iter, imag_tol


@dataclass(frozen=True)
class SweepSettings:
    """What a sweep computes at each point, validated once (plain values: it pickles, so dask
    workers receive it as it is). Built by :func:`sweep_settings`."""

    transient: int
    samples: int
    max_period: int
    period_tol: float
    range_samples: int
    lyapunov: bool
    lyapunov_periods: int
    renormalize: int
    floquet: bool
    floquet_n: int
    floquet_tol: float
    floquet_max_iter: int
    imag_tol: float
    integrator: IntegratorOptions

    def as_dict(self):
        """Flat dict of every setting (the integrator's fields at the top level)."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "integrator"}
        d.update(self.integrator.as_dict())
        return d

    def to_core(self, *, y0=None, continuation=False, order=(), threads=0):
        """The ``_core.SweepOptions`` of these settings for one run."""
        o = _core.SweepOptions()
        o.transient, o.samples, o.max_period = self.transient, self.samples, self.max_period
        o.period_tol, o.range_samples = self.period_tol, self.range_samples
        o.y0 = y0
        o.continuation = bool(continuation)
        o.order = [int(i) for i in order]
        o.threads = int(threads)
        o.lyapunov, o.lyapunov_periods = self.lyapunov, self.lyapunov_periods
        o.lyapunov_renormalize = self.renormalize
        o.floquet = self.floquet
        fo = o.floquet_options
        fo.n, fo.tol, fo.max_iter, fo.imag_tol = (self.floquet_n, self.floquet_tol,
                                                  self.floquet_max_iter, self.imag_tol)
        o.floquet_options = fo
        o.integrator = self.integrator.to_core()
        return o


# The keywords every public sweep function (bifurcation, regime_map, stream_bifurcation) takes and
# hands on unchanged: one list, so that the functions cannot drift apart in what they forward.
SWEEP_KEYWORDS = ("transient", "samples", "max_period", "period_tol", "range_samples", "lyapunov",
                  "lyapunov_periods", "renormalize", "floquet", "floquet_n", "floquet_tol",
                  "floquet_max_iter", "imag_tol")
INTEGRATOR_KEYWORDS = ("method", "rtol", "atol", "max_steps", "max_step", "bound")


def sweep_settings_of(arguments):
    """The checked :class:`SweepSettings` of a sweep function's arguments.

    ``arguments`` is the mapping of the caller's keyword arguments (its ``locals()`` before it
    rebinds any of them): the ``SWEEP_KEYWORDS``, the ``INTEGRATOR_KEYWORDS`` and ``integrator``.
    A method left as None is the sweeps' default (the propagator, ``SWEEP_METHOD``). ValueError
    naming the argument, as :func:`sweep_settings`.

    Returns
    -------
    SweepSettings
        The validated settings, with the integrator options folded in.

    Examples
    --------
    >>> args = dict(transient=10, samples=32, max_period=16, period_tol=1e-4, range_samples=16,
    ...             lyapunov=False, lyapunov_periods=500, renormalize=1, floquet=False, floquet_n=1,
    ...             floquet_tol=1e-10, floquet_max_iter=40, imag_tol=1e-9, integrator=None,
    ...             method=None, rtol=None, atol=None, max_steps=None, max_step=None, bound=None)
    >>> sweep_settings_of(args).transient
    10
    """
    integ = integrator_options(arguments["integrator"], default_method=SWEEP_METHOD,
                               **{k: arguments[k] for k in INTEGRATOR_KEYWORDS})
    return sweep_settings(integrator=integ, **{k: arguments[k] for k in SWEEP_KEYWORDS})


def check_sweep(what, npoints, settings, dim, *, poincare=True, max_memory=None, keyword=False):
    """Refuse a sweep of ``npoints`` points above the memory or work limit, before any model is
    built (``gearcore._internal.memory``): the Poincare sets (values x samples x dim doubles, held
    twice) when kept, a few scalars a point, and the mesh periods every point integrates."""
    s = settings
    per_point = s.transient + s.samples + (s.lyapunov_periods if s.lyapunov else 0)
    if s.floquet:
        # Newton iterations, each a variational flow over floquet_n periods.
        per_point += s.floquet_n * s.floquet_max_iter
    nbytes = float(npoints) * (32 + (2.0 * s.samples * dim if poincare else 0)) * 8
    check_request(what, nbytes=nbytes, periods=float(npoints) * per_point, max_memory=max_memory, keyword=keyword)


def sweep_settings(*, transient=300, samples=64, max_period=16, period_tol=1e-4, range_samples=16,
                   lyapunov=False, lyapunov_periods=500, renormalize=1, floquet=False,
                   floquet_n=1, floquet_tol=1e-10, floquet_max_iter=40, imag_tol=1e-9,
                   integrator=None):
    """The checked :class:`SweepSettings` (ValueError naming the argument), before any work."""
    transient = integer("transient", transient, minimum=0)
    samples = integer("samples", samples, minimum=1)
    max_period = integer("max_period", max_period, minimum=1)
    if samples < 2 * max_period:
        raise ValueError(f"samples must be at least 2*max_period = {2 * max_period}, got {samples}")
    if samples > 10_000_000:
        raise ValueError(f"samples must be at most 1e7, got {samples}")
    period_tol = real("period_tol", period_tol, positive=True)
    range_samples = integer("range_samples", range_samples, minimum=1)
    lyapunov = flag("lyapunov", lyapunov)
    floquet = flag("floquet", floquet)
    lyapunov_periods = integer("lyapunov_periods", lyapunov_periods, minimum=1)
    renormalize = integer("renormalize", renormalize, minimum=1)
    if renormalize > lyapunov_periods:
        raise ValueError(f"renormalize must not exceed lyapunov_periods ({lyapunov_periods}), "
                         f"got {renormalize}")
    floquet_n, floquet_tol, floquet_max_iter, imag_tol = floquet_args(
        floquet_n, floquet_tol, floquet_max_iter, imag_tol)
    if integrator is None:
        integrator = IntegratorOptions()
    return SweepSettings(transient=transient, samples=samples, max_period=max_period,
                         period_tol=period_tol, range_samples=range_samples, lyapunov=lyapunov,
                         lyapunov_periods=lyapunov_periods, renormalize=renormalize,
                         floquet=floquet, floquet_n=floquet_n, floquet_tol=floquet_tol,
                         floquet_max_iter=floquet_max_iter, imag_tol=imag_tol,
                         integrator=integrator)


def run_sweep(models, settings, *, y0=None, continuation=False, order=(), threads=0,
              progress=False, label="sweep"):
    """Run the C++ sweep over ``models`` (gearcore.Model, same dof) with ``settings``.

    The one sweep driver of the package: bifurcation, regime maps and the report call it.
    ``progress`` as for :func:`bifurcation`. Returns the core's dict of arrays, in the order of
    ``models``.
    """
    npts = len(models)
    with progress_callback(progress, label, unit="points") as report:
        if progress is True and settings.floquet and report is not None:
            # The bar counts points: the C++ counts each point twice with floquet=True (its attractor,
            # then its cheap shooting after all attractors), which showed "92 tasks" for 46 points and
            # an ETA from the attractors' rate applied to the shootings too (9:50 for a 2:06 run).
            bar = report

            def report(done, total):
                bar(min(int(done), npts), npts)
        return _core.sweep([m._core for m in models],
                           settings.to_core(y0=y0, continuation=continuation, order=order,
                                            threads=threads), report)


def model_builder(base, param, rpm):
    """A function value -> Model for the swept parameter."""
    if isinstance(base, Model):
        if rpm is not None:
            raise ValueError("rpm applies to a GearSystem sweep only")
        if param not in PARAMETERS:
            raise ValueError(f"param must be one of the model parameters {', '.join(PARAMETERS)}, "
                             f"got {param!r}")
        return lambda v: base.replace(**{param: v})
    if isinstance(base, (TrainModel, Drivetrain, MatrixTrain)):
        # A train's one swept parameter is its speed: Omega of the model, rpm of the drivetrain.
        want = speed_parameter(base)
        if param != want:
            raise ValueError(f"param must be {want!r} for a {type(base).__name__}, got {param!r}")
        if rpm is not None:
            raise ValueError(f"rpm must not be given when sweeping param={param!r}")
        return (lambda v: base.replace(Omega=v)) if want == "Omega" else (lambda v: base.model(v))
    if isinstance(base, GearSystem):
        fields = {f.name for f in dataclasses.fields(GearSystem)} - {"pair", "motor_law", "adhesion",
                                                                     "mesh_stiffness"}
        if param == "rpm":
            if rpm is not None:
                raise ValueError("rpm must not be given when sweeping param='rpm'")
            return lambda v: base.model(v)
        if rpm is None:
            raise ValueError(f"rpm (the pinion speed) is required to sweep {param!r} of a "
                             "GearSystem")
        rpm = real("rpm", rpm, positive=True)
        if param == "K":
            # A torsional drive has no supports: every K would give the same model.
            if base.dof == 1:
                raise ValueError("param 'K' (the support stiffness ratio k2/k1) needs a 3-DOF drive; this "
                                 "drive has dof = 1 (torsional only), whose supports do not enter the model")
            return lambda v: base.with_support_ratio(v).model(rpm)
        if param in PARAMETERS:
            return lambda v: base.model(rpm, **{param: v})
        if param in fields:
            current = getattr(base, param)
            numeric = current is None or (isinstance(current, (int, float))
                                           and not isinstance(current, bool))
            if not numeric:
                raise ValueError(f"param {param!r} is not a numeric GearSystem field")

            def build(v):
                if isinstance(current, int) and float(v).is_integer():
                    v = int(v)
                return base.replace(**{param: v}).model(rpm)

            return build
        raise ValueError(f"param must be 'rpm', 'K', a numeric GearSystem field or a model parameter "
                         f"({', '.join(PARAMETERS)}), got {param!r}")
    raise ValueError("model_or_system must be a gearcore.Model, TrainModel, GearSystem or Drivetrain, got "
                     f"{type(base).__name__}")
