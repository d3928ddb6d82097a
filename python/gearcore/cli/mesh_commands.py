# The loaded-tooth-contact commands: `gearcore ste FILE` (static transmission error, load share and
# mesh stiffness over the excitation period, with figures) and `gearcore harris FILE` (the Harris
# map: peak-to-peak static TE over load). Reliefs, errors and faults come from the drive file's
# [mesh_relief], [mesh_errors] and [mesh_fault] sections; outputs are staged (cli/common.py).
"""The ``ste`` and ``harris`` subcommands."""

import json
import os

from .common import _meta, _save_figure, _savez, _start, _write_text, finite, whole

__all__ = ["add_mesh_commands"]

# At most this many mesh positions per analysis: a hunting period of thousands of mesh cycles then
# gets fewer positions per cycle.
_MAX_POSITIONS = 200_000


def _options(drive, args):
    from ..io.drive_checks import contact_options
    from ..mesh.loaded_contact import excitation_cycles

    opts = contact_options(drive.data, drive.pair)
    mesh = drive.data["mesh"]
    opts.update(extended_contact=mesh["extended_contact"], lambda_pinion=mesh["lambda_pinion"],
                lambda_gear=mesh["lambda_gear"], hertz=args.hertz)
    e1, e2 = opts.get("pinion_errors"), opts.get("gear_errors")
    faults = opts.get("faults", ())
    cycles = excitation_cycles(drive.pair, (e1 is not None and not e1.is_uniform) or any(f.gear == "pinion" for f in faults),
                               (e2 is not None and not e2.is_uniform) or any(f.gear == "gear" for f in faults))
    if args.points is None:
        points = max(16, min(720, _MAX_POSITIONS // cycles))
    else:
        points = args.points
        if points < 8:
            raise ValueError(f"--points must be at least 8, got {points}")
        if points * cycles > 2_000_000:
            raise ValueError(f"--points: {points} x {cycles} mesh cycles exceed 2e6 positions")
    return opts, points, cycles


def _load(args, drive):
    if args.load is None:
        return drive.pair.nominal_load
    if not args.load > 0:
        raise ValueError(f"--load must be positive (N), got {args.load:g}")
    return args.load


def _ste(args):
    from ..mesh.condition import condition_indicators
    from ..mesh.loaded_contact import loaded_contact
    from ..plotting.loaded_contact import plot_loaded_contact

    drive, out = _start(args)
    load = _load(args, drive)
    opts, points, cycles = _options(drive, args)
    r = loaded_contact(drive.pair, load, points, **opts)
    z1 = drive.pair.pinion.teeth
    ind = (condition_indicators(r.te, z1, revolutions=max(1, cycles // z1)) if cycles % z1 == 0
           else {"rms": float((r.te ** 2).mean() ** 0.5), "kurtosis": float("nan"), "fm4": float("nan")})
    _save_figure(plot_loaded_contact(r, title=f"{drive.name}: static TE at {load / 1e3:.4g} kN"),
                 os.path.join(out, "ste.png"))
    mean, cos, sin = r.te_fourier(min(args.harmonics, r.te.size // 2 - 1))
    _savez(os.path.join(out, "ste.npz"), phase=r.phase, mesh_phase=r.mesh_phase, te=r.te,
           load_share=r.load_share, stiffness=r.stiffness, secant=r.secant, n_contact=r.n_contact,
           te_mean=mean, te_cos=cos, te_sin=sin, cycles=r.cycles, indicators=json.dumps(ind),
           **_meta(drive, load=load, points=points, hertz=args.hertz))
    shares = r.load_share
    head = "phase_rad,mesh_cycles,te_um,stiffness_N_per_m,secant_N_per_m,n_contact," + ",".join(
        f"share_slot{k}" for k in range(shares.shape[1]))
    rows = "".join(f"{p:.10g},{i / points:.10g},{t:.10g},{k:.10g},{s:.10g},{n},"
                   + ",".join(f"{v:.6g}" for v in sh) + "\n"
                   for i, (p, t, k, s, n, sh) in enumerate(zip(r.phase, r.te_um, r.stiffness, r.secant,
                                                                r.n_contact, shares)))
    _write_text(os.path.join(out, "ste.csv"), head + "\n" + rows)
    print(f"gearcore ste: {drive.name}: load {load:.4g} N over {r.cycles} mesh cycle(s): TE mean "
          f"{r.te.mean() * 1e6:.4g} um, peak-to-peak {r.peak_to_peak * 1e6:.4g} um; loaded contact ratio "
          f"{r.contact_ratio:.4f}; stiffness mean {r.stiffness.mean():.4g} N/m; RMS {ind['rms'] * 1e6:.4g} um, "
          f"kurtosis {ind['kurtosis']:.4g}, FM4 {ind['fm4']:.4g}; wrote {out}")
    return 0


def _harris(args):
    import numpy as np

    from ..mesh.harris import harris_map
    from ..plotting.loaded_contact import plot_harris_map

    drive, out = _start(args)
    nominal = drive.pair.nominal_load
    lo = args.min_load if args.min_load is not None else 0.1 * nominal
    hi = args.max_load if args.max_load is not None else 2.0 * nominal
    if not 0 < lo < hi:
        raise ValueError(f"--min-load and --max-load must satisfy 0 < min < max (N), got {lo:g} and {hi:g}")
    if not 2 <= args.loads <= 1000:
        raise ValueError(f"--loads must be from 2 to 1000, got {args.loads}")
    opts, points, _cycles = _options(drive, args)
    m = harris_map(drive.pair, np.linspace(lo, hi, args.loads), points, **opts)
    _save_figure(plot_harris_map(m, title=f"{drive.name}: Harris map"), os.path.join(out, "harris.png"))
    t = m.table()
    _savez(os.path.join(out, "harris.npz"), design_load=m.design_load, **t,
           **_meta(drive, points=points, hertz=args.hertz))
    _write_text(os.path.join(out, "harris.csv"), ",".join(t) + "\n" + "".join(
        ",".join(f"{t[k][i]:.10g}" for k in t) + "\n" for i in range(m.load.size)))
    print(f"gearcore harris: {drive.name}: {m.load.size} loads {lo:.4g}-{hi:.4g} N: least peak-to-peak TE "
          f"{m.peak_to_peak.min() * 1e6:.4g} um at the design load {m.design_load:.4g} N; wrote {out}")
    return 0


def add_mesh_commands(sub, config_help, wrap):
    """Register ``ste`` and ``harris`` on the subparsers ``sub``; ``wrap(name, func)`` makes the
    handler (one-line warnings)."""

    def common(p):
        p.add_argument("config", help=config_help)
        p.add_argument("--points", type=whole, default=None,
                       help=f"positions per mesh cycle (default: 720, fewer over a long excitation period: "
                            f"at most {_MAX_POSITIONS} in all)")
        p.add_argument("--hertz", default="constant", choices=("constant", "nonlinear"),
                       help="Hertz contact law: the constant line contact or Ma et al.'s load-dependent one")

    p = sub.add_parser("ste", help="static transmission error, load share and mesh stiffness of the loaded "
                       "teeth with the drive's reliefs, errors and faults: csv, npz and figure")
    common(p)
    p.add_argument("--load", type=finite, default=None, help="force along the line of action (N); default: rated")
    p.add_argument("--harmonics", type=whole, default=64, help="harmonics of the TE's Fourier series in ste.npz")
    p.add_argument("--out", default="out/ste", help="output folder")
    p.set_defaults(func=wrap("ste", _ste))

    p = sub.add_parser("harris", help="Harris map: peak-to-peak static TE over load with the drive's reliefs: "
                       "csv, npz and figure")
    common(p)
    p.add_argument("--min-load", type=finite, default=None, dest="min_load", help="least load (N); default 0.1 x rated")
    p.add_argument("--max-load", type=finite, default=None, dest="max_load", help="largest load (N); default 2 x rated")
    p.add_argument("--loads", type=whole, default=20, help="number of loads")
    p.add_argument("--out", default="out/harris", help="output folder")
    p.set_defaults(func=wrap("harris", _harris))
