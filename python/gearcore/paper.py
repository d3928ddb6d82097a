# The main job: reproduce sections 3-4 of the paper (PAPER_TITLE: mesh stiffness, bifurcation,
# Lyapunov and Floquet analyses over pinion speed and support stiffness ratio, wheel/rail adhesion) and write a
# report (Markdown and a self-contained HTML page) with its figures, arrays and regime tables.
"""Reproduction of the paper's analysis: ``gearcore paper --out DIR`` or :func:`reproduce`."""

import base64
import dataclasses
import html
import json
import os
import time

import numpy as np

from . import __version__, presets
from .analysis import floquet
from .progress import progress_callback
from .sweep import bifurcation
from .simulate import simulate
from .system import Adhesion
from . import paper_census, paper_continuation as branches, paper_period2, paper_responses
from .classify import (CHAOS_THRESHOLD, class_of, classes_of, floquet_classes,  # noqa: F401
                       per_class, period_class, regime_table)

__all__ = ["CHAOS_THRESHOLD", "PAPER_SPEED", "PAPER_K", "PAPER_FLOQUET_SPEED", "PAPER_FLOQUET_K",
           "Settings", "class_of", "classes_of", "regime_table", "reproduce"]

PAPER_TITLE = ("Chaos and Stability of Spur Gear Transmission System for Locomotive Based on Energy "
               "Method and Floquet Theory")

# What the paper states (section 4.1), as (from, to, class) over the pinion speed in rpm.
PAPER_SPEED = [
    (500, 1070, "P1"), (1080, 1160, "P2"), (1170, 1240, "P4"), (1250, 1270, "chaos"),
    (1280, 1430, "P1"), (1440, 1830, "chaos"), (1840, 1990, "P1"), (2000, 2110, "P2"),
    (2120, 2220, "chaos"), (2230, 2400, "P4"), (2410, 2670, "chaos"), (2680, 2830, "P2"),
    (2840, 3000, "P1"),
]
# Section 4.2, over the support stiffness ratio K = k2/k1.
PAPER_K = [(1.0, 4.5, "P2"), (4.5, 5.0, "P1"), (5.0, 6.0, "chaos"), (6.0, 10.0, "P1")]
# Section 4.3: stability of the period-1 orbit (largest Floquet multiplier inside / outside).
PAPER_FLOQUET_SPEED = [
    (500, 1160, "stable"), (1250, 1270, "unstable"), (1440, 1830, "unstable"),
    (1840, 2110, "stable"), (2410, 2670, "unstable"), (2840, 3000, "stable"),
]
PAPER_FLOQUET_K = [(1.0, 5.0, "stable"), (5.0, 6.0, "unstable"), (6.0, 10.0, "stable")]

RESPONSE_SPEEDS = (1000.0, 1150.0, 1600.0)        # Figs. 8-10
RESPONSE_K = (2.5, 5.5, 7.5)                      # Figs. 13-15
MULTIPLIER_SPEEDS = (650.0, 1000.0, 1450.0, 2250.0, 2500.0, 2850.0)  # Fig. 18
MULTIPLIER_K = (3.0, 4.7, 5.4, 5.9)               # Fig. 20
# The paper does not say at which speed it swept K. For a drive file without a searched K speed,
# 1150 rpm is where the paper's own speed sweep has the period-2 response its K sweep reports at the
# nominal K = 2 (an assumption, stated in the report).
K_SWEEP_RPM = 1150.0
_K_SWEEP_REASON = ("it is where its own speed sweep has the period-2 response that its K sweep reports at "
                   "the nominal K = 2")
# Each preset's K-sweep speed (rpm) and the reason for it: searched with the preset's calibration.
PRESET_K_SWEEP = {
    "paper": (2752.4, "the speed searched together with this preset's calibration, in the third of the "
                      "paper's period-2 speed windows (2680-2830 rpm), where the mesh frequency is twice the "
                      "second coupled mode at K = 2"),
    "paper_k": (2745.5, "the speed searched together with this preset's calibration, in the third of the "
                        "paper's period-2 speed windows (2680-2830 rpm), where the mesh frequency is twice the "
                        "second coupled mode at K = 2"),
}
# The two mesh-stiffness options of the preset, as the report names them.
_STIFFNESS_NAME = {"paper_fit": "paper fit", "computed": "computed stiffness"}
ADHESION_RPM = 1500.0                              # the rated speed (conclusion 1)


@dataclasses.dataclass(frozen=True)
class Settings:
    """Resolution of a reproduction run (``quick`` for tests, ``full`` for the paper's grids).

    Examples
    --------
    >>> Settings.quick().transient > 0
    True
    """

    speed_step: float
    k_step: float
    creep_points: int
    transient: int
    samples: int
    lyapunov_periods: int
    response_transient: int
    response_periods: int
    samples_per_period: int

    @classmethod
    def quick(cls):
        return cls(speed_step=125.0, k_step=1.0, creep_points=7, transient=150, samples=32,
                   lyapunov_periods=100, response_transient=150, response_periods=48,
                   samples_per_period=32)

    @classmethod
    def full(cls):
        return cls(speed_step=10.0, k_step=0.05, creep_points=31, transient=6000, samples=64,
                   lyapunov_periods=500, response_transient=6000, response_periods=200,
                   samples_per_period=64)


