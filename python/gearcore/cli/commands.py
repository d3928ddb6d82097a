# The handlers of the ``gearcore`` subcommands: each reads its arguments, runs the library and writes
# its arrays (.npz, with the configuration and version stored alongside) and figures.
"""The subcommands of the ``gearcore`` command line."""

import json
import os
import sys
import time
import warnings

from ..integrate.errors import DIVERGED_FLAG, solver_error
from ..io.drive_checks import check_load, check_speed

from .common import (_matplotlib, _drive_name, _meta, _out, _save_figure, _savez, _start, _write_text,
                     check_output_folder, continuation_arrays, train_of)


def _warn(text):
    from ..io.drive_file import PlausibilityWarning

    warnings.warn(text, PlausibilityWarning, stacklevel=2)


def _demo(args):
    _matplotlib()

    from .. import Model, Stiffness, bifurcation, simulate
    from ..plotting.response import plot_response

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
    _save_figure(fig, fig_path)
    _savez(os.path.join(args.out, "response.npz"), t=r.t, y=r.y, force=r.force, contact=r.contact,
             poincare=r.poincare, model=json.dumps(model.to_dict(), default=float),
             settings=json.dumps(r.settings))
    kind = (str(point.status[0]) if point.status[0] != "ok"
            else f"period-{period}" if period else "not periodic within 8 periods")
    print(f"gearcore demo: Omega = {args.omega:g}: {kind}, {r.stats['impacts']} contact changes, "
          f"{elapsed:.2f} s; wrote {fig_path}")
    return 0


def _stiffness(args):
    pass

    from ..mesh.energy_method import mesh_stiffness
    from ..plotting.mesh import plot_mesh_stiffness

    drive, out = _start(args)
    load = args.load if args.load is not None else drive.pair.nominal_load
    if args.load is not None:
        if not args.load >= 0:
            raise ValueError(f"--load must be >= 0 (N), got {args.load:g}")
        check_load("--load", load, min(drive.pinion.face_width, drive.gear.face_width), _warn)
    res = mesh_stiffness(drive.pair, load=load, points=args.points)
    fig = plot_mesh_stiffness(res)
    _save_figure(fig, os.path.join(out, "mesh_stiffness.png"))
    phase, values = res.table()
    _savez(os.path.join(out, "mesh_stiffness.npz"), phase=res.phase, stiffness=res.stiffness,
             n_contact=res.n_contact, load_share=res.load_share,
             table_phase=phase, table_values=values,
             **_meta(drive, load=load, points=args.points))
    _write_text(os.path.join(out, "mesh_stiffness.csv"), "phase_rad,stiffness_N_per_m\n" + "".join(
        f"{p:.10g},{k:.10g}\n" for p, k in zip(res.phase, res.stiffness)))
    from .analyses import write_result

    write_result(res, out, "mesh_stiffness", args.format)
    print(f"gearcore stiffness: {drive.name}: contact ratio {drive.pair.contact_ratio:.4f}, load {load:.4g} N: "
          f"mean {res.mean:.4g}, min {res.min:.4g}, max {res.max:.4g} N/m; wrote {out}")
    return 0


