# The user's-own-drive commands of the ``gearcore`` command line: `report` (the design report),
# `modes` (natural frequencies, Campbell diagram) and `runup` (a speed ramp); their options and handlers.
"""The ``gearcore report``, ``gearcore modes`` and ``gearcore runup`` subcommands."""

import os
import time

from .common import finite, whole
from .common import (_drive_name, _is_train_file, _load, _matplotlib, _meta, _out, _save_figure, _savez, _write_text,
                     check_output_folder, refuse_train, train_of)

__all__ = ["register"]


def register(sub):
    """Add the three subcommands to the parser's subparsers ``sub``."""
    p = sub.add_parser("report", help="design report of your own drive (Markdown + HTML, SI): modes, Campbell, "
                       "Kv beside ISO 6336, regimes over speed, branch, attractors, responses")
    p.add_argument("config", help="drive file (TOML) or preset")
    p.add_argument("--out", default="out/report", help="output folder")
    p.add_argument("--from", type=finite, default=None, dest="start_value",
                   help="lowest pinion speed (rpm); default 0.2x the rated speed ([motor] rated_speed_rpm)")
    p.add_argument("--to", type=finite, default=None, dest="stop_value",
                   help="highest pinion speed (rpm); default 1.5x the rated speed")
    p.add_argument("--quick", action="store_true", help="coarse grids (tests, a first look)")
    p.add_argument("--threads", type=whole, default=None, help="OpenMP threads (None: all cores)")
    p.set_defaults(func=_report)

    p = sub.add_parser("modes", help="natural frequencies, mode shapes and the Campbell diagram: tables and figures")
    p.add_argument("config", help="drive file (TOML) or preset")
    p.add_argument("--from", type=finite, default=None, dest="start_value",
                   help="lowest pinion speed of the Campbell diagram (rpm); default 0.2x the rated speed")
    p.add_argument("--to", type=finite, default=None, dest="stop_value",
                   help="highest pinion speed (rpm); default 1.5x the rated speed")
    p.add_argument("--orders", type=whole, nargs="+", default=[1, 2, 3], help="mesh orders")
    p.add_argument("--out", default="out/modes", help="output folder")
    p.set_defaults(func=_modes)

    p = sub.add_parser("runup", help="run-up or coast-down over a linear speed ramp: TE and force over time, "
                       "waterfall with the Campbell lines")
    p.add_argument("config", help="drive file (TOML) or preset")
    p.add_argument("--from", type=finite, required=True, dest="start_value", help="pinion speed at the start (rpm)")
    p.add_argument("--to", type=finite, required=True, dest="stop_value", help="pinion speed at the end (rpm)")
    p.add_argument("--duration", type=finite, required=True, help="length of the ramp (s)")
    p.add_argument("--samples-per-period", type=whole, default=16, dest="samples_per_period",
                   help="samples per mesh period (of the first mesh on a train)")
    p.add_argument("--block", type=whole, default=32, help="mesh periods per spectrum of the waterfall")
    p.add_argument("--load-step", type=finite, nargs=2, action="append", default=[], dest="load_steps",
                   metavar=("TIME", "FACTOR"), help="from TIME (s) on, the torques times FACTOR (repeatable)")
    p.add_argument("--out", default="out/runup", help="output folder")
    p.set_defaults(func=_runup)


def _speeds(args, drive):
    from ..report.design import rated_speed

    rated = rated_speed(drive)[0]
    lo = 0.2 * rated if args.start_value is None else args.start_value
    hi = 1.5 * rated if args.stop_value is None else args.stop_value
    if not (lo > 0 and hi > lo):
        raise ValueError(f"--from {lo:g} and --to {hi:g}: need 0 < --from < --to")
    return lo, hi


def _report(args):
    from ..report.design import design_report

    start = time.perf_counter()
    config = _drive_name(args.config)
    refuse_train(config, "report")
    check_output_folder(args.out)
    # A file is passed by path (the report names it); a preset as its Drive.
    s = design_report(config if os.path.exists(config) else _load(config), args.out, quick=args.quick, rpm_from=args.start_value,
                      rpm_to=args.stop_value, threads=args.threads)
    f = ", ".join(f"{x:.4g}" for x in s["modes"]["frequencies"])
    kv = s["dynamic_factor"]
    peak = f"Kv peak {kv['peak_kv']:.3g} at {kv['peak_rpm']:.0f} rpm" if "peak_kv" in kv else "no Kv"
    c = s.get("contact")
    if c:  # the drive file's contact sections: the mesh as built
        peak += (f"; mesh as built: static TE p-p {c['te_peak_to_peak'] * 1e6:.4g} um, loaded contact ratio "
                 f"{c['contact_ratio']:.4f}")
    print(f"gearcore report: {s['drive']['name']}: modes {f} Hz; {peak}; {len(s['regimes']['intervals'])} regime "
          f"intervals; {len(s['figures'])} figures; {time.perf_counter() - start:.0f} s; report: "
          f"{os.path.join(args.out, 'report.html')}")
    return 0


