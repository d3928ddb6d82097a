# The `gearcore` command line. Each subcommand writes its arrays (.npz, with the configuration and
# version stored alongside) and its figures to an output folder, and exits non-zero with a one-line
# message on bad input.
"""gearcore command line: ``gearcore --help``."""

import argparse
import json
import os
import sys
import time

__all__ = ["main"]


def _matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _drive_name(config, option=""):
    """``config`` unchanged if it is a preset's name or an existing path; ValueError otherwise."""
    from . import presets

    if config not in presets.NAMES and not os.path.exists(config):
        raise ValueError(f"{option}{config}: no such drive file (or use "
                         f"{' or '.join(map(repr, presets.NAMES))} for a preset)")
    return config


def _load(config):
    """A drive from a TOML path, or a preset's name ('paper', 'paper_k')."""
    from . import presets
    from .config import load_drive

    if _drive_name(config) in presets.NAMES:
        return presets.paper_drive(preset=config)
    return load_drive(config)


def _meta(drive, **settings):
    from . import __version__

    return {"config": json.dumps(drive.data, default=float), "version": __version__,
            "settings": json.dumps(settings, default=float)}


def _start(args):
    """The common start of a command that draws: the Agg backend, the drive and the output folder."""
    _matplotlib()
    return _load(args.config), _out(args.out)


def _save_figure(fig, path):
    """Write ``fig`` to ``path`` (PNG, 130 dpi) and close it."""
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=130)
    plt.close(fig)