def _simulate(args):
    import numpy as np

    from ..integrate import simulate
    from ..model.modal import samples_per_period_for, settle_transient, still_settling
    from ..plotting.response import plot_response
    from ..plotting.results import plot_response_si
    from .analyses import warn, write_result

    train = train_of(args.config)
    if train is not None:
        from . import train_commands

        return train_commands.simulate(args, train)
    drive, out = _start(args)
    check_speed(drive.system, args.rpm, "--rpm", _warn)
    model = drive.model(args.rpm)
    # "auto": chosen for the drive (a transient its slowest mode decays in, sampling that
    # resolves its fastest natural frequency), docs/analysis.md "Defaults".
    transient = settle_transient(model) if args.transient == "auto" else args.transient
    spp = samples_per_period_for(model) if args.samples_per_period == "auto" else args.samples_per_period
    start = time.perf_counter()
    r = simulate(drive.system, rpm=args.rpm, transient=transient, periods=args.periods,
                 samples_per_period=spp, method=args.method)
    elapsed = time.perf_counter() - start
    if r.status == DIVERGED_FLAG:
        # Nothing to draw or keep: the recorded response is empty.
        raise solver_error(f"diverged: {r.message}", DIVERGED_FLAG)
    settling = still_settling(r)
    if settling:
        warn("simulate", f"{settling} after {transient} transient periods; give a longer --transient "
                         f"(the slowest mode needs about {settle_transient(model)})")
    fig = plot_response(r, title=f"{drive.name}: pinion speed {args.rpm:g} rpm (Omega = {model.Omega:.4f})")
    _save_figure(fig, os.path.join(out, "response.png"))
    _save_figure(plot_response_si(r), os.path.join(out, "response_si.png"))
    _savez(os.path.join(out, "response.npz"), t=r.t, y=r.y, force=r.force, contact=r.contact,
             poincare=r.poincare, y_final=r.y_final, status=r.status,
             model=json.dumps(model.to_dict(), default=float),
             **_meta(drive, rpm=args.rpm, **r.settings))
    si = r.si
    _savez(os.path.join(out, "response_si.npz"), t_s=si.t, q_um=si.q_um, q_dot_m_per_s=si.q_dot,
             mesh_force_N=si.mesh_force, static_mesh_force_N=si.static_mesh_force,
             mesh_frequency_Hz=si.mesh_frequency / (2 * np.pi),
             **({} if si.y1 is None else dict(y1_um=si.y1 * 1e6, y2_um=si.y2 * 1e6,
                                               bearing_force1_N=si.bearing_force1, bearing_force2_N=si.bearing_force2)))
    write_result(r, out, "response", args.format)
    sep = "with tooth separation" if (r.contact != 1).any() else "no tooth separation"
    print(f"gearcore simulate: {args.rpm:g} rpm, Omega = {model.Omega:.4f}: {sep}, "
          f"{r.stats['impacts']} contact changes, {elapsed:.2f} s (transient {transient}, {spp} samples per "
          f"period){'; STILL SETTLING' if settling else ''}; {r.message} Wrote {out}")
    return 0 if r.success else 1


