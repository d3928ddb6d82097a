# The CLI's commands for the headline analyses that had none (issue 27, item 11): lyapunov, floquet,
# attractors, basins, regime-map; and what every command shares for them: --format npz|csv|netcdf
# (result.save, loadable by gearcore.load), SI arrays beside the nondimensional ones, one-line warnings.
"""Handlers of ``gearcore lyapunov``, ``floquet``, ``attractors``, ``basins`` and ``regime-map``."""

import functools
import os
import sys
import time
import warnings

import numpy as np

from .common import _save_figure, _savez, _start, _write_text, output_file, train_of

__all__ = ["one_line_warnings", "warn", "write_result"]


def warn(command, message):
    """Print ``gearcore <command>: warning: <message>`` (one line) on stderr."""
    print(f"gearcore {command}: warning: {' '.join(str(message).split())}", file=sys.stderr)


def one_line_warnings(command, func):
    """``func(args)`` with every Python warning it raises printed as one line ``gearcore <command>:
    warning: ...`` (no file path, no source line)."""

    @functools.wraps(func)
    def run(args):
        def show(message, category, filename, lineno, file=None, line=None):
            warn(command, message)

        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = show
            return func(args)

    return run


def write_result(result, out, name, fmt):
    """The loadable arrays of ``result`` in ``out``: ``name``_result.npz (``gearcore.load``) for
    "npz", else ``name``.nc (netCDF) or ``name``_<dims>.csv."""
    from ..io.results import write_arrays

    base = name + "_result" if fmt == "npz" else name
    return write_arrays(result, out, base, fmt, output=output_file)


def si_bifurcation(r, drive, out, unit):
    """The SI figure and arrays of a sweep of a GearSystem: the Poincare samples of the dynamic
    transmission error in um over the swept parameter."""
    import matplotlib.pyplot as plt

    b = drive.system.backlash
    dim = r.poincare.shape[2]
    q_um = r.poincare[:, :, dim - 2] * b * 1e6
    _savez(os.path.join(out, "bifurcation_si.npz"), values=r.values, poincare_q_um=q_um,
           poincare_q_dot_m_per_s=r.poincare[:, :, dim - 1] * drive.system.scales["velocity"])
    fig, ax = plt.subplots(figsize=(7.0, 4.5), constrained_layout=True)
    ok = r.ok
    ax.plot(np.repeat(r.values[ok], q_um.shape[1]), q_um[ok].ravel(), ",", color="k")
    ax.set_xlabel(unit)
    ax.set_ylabel("dynamic transmission error q at mesh phase 0 (um)")
    ax.set_title(f"{drive.name}: bifurcation diagram, SI units")
    _save_figure(fig, os.path.join(out, "bifurcation_si.png"))