def _sweep(system, param, values, label, st, progress, **kw):
    """(result, seconds) of one sweep of the report, with its progress shown under ``label``."""
    t0 = time.perf_counter()
    with progress_callback(bool(progress), label) as report:
        r = bifurcation(system, param, values, transient=st.transient, samples=st.samples,
                        progress=report or False, **kw)
    return r, time.perf_counter() - t0


# --------------------------------------------------------------------------------------------
# report writing


class _Report:
    """Blocks of a report rendered to both Markdown and self-contained HTML."""

    def __init__(self, out):
        self.out = out
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text):
        self.blocks.append(("p", text))

    def table(self, header, rows):
        self.blocks.append(("table", header, rows))

    def fig(self, fig, name, caption):
        path = os.path.join(self.out, name)
        fig.savefig(path, dpi=120)
        import matplotlib.pyplot as plt

        plt.close(fig)
        self.blocks.append(("fig", name, caption))

    def markdown(self):
        lines = []
        for b in self.blocks:
            if b[0] == "h":
                lines += ["#" * b[1] + " " + b[2], ""]
            elif b[0] == "p":
                lines += [b[1], ""]
            elif b[0] == "table":
                lines.append("| " + " | ".join(b[1]) + " |")
                lines.append("|" + "---|" * len(b[1]))
                lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in b[2]]
                lines.append("")
            elif b[0] == "fig":
                lines += [f"![{b[2]}]({b[1]})", "", f"*{b[2]}*", ""]
        return "\n".join(lines)

    def html(self):
        parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>gearcore: reproduction of "
                 + html.escape(PAPER_TITLE) + "</title>",
                 "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.45}"
                 "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px}"
                 "th{background:#eee;position:sticky;top:0;cursor:pointer}tr:nth-child(even) td{background:#f7f7f7}"
                 "td{font-variant-numeric:tabular-nums}.tablewrap{overflow-x:auto;max-width:100%}"
                 "img{max-width:100%}figcaption{font-style:italic;margin-bottom:1.5em}"
                 "code{background:#f4f4f4}</style>"
                 # Click a column header to sort the table by it (numbers as numbers), again to reverse.
                 "<script>document.addEventListener('click',e=>{const th=e.target.closest('th');if(!th)return;"
                 "const tb=th.closest('table').tBodies[0],i=th.cellIndex,up=th.dataset.up!=='1';th.dataset.up=up?'1':'0';"
                 "const key=r=>{const t=r.cells[i].textContent.trim(),x=parseFloat(t);return isNaN(x)?t:x};"
                 "[...tb.rows].sort((a,b)=>{const x=key(a),y=key(b);return (typeof x===typeof y?(x<y?-1:x>y?1:0)"
                 ":(typeof x==='number'?-1:1))*(up?1:-1)}).forEach(r=>tb.appendChild(r))})</script></head><body>"]
        for b in self.blocks:
            if b[0] == "h":
                parts.append(f"<h{b[1]}>{html.escape(b[2])}</h{b[1]}>")
            elif b[0] == "p":
                parts.append(f"<p>{html.escape(b[1])}</p>")
            elif b[0] == "table":
                head = "".join(f"<th>{html.escape(str(c))}</th>" for c in b[1])
                body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in b[2])
                parts.append(f"<div class='tablewrap'><table><thead><tr>{head}</tr></thead>"
                             f"<tbody>{body}</tbody></table></div>")
            elif b[0] == "fig":
                with open(os.path.join(self.out, b[1]), "rb") as f:
                    data = base64.b64encode(f.read()).decode("ascii")
                parts.append(f"<figure><img src='data:image/png;base64,{data}' alt='{html.escape(b[2])}'>"
                             f"<figcaption>{html.escape(b[2])}</figcaption></figure>")
        parts.append("</body></html>")
        return "\n".join(parts)


def _fmt(x):
    return "n/a" if not np.isfinite(x) else f"{x:.2f}"


# Which sweep the regime tables score, said once in the report.
_STARTS_TEXT = ("The sweeps of the figures and of the first regime tables are continuation up-sweeps: each "
                "point starts from the final state of the one below it, as a drive run up to speed does, so "
                "they follow one attractor (the primary one of the census below) until it is lost. The tables "
                "marked 'fresh starts' sweep again with every point started from the static deflection at "
                "rest; the goals of the calibration are stated for both.")


_PERIOD_RULE = ("classes taken from the period: 1, 2, 4 as P1, P2, P4, anything else (another period, "
                "chaos, QP) as chaos, as the paper's bifurcation diagrams show them")


