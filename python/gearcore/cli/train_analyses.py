# The CLI's remaining dynamics commands on a train (issue 30): `kv`, `continue`, `attractors`, `basins`
# and `regime-map` on a drivetrain file or on a one-pair drive file with contact sections (whose
# Drive.dynamics() is the one-mesh train of the loaded contact), as cli/train_commands.py runs
# simulate and the rest: the library's train analyses, nondimensional arrays with SI ones beside them
# (train.scales), and one-line refusals of what only the one-pair model has.
"""Handlers of ``gearcore kv|continue|attractors|basins|regime-map`` for a train."""

import os
import re
import time

import numpy as np

from .common import _is_train_file, _matplotlib, continuation_arrays, _out, _save_figure, _savez, _write_text
from .train_commands import _meta, write_result

__all__ = ["attractors", "basins", "continuation", "kv", "regime_map"]

# What a train's regime map varies on its second axis (Drivetrain.varied), and the units of each.
_Y_UNITS = {"te_amplitude": "m", "backlash": "m", "phase": "rad", "torque": "N m", "power": "W",
            "harmonic_torque": "N m"}
_Y_NAMES = "mesh<i>.<te_amplitude|backlash|phase> or load<i>.<torque|power|harmonic_torque>"


def _body(train):
    return train._meshes[0].a if train._meshes else "the first mesh body"


def _kind(args):
    """What the file is, for a refusal: a drivetrain file or a drive file's loaded-contact train."""
    return "a drivetrain file" if _is_train_file(args.config) else "a drive file's loaded-contact train"


def _orbit_method(args):
    """The integrator of a command that shoots a train's orbits: the one given with --method, else
    the propagator (Newton shooting of the loaded-contact train, 368 stiffness pieces over a pinion
    revolution, takes about 1 s a shot with it and a minute on dop853)."""
    return args.method if getattr(args, "method_given", False) else "propagator"


def _mesh_si(train, rpm):
    """The first mesh's length (m) and velocity (m/s) scales: its half backlash b and b wn."""
    sc = train.scales(rpm)
    return sc["length"], sc["velocity"], sc["frequency"]


