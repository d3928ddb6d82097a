# The CLI on drivetrain files (TOML with [[body]] tables, gearcore.load_drivetrain): the file kind is
# told by its [[body]] arrays; `modes` (with the Campbell diagram), `simulate`, `bifurcation`,
# `lyapunov` and `floquet` run on the train, every other command refuses it in one line, as do the
# options only the one-pair model has.
"""Handlers of ``gearcore modes|simulate|bifurcation|lyapunov|floquet`` for a drivetrain file."""

import json
import os
import time

from .common import _matplotlib, _out, _save_figure, _savez, _write_text, output_file

__all__ = ["bifurcation", "floquet", "lyapunov", "modes", "simulate"]


def _meta(train, **settings):
    from .._core import __version__

    return {"config": json.dumps(train.to_dict(), default=float), "version": __version__,
            "settings": json.dumps(settings, default=float)}


def write_result(result, out, name, fmt):
    """The loadable arrays of ``result`` (as cli/analyses.py writes them: gearcore.load reads the npz)."""
    from ..io.results import write_arrays

    return write_arrays(result, out, name + "_result" if fmt == "npz" else name, fmt, output=output_file)


def _transient(args, model):
    from ..model.modal import settle_transient

    return settle_transient(model) if args.transient == "auto" else args.transient


def modes(args, train):
    """``gearcore modes FILE``: the train's modes (dominant body and element) and its Campbell diagram."""
    import numpy as np

    from ..analysis.modes import campbell

    _matplotlib()
    if args.start_value is None or args.stop_value is None:
        raise ValueError("--from and --to: a drivetrain file has no rated speed; give the speed range "
                         f"(rpm of {train._meshes[0].a if train._meshes else 'the first mesh body'})")
    lo, hi = args.start_value, args.stop_value
    if not (lo > 0 and hi > lo):
        raise ValueError(f"--from {lo:g} and --to {hi:g}: need 0 < --from < --to")
    c = campbell(train, np.linspace(lo, hi, 64), orders=args.orders)
    out = _out(args.out)
    _save_figure(c.plot(), os.path.join(out, "campbell.png"))
    m = c.modes
    _savez(os.path.join(out, "modes.npz"), frequencies=m.frequencies, shapes=m.shapes, dofs=np.array(m.dofs),
           meshes=np.array(c.meshes), orders=c.orders, slopes_hz_per_rpm=c.slopes, crossing_rpm=c.crossings,
           **_meta(train, rpm=[lo, hi]))
    text = (f"# Modes: {train.name}\n\n| mode | frequency (Hz) | body (kinetic energy) | element (strain energy) |\n"
            "|---|---|---|---|\n")
    for k, f in enumerate(m.frequencies):
        body, elem = m.dominant(k)
        kin = m.kinetic[body][k]
        strain = f"{elem} ({m.strain[elem][k]:.2f})" if elem and f > 0 else "rigid-body mode"
        text += f"| {k + 1} | {f:.2f} | {body} ({kin:.2f}) | {strain} |\n"
    text += "\n| mesh | order | elastic mode | speed (rpm) | frequency (Hz) |\n|---|---|---|---|---|\n"
    text += "".join(f"| {me} | {o} | {j} | {r:.1f} | {fr:.2f} |\n" for me, o, j, r, fr in c.table())
    _write_text(os.path.join(out, "modes.md"), text)
    print(f"gearcore modes: {train.name}: " + ", ".join(f"{x:.4g}" for x in c.frequencies) + " Hz; "
          f"{len(c.meshes)} mesh(es), {len(c.table())} crossings in {lo:g}-{hi:g} rpm; wrote {out}")
    return 0


def simulate(args, train):
    """``gearcore simulate FILE --rpm R``: the train's response, its first mesh in SI units too."""
    import numpy as np

    from ..integrate import simulate as run
    from ..integrate.errors import DIVERGED_FLAG, solver_error
    from ..model.modal import samples_per_period_for
    from ..plotting.response import plot_response

    _matplotlib()
    out = _out(args.out)
    model = train.model(args.rpm)
    transient = _transient(args, model)
    spp = samples_per_period_for(model) if args.samples_per_period == "auto" else args.samples_per_period
    t0 = time.perf_counter()
    r = run(train, rpm=args.rpm, transient=transient, periods=args.periods, samples_per_period=spp,
            method=args.method)
    elapsed = time.perf_counter() - t0
    if r.status == DIVERGED_FLAG:
        raise solver_error(f"diverged: {r.message}", DIVERGED_FLAG)
    _save_figure(plot_response(r, title=f"{train.name}: {args.rpm:g} rpm, first mesh"),
                 os.path.join(out, "response.png"))
    _savez(os.path.join(out, "response.npz"), t=r.t, y=r.y, force=r.force, contact=r.contact,
           poincare=r.poincare, y_final=r.y_final, status=r.status, labels=np.array(model.state_labels),
           model=json.dumps(model.to_dict(), default=float), **_meta(train, rpm=args.rpm, **r.settings))
    # SI: tau = wn t, lengths in the first mesh's half backlash, forces in b k_mean (train.scales).
    sc = train.scales(args.rpm)
    _savez(os.path.join(out, "response_si.npz"), t_s=r.t * sc["time"],
           mesh_deflection_um=r.y[:, 0:2 * model.n_meshes:2] * sc["length"] * 1e6,
           first_mesh_force_N=r.force * sc["force"], meshes=np.array(model.labels[:model.n_meshes]))
    write_result(r, out, "response", args.format)
    sep = "with tooth separation" if (r.contact != 1).any() else "no tooth separation"
    print(f"gearcore simulate: {train.name}: {args.rpm:g} rpm, {model.n_meshes} mesh(es), Omega = {model.Omega:.4f}: "
          f"{sep} on the first mesh, {r.stats['impacts']} contact changes, {elapsed:.2f} s (transient {transient}, "
          f"{spp} samples per period); {r.message} Wrote {out}")
    return 0 if r.success else 1