def _regime_block(rep, title, unit, values, classes, intervals, by_period=False):
    """A regime table against the paper's ``intervals``; with ``by_period`` scored by the period
    rule (period_class), with the agreement that counts only identical class names beside it.
    Returns (rows, overall, strict overall or None)."""
    rows, overall = regime_table(values, classes, intervals, scored_as=period_class if by_period else None)
    rep.h(3, title)
    rep.table([f"interval ({unit})", "paper", "grid points", "gearcore finds", "agreement"],
              [(f"{lo:g}-{hi:g}", want, n, found, _fmt(frac)) for lo, hi, want, n, found, frac in rows])
    strict, rule = None, ""
    if by_period:
        strict = regime_table(values, classes, intervals)[1]
        rule = (f" ({_PERIOD_RULE}; counting only identical names, other periods and QP never agreeing: "
                f"{_fmt(strict)})")
    rep.p(f"Agreement over all stated intervals: {_fmt(overall)} of the grid points{rule}. Per class: "
          + ", ".join(f"{k} {_fmt(v)}" for k, v in per_class(rows).items()) + ".")
    return rows, overall, strict


def _save(out, name, result, extra=None):
    arrays = {"values": result.values, "period": result.period, "regime": result.regime,
              "status": result.status.astype(str), "poincare": result.poincare,
              "impacts": result.impacts}
    for key in ("lyapunov", "lyapunov_error", "floquet_max", "floquet_converged", "floquet_seed"):
        v = getattr(result, key)
        if v is not None:
            arrays[key] = v
    if result.floquet_multipliers is not None:
        arrays["floquet_multipliers"] = result.floquet_multipliers
    arrays.update(extra or {})
    np.savez(os.path.join(out, "data", name + ".npz"), settings=json.dumps(result.settings, default=str),
             **arrays)


# --------------------------------------------------------------------------------------------
# the steps of the report: each adds its section to the report and its numbers to the summary


@dataclasses.dataclass
class _Run:
    """What every step of a reproduction shares: where and how it runs, and what it produced."""

    out: str
    st: Settings
    quick: bool
    threads: object
    method: str
    progress: bool
    drive: object
    k_rpm: float              # the K sweep's pinion speed (rpm)
    k_reason: str             # why that speed
    sources: object           # [(parameter, value, source, note)] of the drive file, or None
    drive_label: str          # how the report names the drive
    rep: _Report
    timings: dict
    summary: dict
    results: dict = dataclasses.field(default_factory=dict)  # what later sections reuse

    @property
    def system(self):
        return self.drive.system

    def sweep(self, step, system, param, values, label, **kw):
        """One sweep of the report, timed as ``step``."""
        r, self.timings[step] = _sweep(system, param, values, label, self.st, self.progress,
                                       threads=self.threads, method=self.method, lyapunov=True,
                                       lyapunov_periods=self.st.lyapunov_periods, **kw)
        return r

    def timed(self, step, fn, *args):
        """``fn(*args)``, its wall time recorded as ``step``."""
        t0 = time.perf_counter()
        value = fn(*args)
        self.timings[step] = time.perf_counter() - t0
        return value


def _figure(run, fig, name, caption, xlabel=None):
    if xlabel is not None:
        fig.axes[0].set_xlabel(xlabel)
    run.rep.fig(fig, name, caption)


def _intro(run):
    st = run.st
    run.rep.h(1, f"gearcore reproduction of sections 3-4 of \u201c{PAPER_TITLE}\u201d")
    run.rep.p(f"Drive: {run.drive_label}. "
              f"gearcore {__version__}, integrator {run.method}, resolution "
              f"{'quick (coarse grids, for tests)' if run.quick else 'full (the paper grids)'}: speed step "
              f"{st.speed_step:g} rpm, K step {st.k_step:g}, transient {st.transient} mesh periods, "
              f"{st.samples} Poincare samples per point, Lyapunov exponent over {st.lyapunov_periods} periods.")


def _drive_section(run):
    rep, system = run.rep, run.system
    rep.h(2, "The drive")
    if run.sources:
        rep.p(f"Every parameter of {run.drive_label}, with its source where the file marks one: GIVEN by the "
              "paper, DERIVED from given data, or ASSUMED where the paper is silent (reason given).")
        rep.table(["parameter", "value", "source", "note"], run.sources)
    else:
        rep.p(f"The parameters of {run.drive_label} (no source is annotated):")
        rep.table(["parameter", "value"], [(key, f"{v:.6g}" if isinstance(v, float) else str(v))
                                           for key, v in _flat(run.drive.data)])
    rep.table(["derived quantity", "value"], [
        ("pinion mass m1 (kg)", f"{system.m1:.2f}"), ("gear mass m2 (kg)", f"{system.m2:.1f}"),
        ("pinion inertia I1 (kg m^2)", f"{system.I1:.4f}"), ("gear inertia I2 (kg m^2)", f"{system.I2:.2f}"),
        ("equivalent mass me (kg)", f"{system.equivalent_mass:.3f}"),
        (f"mean mesh stiffness, {_STIFFNESS_NAME[run.drive.data['mesh']['stiffness']]} (N/m)",
         f"{system.mean_mesh_stiffness:.4g}"),
        ("natural frequency wn (rad/s)", f"{system.natural_frequency:.1f}"),
        ("Omega at 500 / 3000 rpm", f"{system.Omega(500):.4f} / {system.Omega(3000):.4f}"),
        ("static deflection / b at 1500 rpm (Pm)", f"{system.model(1500).Pm:.3f}"),
    ])