def _modes(args):
    import numpy as np

    from ..analysis.modes import campbell

    train = train_of(args.config, contact=False)
    if train is not None:
        from . import train_commands

        return train_commands.modes(args, train)
    _matplotlib()
    drive = _load(_drive_name(args.config))
    lo, hi = _speeds(args, drive)
    c = campbell(drive, np.linspace(lo, hi, 64), orders=args.orders)
    out = _out(args.out)
    _save_figure(c.modes.plot(), os.path.join(out, "modes.png"))
    _save_figure(c.plot(), os.path.join(out, "campbell.png"))
    _savez(os.path.join(out, "modes.npz"), frequencies=c.frequencies, shapes=c.modes.shapes,
           energy=c.modes.energy, orders=c.orders, crossing_rpm=c.crossings, **_meta(drive, rpm=[lo, hi]))
    text = f"# Modes: {drive.name}\n\n| mode | frequency (Hz) | moves | strain-energy share |\n|---|---|---|---|\n"
    text += "".join(f"| {i} | {fr:.2f} | {what} | {share:.2f} |\n" for i, fr, what, share in c.modes.table())
    text += "\n| mesh order | mode | speed (rpm) | frequency (Hz) |\n|---|---|---|---|\n"
    text += "".join(f"| {o} | {j} | {r:.1f} | {fr:.2f} |\n" for o, j, r, fr in c.table())
    _write_text(os.path.join(out, "modes.md"), text)
    print(f"gearcore modes: {drive.name}: " + ", ".join(f"{x:.4g}" for x in c.frequencies) + f" Hz; "
          f"{len(c.table())} crossings in {lo:.0f}-{hi:.0f} rpm; wrote {out}")
    return 0


def _runup(args):
    from ..analysis.runup import runup

    _matplotlib()
    # A drivetrain file, or a drive file with contact sections (its loaded-contact train), runs the
    # train period by period of its common period (analysis/train_runup.py); every option applies.
    train = train_of(args.config)
    pair = None if train is not None and _is_train_file(args.config) else _load(_drive_name(args.config))
    drive = train if train is not None else pair
    check_output_folder(args.out)
    start = time.perf_counter()
    r = runup(drive, args.start_value, args.stop_value, args.duration, load_steps=[tuple(s) for s in args.load_steps],
              samples_per_period=args.samples_per_period)
    elapsed = time.perf_counter() - start
    out = _out(args.out)
    block = max(2, min(args.block, len(r.period_rpm) // 2))
    _save_figure(r.plot(block=block), os.path.join(out, "runup.png"))
    rpm, orders, amp = r.waterfall(block)
    if train is None:
        extra, meta, periods = {}, _meta(drive, **r.settings), f"{len(r.period_rpm)} mesh periods"
    else:
        import numpy as np

        from .train_commands import _meta as train_meta

        extra = dict(deflections=r.deflections, meshes=np.array(r.meshes), mesh_periods=r.mesh_periods)
        meta = train_meta(train, **r.settings)
        H = r.mesh_periods
        periods = (f"{len(r.period_rpm)} mesh periods" if H == 1 else
                   f"{len(r.period_rpm) // H} periods of the train ({H} mesh periods each)")
        periods += f", {len(r.meshes)} mesh(es)"
    _savez(os.path.join(out, "runup.npz"), t=r.t, rpm=r.rpm, te=r.te, force=r.force, contact=r.contact,
           period_start=r.period_start, period_rpm=r.period_rpm, waterfall_rpm=rpm, waterfall_orders=orders,
           waterfall_amplitude=amp, **extra, **meta)
    state = "" if r.success else f" ({r.message})"
    name = (pair if pair is not None else train).name
    print(f"gearcore runup: {name}: {r.period_rpm[0]:.0f} -> {r.period_rpm[-1]:.0f} rpm over {args.duration:g} s, "
          f"{periods}, TE {r.te.min() * 1e6:.2f} to {r.te.max() * 1e6:.2f} um, force max "
          f"{r.force.max() * 1e-3:.3f} kN{state}; {elapsed:.1f} s; wrote {out}")
    return 0 if r.success else 1
