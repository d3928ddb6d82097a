# What the commands share: the headless figure backend, the drive named on the command line (a
# preset or a file), the output folder checked before any work, the metadata stored with arrays,
# and the staged outputs: every file a command writes goes to a temporary name in its folder and is
# renamed only when the command has finished (main() commits or discards them), so that a failed or
# interrupted run leaves the folder as it was, never a half-written or half-replaced set of files.
"""Shared helpers of the ``gearcore`` commands."""

import argparse
import contextlib
import json
import math
import os
import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["TRAIN_COMMANDS", "check_output_folder", "finite", "refuse_train", "train_of", "whole"]

# The commands that take a drivetrain file (cli/train_commands.py, cli/train_analyses.py, runup in cli/design.py).
TRAIN_COMMANDS = ("modes", "simulate", "bifurcation", "lyapunov", "floquet", "kv", "continue", "attractors", "basins",
                  "regime-map", "runup")

_STAGED = []  # (temporary, final) paths of the running command's outputs


@contextlib.contextmanager
def output_file(path):
    """A temporary path beside ``path`` (same extension, so numpy and matplotlib keep the format),
    renamed to ``path`` by :func:`commit_outputs` once the command has succeeded."""
    folder, name = os.path.split(os.fspath(path))
    root, ext = os.path.splitext(name)
    # The output folder is made with the first file, once the work is done: a run killed while it
    # computes (even by SIGKILL) leaves no empty folder.
    try:
        os.makedirs(folder or ".", exist_ok=True)
    except OSError as e:
        raise ValueError(f"--out {folder}: cannot create it: {e.strerror}") from None
    tmp = os.path.join(folder, f".{root}.partial-{os.getpid()}{ext}")
    _STAGED.append((tmp, os.fspath(path)))
    yield tmp


def commit_outputs():
    """Rename the staged outputs to their names; every target is checked first, so a target that
    is a folder refuses the whole set (ValueError naming it) and nothing is replaced."""
    for _tmp, final in _STAGED:
        if os.path.isdir(final):
            raise ValueError(f"--out {os.path.dirname(final) or '.'}: {os.path.basename(final)} is a folder; "
                             "cannot write the file of that name")
    done = []
    while _STAGED:
        tmp, final = _STAGED.pop(0)
        os.replace(tmp, final)
        done.append(final)
    return done


def discard_outputs():
    """Remove the staged outputs not committed (a failed or interrupted command)."""
    while _STAGED:
        tmp, _final = _STAGED.pop()
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def _savez(path, **arrays):
    import numpy as np

    with output_file(path) as tmp:
        np.savez(tmp, **arrays)


def _write_text(path, text):
    with output_file(path) as tmp:
        with open(tmp, "w") as f:
            f.write(text)


def _matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _drive_name(config, option=""):
    """``config`` unchanged if it is a preset's name or an existing path; ValueError otherwise."""
    from .. import presets

    if config not in presets.NAMES and not os.path.exists(config):
        raise ValueError(f"{option}{config}: no such drive file (or use "
                         f"{' or '.join(map(repr, presets.NAMES))} for a preset)")
    return config


def _load(config):
    """A drive from a TOML path, or a preset's name ('paper', 'paper_k')."""
    from .. import presets
    from ..io.drive_file import load_drive

    if _drive_name(config) in presets.NAMES:
        return presets.paper_drive(preset=config)
    return load_drive(config)


def _is_train_file(config):
    """Whether ``config`` is a path to a TOML file with ``[[body]]`` tables (a drivetrain file)."""
    from ..io.drivetrain_file import is_drivetrain_file

    if not isinstance(config, str) or not os.path.isfile(config):
        return False
    try:
        with open(config, "rb") as f:
            return is_drivetrain_file(tomllib.load(f))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False  # the one-pair loader says what is wrong with it


def train_of(config, contact=True):
    """The :class:`gearcore.Drivetrain` of ``config`` if it is a drivetrain file, or (``contact``) a
    one-pair drive file with [mesh_relief], [mesh_errors] or [mesh_fault] sections, whose mesh then
    takes its stiffness and transmission error from the loaded contact (``Drive.dynamics``); else
    None. A bad entry is one ValueError naming the file, the table, its number and the key."""
    if not _is_train_file(config):
        if not contact:
            return None
        drive = _load(config)
        return drive.dynamics() if drive.has_contact_sections else None
    from ..io.drivetrain_file import load_drivetrain

    try:
        return load_drivetrain(config)
    except ValueError as e:
        raise ValueError(f"{config}: {e}") from None


def refuse_train(config, command):
    """ValueError (one line) if ``config`` is a drivetrain file: ``command`` takes a one-pair drive."""
    if _is_train_file(config):
        raise ValueError(f"{config}: a drivetrain file ([[body]] tables); `gearcore {command}` takes a one-pair "
                         f"drive file; drivetrain files go to {', '.join(TRAIN_COMMANDS)}")


def _meta(drive, **settings):
    from .._core import __version__

    return {"config": json.dumps(drive.data, default=float), "version": __version__,
            "settings": json.dumps(settings, default=float)}


def _start(args):
    """The common start of a command that draws: the Agg backend, the drive and the output folder."""
    _matplotlib()
    refuse_train(args.config, args.command)
    drive = _load(args.config)
    if drive.has_contact_sections and args.command not in TRAIN_COMMANDS + ("ste", "harris", "stiffness"):
        # Said, not hidden: these commands run the pair's model, whose TE is the sinusoid.
        print(f"gearcore {args.command}: warning: {args.config}: the contact sections ([mesh_relief], "
              f"[mesh_errors], [mesh_fault]) enter {', '.join(TRAIN_COMMANDS[1:])} and ste, harris, report; "
              f"`{args.command}` runs the pair's model with the sinusoidal TE", file=sys.stderr)
    return drive, _out(args.out)


def _save_figure(fig, path):
    """Write ``fig`` to ``path`` (PNG, 130 dpi) and close it."""
    import matplotlib.pyplot as plt

    try:
        with output_file(path) as tmp:
            fig.savefig(tmp, dpi=130)
    finally:
        plt.close(fig)


def check_output_folder(path):
    """Raise ValueError (one line) unless ``path`` is, or can be made, a writable folder; creates
    nothing (the folder is made only when the results are written)."""
    if not isinstance(path, str) or not path.strip():
        raise ValueError(f"--out {path!r}: give a folder name")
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
    """``path`` once checked; the folder itself is made when the first result is written."""
    check_output_folder(path)
    return path


# Option types: numbers as the command line gives them, inf, nan and fractions refused here (their
# range is the library's to check, naming the option).
def whole(text):
    """An integer option: digits or an integral number such as 1e6; inf, nan and fractions refused
    here, the range by the library (naming the option)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if not math.isfinite(v) or v != int(v):
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}")
    try:
        return int(text)
    except ValueError:
        return int(v)


def finite(text):
    """A real option: inf and nan refused (their range is the library's to check)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return v


def continuation_arrays(r):
    """The arrays of continuation.npz (the pair's and a train's handlers write the same set)."""
    import numpy as np

    sp = r.special
    return dict(values=r.values, states=r.states, stable=r.stable, multipliers=r.multipliers, w3_min=r.w3_min,
                w3_max=r.w3_max, arclength=r.arclength, special_kind=np.array([s.kind for s in sp], dtype=str),
                special_value=np.array([s.value for s in sp], dtype=float),
                special_index=np.array([s.index for s in sp], dtype=int),
                special_detail=np.array([s.detail for s in sp], dtype=str), reason=r.reason)