def _mesh_stiffness_section(run):
    """Fig. 5."""
    from .gear import mesh_stiffness
    from .plot_mesh import plot_mesh_stiffness

    rep, drive = run.rep, run.drive
    ms = mesh_stiffness(drive.pair, points=720 if not run.quick else 180)
    rep.h(2, "Mesh stiffness (Fig. 5)")
    rep.fig(plot_mesh_stiffness(ms), "fig05_mesh_stiffness.png",
            "Fig. 5: mesh stiffness by the potential energy method at the rated load, beside the paper's "
            "eq. (24) fit read in the normalised phase (gearcore errata item 11).")
    fit = _with_stiffness(run, "paper_fit").system.mesh_stiffness
    face = drive.pair.pinion.face_width
    rep.p(f"Computed: mean {ms.mean:.4g} N/m, max {ms.max:.4g}, min {ms.min:.4g} at {drive.pair.nominal_load:.4g} N; "
          f"the paper's fit: mean {fit.mean:.4g}, max {fit.max:.4g}, min {fit.min:.4g} N/m. The computed "
          f"stiffness is {ms.mean / fit.mean:.2f} times the fit: every term of the energy method scales with "
          f"E times the face width, so the fit corresponds to {fit.mean / ms.mean:.2f} of the {face * 1e3:g} mm "
          "face width (see docs/mesh_stiffness.md, which also compares with ISO 6336). Both options run below.")
    np.savez(os.path.join(run.out, "data", "mesh_stiffness.npz"), phase=ms.phase, stiffness=ms.stiffness,
             fit=fit(ms.phase))


def _sweep_pair(run, what, name, param, values, label, **kw):
    """The report's two sweeps of ``param``, saved as ``name`` and ``name``_fresh: the up-sweep (each
    point starts from the final state of the one below, with the period-1 orbit's Floquet multipliers)
    and fresh starts from the static deflection. Returns (up, fresh)."""
    up = run.sweep(what, run.system, param, values, label, floquet=True, start="up", **kw)
    _save(run.out, name, up)
    fresh = run.sweep(f"{what}, fresh starts", run.system, param, values, f"{label}, fresh starts", **kw)
    _save(run.out, f"{name}_fresh", fresh)
    return up, fresh


def _scored_pair(rep, title, unit, values, up, fresh, intervals, floquet_title, floquet_intervals):
    """The regime tables of a _sweep_pair (up-sweep, fresh starts, the up-sweep's Floquet stability)
    against the paper's ``intervals`` and ``floquet_intervals``; their summary entry."""
    rows, agree, strict = _regime_block(rep, f"Regime table: {title}", unit, values, classes_of(up), intervals,
                                        by_period=True)
    f_rows, f_agree, f_strict = _regime_block(rep, f"Regime table: {title}, fresh starts", unit, values,
                                              classes_of(fresh), intervals, by_period=True)
    fl_rows, fl_agree, _ = _regime_block(rep, f"Regime table: {floquet_title}", unit, values, floquet_classes(up),
                                         floquet_intervals)
    return {"agreement": agree, "strict_agreement": strict, "rows": rows, "per_class": per_class(rows),
            "fresh": {"agreement": f_agree, "strict_agreement": f_strict, "rows": f_rows,
                      "per_class": per_class(f_rows)},
            "floquet_agreement": fl_agree, "floquet_rows": fl_rows}


def _speed_sweep(run):
    """Figs. 6, 7, 17 and the regime tables over speed; returns (speeds, classes)."""
    from .plotting import plot_floquet_max, plot_lyapunov

    rep = run.rep
    speeds = np.arange(500.0, 3000.0 + 1e-9, run.st.speed_step)
    name = _STIFFNESS_NAME[run.drive.data['mesh']['stiffness']]
    sp, spf = _sweep_pair(run, "speed sweep", "speed_sweep", "rpm", speeds, f"speed sweep ({name})")
    rep.h(2, "Pinion speed 500-3000 rpm (Figs. 6, 7, 17)")
    _figure(run, branches.overlay(run, sp), "fig06_bifurcation_speed.png",
            "Fig. 6: bifurcation diagram, w3 at mesh phase 0 over the pinion speed." + branches.caption(run, "rpm"),
            "pinion speed (rpm)")
    _figure(run, plot_lyapunov(sp), "fig07_lyapunov_speed.png",
            "Fig. 7: largest Lyapunov exponent (per unit nondimensional time) over the pinion speed.",
            "pinion speed (rpm)")
    _figure(run, plot_floquet_max(sp), "fig17_floquet_speed.png",
            "Fig. 17: largest Floquet multiplier modulus of the period-1 orbit (continued, stable or not).",
            "pinion speed (rpm)")
    rep.p(_STARTS_TEXT)
    summary = _scored_pair(rep, "speed (section 4.1)", "rpm", speeds, sp, spf, PAPER_SPEED,
                           "Floquet stability over speed (section 4.3.2)", PAPER_FLOQUET_SPEED)
    p1 = regime_table(speeds, np.full(speeds.size, "P1"), PAPER_SPEED)[1]
    rep.p(f"For scale: answering period-1 everywhere would agree on {_fmt(p1)} of the speed grid. "
          f"Points that failed or diverged: {int((sp.status != 'ok').sum())} (never counted as chaos). "
          f"{sp.floquet_summary()}.")
    run.summary["speed"] = {**summary, "all_period1_agreement": p1}
    return speeds, classes_of(sp)