def bifurcation(args, train):
    """``gearcore bifurcation FILE --param rpm``: a speed sweep of the train."""
    import numpy as np

    from ..analysis.bifurcation import bifurcation as sweep
    from ..analysis.classify import classes_of
    from ..plotting.response import plot_bifurcation, plot_floquet_max, plot_lyapunov

    if args.param != "rpm":
        raise ValueError(f"--param {args.param}: a drivetrain file is swept in rpm only (the speed of "
                         f"{train._meshes[0].a if train._meshes else 'its first mesh body'})")
    if args.points < 2:
        raise ValueError(f"--points must be at least 2, got {args.points}")
    _matplotlib()
    out = _out(args.out)
    values = np.linspace(args.start_value, args.stop_value, args.points)
    t0 = time.perf_counter()
    r = sweep(train, "rpm", values, progress=not args.no_progress, transient=args.transient, samples=args.samples,
              threads=args.threads, start=args.start, lyapunov=True, lyapunov_periods=args.lyapunov_periods,
              floquet=True, method=args.method)
    seconds = time.perf_counter() - t0
    for plot, name in ((plot_bifurcation, "bifurcation.png"), (plot_lyapunov, "lyapunov.png"),
                       (plot_floquet_max, "floquet_max.png")):
        fig = plot(r)
        fig.axes[0].set_xlabel(f"speed of {train._meshes[0].a} (rpm)")
        _save_figure(fig, os.path.join(out, name))
    classes = classes_of(r)
    _savez(os.path.join(out, "bifurcation.npz"), values=r.values, poincare=r.poincare, period=r.period,
           status=r.status.astype(str), lyapunov=r.lyapunov, floquet_max=r.floquet_max, classes=classes.astype(str),
           **_meta(train, param="rpm", sweep=r.settings))
    write_result(r, out, "bifurcation", args.format)
    rows, start = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or classes[i] != classes[start]:
            rows.append(f"| {values[start]:.6g} - {values[i - 1]:.6g} | {classes[start]} | {i - start} |")
            start = i
    _write_text(os.path.join(out, "regimes.md"), "| rpm interval | class | points |\n|---|---|---|\n"
                + "\n".join(rows) + "\n")
    print(f"gearcore bifurcation: {train.name}: {len(values)} points in {seconds:.1f} s (transient "
          f"{r.settings['transient']}), {len(rows)} regime intervals, {int((r.status != 'ok').sum())} failed or "
          f"diverged; {r.floquet_summary()}; wrote {out}")
    return 0


def lyapunov(args, train):
    """``gearcore lyapunov FILE --rpm R``: the train's Lyapunov spectrum."""
    from ..analysis.lyapunov import lyapunov as spectrum
    from ..plotting.results import plot_lyapunov_convergence

    _matplotlib()
    out = _out(args.out)
    model = train.model(args.rpm)
    transient = _transient(args, model)
    t0 = time.perf_counter()
    r = spectrum(train, rpm=args.rpm, transient=transient, periods=args.periods, n=args.n, method=args.method)
    _save_figure(plot_lyapunov_convergence(r), os.path.join(out, "lyapunov.png"))
    write_result(r, out, "lyapunov", args.format)
    wn = train.scales(args.rpm)["frequency"]
    text = ", ".join(f"{lam:+.4g} +- {err:.2g}" for lam, err in zip(r.exponents, r.error))
    print(f"gearcore lyapunov: {train.name}: {args.rpm:g} rpm: exponents {text} per unit tau (largest "
          f"{r.largest * wn:+.4g} 1/s), {time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0


def floquet(args, train):
    """``gearcore floquet FILE --rpm R``: the train's periodic orbit and its multipliers."""
    from ..analysis.floquet import floquet as shoot
    from ..plotting.response import plot_multipliers

    _matplotlib()
    out = _out(args.out)
    model = train.model(args.rpm)
    transient = _transient(args, model)
    t0 = time.perf_counter()
    r = shoot(train, rpm=args.rpm, n=args.n, transient=transient, method=args.method)
    _save_figure(plot_multipliers(r), os.path.join(out, "multipliers.png"))
    write_result(r, out, "floquet", args.format)
    print(f"gearcore floquet: {train.name}: {args.rpm:g} rpm, period-{args.n} orbit (common periods): converged "
          f"{r.converged}, largest |multiplier| {r.max_modulus:.6f} ({r.bifurcation}), "
          f"{time.perf_counter() - t0:.1f} s; wrote {out}")
    return 0 if r.converged else 1