def kv(args, train):
    """``gearcore kv FILE --from A --to B``: the dynamic factor of every mesh of the train."""
    from ..analysis.dynamic_factor import dynamic_factor

    if args.points < 2:
        raise ValueError(f"--points must be at least 2, got {args.points}")
    for value, option in ((args.start_value, "--from"), (args.stop_value, "--to")):
        if not value > 0:
            raise ValueError(f"{option} {value:g}: the speed of {_body(train)} must be positive (rpm)")
    if args.format == "netcdf":
        raise ValueError("--format netcdf: a train's Kv is written as npz (dynamic_factor.npz) or csv")
    _matplotlib()
    import matplotlib.pyplot as plt

    out = _out(args.out)
    rpm = np.linspace(args.start_value, args.stop_value, args.points)
    t0 = time.perf_counter()
    r = dynamic_factor(train, rpm, transient=args.transient, periods=args.periods,
                       samples_per_period=args.samples_per_period, method=args.method)
    elapsed = time.perf_counter() - t0
    fig, ax = plt.subplots(figsize=(7.0, 4.5), constrained_layout=True)
    for j, name in enumerate(r.meshes):
        ax.plot(r.rpm, r.kv[:, j], ".-", label=name)
    ax.set_xlabel(f"speed of {_body(train)} (rpm)")
    ax.set_ylabel("Kv = max dynamic / static mesh force")
    ax.set_title(f"{train.name}: dynamic factor per mesh", fontsize=10)
    ax.legend(fontsize=8)
    _save_figure(fig, os.path.join(out, "dynamic_factor.png"))
    _savez(os.path.join(out, "dynamic_factor.npz"), rpm=r.rpm, Omega=r.Omega, meshes=np.array(r.meshes), kv=r.kv,
           static_force_N=r.static_force, max_force_N=r.max_force, separation_fraction=r.separation_fraction,
           period_s=r.period_s, mesh_periods=r.mesh_periods, status=r.status.astype(str),
           reason=r.reason.astype(str), y_final=r.y_final, **_meta(train, **r.settings))
    head = "| rpm | " + " | ".join(f"Kv {m}" for m in r.meshes) + " | status |\n"
    head += "|---" * (len(r.meshes) + 2) + "|\n"
    rows = "".join(f"| {v:.6g} | " + " | ".join(f"{k:.4f}" for k in kvs) + f" | {s} |\n"
                   for v, kvs, s in zip(r.rpm, r.kv, r.status))
    if args.format == "csv":
        _write_text(os.path.join(out, "dynamic_factor.csv"), "rpm," + ",".join(f"kv {m}" for m in r.meshes)
                    + ",status\n" + "".join(f"{v:.10g}," + ",".join(f"{k:.10g}" for k in kvs) + f",{s}\n"
                                            for v, kvs, s in zip(r.rpm, r.kv, r.status)))
    ok = r.ok
    peak = [(r.rpm[ok][np.nanargmax(r.kv[ok, j])], np.nanmax(r.kv[ok, j])) if ok.any() else (np.nan, np.nan)
            for j in range(len(r.meshes))]
    peaks = "; ".join(f"{m}: peak Kv {k:.3f} at {v:g} rpm" for m, (v, k) in zip(r.meshes, peak))
    _write_text(os.path.join(out, "kv.md"), f"# Dynamic factor: {train.name}\n\n{peaks}.\n\n"
                f"Each speed: {r.settings['transient']} excitation periods discarded, {r.settings['periods']} "
                f"recorded (one excitation period = {r.mesh_periods} period(s) of the first mesh). Kv is each "
                "mesh's largest dynamic force over its static force, on the flank the static load presses.\n\n"
                "ISO 6336-1's Kv is not given here: gearcore.dynamic_factor gives it for a one-pair drive "
                "(GearSystem or Drive), not for a train (--grade is not used).\n\n" + head + rows)
    print(f"gearcore kv: {train.name}: {peaks}; {int(np.sum(~ok))} speeds without a steady response "
          f"(diverged or failed: see kv.md), {elapsed:.1f} s; wrote {out}")
    return 0 if ok.any() else 1


def continuation(args, train):
    """``gearcore continue FILE --param rpm``: the train's periodic orbit followed in speed."""
    from .. import bifurcation
    from ..analysis.continuation import continuation as follow
    from ..plotting.continuation import plot_continuation

    if args.param != "rpm":
        raise ValueError(f"--param {args.param}: {_kind(args)} is followed in rpm only (the speed of "
                         f"{_body(train)})")
    if args.sweep_points == 1 or args.sweep_points < 0:
        raise ValueError(f"--sweep-points must be 0 or at least 2, got {args.sweep_points}")
    _matplotlib()
    out = _out(args.out)
    method = _orbit_method(args)
    t0 = time.perf_counter()
    r = follow(train, "rpm", args.start_value, args.stop_value, n=args.n, step=args.step,
               max_steps=args.max_steps, method=method)
    seconds = time.perf_counter() - t0
    sweeps = []
    if args.sweep_points:
        grid = np.linspace(args.start_value, args.stop_value, args.sweep_points)
        for direction in ("up", "down"):
            sweeps.append(bifurcation(train, "rpm", grid, start=direction, transient=args.transient, samples=32,
                                      method=method, threads=args.threads, progress=not args.no_progress))
    for coord, name, overlay in (("extremes", "continuation.png", ()), ("w3", "continuation_phase0.png", sweeps)):
        fig = plot_continuation(r, coord=coord, sweeps=overlay)
        fig.axes[0].set_xlabel(f"speed of {_body(train)} (rpm)")
        fig.axes[0].set_title(f"{train.name}: period-{r.n} branch, first mesh (units of its half backlash)",
                              fontsize=10)
        _save_figure(fig, os.path.join(out, name))
    sp = r.special
    _savez(os.path.join(out, "continuation.npz"), **continuation_arrays(r),
           **_meta(train, param="rpm", continuation=r.settings))
    # SI: the first mesh's deflection (its half backlash b) over the orbit and at phase 0.
    b, v, _ = _mesh_si(train, args.start_value)
    i = r.settings["mesh_index"]
    _savez(os.path.join(out, "continuation_si.npz"), rpm=r.values, first_mesh_min_um=r.w3_min * b * 1e6,
           first_mesh_max_um=r.w3_max * b * 1e6, first_mesh_phase0_um=r.states[:, i] * b * 1e6,
           first_mesh_rate_phase0_m_per_s=r.states[:, i + 1] * v)
    write_result(r, out, "continuation", args.format)
    rows = [f"| {s.kind} | {s.value:.8g} | {s.index} | {np.abs(s.multipliers).max():.6f} | {s.detail} |" for s in sp]
    _write_text(os.path.join(out, "special_points.md"),
                "| kind | rpm | index | max multiplier modulus | detail |\n|---|---|---|---|---|\n"
                + "\n".join(rows) + ("\n" if rows else "") + f"\nBranch stopped: {r.reason}.\n")
    print(f"gearcore continue: {train.name}: {r.values.size} points in {seconds:.1f} s ({method}), {len(sp)} "
          f"special points; {r.reason}; wrote {out}")
    return 0