def _computed_speed_sweep(run, speeds):
    """Fig. 6 again with the preset's other stiffness option (the computed one when the preset
    uses the paper's fit, the fit when it uses the computed one), and its regime table."""
    from .plotting import plot_bifurcation

    # The computed stiffness enters the dynamics as Chebyshev pieces between the contact changes
    # (the preset's waveform): smooth pieces keep the explicit integrator's steps long.
    other = "paper_fit" if run.drive.data["mesh"]["stiffness"] == "computed" else "computed"
    name = _STIFFNESS_NAME[other]
    spc = run.sweep(f"speed sweep, {name}", _with_stiffness(run, other).system, "rpm", speeds,
                    f"speed sweep ({name})", start="up")
    _save(run.out, f"speed_sweep_{other}", spc)
    _figure(run, plot_bifurcation(spc), f"fig06b_bifurcation_speed_{other}.png",
            {"computed": "Fig. 6 with the computed mesh stiffness (potential energy method, as Chebyshev "
                         "pieces between the contact changes) instead of the paper's fit.",
             "paper_fit": "Fig. 6 with the paper's eq. (24) stiffness fit instead of the computed "
                          "stiffness of the preset."}[other], "pinion speed (rpm)")
    title = "computed mesh stiffness" if other == "computed" else "the paper's fit"
    c_rows, c_agree, c_strict = _regime_block(run.rep, f"Regime table: speed, {title}", "rpm", speeds,
                                              classes_of(spc), PAPER_SPEED, by_period=True)
    run.summary[f"speed_{other}"] = {"agreement": c_agree, "strict_agreement": c_strict, "rows": c_rows}


def _with_stiffness(run, option):
    """The report's drive with the mesh stiffness option ``option`` ("computed" or "paper_fit")."""
    from .config import drive_from_dict

    if run.drive.data["mesh"]["stiffness"] == option:
        return run.drive
    # The validated data carry the defaults, None for what is not given: drop those to rebuild.
    data = {sec: {k: x for k, x in v.items() if x is not None} if isinstance(v, dict) else v
            for sec, v in run.drive.data.items() if v is not None}
    data["mesh"]["stiffness"] = option
    return drive_from_dict(data)


def _response(run, model):
    return simulate(model, transient=run.st.response_transient, periods=run.st.response_periods,
                    samples_per_period=run.st.samples_per_period, method=run.method)


def _speed_responses(run, speeds, classes):
    """Figs. 8-10."""
    from .plotting import plot_response

    system = run.system
    run.rep.h(2, "Responses at 1000, 1150, 1600 rpm (Figs. 8-10)")
    for i, rpm in enumerate(RESPONSE_SPEEDS):
        r = _response(run, system.model(rpm))
        k = int(np.argmin(np.abs(speeds - rpm)))
        run.rep.fig(plot_response(r, title=f"{rpm:g} rpm (Omega = {system.Omega(rpm):.4f})"),
                    f"fig{8 + i:02d}_response_{int(rpm)}rpm.png",
                    f"Fig. {8 + i}: phase portrait, Poincare map, time history and spectrum at {rpm:g} rpm "
                    f"(sweep class at the nearest grid point: {classes[k]}).")
        np.savez(os.path.join(run.out, "data", f"response_{int(rpm)}rpm.npz"), t=r.t, y=r.y, poincare=r.poincare)


def _multipliers(run, models, keys, titles, axs):
    """Floquet multipliers of the period-1 orbit of each model drawn into ``axs`` (titled
    ``titles``); the table rows, first column ``keys``."""
    from .plotting import plot_multipliers

    rows = []
    for ax, model, key, label in zip(axs, models, keys, titles):
        f = floquet(model, transient=run.st.transient, method=run.method)
        plot_multipliers(f, ax=ax)
        ax.set_title(f"{label}: |lambda|max = {f.max_modulus:.3f}")
        rows.append((key, f"{f.max_modulus:.4f}", f.bifurcation, "yes" if f.converged else "no"))
    return rows