def check_output_folder(path):
    """Raise ValueError (one line) unless ``path`` is, or can be made, a writable folder; creates
    nothing (the folder is made only when the results are written)."""
    if os.path.exists(path):
        if not os.path.isdir(path):
            raise ValueError(f"--out {path}: exists and is not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise ValueError(f"--out {path}: folder not writable")
        return path
    parent = os.path.dirname(os.path.abspath(path))
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise ValueError(f"--out {path}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"--out {path}: cannot create it, {parent} is not writable")
    return path


def _out(path):
    check_output_folder(path)
    os.makedirs(path, exist_ok=True)
    return path


def _demo(args):
    _matplotlib()
    import numpy as np

    from . import Model, Stiffness, bifurcation, simulate
    from .plotting import plot_response

    _out(args.out)
    model = Model(dof=1, Omega=args.omega, Pm=0.1, Ea=0.1, c33=0.1, stiffness=Stiffness.paper_fit())
    start = time.perf_counter()
    r = simulate(model, transient=args.transient, periods=args.periods, samples_per_period=64)
    elapsed = time.perf_counter() - start
    # The period by the sweep's own C++ classification: a one-point bifurcation.
    point = bifurcation(model, "Omega", [args.omega], transient=args.transient, samples=args.periods,
                        max_period=max(1, min(8, args.periods // 2)), method=r.settings.get("method"))
    period = int(point.period[0])
    fig = plot_response(r, title=f"Torsional model, paper's mesh stiffness fit, Omega = {args.omega:g}")
    fig_path = os.path.join(args.out, "response.png")
    fig.savefig(fig_path, dpi=130)
    np.savez(os.path.join(args.out, "response.npz"), t=r.t, y=r.y, force=r.force, contact=r.contact,
             poincare=r.poincare, model=json.dumps(model.to_dict(), default=float),
             settings=json.dumps(r.settings))
    kind = (str(point.status[0]) if point.status[0] != "ok"
            else f"period-{period}" if period else "not periodic within 8 periods")
    print(f"gearcore demo: Omega = {args.omega:g}: {kind}, {r.stats['impacts']} contact changes, "
          f"{elapsed:.2f} s; wrote {fig_path}")
    return 0


def _stiffness(args):
    import numpy as np

    from .gear import mesh_stiffness
    from .plot_mesh import plot_mesh_stiffness

    drive, out = _start(args)
    load = args.load if args.load is not None else drive.pair.nominal_load
    res = mesh_stiffness(drive.pair, load=load, points=args.points)
    fig = plot_mesh_stiffness(res)
    _save_figure(fig, os.path.join(out, "mesh_stiffness.png"))
    phase, values = res.table()
    np.savez(os.path.join(out, "mesh_stiffness.npz"), phase=res.phase, stiffness=res.stiffness,
             n_contact=res.n_contact, load_share=res.load_share,
             table_phase=phase, table_values=values,
             **_meta(drive, load=load, points=args.points))
    with open(os.path.join(out, "mesh_stiffness.csv"), "w") as f:
        f.write("phase_rad,stiffness_N_per_m\n")
        for p, k in zip(res.phase, res.stiffness):
            f.write(f"{p:.10g},{k:.10g}\n")
    print(f"gearcore stiffness: {drive.name}: contact ratio {drive.pair.contact_ratio:.4f}, load {load:.4g} N: "
          f"mean {res.mean:.4g}, min {res.min:.4g}, max {res.max:.4g} N/m; wrote {out}")
    return 0


def _simulate(args):
    import numpy as np

    from . import simulate
    from .plotting import plot_response

    drive, out = _start(args)
    model = drive.model(args.rpm)
    start = time.perf_counter()
    r = simulate(model, transient=args.transient, periods=args.periods,
                 samples_per_period=args.samples_per_period, method=args.method)
    elapsed = time.perf_counter() - start
    fig = plot_response(r, title=f"{drive.name}: pinion speed {args.rpm:g} rpm (Omega = {model.Omega:.4f})")
    _save_figure(fig, os.path.join(out, "response.png"))
    np.savez(os.path.join(out, "response.npz"), t=r.t, y=r.y, force=r.force, contact=r.contact,
             poincare=r.poincare, y_final=r.y_final, status=r.status,
             model=json.dumps(model.to_dict(), default=float),
             **_meta(drive, rpm=args.rpm, **r.settings))
    sep = "with tooth separation" if (r.contact != 1).any() else "no tooth separation"
    print(f"gearcore simulate: {args.rpm:g} rpm, Omega = {model.Omega:.4f}: {sep}, "
          f"{r.stats['impacts']} contact changes, {elapsed:.2f} s; {r.message} Wrote {out}")
    return 0 if r.success else 1


def _bifurcation(args):
    import numpy as np

    from .classify import classes_of
    from .plotting import plot_bifurcation, plot_floquet_max, plot_lyapunov
    from .sweep import bifurcation

    drive, out = _start(args)
    if args.points < 2:
        raise ValueError(f"points must be at least 2, got {args.points}")
    values = np.linspace(args.start_value, args.stop_value, args.points)
    rpm = None if args.param == "rpm" else args.rpm
    if rpm is None and args.param != "rpm":
        raise ValueError(f"--rpm is required to sweep {args.param!r}")
    t0 = time.perf_counter()
    r = bifurcation(drive.system, args.param, values, progress=not args.no_progress, rpm=rpm,
                    transient=args.transient, samples=args.samples, threads=args.threads,
                    start=args.start, lyapunov=True, lyapunov_periods=args.lyapunov_periods,
                    floquet=True, method=args.method)
    seconds = time.perf_counter() - t0
    unit = {"rpm": "pinion speed (rpm)", "K": "support stiffness ratio K = k2/k1"}.get(args.param, args.param)
    for plot, name in ((plot_bifurcation, "bifurcation.png"), (plot_lyapunov, "lyapunov.png"),
                       (plot_floquet_max, "floquet_max.png")):
        fig = plot(r)
        fig.axes[0].set_xlabel(unit)
        _save_figure(fig, os.path.join(out, name))
    classes = classes_of(r)
    np.savez(os.path.join(out, "bifurcation.npz"), values=r.values, poincare=r.poincare, period=r.period,
             regime=r.regime, status=r.status.astype(str), reason=r.reason.astype(str), lyapunov=r.lyapunov,
             floquet_max=r.floquet_max, floquet_status=r.floquet_status, floquet_reason=r.floquet_reason,
             classes=classes.astype(str),
             **_meta(drive, param=args.param, sweep_rpm=rpm, sweep=r.settings))
    # The regime table: runs of equal class along the swept parameter.
    rows, start = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or classes[i] != classes[start]:
            rows.append(f"| {values[start]:.6g} - {values[i - 1]:.6g} | {classes[start]} | {i - start} |")
            start = i
    with open(os.path.join(out, "regimes.md"), "w") as f:
        f.write(f"| {args.param} interval | class | points |\n|---|---|---|\n" + "\n".join(rows) + "\n")
    fl = r.floquet_summary()
    print(f"gearcore bifurcation: {len(values)} points in {seconds:.1f} s, {len(rows)} regime intervals, "
          f"{int((r.status != 'ok').sum())} failed or diverged; {fl}; wrote {out}")
    return 0


def _continue(args):
    import numpy as np

    from .continuation import continuation
    from .plot_continuation import plot_continuation

    drive, out = _start(args)
    rpm = None if args.param == "rpm" else args.rpm
    step = None if args.step is None else args.step
    start = time.perf_counter()
    r = continuation(drive.system, args.param, args.start_value, args.stop_value, n=args.n, rpm=rpm,
                     step=step, max_steps=args.max_steps, method=args.method)
    seconds = time.perf_counter() - start
    sweeps = []
    if args.sweep_points:
        from . import bifurcation

        grid = np.linspace(args.start_value, args.stop_value, args.sweep_points)
        for direction in ("up", "down"):
            sweeps.append(bifurcation(drive.system, args.param, grid, rpm=rpm, start=direction,
                                      transient=args.transient, samples=32, method=args.method))
    unit = {"rpm": "pinion speed (rpm)", "K": "support stiffness ratio K = k2/k1"}.get(args.param, args.param)
    # The extremes over the orbit, and the phase-0 state (where the sweeps' Poincare points fall
    # on the branch) with the sweeps overlaid.
    for coord, name, overlay in (("extremes", "continuation.png", ()),
                                 ("w3", "continuation_phase0.png", sweeps)):
        fig = plot_continuation(r, coord=coord, sweeps=overlay)
        fig.axes[0].set_xlabel(unit)
        _save_figure(fig, os.path.join(out, name))
    sp = r.special
    np.savez(os.path.join(out, "continuation.npz"), values=r.values, states=r.states, stable=r.stable,
             multipliers=r.multipliers, w3_min=r.w3_min, w3_max=r.w3_max, arclength=r.arclength,
             special_kind=np.array([s.kind for s in sp], dtype=str),
             special_value=np.array([s.value for s in sp], dtype=float),
             special_index=np.array([s.index for s in sp], dtype=int),
             special_detail=np.array([s.detail for s in sp], dtype=str), reason=r.reason,
             **_meta(drive, param=args.param, continuation_rpm=rpm, continuation=r.settings))
    rows = [f"| {s.kind} | {s.value:.8g} | {s.index} | {np.abs(s.multipliers).max():.6f} | {s.detail} |"
            for s in sp]
    with open(os.path.join(out, "special_points.md"), "w") as f:
        f.write(f"| kind | {args.param} | index | max multiplier modulus | detail |\n|---|---|---|---|---|\n"
                + "\n".join(rows) + ("\n" if rows else "") + f"\nBranch stopped: {r.reason}.\n")
    print(f"gearcore continue: {r.values.size} points in {seconds:.1f} s, {len(sp)} special points; "
          f"{r.reason}; wrote {out}")
    return 0


def _paper(args):
    from ._validate import real
    from .paper import reproduce

    start = time.perf_counter()
    drive = _drive_name(args.drive, "--drive ")
    if args.k_rpm is not None:
        real("--k-rpm", args.k_rpm, positive=True)
    check_output_folder(args.out)
    summary = reproduce(args.out, drive=drive, k_sweep_rpm=args.k_rpm, quick=args.quick, threads=args.threads,
                        method=args.method, progress=not args.no_progress)
    print(f"gearcore paper: speed agreement {summary['speed']['agreement']:.2f} (fresh starts "
          f"{summary['speed']['fresh']['agreement']:.2f}), K agreement {summary['K']['agreement']:.2f} (fresh "
          f"{summary['K']['fresh']['agreement']:.2f}) at {summary['k_sweep_rpm']:g} rpm; {len(summary['figures'])} figures; "
          f"{time.perf_counter() - start:.0f} s; report: {os.path.join(args.out, 'report.html')}")
    return 0


def _kv(args):
    import numpy as np

    from .dynamic_factor import dynamic_factor

    drive, out = _start(args)
    if args.points < 2:
        raise ValueError(f"points must be at least 2, got {args.points}")
    rpm = np.linspace(args.start_value, args.stop_value, args.points)
    start = time.perf_counter()
    r = dynamic_factor(drive, rpm, transient=args.transient, periods=args.periods,
                       samples_per_period=args.samples_per_period, method=args.method,
                       accuracy_grade=args.grade)
    elapsed = time.perf_counter() - start
    fig = r.plot()
    fig.axes[0].set_title(f"{drive.name}: dynamic factor", fontsize=10)
    _save_figure(fig, os.path.join(out, "dynamic_factor.png"))
    np.savez(os.path.join(out, "dynamic_factor.npz"), rpm=r.rpm, Omega=r.Omega, kv=r.kv, kv_iso=r.kv_iso,
             static_force=r.static_force, max_force=r.max_force, dte_rms=r.dte_rms, dte_ptp=r.dte_ptp,
             bearing_force1=r.bearing_force1, bearing_force2=r.bearing_force2,
             separation_fraction=r.separation_fraction, back_contact_fraction=r.back_contact_fraction,
             impact_velocity=r.impact_velocity, status=r.status, resonance_rpm=r.resonance_rpm,
             iso_resonance_rpm=r.iso_resonance_rpm, **_meta(drive, **{k: v for k, v in r.settings.items()
                                                                    if k != "system"}))
    peak_rpm, peak_kv = r.peak()
    with open(os.path.join(out, "dynamic_factor.md"), "w") as f:
        f.write(f"# Dynamic factor: {drive.name}\n\n")
        f.write(f"Peak Kv = {peak_kv:.3f} at {peak_rpm:g} rpm; model resonances at "
                f"{', '.join(f'{x:.0f}' for x in r.resonance_rpm)} rpm; ISO n_E1 = {r.iso_resonance_rpm:.0f} rpm.\n\n")
        f.write((r.iso or {}).get("assumptions", "") + ".\n\n")
        f.write(r.table() + "\n")
    print(f"gearcore kv: {drive.name}: peak Kv {peak_kv:.3f} at {peak_rpm:g} rpm, "
          f"{int(np.sum(~r.ok))} speeds without a steady response (growing, diverged or failed: see "
          f"the table), {elapsed:.1f} s; wrote {out}")
    return 0 if r.ok.any() else 1


def _keys(args):
    from .config import schema_markdown

    print(schema_markdown())
    return 0


def _preset(args):
    from . import presets

    text = presets.paper_file(args.name).read_text()
    if args.out:
        folder = os.path.dirname(os.path.abspath(args.out))
        if os.path.isdir(args.out):
            raise ValueError(f"--out {args.out}: is a folder; give a file name")
        if not os.path.isdir(folder):
            raise ValueError(f"--out {args.out}: folder {folder} does not exist")
        if not os.access(folder, os.W_OK):
            raise ValueError(f"--out {args.out}: folder {folder} is not writable")
        with open(args.out, "w") as f:
            f.write(text)
        print(f"gearcore preset: wrote {args.out}")
    else:
        sys.stdout.write(text)
    return 0


_METHOD_HELP = ("integrator: dop853 (explicit Dormand-Prince 8(5,3), the fastest here), adams or bdf "
                "(SUNDIALS CVODE)")


def _swept_parameter(p, start_help, stop_help):
    """The drive file and the parameter interval of a command that follows one parameter
    (bifurcation, continue)."""
    p.add_argument("config")
    p.add_argument("--param", required=True, help="rpm, K (k2/k1), a GearSystem field or a model coefficient")
    p.add_argument("--from", type=float, required=True, dest="start_value", help=start_help)
    p.add_argument("--to", type=float, required=True, dest="stop_value", help=stop_help)
    p.add_argument("--rpm", type=float, default=1500.0, help="pinion speed when another parameter is followed")


def _method_out_and_run(p, out, func):
    """The arguments every computing command ends with (the integrator, the output folder) and its
    handler."""
    from .options import DEFAULT_METHOD, METHODS

    p.add_argument("--method", default=DEFAULT_METHOD, choices=METHODS, help=_METHOD_HELP)
    p.add_argument("--out", default=out, help="output folder")
    p.set_defaults(func=func)


def build_parser():
    from . import __version__
    from .options import METHODS

    parser = argparse.ArgumentParser(
        prog="gearcore", description="Nonlinear dynamics of geared drives. CONFIG is a drive file "
        "(TOML, see `gearcore keys`) or a preset: 'paper' (the paper's drive, calibrated for its speed sweep) "
        "or 'paper_k' (calibrated for its K sweep).")
    parser.add_argument("--version", action="version", version=f"gearcore {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    # Every subcommand's --help shows each option's default (and its choices where it has some).
    _add = sub.add_parser
    sub.add_parser = lambda *a, **kw: _add(*a, formatter_class=argparse.ArgumentDefaultsHelpFormatter, **kw)

    p = sub.add_parser("demo", help="simulate one nondimensional response and write its four-panel figure")
    p.add_argument("--out", default="out/demo", help="output folder")
    p.add_argument("--omega", type=float, default=1.2, help="nondimensional mesh frequency")
    p.add_argument("--transient", type=int, default=300, help="mesh periods discarded")
    p.add_argument("--periods", type=int, default=200, help="mesh periods recorded")
    p.set_defaults(func=_demo)

    p = sub.add_parser("stiffness", help="mesh stiffness curve of a drive: table (csv, npz) and figure")
    p.add_argument("config")
    p.add_argument("--load", type=float, default=None, help="transmitted force (N); default: rated")
    p.add_argument("--points", type=int, default=720, help="mesh positions per period")
    p.add_argument("--out", default="out/stiffness", help="output folder")
    p.set_defaults(func=_stiffness)

    p = sub.add_parser("simulate", help="response at one pinion speed: four-panel figure and arrays")
    p.add_argument("config")
    p.add_argument("--rpm", type=float, required=True, help="pinion speed (rpm)")
    p.add_argument("--transient", type=int, default=1000, help="mesh periods discarded")
    p.add_argument("--periods", type=int, default=200, help="mesh periods recorded")
    p.add_argument("--samples-per-period", type=int, default=64, dest="samples_per_period")
    _method_out_and_run(p, "out/simulate", _simulate)

    p = sub.add_parser("bifurcation", help="sweep one parameter: diagram, Lyapunov exponent, Floquet "
                       "multiplier, regime table and arrays")
    _swept_parameter(p, "first value", "last value")
    p.add_argument("--points", type=int, default=101, help="number of values")
    p.add_argument("--transient", type=int, default=3000, help="mesh periods discarded per point")
    p.add_argument("--samples", type=int, default=64, help="Poincare samples per point")
    p.add_argument("--lyapunov-periods", type=int, default=300, dest="lyapunov_periods")
    p.add_argument("--start", default="fresh", choices=("fresh", "up", "down"),
                   help="fresh (parallel), up or down (continuation)")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--no-progress", action="store_true", dest="no_progress")
    _method_out_and_run(p, "out/bifurcation", _bifurcation)

    p = sub.add_parser("continue", help="continue a periodic orbit in one parameter: branch figure with its "
                       "stable and unstable parts and special points, arrays, table of special points")
    _swept_parameter(p, "start value", "end of the interval")
    p.add_argument("--n", type=int, default=1, help="period of the orbit in mesh periods")
    p.add_argument("--step", type=float, default=None, help="first step (parameter units)")
    p.add_argument("--max-steps", type=int, default=500, dest="max_steps", help="step limit")
    p.add_argument("--sweep-points", type=int, default=0, dest="sweep_points",
                   help="overlay up and down sweeps with this many points (0: none)")
    p.add_argument("--transient", type=int, default=1000, help="mesh periods discarded per sweep point")
    _method_out_and_run(p, "out/continue", _continue)

    p = sub.add_parser("paper", help="reproduce the paper's sections 3-4 as a report (Markdown + HTML)")
    p.add_argument("--out", default="out/paper", help="output folder")
    p.add_argument("--drive", default="paper",
                   help="the drive: a preset ('paper', or 'paper_k', which favours the K sweep) or a 3-DOF drive file")
    p.add_argument("--k-rpm", type=float, default=None, dest="k_rpm",
                   help="pinion speed of the K sweep (rpm); default: the preset's (paper 2752.4, paper_k 2745.5), "
                        "1150 for a drive file")
    p.add_argument("--quick", action="store_true", help="coarse grids: the whole pipeline in under a minute")
    p.add_argument("--threads", type=int, default=None, help="OpenMP threads (None: all cores)")
    # The report's sweeps (6000-period transients) on the propagator: same classes as dop853,
    # several times faster (BENCHMARKS.md).
    p.add_argument("--method", default="propagator", choices=METHODS, help=_METHOD_HELP)
    p.add_argument("--no-progress", action="store_true", dest="no_progress", help="no progress bars")
    p.set_defaults(func=_paper)

    p = sub.add_parser("kv", help="dynamic factor Kv over pinion speed beside ISO 6336-1: figure, "
                       "Markdown table and arrays")
    p.add_argument("config")
    p.add_argument("--from", type=float, required=True, dest="start_value", help="first pinion speed (rpm)")
    p.add_argument("--to", type=float, required=True, dest="stop_value", help="last pinion speed (rpm)")
    p.add_argument("--points", type=int, default=61, help="number of speeds")
    p.add_argument("--transient", type=int, default=300, help="mesh periods discarded per speed")
    p.add_argument("--periods", type=int, default=50, help="mesh periods recorded per speed")
    p.add_argument("--samples-per-period", type=int, default=64, dest="samples_per_period")
    p.add_argument("--grade", type=int, default=7, help="ISO 1328 accuracy grade assumed for ISO's Kv")
    _method_out_and_run(p, "out/kv", _kv)

    p = sub.add_parser("keys", help="print every key a drive file may hold (Markdown table)")
    p.set_defaults(func=_keys)

    p = sub.add_parser("preset", help="print (or write with --out) a preset's drive file, to edit")
    p.add_argument("name", nargs="?", default="paper",
                   help="the preset: paper (calibrated for the speed sweep) or paper_k (for the K sweep)")
    p.add_argument("--out", default=None, help="file to write")
    p.set_defaults(func=_preset)
    return parser


def _cli_names(message, parser, command):
    """The message with the Python names of the command's options (samples_per_period) replaced by
    the CLI's (--samples-per-period)."""
    import re

    # Library names the CLI has no option for, said in words.
    message = re.sub(r"2\*max_period = (\d+)", r"\1 (twice the longest period classified)", message)
    sub = next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)), None)
    if sub is None or command not in sub.choices:
        return message
    for action in sub.choices[command]._actions:
        flags = [f for f in action.option_strings if f.startswith("--")]
        if flags and action.dest != flags[0][2:]:
            message = re.sub(rf"(?<![-\w]){re.escape(action.dest)}(?!\w)", flags[0], message)
    return message


def _where(args):
    """The point a command was computing, for a solver failure's message."""
    rpm = getattr(args, "rpm", None)
    return f" at {rpm:g} rpm" if rpm is not None and args.command == "simulate" else ""


def main(argv=None):
    """Run the command line; returns the exit status (0 done, 1 solver failure or no result,
    2 a user error: one line on stderr, no traceback)."""
    from ._core import SolverError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    out = getattr(args, "out", None) if args.command != "preset" else None
    made = []  # the folders a run would create, deepest first
    if out is not None:
        p = os.path.abspath(out)
        while p and not os.path.exists(p) and p != os.path.dirname(p):
            made.append(p)
            p = os.path.dirname(p)
    try:
        return args.func(args)
    except (ValueError, OSError) as e:
        msg = e.strerror + f": {e.filename}" if isinstance(e, OSError) and e.strerror else str(e)
        print(f"gearcore {args.command}: error: {_cli_names(msg, parser, args.command)}".splitlines()[0],
              file=sys.stderr)
        return 2
    except SolverError as e:
        print(f"gearcore {args.command}: solver failure{_where(args)} (flag {getattr(e, 'flag', '?')}): "
              f"{str(e).splitlines()[0] if str(e) else ''}", file=sys.stderr)
        return 1
    finally:
        # A failed run leaves no empty folder behind (a folder it made and wrote nothing into).
        for p in made:
            if os.path.isdir(p) and not os.listdir(p):
                os.rmdir(p)


if __name__ == "__main__":
    sys.exit(main())