def attractors(args, train):
    """``gearcore attractors FILE --rpm R``: the census of the train's coexisting attractors."""
    from ..analysis.attractors import attractors as census
    from ..analysis.classify import class_of
    from ..plotting.results import plot_census

    _matplotlib()
    out = _out(args.out)
    method = _orbit_method(args)
    t0 = time.perf_counter()
    r = census(train, rpm=args.rpm, starts=args.starts, seed=args.seed, transient=args.transient,
               samples=args.samples, lyapunov_periods=args.lyapunov_periods, threads=args.threads, method=method)
    _save_figure(plot_census(r), os.path.join(out, "attractors.png"))
    write_result(r, out, "attractors", args.format)
    b, v, wn = _mesh_si(train, args.rpm)
    i = 2 * r.model.meshes[0]["coordinate"]
    a = r.attractors
    _savez(os.path.join(out, "attractors_si.npz"), period=np.array([x.period for x in a], dtype=int),
           fraction=np.array([x.fraction for x in a], dtype=float),
           lyapunov_per_s=np.array([x.lyapunov for x in a], dtype=float) * wn,
           first_mesh_um=np.array([x.state[i] for x in a], dtype=float) * b * 1e6,
           first_mesh_rate_m_per_s=np.array([x.state[i + 1] for x in a], dtype=float) * v,
           **_meta(train, rpm=args.rpm, census=r.settings))
    kinds = ", ".join(f"{class_of(x.period, 'ok', x.lyapunov, x.lyapunov_error)} {x.fraction:.0%}" for x in a)
    print(f"gearcore attractors: {train.name}: {args.rpm:g} rpm, {args.starts} starts: {len(a)} attractor(s) "
          f"({kinds or 'none'}), diverged {r.diverged:.0%}, failed {r.failed:.0%}, {method}, "
          f"{time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0


def basins(args, train):
    """``gearcore basins FILE --rpm R``: basins over the first mesh's initial deflection and its rate."""
    from ..analysis.basins import basins as grid
    from ..plotting.basins import plot_basins

    _matplotlib()
    out = _out(args.out)
    method = _orbit_method(args)
    t0 = time.perf_counter()
    r = grid(train, rpm=args.rpm, w3=(args.w3[0], args.w3[1], int(args.w3[2])),
             dw3=(args.dw3[0], args.dw3[1], int(args.dw3[2])), transient=args.transient, samples=args.samples,
             lyapunov_periods=args.lyapunov_periods, threads=args.threads, method=method)
    mesh = r.census.model.labels[0]
    fig = plot_basins(r)
    fig.axes[0].set_xlabel(f"initial deflection of {mesh} (units of its half backlash)")
    fig.axes[0].set_ylabel("its initial rate (units of half backlash x wn)")
    _save_figure(fig, os.path.join(out, "basins.png"))
    write_result(r, out, "basins", args.format)
    b, v, _ = _mesh_si(train, args.rpm)
    _savez(os.path.join(out, "basins_si.npz"), first_mesh_um=r.w3 * b * 1e6, first_mesh_rate_m_per_s=r.dw3 * v,
           labels=r.labels, period=np.array([a.period for a in r.attractors], dtype=int),
           **_meta(train, rpm=args.rpm, basins=r.settings))
    print(f"gearcore basins: {train.name}: {args.rpm:g} rpm, grid over {mesh}: {r!r}, {method}, "
          f"{time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0


def _axis(option, spec):
    name, lo, hi, n = spec
    try:
        lo, hi, n = float(lo), float(hi), float(n)
    except ValueError:
        raise ValueError(f"{option} {' '.join(spec)}: FROM, TO and POINTS must be numbers") from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or n != int(n) or n < 1:
        raise ValueError(f"{option} {' '.join(spec)}: FROM and TO must be finite, POINTS a whole number >= 1")
    return name, np.linspace(lo, hi, int(n))


def regime_map(args, train):
    """``gearcore regime-map FILE --x rpm ... --y mesh1.te_amplitude ...``: the class of the train's
    attractor over its speed and one number of a mesh or a load."""
    from ..analysis.classify import classes_of
    from ..regime_map.api import regime_map as chart

    if args.x[0] != "rpm":
        raise ValueError(f"--x {args.x[0]}: {_kind(args)} is mapped with --x rpm (the speed of {_body(train)})")
    hit = re.fullmatch(r"(mesh|load)[1-9][0-9]*\.(\w+)", args.y[0])
    try:
        if hit is None:
            raise ValueError(args.y[0])
        train.varied(args.y[0], 0.0 if args.y[0].endswith("phase") else 1.0)
    except ValueError:
        raise ValueError(f"--y {args.y[0]}: {_kind(args)} is mapped over {_Y_NAMES} (numbered from 1, a "
                         "field that mesh or load has)") from None
    x, y = _axis("--x", args.x), _axis("--y", args.y)
    _matplotlib()
    out = _out(args.out)
    t0 = time.perf_counter()
    r = chart(train, x, y, transient=args.transient, samples=args.samples, lyapunov_periods=args.lyapunov_periods,
              threads=args.threads, method=args.method, store=args.store, resume=args.resume,
              progress=not args.no_progress)
    for kind in ("regime", "period", "lyapunov"):
        _save_figure(r.plot(kind=kind), os.path.join(out, f"regime_map_{kind}.png"))
    write_result(r, out, "regime_map", args.format)
    classes = classes_of(r)
    wn = train.scales()["frequency"]
    unit = _Y_UNITS[hit[2]]
    _savez(os.path.join(out, "regime_map_si.npz"), rpm=x[1], y=y[1], y_name=y[0], y_unit=unit,
           lyapunov_per_s=np.asarray(r.lyapunov) * wn, period=np.asarray(r.period), classes=classes.astype(str),
           **_meta(train, x=x[0], y=y[0], map=r.settings))
    names, counts = np.unique(classes, return_counts=True)
    _write_text(os.path.join(out, "classes.md"), f"# Regime map: {train.name}\n\nx: speed of {_body(train)} "
                f"(rpm), y: {y[0]} ({unit}).\n\n| class | points |\n|---|---|\n"
                + "".join(f"| {n} | {c} |\n" for n, c in zip(names, counts)))
    print(f"gearcore regime-map: {train.name}: {classes.size} points (rpm x {y[0]}) in {time.perf_counter() - t0:.1f} "
          "s: " + ", ".join(f"{n} x{c}" for n, c in zip(names, counts)) + f"; wrote {out}")
    return 0