def _speed_multipliers(run):
    """Fig. 18."""
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 3, figsize=(12, 8), constrained_layout=True)
    rows = _multipliers(run, [run.system.model(rpm) for rpm in MULTIPLIER_SPEEDS],
                        [f"{rpm:g}" for rpm in MULTIPLIER_SPEEDS], [f"{rpm:g} rpm" for rpm in MULTIPLIER_SPEEDS],
                        axs.flat)
    run.rep.h(2, "Floquet multipliers at six speeds (Fig. 18)")
    run.rep.fig(fig, "fig18_multipliers_speed.png", "Fig. 18: Floquet multipliers of the period-1 orbit on the unit circle.")
    run.rep.table(["rpm", "largest modulus", "classification (rules 5(i)-(iv))", "Newton converged"], rows)


def _k_sweep(run):
    """Figs. 11, 12, 19 and the regime tables over K."""
    from .plotting import plot_floquet_max, plot_lyapunov

    rep = run.rep
    Ks = np.round(np.arange(1.0, 10.0 + 1e-9, run.st.k_step), 10)
    ks, ksf = _sweep_pair(run, "K sweep", "k_sweep", "K", Ks, "K sweep", rpm=run.k_rpm)
    rep.h(2, f"Support stiffness ratio K = k2/k1 = 1-10 at {run.k_rpm:g} rpm (Figs. 11, 12, 19)")
    rep.p(f"The paper does not say at which speed it swept K; {run.k_rpm:g} rpm is assumed: {run.k_reason}. "
          f"k1 is kept at {run.system.k1 / 1e9:g}e9 N/m and k2 = K k1.")
    _figure(run, branches.overlay(run, ks, rpm=run.k_rpm), "fig11_bifurcation_K.png",
            "Fig. 11: bifurcation diagram over K." + branches.caption(run, "K"), "support stiffness ratio K = k2/k1")
    for plot, name, cap in ((plot_lyapunov, "fig12_lyapunov_K.png", "Fig. 12: largest Lyapunov exponent over K."),
                            (plot_floquet_max, "fig19_floquet_K.png", "Fig. 19: largest Floquet multiplier over K.")):
        _figure(run, plot(ks), name, cap, "support stiffness ratio K = k2/k1")
    rep.p(f"Points that failed or diverged: {int((ks.status != 'ok').sum())}. {ks.floquet_summary()}.")
    run.summary["K"] = _scored_pair(rep, "K (section 4.2)", "K", Ks, ks, ksf, PAPER_K,
                                    "Floquet stability over K (section 4.3.3)", PAPER_FLOQUET_K)


def _k_responses_and_multipliers(run):
    """Figs. 13-15 and 20."""
    import matplotlib.pyplot as plt

    from .plotting import plot_response

    system = run.system
    run.rep.h(2, "Responses at K = 2.5, 5.5, 7.5 (Figs. 13-15) and multipliers at four K (Fig. 20)")
    for i, K in enumerate(RESPONSE_K):
        r = _response(run, system.with_support_ratio(K).model(run.k_rpm))
        run.rep.fig(plot_response(r, title=f"K = {K:g} at {run.k_rpm:g} rpm"), f"fig{13 + i}_response_K{K:g}.png",
                    f"Fig. {13 + i}: response at K = {K:g}.")
    fig, axs = plt.subplots(1, 4, figsize=(15, 4), constrained_layout=True)
    rows = _multipliers(run, [system.with_support_ratio(K).model(run.k_rpm) for K in MULTIPLIER_K],
                        [f"{K:g}" for K in MULTIPLIER_K], [f"K = {K:g}" for K in MULTIPLIER_K], axs)
    run.rep.fig(fig, "fig20_multipliers_K.png", "Fig. 20: Floquet multipliers of the period-1 orbit at four K.")
    run.rep.table(["K", "largest modulus", "classification", "Newton converged"], rows)


def _adhesion(run):
    """The creep sweep at rated power (eqs. 5-7)."""
    from .plotting import plot_bifurcation, plot_lyapunov

    rep = run.rep
    creeps = np.linspace(0.0, 0.03, run.st.creep_points)
    adh = Adhesion()
    torques = np.array([adh.torque(s) for s in creeps])
    base = run.system.replace(adhesion=None)
    ad = run.sweep("adhesion sweep", base, "load_torque", torques, "adhesion (creep) sweep", rpm=ADHESION_RPM)
    ad = dataclasses.replace(ad, param="creep", values=creeps)
    _save(run.out, "adhesion_sweep", ad, {"load_torque": torques})
    rep.h(2, "Wheel/rail adhesion (eqs. 5-7): creep 0-0.03 at rated power")
    T1 = run.system.torques(ADHESION_RPM)[0]     # the preset gives a power or a rated torque
    rep.p(f"Motor torque {T1:.5g} N m ({T1 * run.system.pinion_speed(ADHESION_RPM) / 1e3:.4g} kW) at "
          f"{ADHESION_RPM:g} rpm; the wheelset torque is "
          f"T2 = W R mu(s) with s_c = 0.01 (given), f_m = {adh.f_m}, k_f = {adh.k_f}, W = {adh.axle_load:.4g} N, "
          f"R = {adh.wheel_radius} m (assumed). Past the adhesion peak the torque falls with creep (slip).")
    _figure(run, plot_bifurcation(ad), "fig_adhesion_bifurcation.png",
            "Response over the creep: w3 at mesh phase 0.", "creep s")
    _figure(run, plot_lyapunov(ad), "fig_adhesion_lyapunov.png",
            "Largest Lyapunov exponent over the creep.", "creep s")
    ac = list(classes_of(ad))
    rep.table(["creep", "T2 (N m)", "class", "largest Lyapunov exponent"],
              [(f"{s:.4f}", f"{t:.0f}", c, f"{l:.4g}") for s, t, c, l in zip(creeps, torques, ac, ad.lyapunov)])
    run.summary["adhesion"] = {"creep": creeps.tolist(), "class": ac}