def _lyapunov(args):
    from ..analysis.lyapunov import lyapunov
    from ..model.modal import settle_transient
    from ..plotting.results import plot_lyapunov_convergence

    train = train_of(args.config)
    if train is not None:
        from . import train_commands

        return train_commands.lyapunov(args, train)
    drive, out = _start(args)
    model = drive.model(args.rpm)
    transient = settle_transient(model) if args.transient == "auto" else args.transient
    t0 = time.perf_counter()
    r = lyapunov(drive.system, rpm=args.rpm, transient=transient, periods=args.periods, n=args.n,
                 method=args.method)
    _save_figure(plot_lyapunov_convergence(r), os.path.join(out, "lyapunov.png"))
    write_result(r, out, "lyapunov", args.format)
    # The exponents per second as well: tau = wn t.
    wn = drive.system.scales["frequency"]
    text = ", ".join(f"{lam:+.4g} +- {err:.2g}" for lam, err in zip(r.exponents, r.error))
    print(f"gearcore lyapunov: {args.rpm:g} rpm: exponents {text} per unit tau "
          f"(largest {r.largest * wn:+.4g} 1/s), {time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0


def _floquet(args):
    from ..analysis.floquet import floquet
    from ..model.modal import settle_transient
    from ..plotting.response import plot_multipliers

    train = train_of(args.config)
    if train is not None:
        from . import train_commands

        return train_commands.floquet(args, train)
    drive, out = _start(args)
    model = drive.model(args.rpm)
    transient = settle_transient(model) if args.transient == "auto" else args.transient
    t0 = time.perf_counter()
    r = floquet(drive.system, rpm=args.rpm, n=args.n, transient=transient, method=args.method)
    _save_figure(plot_multipliers(r), os.path.join(out, "multipliers.png"))
    write_result(r, out, "floquet", args.format)
    print(f"gearcore floquet: {args.rpm:g} rpm, period-{args.n} orbit: converged {r.converged}, largest "
          f"|multiplier| {r.max_modulus:.6f} ({r.bifurcation}), {time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0 if r.converged else 1


def _attractors(args):
    from ..analysis.attractors import attractors
    from ..plotting.results import plot_census

    train = train_of(args.config)
    if train is not None:
        from . import train_analyses

        return train_analyses.attractors(args, train)
    drive, out = _start(args)
    t0 = time.perf_counter()
    r = attractors(drive.system, rpm=args.rpm, starts=args.starts, seed=args.seed, transient=args.transient,
                   samples=args.samples, lyapunov_periods=args.lyapunov_periods, threads=args.threads,
                   method=args.method)
    _save_figure(plot_census(r), os.path.join(out, "attractors.png"))
    write_result(r, out, "attractors", args.format)
    from ..analysis.classify import class_of

    kinds = ", ".join(f"{class_of(a.period, 'ok', a.lyapunov, a.lyapunov_error)} {a.fraction:.0%}"
                      for a in r.attractors)
    print(f"gearcore attractors: {args.rpm:g} rpm, {args.starts} starts: {len(r.attractors)} attractor(s) "
          f"({kinds or 'none'}), diverged {r.diverged:.0%}, failed {r.failed:.0%}, "
          f"{time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0


def _basins(args):
    from ..analysis.basins import basins
    from ..plotting.basins import plot_basins

    train = train_of(args.config)
    if train is not None:
        from . import train_analyses

        return train_analyses.basins(args, train)
    drive, out = _start(args)
    t0 = time.perf_counter()
    r = basins(drive.system, rpm=args.rpm, w3=(args.w3[0], args.w3[1], int(args.w3[2])),
               dw3=(args.dw3[0], args.dw3[1], int(args.dw3[2])), transient=args.transient,
               samples=args.samples, lyapunov_periods=args.lyapunov_periods, threads=args.threads,
               method=args.method)
    _save_figure(plot_basins(r), os.path.join(out, "basins.png"))
    write_result(r, out, "basins", args.format)
    print(f"gearcore basins: {args.rpm:g} rpm: {r!r}, {time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0


def _regime_map(args):
    from ..analysis.classify import classes_of
    from ..regime_map.api import regime_map

    train = train_of(args.config)
    if train is not None:
        from . import train_analyses

        return train_analyses.regime_map(args, train)
    drive, out = _start(args)
    x = (args.x[0], np.linspace(float(args.x[1]), float(args.x[2]), int(float(args.x[3]))))
    y = (args.y[0], np.linspace(float(args.y[1]), float(args.y[2]), int(float(args.y[3]))))
    rpm = None if "rpm" in (x[0], y[0]) else args.rpm
    t0 = time.perf_counter()
    r = regime_map(drive.system, x, y, rpm=rpm, transient=args.transient, samples=args.samples,
                   lyapunov_periods=args.lyapunov_periods, threads=args.threads, method=args.method,
                   store=args.store, resume=args.resume, progress=not args.no_progress)
    for kind in ("regime", "period", "lyapunov"):
        _save_figure(r.plot(kind=kind), os.path.join(out, f"regime_map_{kind}.png"))
    write_result(r, out, "regime_map", args.format)
    classes = classes_of(r)
    names, counts = np.unique(classes, return_counts=True)
    _write_text(os.path.join(out, "classes.md"),
                "| class | points |\n|---|---|\n" + "".join(f"| {n} | {c} |\n" for n, c in zip(names, counts)))
    print(f"gearcore regime-map: {classes.size} points in {time.perf_counter() - t0:.1f} s: "
          + ", ".join(f"{n} x{c}" for n, c in zip(names, counts)) + f"; wrote {out}")
    return 0
