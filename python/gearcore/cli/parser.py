# The argument parser of the ``gearcore`` command line: every subcommand, its options with help
# text and defaults, and the handler it runs (commands.py).
"""The ``gearcore`` argument parser."""

import argparse
import sys

from ..model.modal import DEFAULTS
from . import design
from .analyses import _attractors, _basins, _floquet, _lyapunov, _regime_map, one_line_warnings
from .common import finite, whole
from .mesh_commands import add_mesh_commands
from .commands import (_bifurcation, _continue, _demo, _keys, _kv, _paper, _preset, _simulate, _stiffness,
                       _verify)

__all__ = ["build_parser"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line ("gearcore CMD: error: ..."), exit 2."""

    def error(self, message):
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(2)


_METHOD_HELP = ("integrator: dop853 (explicit Dormand-Prince 8(5,3)), propagator (sweeps: transition "
                "matrices per contact branch, with dop853 where it refuses a model), adams or bdf (SUNDIALS CVODE)")
_CONFIG_HELP = "drive file (TOML, see `gearcore keys`) or a preset: paper, paper_k"
_AUTO = "(auto: chosen for the drive, long enough for its slowest mode to decay by 1e-6)"


def _auto_int(text):
    """An integer option that may also be "auto" (chosen for the drive); inf, nan and fractions
    refused as by :func:`whole`."""
    return "auto" if text == "auto" else whole(text)


_FORMAT_HELP = ("format of the loadable arrays: npz (gearcore.load reads it back), csv (one file per set of "
                "dimensions) or netcdf")


def _swept_parameter(p, start_help, stop_help):
    """The drive file and the parameter interval of a command that follows one parameter
    (bifurcation, continue)."""
    p.add_argument("config", help=_CONFIG_HELP)
    p.add_argument("--param", required=True, help="rpm, K (k2/k1), a GearSystem field or a model coefficient")
    p.add_argument("--from", type=finite, required=True, dest="start_value", help=start_help)
    p.add_argument("--to", type=finite, required=True, dest="stop_value", help=stop_help)
    p.add_argument("--rpm", type=finite, default=1500.0, help="pinion speed when another parameter is followed")


class _Given(argparse.Action):
    """Stores the option's value and that it was given (``<dest>_given``): a train's orbit shooting
    takes the propagator unless --method was given (cli/train_analyses.py)."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, self.dest + "_given", True)


def _method_out_and_run(p, out, func, method=None):
    """The arguments every computing command ends with (the integrator, the output folder, the
    format of its arrays) and its handler, whose warnings print as one line."""
    from ..integrate.options import DEFAULT_METHOD, METHODS
    from ..io.results import FORMATS

    shoots = p.prog.split()[-1] in ("continue", "attractors", "basins")
    p.add_argument("--method", default=method or DEFAULT_METHOD, choices=METHODS, action=_Given,
                   help=_METHOD_HELP + ("; on a train: propagator unless given" if shoots else ""))
    p.add_argument("--out", default=out, help="output folder")
    p.add_argument("--format", default="npz", choices=FORMATS, help=_FORMAT_HELP)
    p.set_defaults(func=one_line_warnings(p.prog.split()[-1], func))


def _threads_progress(p):
    p.add_argument("--threads", type=whole, default=None, help="OpenMP threads (default: all cores)")
    p.add_argument("--no-progress", action="store_true", dest="no_progress", help="no progress bar")


def _one_speed(p, what):
    p.add_argument("config", help=_CONFIG_HELP)
    p.add_argument("--rpm", type=finite, required=True, help=f"pinion speed (rpm) of the {what}")


def _analyses(sub):
    """The commands of cli/analyses.py: lyapunov, floquet, attractors, basins, regime-map."""
    p = sub.add_parser("lyapunov", help="Lyapunov exponents at one speed, with their convergence errors")
    _one_speed(p, "response")
    p.add_argument("--transient", type=_auto_int, default="auto", help=f"mesh periods discarded {_AUTO}")
    p.add_argument("--periods", type=whole, default=2000, help="mesh periods of the average")
    p.add_argument("--n", type=whole, default=None, help="number of exponents (default: all, 2*dof)")
    _method_out_and_run(p, "out/lyapunov", _lyapunov)

    p = sub.add_parser("floquet", help="Floquet multipliers of the periodic orbit at one speed")
    _one_speed(p, "orbit")
    p.add_argument("--n", type=whole, default=1, help="period of the orbit in mesh periods")
    p.add_argument("--transient", type=_auto_int, default="auto", help=f"mesh periods before the shooting {_AUTO}")
    _method_out_and_run(p, "out/floquet", _floquet)

    def census_args(p, transient=500):
        p.add_argument("--transient", type=whole, default=transient, help="mesh periods each start runs first")
        p.add_argument("--samples", type=whole, default=DEFAULTS["samples"], help="Poincare samples per start")
        p.add_argument("--lyapunov-periods", type=whole, default=DEFAULTS["lyapunov_periods"],
                       dest="lyapunov_periods", help="mesh periods of each attractor's largest exponent")
        p.add_argument("--threads", type=whole, default=None, help="OpenMP threads (default: all cores)")

    p = sub.add_parser("attractors", help="coexisting attractors at one speed from random starts")
    _one_speed(p, "census")
    p.add_argument("--starts", type=whole, default=64, help="number of random initial states")
    p.add_argument("--seed", type=whole, default=0, help="seed of the random starts")
    census_args(p)
    _method_out_and_run(p, "out/attractors", _attractors)

    p = sub.add_parser("basins", help="basins of attraction over a grid of initial (w3, w3') at one speed")
    _one_speed(p, "basins")
    p.add_argument("--w3", type=finite, nargs=3, default=(-2.0, 4.0, 41), metavar=("LO", "HI", "N"),
                   help="initial w3 grid (units of b); a train: the first mesh's deflection (units of its half "
                        "backlash)")
    p.add_argument("--dw3", type=finite, nargs=3, default=(-2.0, 2.0, 41), metavar=("LO", "HI", "N"),
                   help="initial w3' grid (units of b wn); a train: the first mesh's deflection rate (its half "
                        "backlash x wn)")
    census_args(p)
    _method_out_and_run(p, "out/basins", _basins)

    p = sub.add_parser("regime-map", help="map of the attractor's class over two parameters")
    p.add_argument("config", help=_CONFIG_HELP)
    p.add_argument("--x", nargs=4, required=True, metavar=("NAME", "FROM", "TO", "POINTS"),
                   help="first parameter (rpm, K, a GearSystem field or model coefficient; a train: rpm) and its grid")
    p.add_argument("--y", nargs=4, required=True, metavar=("NAME", "FROM", "TO", "POINTS"),
                   help="second parameter and its grid (a train: mesh<i>.te_amplitude|backlash|phase or "
                        "load<i>.torque|power|harmonic_torque, i from 1)")
    p.add_argument("--rpm", type=finite, default=1500.0, help="pinion speed when neither parameter is rpm")
    p.add_argument("--transient", type=whole, default=DEFAULTS["transient"], help="mesh periods discarded per point")
    p.add_argument("--samples", type=whole, default=DEFAULTS["samples"], help="Poincare samples per point")
    p.add_argument("--lyapunov-periods", type=whole, default=DEFAULTS["lyapunov_periods"], dest="lyapunov_periods",
                   help="mesh periods of each point's largest exponent")
    p.add_argument("--store", default=None, help="Zarr store to write the map into (resumable)")
    p.add_argument("--resume", action="store_true", help="continue the map in --store")
    _threads_progress(p)
    _method_out_and_run(p, "out/regime_map", _regime_map, method=DEFAULTS["sweep_method"])


def build_parser():
    from .._core import __version__
    from ..integrate.options import METHODS

    parser = _Parser(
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
    p.add_argument("--omega", type=finite, default=1.2, help="nondimensional mesh frequency")
    p.add_argument("--transient", type=whole, default=300, help="mesh periods discarded")
    p.add_argument("--periods", type=whole, default=200, help="mesh periods recorded")
    p.set_defaults(func=_demo)

    p = sub.add_parser("stiffness", help="mesh stiffness curve of a drive: table (csv, npz) and figure")
    p.add_argument("config", help=_CONFIG_HELP)
    p.add_argument("--load", type=finite, default=None, help="transmitted force (N); default: rated")
    p.add_argument("--points", type=whole, default=720, help="mesh positions per period")
    p.add_argument("--out", default="out/stiffness", help="output folder")
    p.add_argument("--format", default="npz", choices=("npz", "csv", "netcdf"), help=_FORMAT_HELP)
    p.set_defaults(func=one_line_warnings("stiffness", _stiffness))

    add_mesh_commands(sub, _CONFIG_HELP, one_line_warnings)

    p = sub.add_parser("simulate", help="response at one pinion speed: four-panel figure and arrays")
    p.add_argument("config", help=_CONFIG_HELP)
    p.add_argument("--rpm", type=finite, required=True, help="pinion speed (rpm)")
    p.add_argument("--transient", type=_auto_int, default="auto", help=f"mesh periods discarded {_AUTO}")
    p.add_argument("--periods", type=whole, default=DEFAULTS["periods"], help="mesh periods recorded")
    p.add_argument("--samples-per-period", type=_auto_int, default="auto", dest="samples_per_period",
                   help="samples per mesh period (auto: chosen for the drive, 48 per cycle of its fastest "
                        f"natural frequency, at least {DEFAULTS['samples_per_period']})")
    _method_out_and_run(p, "out/simulate", _simulate)

    p = sub.add_parser("bifurcation", help="sweep one parameter: diagram, Lyapunov exponent, Floquet "
                       "multiplier, regime table and arrays")
    _swept_parameter(p, "first value", "last value")
    p.add_argument("--points", type=whole, default=101, help="number of values")
    p.add_argument("--transient", type=_auto_int, default="auto", help=f"mesh periods discarded per point {_AUTO}")
    p.add_argument("--samples", type=whole, default=DEFAULTS["samples"], help="Poincare samples per point")
    p.add_argument("--lyapunov-periods", type=whole, default=DEFAULTS["lyapunov_periods"], dest="lyapunov_periods",
                   help="mesh periods of the largest exponent's average (8x and 32x longer where it is "
                        "inside its error bar)")
    p.add_argument("--start", default="fresh", choices=("fresh", "up", "down"),
                   help="fresh (parallel), up or down (continuation)")
    _threads_progress(p)
    _method_out_and_run(p, "out/bifurcation", _bifurcation, method=DEFAULTS["sweep_method"])

    p = sub.add_parser("continue", help="continue a periodic orbit in one parameter: branch figure with its "
                       "stable and unstable parts and special points, arrays, table of special points")
    _swept_parameter(p, "start value", "end of the interval")
    p.add_argument("--n", type=whole, default=1, help="period of the orbit in mesh periods")
    p.add_argument("--step", type=finite, default=None, help="first step (parameter units)")
    p.add_argument("--max-steps", type=whole, default=500, dest="max_steps", help="step limit")
    p.add_argument("--sweep-points", type=whole, default=0, dest="sweep_points",
                   help="overlay up and down sweeps with this many points (0: none)")
    p.add_argument("--transient", type=whole, default=1000, help="mesh periods discarded per sweep point")
    _threads_progress(p)
    _method_out_and_run(p, "out/continue", _continue)

    p = sub.add_parser("paper", help="reproduce the paper's sections 3-4 as a report (Markdown + HTML)")
    p.add_argument("--out", default="out/paper", help="output folder")
    p.add_argument("--drive", default="paper",
                   help="the drive: a preset ('paper', or 'paper_k', which favours the K sweep) or a 3-DOF drive file")
    p.add_argument("--k-rpm", type=finite, default=None, dest="k_rpm",
                   help="pinion speed of the K sweep (rpm); default: the preset's (paper 2752.4, paper_k 2745.5), "
                        "1150 for a drive file")
    p.add_argument("--quick", action="store_true", help="coarse grids: the whole pipeline in under a minute")
    p.add_argument("--threads", type=whole, default=None, help="OpenMP threads (None: all cores)")
    # The report's sweeps (6000-period transients) on the propagator: same classes as dop853,
    # several times faster (BENCHMARKS.md).
    p.add_argument("--method", default="propagator", choices=METHODS, help=_METHOD_HELP)
    p.add_argument("--no-progress", action="store_true", dest="no_progress", help="no progress bars")
    p.set_defaults(func=_paper)

    p = sub.add_parser("kv", help="dynamic factor Kv over pinion speed beside ISO 6336-1: figure, "
                       "Markdown table and arrays")
    p.add_argument("config", help=_CONFIG_HELP)
    p.add_argument("--from", type=finite, required=True, dest="start_value", help="first pinion speed (rpm)")
    p.add_argument("--to", type=finite, required=True, dest="stop_value", help="last pinion speed (rpm)")
    p.add_argument("--points", type=whole, default=61, help="number of speeds")
    p.add_argument("--transient", type=whole, default=300, help="mesh periods discarded per speed")
    p.add_argument("--periods", type=whole, default=50, help="mesh periods recorded per speed")
    p.add_argument("--samples-per-period", type=whole, default=64, dest="samples_per_period",
                   help="samples per mesh period")
    p.add_argument("--grade", type=whole, default=7, help="ISO 1328 accuracy grade assumed for ISO's Kv")
    p.add_argument("--no-progress", action="store_true", dest="no_progress", help="no progress bar")
    _method_out_and_run(p, "out/kv", _kv)

    _analyses(sub)

    p = sub.add_parser("keys", help="print every key a drive file and a drivetrain file may hold (Markdown tables) and the load law")
    p.set_defaults(func=_keys)

    p = sub.add_parser("preset", help="print (or write with --out) a preset's drive file, to edit")
    p.add_argument("name", nargs="?", default="paper",
                   help="the preset: paper (calibrated for the speed sweep) or paper_k (for the K sweep)")
    p.add_argument("--out", default=None, help="file to write")
    p.add_argument("--force", action="store_true", help="replace an existing file (it may hold your edits)")
    p.set_defaults(func=_preset)

    p = sub.add_parser("verify", help="check a regime-map store: every chunk against its checksum "
                       "(exit 0 intact, 1 damaged, 2 not a store)")
    p.add_argument("store", help="the store's folder (regime_map(..., store=STORE))")
    p.set_defaults(func=_verify)

    design.register(sub)  # report, modes, runup: the user's own drive (cli/design.py)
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