def _dynamic_factor(run, speeds):
    """Kv over the speed beside ISO 6336-1 method B (the gear designer's answer)."""
    from .dynamic_factor import dynamic_factor, plot_dynamic_factor

    rep = run.rep
    kv = dynamic_factor(run.system, speeds, pair=run.drive.pair, transient=run.st.transient,
                        method=run.method)
    np.savez(os.path.join(run.out, "data", "dynamic_factor.npz"), rpm=kv.rpm, kv=kv.kv,
             kv_iso=kv.kv_iso, status=kv.status.astype(str))
    rep.h(2, "Dynamic factor Kv beside ISO 6336-1")
    _figure(run, plot_dynamic_factor(kv), "fig_dynamic_factor.png",
            "Dynamic factor Kv (largest dynamic mesh force over the static one) on the up-sweep's "
            "steady response, with ISO 6336-1 method B's Kv and the model's resonance speeds marked.")
    ok = kv.status == "ok"
    if np.any(ok):
        at, peak = kv.peak()
        rep.p(f"Largest Kv {peak:.3g} at {at:.0f} rpm (ISO 6336-1 there: {np.interp(at, kv.rpm, kv.kv_iso):.3g}); "
              f"ISO's resonance speed n_E1 = {kv.iso_resonance_rpm:.0f} rpm; model resonances at "
              + ", ".join(f"{r:.0f}" for r in kv.resonance_rpm) + " rpm. Speeds without a steady response: "
              f"{int((~ok).sum())} of {kv.rpm.size}. The paper's bearing damping (500 N s/m on GN/m supports) "
              "leaves those modes almost undamped, so the peaks are the model's answer for these data, not "
              "loads a real gear would carry (docs/dynamic_factor.md).")
    run.summary["dynamic_factor"] = {"rpm": kv.rpm.tolist(), "kv": kv.kv.tolist(), "kv_iso": kv.kv_iso.tolist()}


def _differences(run):
    run.rep.h(2, "Where and why gearcore differs from the paper")
    run.rep.p("The paper leaves out the masses, inertias, backlash, transmission-error amplitude, motor and load "
              "data, so the speeds at which its responses change class cannot be checked directly: they are set by "
              "the two lowest coupled modes and their half-frequency resonances (pinion inertia and translating "
              "masses), and the width of the bands by the ratio of transmission-error amplitude to static mesh "
              "deflection. Its printed equations are garbled (gearcore errata items 1-3: signs of the mesh force, velocities for "
              "accelerations, a time scale built on a varying stiffness), so what it integrated is not known either; "
              "gearcore integrates the energy-consistent model. Its mesh stiffness fit is about half of what the energy "
              "method and ISO 6336 give for a 140 mm face (Fig. 5). Its Floquet section calls a complex pair leaving the "
              "unit circle period doubling (gearcore errata item 12); gearcore classifies by the rules 5(i)-(iv). Nobody has "
              "reproduced the paper's period-2 -> period-4 cascades with this model.")


def _write(run):
    """The timings table, then report.md, report.html and summary.json."""
    run.rep.h(2, "Timings")
    run.rep.table(["step", "seconds"], [(k, f"{v:.1f}") for k, v in run.timings.items()])
    run.summary["timings"] = run.timings
    with open(os.path.join(run.out, "report.md"), "w") as f:
        f.write(run.rep.markdown())
    with open(os.path.join(run.out, "report.html"), "w") as f:
        f.write(run.rep.html())
    with open(os.path.join(run.out, "summary.json"), "w") as f:
        json.dump(run.summary, f, indent=1, default=float)
    run.summary["figures"] = [b[1] for b in run.rep.blocks if b[0] == "fig"]


def _file_rows(path):
    """[(parameter, value, source, note)] of every key a drive file sets, the source and note from
    its GIVEN / DERIVED / ASSUMED comments ("-" where it has none); None if it has no such comment."""
    from .config import tomllib

    marked = presets.paper_sources(path)
    if not marked:
        return None
    with open(path, "rb") as f:
        data = tomllib.load(f)
    return [(key, *marked.get(key, (repr(v) if isinstance(v, float) else str(v), "-", ""))) for key, v in _flat(data)]


def _flat(data):
    """(section.key, value) of a drive's section tables, leaving out what is unset (None) or a table."""
    return [(f"{sec}.{k}", v) for sec, table in data.items() if isinstance(table, dict)
            for k, v in table.items() if v is not None and not isinstance(v, dict)]