def _bifurcation(args):
    import numpy as np

    from ..analysis.classify import classes_of
    from ..plotting.response import plot_bifurcation, plot_floquet_max, plot_lyapunov
    from ..analysis.bifurcation import bifurcation

    train = train_of(args.config)
    if train is not None:
        from . import train_commands

        return train_commands.bifurcation(args, train)
    drive, out = _start(args)
    if args.points < 2:
        raise ValueError(f"points must be at least 2, got {args.points}")
    values = np.linspace(args.start_value, args.stop_value, args.points)
    rpm = None if args.param == "rpm" else args.rpm
    for value, option in (((args.start_value, "--from"), (args.stop_value, "--to")) if rpm is None
                          else ((args.rpm, "--rpm"),)):
        if value > 0:
            check_speed(drive.system, value, option, _warn)
    if rpm is None and args.param != "rpm":
        raise ValueError(f"--rpm is required to sweep {args.param!r}")
    from .analyses import si_bifurcation, write_result

    # "auto": the longest transient any swept point's slowest mode needs (bifurcation's own rule).
    transient = args.transient
    t0 = time.perf_counter()
    r = bifurcation(drive.system, args.param, values, progress=not args.no_progress, rpm=rpm,
                    transient=transient, samples=args.samples, threads=args.threads,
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
    _savez(os.path.join(out, "bifurcation.npz"), values=r.values, poincare=r.poincare, period=r.period,
             regime=r.regime, status=r.status.astype(str), reason=r.reason.astype(str), lyapunov=r.lyapunov,
             floquet_max=r.floquet_max, floquet_status=r.floquet_status, floquet_reason=r.floquet_reason,
             classes=classes.astype(str), lyapunov_error=r.lyapunov_error, lyapunov_refined=r.lyapunov_refined,
             lyapunov_refined_error=r.lyapunov_refined_error,
             **_meta(drive, param=args.param, sweep_rpm=rpm, sweep=r.settings))
    si_bifurcation(r, drive, out, unit)
    write_result(r, out, "bifurcation", args.format)
    # The regime table: runs of equal class along the swept parameter.
    rows, start = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or classes[i] != classes[start]:
            rows.append(f"| {values[start]:.6g} - {values[i - 1]:.6g} | {classes[start]} | {i - start} |")
            start = i
    _write_text(os.path.join(out, "regimes.md"),
                f"| {args.param} interval | class | points |\n|---|---|---|\n" + "\n".join(rows) + "\n")
    fl = r.floquet_summary()
    print(f"gearcore bifurcation: {len(values)} points in {seconds:.1f} s (transient {r.settings['transient']}), "
          f"{len(rows)} regime intervals, "
          f"{int((r.status != 'ok').sum())} failed or diverged; {fl}; wrote {out}")
    return 0


def _continue(args):
    import numpy as np

    from ..analysis.continuation import continuation
    from ..plotting.continuation import plot_continuation

    train = train_of(args.config)
    if train is not None:
        from . import train_analyses

        return train_analyses.continuation(args, train)
    drive, out = _start(args)
    rpm = None if args.param == "rpm" else args.rpm
    step = None if args.step is None else args.step
    start = time.perf_counter()
    r = continuation(drive.system, args.param, args.start_value, args.stop_value, n=args.n, rpm=rpm,
                     step=step, max_steps=args.max_steps, method=args.method)
    from .analyses import write_result
    seconds = time.perf_counter() - start
    sweeps = []
    if args.sweep_points:
        from .. import bifurcation

        grid = np.linspace(args.start_value, args.stop_value, args.sweep_points)
        for direction in ("up", "down"):
            sweeps.append(bifurcation(drive.system, args.param, grid, rpm=rpm, start=direction,
                                      transient=args.transient, samples=32, method=args.method,
                                      threads=args.threads, progress=not args.no_progress))
    unit = {"rpm": "pinion speed (rpm)", "K": "support stiffness ratio K = k2/k1"}.get(args.param, args.param)
    # The extremes over the orbit, and the phase-0 state (where the sweeps' Poincare points fall
    # on the branch) with the sweeps overlaid.
    for coord, name, overlay in (("extremes", "continuation.png", ()),
                                 ("w3", "continuation_phase0.png", sweeps)):
        fig = plot_continuation(r, coord=coord, sweeps=overlay)
        fig.axes[0].set_xlabel(unit)
        _save_figure(fig, os.path.join(out, name))
    sp = r.special
    _savez(os.path.join(out, "continuation.npz"), **continuation_arrays(r),
           **_meta(drive, param=args.param, continuation_rpm=rpm, continuation=r.settings))
    write_result(r, out, "continuation", args.format)
    rows = [f"| {s.kind} | {s.value:.8g} | {s.index} | {np.abs(s.multipliers).max():.6f} | {s.detail} |"
            for s in sp]
    _write_text(os.path.join(out, "special_points.md"),
                f"| kind | {args.param} | index | max multiplier modulus | detail |\n|---|---|---|---|---|\n"
                + "\n".join(rows) + ("\n" if rows else "") + f"\nBranch stopped: {r.reason}.\n")
    print(f"gearcore continue: {r.values.size} points in {seconds:.1f} s, {len(sp)} special points; "
          f"{r.reason}; wrote {out}")
    return 0


def _paper(args):
    from .._internal.validate import real
    from ..report.paper import reproduce

    start = time.perf_counter()
    drive = _drive_name(args.drive, "--drive ")
    if args.k_rpm is not None:
        real("--k-rpm", args.k_rpm, positive=True)
    check_output_folder(args.out)
    if args.threads is not None and args.threads < 1:
        raise ValueError(f"--threads must be at least 1, got {args.threads}")
    summary = reproduce(args.out, drive=drive, k_sweep_rpm=args.k_rpm, quick=args.quick, threads=args.threads,
                        method=args.method, progress=not args.no_progress)
    print(f"gearcore paper: speed agreement {summary['speed']['agreement']:.2f} (fresh starts "
          f"{summary['speed']['fresh']['agreement']:.2f}), K agreement {summary['K']['agreement']:.2f} (fresh "
          f"{summary['K']['fresh']['agreement']:.2f}) at {summary['k_sweep_rpm']:g} rpm; {len(summary['figures'])} figures; "
          f"{time.perf_counter() - start:.0f} s; report: {os.path.join(args.out, 'report.html')}")
    return 0


def _kv(args):
    import numpy as np

    from ..analysis.dynamic_factor import dynamic_factor

    train = train_of(args.config)
    if train is not None:
        from . import train_analyses

        return train_analyses.kv(args, train)
    drive, out = _start(args)
    if args.points < 2:
        raise ValueError(f"points must be at least 2, got {args.points}")
    for value, option in ((args.start_value, "--from"), (args.stop_value, "--to")):
        if value > 0:
            check_speed(drive.system, value, option, _warn)
    rpm = np.linspace(args.start_value, args.stop_value, args.points)
    start = time.perf_counter()
    r = dynamic_factor(drive, rpm, transient=args.transient, periods=args.periods,
                       samples_per_period=args.samples_per_period, method=args.method,
                       accuracy_grade=args.grade, progress=not args.no_progress)
    elapsed = time.perf_counter() - start
    fig = r.plot()
    fig.axes[0].set_title(f"{drive.name}: dynamic factor", fontsize=10)
    _save_figure(fig, os.path.join(out, "dynamic_factor.png"))
    _savez(os.path.join(out, "dynamic_factor.npz"), rpm=r.rpm, Omega=r.Omega, kv=r.kv, kv_iso=r.kv_iso,
             static_force=r.static_force, max_force=r.max_force, dte_rms=r.dte_rms, dte_ptp=r.dte_ptp,
             bearing_force1=r.bearing_force1, bearing_force2=r.bearing_force2,
             separation_fraction=r.separation_fraction, back_contact_fraction=r.back_contact_fraction,
             impact_velocity=r.impact_velocity, status=r.status, resonance_rpm=r.resonance_rpm,
             iso_resonance_rpm=r.iso_resonance_rpm, **_meta(drive, **{k: v for k, v in r.settings.items()
                                                                    if k != "system"}))
    from .analyses import write_result

    write_result(r, out, "dynamic_factor", args.format)
    peak_rpm, peak_kv = r.peak()
    _write_text(os.path.join(out, "dynamic_factor.md"), f"# Dynamic factor: {drive.name}\n\n"
                f"Peak Kv = {peak_kv:.3f} at {peak_rpm:g} rpm; model resonances at "
                f"{', '.join(f'{x:.0f}' for x in r.resonance_rpm)} rpm; ISO n_E1 = {r.iso_resonance_rpm:.0f} rpm.\n\n"
                + (r.iso or {}).get("assumptions", "") + ".\n\n" + r.table() + "\n")
    print(f"gearcore kv: {drive.name}: peak Kv {peak_kv:.3f} at {peak_rpm:g} rpm, "
          f"{int(np.sum(~r.ok))} speeds without a steady response (growing, diverged or failed: see "
          f"the table), {elapsed:.1f} s; wrote {out}")
    return 0 if r.ok.any() else 1


def _keys(args):
    from ..io.drive_file import schema_markdown
    from ..io.drivetrain_file import drivetrain_schema_markdown

    print(schema_markdown())
    print("\n## Drivetrain files\n\nA file with [[body]] tables is a drivetrain (any train of bodies, shafts, bearings "
          "and meshes, gearcore.load_drivetrain); `gearcore modes`, `simulate`, `bifurcation` and `continue` "
          "(in rpm), `lyapunov`, `floquet`, `kv` (one Kv per mesh), `attractors`, `basins` (over the first mesh's "
          "deflection and its rate) and `regime-map` (x rpm, y a number of a mesh or a load: mesh<i>.te_amplitude, "
          "backlash, phase; load<i>.torque, power, harmonic_torque) take it, rpm being the speed of the first "
          "mesh's first body. All of them but `modes` run a drive file with [mesh_relief], [mesh_errors] or "
          "[mesh_fault] sections as the one-mesh train of its loaded contact.\n")
    print(drivetrain_schema_markdown())
    return 0


def _preset(args):
    from .. import presets

    text = presets.paper_file(args.name).read_text()
    if args.out:
        folder = os.path.dirname(os.path.abspath(args.out))
        if os.path.isdir(args.out):
            raise ValueError(f"--out {args.out}: is a folder; give a file name")
        if not os.path.isdir(folder):
            raise ValueError(f"--out {args.out}: folder {folder} does not exist")
        if not os.access(folder, os.W_OK):
            raise ValueError(f"--out {args.out}: folder {folder} is not writable")
        # An existing file may hold the user's edits: replaced only on request.
        if os.path.exists(args.out) and not args.force:
            raise ValueError(f"--out {args.out}: exists (perhaps your edited drive); give --force to replace it")
        _write_text(args.out, text)
        print(f"gearcore preset: wrote {args.out}")
    else:
        sys.stdout.write(text)
    return 0


def _verify(args):
    from ..regime_map.integrity import verify_store

    if not os.path.exists(args.store):
        raise ValueError(f"{args.store}: no such store")
    if not os.path.isdir(args.store):
        raise ValueError(f"{args.store}: is a file, not a regime-map store (a folder)")
    report = verify_store(args.store)
    print(report)
    return 0 if report.ok else 1
