# The design report of a user's own drive (`gearcore report FILE`): the drive and its derived data,
# mesh stiffness and static TE, modes and the Campbell diagram, Kv beside ISO 6336 over the drive's
# own speed range, the speed sweep's regimes, the continued branch, the attractors at the rated speed
# and responses, all in SI. Each section is a module report/design_*.py; this one runs them in order.
"""The design report of a drive file: ``gearcore report FILE`` or :func:`design_report`."""

import dataclasses
import json
import os
import time

from .._core import __version__
from .._internal.folders import staged_folder
from .._internal.validate import real
from . import design_contact, design_drive, design_kv, design_modes, design_regimes, design_responses
from .document import Report

__all__ = ["DesignSettings", "design_report"]


@dataclasses.dataclass(frozen=True)
class DesignSettings:
    """Resolution of a design report (``quick`` for tests, ``full`` for a design review).

    Examples
    --------
    >>> DesignSettings.quick().speed_points < DesignSettings.full().speed_points
    True
    """

    speed_points: int
    kv_points: int
    transient: int
    samples: int
    lyapunov_periods: int
    response_periods: int
    samples_per_period: int
    starts: int
    branch_seeds: int
    branch_steps: int
    orders: tuple = (1, 2, 3)
    # "The mesh as built" (design_contact.py, drives with contact sections): positions a mesh cycle of
    # the loaded contact, loads of the Harris map, pinion revolutions of the loaded train's response
    # (transient, recorded) and samples a mesh cycle; its Kv at contact_kv_points speeds (0: not run);
    # no dynamics where one excitation period is more pinion revolutions than contact_max_revolutions.
    contact_points: int = 16
    harris_loads: int = 6
    contact_transient: int = 1
    contact_revolutions: int = 1
    contact_samples: int = 8
    contact_kv_points: int = 0
    contact_kv_transient: int = 10
    contact_kv_revolutions: int = 2
    contact_max_revolutions: int = 2

    @classmethod
    def quick(cls):
        return cls(speed_points=12, kv_points=10, transient=150, samples=32, lyapunov_periods=100,
                   response_periods=32, samples_per_period=64, starts=4, branch_seeds=2, branch_steps=40)

    @classmethod
    def full(cls):
        return cls(speed_points=131, kv_points=66, transient=3000, samples=64, lyapunov_periods=500,
                   response_periods=200, samples_per_period=128, starts=24, branch_seeds=6, branch_steps=400,
                   contact_points=32, harris_loads=20, contact_transient=20, contact_revolutions=8,
                   contact_samples=16, contact_kv_points=8, contact_max_revolutions=24)


@dataclasses.dataclass
class DesignRun:
    """What the design report's sections share."""

    out: str
    drive: object
    source: str
    rated_rpm: float
    rpm_lo: float
    rpm_hi: float
    range_reason: str
    st: DesignSettings
    quick: bool
    threads: object
    rep: Report
    summary: dict
    timings: dict = dataclasses.field(default_factory=dict)
    results: dict = dataclasses.field(default_factory=dict)

    @property
    def system(self):
        return self.drive.system

    def timed(self, step, fn, *args):
        t0 = time.perf_counter()
        value = fn(*args)
        self.timings[step] = time.perf_counter() - t0
        return value


def rated_speed(drive):
    """The drive's rated pinion speed (rpm) from its [motor] section, and where it came from.

    Returns
    -------
    rpm : float
    source : str

    Examples
    --------
    >>> import gearcore
    >>> rated_speed(gearcore.load_drive("tests/data/metro.toml"))[0]  # doctest: +SKIP
    3000.0
    """
    motor = drive.data.get("motor") or {}
    return float(motor.get("rated_speed_rpm") or 1500.0), "[motor] rated_speed_rpm"