def _resolve_drive(drive):
    """(Drive, source rows or None, label, preset name or None) for reproduce's ``drive`` argument."""
    from .config import Drive, load_drive

    if isinstance(drive, Drive):
        return drive, None, f"the drive {drive.name!r}", None
    if isinstance(drive, str) and drive in presets.NAMES:
        label = "gearcore.presets.paper()" if drive == "paper" else f'gearcore.presets.paper(preset="{drive}")'
        return presets.paper_drive(preset=drive), _file_rows(presets.paper_file(drive)), label, drive
    if not isinstance(drive, (str, os.PathLike)):
        raise ValueError(f"drive must be a preset name ({', '.join(presets.NAMES)}), a drive file's path or a "
                         f"gearcore.config.Drive, got {type(drive).__name__}")
    try:
        d = load_drive(drive)
    except ValueError as e:
        raise ValueError(f"drive: {e}") from None
    return d, _file_rows(drive), f"the drive file {os.fspath(drive)}", None


def reproduce(out, *, drive="paper", k_sweep_rpm=None, quick=False, threads=None, method="propagator",
              progress=True, settings=None):
    """Compute and draw every result of the paper's sections 3-4 and write the report to ``out``.

    ``reproduce(out, *, drive="paper", k_sweep_rpm=None, quick=False, threads=None,
    method="propagator", progress=True, settings=None) -> dict`` (the regime tables, agreements and
    step timings; also written to ``out/summary.json``).

    Writes ``out/report.md``, ``out/report.html`` (self-contained), the figures ``out/fig*.png``
    and the arrays behind every figure and table in ``out/data/*.npz``. ``quick=True`` runs the
    whole pipeline on coarse grids (under a minute on two cores; for tests); the default
    resolution is the paper's (10 rpm, dK = 0.05). The speed sweep also runs with the drive's other
    stiffness option (computed or the paper's fit).

    Parameters
    ----------
    drive : str, path or gearcore.config.Drive
        A preset name ("paper", the default: :func:`gearcore.presets.paper`; "paper_k", the
        calibration that favours the K sweep), a 3-DOF drive file (TOML; its GIVEN / DERIVED /
        ASSUMED comments become the report's source column), or a Drive. The regime tables compare
        it with the paper's classes all the same.
    k_sweep_rpm : float, optional
        Pinion speed of the K sweep (rpm). None: the preset's (:data:`PRESET_K_SWEEP`: 2752.4 rpm for
        "paper", 2745.5 rpm for "paper_k"), or 1150 rpm for any other drive.

    Returns
    -------
    dict
        The summary written to ``out/summary.json`` (settings, agreement with the paper, timings),
        plus ``figures``, the names of the figure files.

    Examples
    --------
    A quick run takes about 10 s (``tests/test_paper.py`` and ``tests/test_browser.py`` run it):

    >>> import tempfile
    >>> summary = reproduce(tempfile.mkdtemp(), quick=True, progress=False)  # doctest: +SKIP
    """
    import matplotlib

    from ._validate import real

    d, sources, label, preset = _resolve_drive(drive)
    if d.system.dof != 3:
        raise ValueError(f"drive: the paper's analysis needs the 3-DOF model (supports k1, k2), got dof = {d.system.dof}")
    if k_sweep_rpm is None:
        k_rpm, k_reason = PRESET_K_SWEEP.get(preset, (K_SWEEP_RPM, _K_SWEEP_REASON))
    else:
        k_rpm, k_reason = real("k_sweep_rpm", k_sweep_rpm, positive=True), "given by the caller (k_sweep_rpm)"
    matplotlib.use("Agg")
    st = settings or (Settings.quick() if quick else Settings.full())
    try:
        os.makedirs(os.path.join(out, "data"), exist_ok=True)
    except OSError as e:
        raise ValueError(f"out {out}: cannot create the report folder: {e.strerror}") from None
    run = _Run(out=out, st=st, quick=bool(quick), threads=threads, method=method, progress=progress,
               drive=d, k_rpm=k_rpm, k_reason=k_reason, sources=sources, drive_label=label, rep=_Report(out),
               timings={}, summary={"version": __version__, "quick": bool(quick), "settings": dataclasses.asdict(st),
                                    "method": method, "drive": label, "k_sweep_rpm": k_rpm})
    _intro(run)
    _drive_section(run)
    run.timed("mesh stiffness", _mesh_stiffness_section, run)
    speeds, classes = _speed_sweep(run)
    _computed_speed_sweep(run, speeds)
    run.timed("responses over speed", _speed_responses, run, speeds, classes)
    run.timed("responses of the sweep's classes", paper_responses.section, run, classes)
    run.timed("multipliers over speed", _speed_multipliers, run)
    _k_sweep(run)
    run.timed("responses and multipliers over K", _k_responses_and_multipliers, run)
    branches.section(run)
    run.timed("period-2 branches", paper_period2.section, run)
    paper_census.section(run)
    _adhesion(run)
    run.timed("dynamic factor", _dynamic_factor, run, speeds)
    _differences(run)
    _write(run)
    return run.summary