def design_report(drive, out, *, quick=False, rpm_from=None, rpm_to=None, threads=None, settings=None):
    """Compute the design report of ``drive`` and write it to ``out``.

    Parameters
    ----------
    drive : str, path or Drive
        A drive file (TOML) or a :func:`gearcore.load_drive` result.
    out : str
        Folder for ``report.md``, ``report.html`` (self-contained), ``summary.json``, the figures
        ``fig_*.png`` and the arrays ``data/*.npz``.
    quick : bool
        Coarse grids (tests, a first look; well under a minute for a 3-DOF drive).
    rpm_from, rpm_to : float, optional
        Speed range (rpm); default 0.2 and 1.5 times the rated speed of the file's [motor] section.
    threads : int, optional
        Threads of the sweeps and the attractor census.
    settings : DesignSettings, optional
        Overrides the resolution that ``quick`` picks.

    Returns
    -------
    dict
        The summary written to ``out/summary.json``: the drive's data, modes and crossings, Kv,
        regime intervals, branch points, attractors, timings (s), the figure files.

    Examples
    --------
    >>> import tempfile
    >>> s = design_report("tests/data/industrial.toml", tempfile.mkdtemp(), quick=True)  # doctest: +SKIP
    """
    import matplotlib

    from ..io.drive_file import Drive, load_drive

    if isinstance(drive, Drive):
        d, source = drive, f"the drive {drive.name!r}"
    elif isinstance(drive, (str, os.PathLike)):
        d, source = load_drive(drive), os.fspath(drive)
    else:
        raise ValueError(f"drive must be a drive file's path or a Drive, got {type(drive).__name__}")
    rated, where = rated_speed(d)
    lo = 0.2 * rated if rpm_from is None else real("rpm_from", rpm_from, positive=True)
    hi = 1.5 * rated if rpm_to is None else real("rpm_to", rpm_to, positive=True)
    if not hi > lo:
        raise ValueError(f"rpm_to ({hi:g}) must be above rpm_from ({lo:g})")
    reason = (f"0.2x to 1.5x the rated speed from {where}" if rpm_from is None and rpm_to is None
              else "given by the caller")
    st = settings or (DesignSettings.quick() if quick else DesignSettings.full())
    matplotlib.use("Agg")
    # Written into a temporary folder moved into ``out`` at the end (as the paper's report): an
    # error or Ctrl-C leaves no half-written report.
    with staged_folder(out, what="report folder") as work:
        os.makedirs(os.path.join(work, "data"))
        run = DesignRun(out=work, drive=d, source=source, rated_rpm=rated, rpm_lo=lo, rpm_hi=hi, range_reason=reason,
                        st=st, quick=bool(quick), threads=threads, rep=Report(work, f"Design report: {d.name}"),
                        summary={"version": __version__, "quick": bool(quick), "drive_file": source,
                                 "settings": dataclasses.asdict(st), "rpm_range": [lo, hi], "rated_rpm": rated})
        design_drive.intro(run)
        run.timed("drive and mesh stiffness", design_drive.section, run)
        run.timed("modes and Campbell diagram", design_modes.section, run)
        run.timed("dynamic factor", design_kv.section, run)
        if d.has_contact_sections:
            run.timed("the mesh as built", design_contact.section, run)
        run.timed("speed sweep", design_regimes.sweep_section, run)
        run.timed("continued branch", design_regimes.branch_section, run)
        run.timed("attractors at the rated speed", design_regimes.attractors_section, run)
        run.timed("responses", design_responses.section, run)
        design_drive.summary(run)
        run.rep.h(2, "Timings")
        run.rep.table(["step", "seconds"], [(k, f"{v:.1f}") for k, v in run.timings.items()])
        run.summary["timings"] = run.timings
        run.summary["figures"] = [b[1] for b in run.rep.blocks if b[0] == "fig"]
        with open(os.path.join(work, "report.md"), "w") as f:
            f.write(run.rep.markdown())
        with open(os.path.join(work, "report.html"), "w") as f:
            f.write(run.rep.html())
        with open(os.path.join(work, "summary.json"), "w") as f:
            json.dump(run.summary, f, indent=1, default=float)
        return run.summary
