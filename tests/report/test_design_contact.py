# The design report of a drive file with loaded-contact sections (issue 30): the paper preset with a
# pinion tip relief and grade-6 pitch errors, `gearcore report FILE --quick`. Its section "The mesh
# as built" against the API computed again here (the loaded contact, the perfect pair, the Harris
# map's design load, the static TE's shaft orders, the loaded train's response and its indicators),
# its figures written, no stderr warning, and the report saying which sections run the sinusoidal TE.
import contextlib
import io
import json
import math
import os

import numpy as np
import pytest

import gearcore
from gearcore.cli import main
from gearcore.config import load_drive
from gearcore.mesh import condition_indicators, harris_map, loaded_contact
from gearcore.report.design import DesignSettings

EXTRA = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0

[mesh_errors]
pinion_grade = 6
seed = 3
"""
FIGURES = ("fig_contact_ste.png", "fig_contact_harris.png", "fig_contact_excitation.png", "fig_contact_response.png")
ST = DesignSettings.quick()


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("contact_report")
    path = folder / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + EXTRA)
    out = folder / "out"
    err, said = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(said):
        assert main(["report", str(path), "--quick", "--out", str(out)]) == 0
    with open(out / "summary.json") as f:
        summary = json.load(f)
    return load_drive(path), out, summary, (out / "report.md").read_text(), err.getvalue() + said.getvalue()


def _opts(drive):
    from gearcore.io.drive_checks import contact_options

    mesh = drive.data["mesh"]
    return dict(contact_options(drive.data, drive.pair), extended_contact=mesh["extended_contact"],
                lambda_pinion=mesh["lambda_pinion"], lambda_gear=mesh["lambda_gear"])


def test_section_figures_and_no_warning(report):
    drive, out, s, md, said = report
    assert "## The mesh as built" in md and "### Harris map" in md
    assert "warning" not in said.lower() and "gearcore report: " in said   # stderr and stdout
    for name in FIGURES:
        assert name in s["figures"] and (out / name).stat().st_size > 1000
    assert (out / "data" / "contact.npz").stat().st_size > 0
    # Honest: the sections that still run the sinusoidal TE say so, in the report itself.
    assert "run the pair's model as before: the perfect pair's mesh stiffness and the sinusoidal TE" in md
    assert "pinion tip relief | 40.00 um, linear, from roll angle 23.00 deg" in md
    assert "ISO 1328-1 grade 6, seed 3" in md
    # The quick report leaves out the loaded train's Kv and says so.
    assert "Not computed at this resolution" in md and "fig_contact_kv.png" not in s["figures"]


def test_static_numbers_are_the_apis(report):
    drive, out, s, md, _ = report
    c = drive.loaded_contact(points=ST.contact_points)
    plain = {k: v for k, v in _opts(drive).items() if k in ("extended_contact", "lambda_pinion", "lambda_gear")}
    perfect = loaded_contact(drive.pair, c.load, ST.contact_points, **plain)
    assert c.cycles == 23 and s["contact"]["cycles"] == 23
    assert f"| peak-to-peak static TE (um) | {c.peak_to_peak * 1e6:.4g} | {perfect.peak_to_peak * 1e6:.4g} |" in md
    assert s["contact"]["te_peak_to_peak"] == pytest.approx(c.peak_to_peak, rel=1e-12)
    assert f"Loaded contact ratio {c.contact_ratio:.4f} against the unloaded (geometric) {drive.pair.contact_ratio:.4f}" in md
    assert s["contact"]["contact_ratio"] == c.contact_ratio
    assert f"mean effective mesh stiffness {c.stiffness.mean():.4g} N/m" in md
    assert f"the perfect pair's {perfect.stiffness.mean():.4g} N/m" in md
    # What the sections do: the errors and the relief raise the TE variation; the long tip relief
    # takes pairs out of contact (loaded ratio below the perfect pair's, which exceeds the geometric
    # one through the extended contact), and the mean stiffness falls with it.
    assert c.peak_to_peak > 2 * perfect.peak_to_peak
    assert c.contact_ratio < perfect.contact_ratio and perfect.contact_ratio > drive.pair.contact_ratio
    assert c.stiffness.mean() < perfect.stiffness.mean()
    # The command's line and the summary table at the top carry both.
    assert (f"mesh as built: static TE p-p {c.peak_to_peak * 1e6:.4g} um, loaded contact ratio "
            f"{c.contact_ratio:.4f}") in report[4]
    assert f"| peak-to-peak static TE as built, perfect pair (um) | {c.peak_to_peak * 1e6:.4g}, " in md


def test_design_load_is_harris(report):
    drive, out, s, md, _ = report
    nominal = drive.pair.nominal_load
    m = harris_map(drive.pair, np.linspace(0.1 * nominal, 2.0 * nominal, ST.harris_loads), ST.contact_points,
                   **_opts(drive))
    assert s["contact"]["design_load"] == pytest.approx(m.design_load, rel=1e-12)
    assert f"{m.design_load:.4g} N, {m.design_load / nominal:.3g} times the rated load" in md
    # The Harris map's lowest load is the peak-to-peak TE of the loaded contact at that load.
    lo = loaded_contact(drive.pair, 0.1 * nominal, ST.contact_points, **_opts(drive))
    assert m.peak_to_peak[0] == pytest.approx(lo.peak_to_peak, rel=1e-12)


def test_excitation_lines(report):
    drive, out, s, md, _ = report
    te = drive.loaded_contact(points=ST.contact_points).te
    amp = 2 * np.abs(np.fft.rfft(te)) / te.size      # bin k: shaft order k (one revolution)
    for order in (1, 2, 23, 46):
        assert f"| {order} | {amp[order] * 1e6:.4g} |" in md
    # The grade-6 pitch errors (about 12 um) put a line of micrometres at shaft order 1; the
    # perfect pair's TE repeats every mesh cycle, with no line there.
    assert amp[1] > 1e-6
    perfect = loaded_contact(drive.pair, None, ST.contact_points, cycles=23)
    assert 2 * abs(np.fft.rfft(perfect.te)[1]) / perfect.te.size < 1e-12 * np.abs(perfect.te).max()


def test_response_and_indicators_are_the_apis(report):
    drive, out, s, md, _ = report
    train = drive.dynamics(points=ST.contact_points)
    r = gearcore.simulate(train, rpm=1500.0, transient=ST.contact_transient, periods=ST.contact_revolutions,
                          samples_per_period=ST.contact_samples * 23)
    # The mesh coordinate less the half backlash (the train's length unit): the loaded flank's deflection.
    q = (r.y[:, 0] - 1.0) * drive.system.backlash
    got = s["contact"]["response"]["as built"]
    ind = condition_indicators(q, 23, revolutions=ST.contact_revolutions)
    for key in ("rms", "kurtosis", "fm4"):
        assert got[key] == pytest.approx(ind[key], rel=1e-9), key
    amp = 2 * np.abs(np.fft.rfft(q - q.mean())) / q.size
    n = ST.contact_revolutions
    assert got["mesh"] == pytest.approx(amp[23 * n], rel=1e-9)
    assert got["sidebands"] == pytest.approx([amp[22 * n], amp[24 * n]], rel=1e-9)
    assert f"| as built | {amp[n] * 1e6:.3g} | {amp[22 * n] * 1e6:.3g} | {amp[23 * n] * 1e6:.4g} |" in md
    # The deflection's mean is of the static deflection's size (tens of um), not the backlash (90 um).
    static = drive.system.mean_mesh_force(1500.0) / train.scales()["stiffness"]
    assert 0.5 * static < q.mean() < 2.0 * static
    assert s["contact"]["response"]["perfect pair"]["success"]


@pytest.mark.skipif(not os.environ.get("GEARCORE_SLOW"), reason="a pinion revolution per period: GEARCORE_SLOW=1")
def test_loaded_kv_in_the_full_sections(tmp_path):
    """The loaded train's Kv subsection (the full report's) at two speeds, against gearcore.dynamic_factor."""
    import dataclasses

    from gearcore.report import design_contact

    st = dataclasses.replace(ST, contact_kv_points=2, contact_kv_transient=1, contact_kv_revolutions=1)
    run = _run(tmp_path, st)
    run.summary["contact"] = {}
    drive = run.drive
    run.results["kv"] = gearcore.dynamic_factor(drive, [1000.0, 1500.0], transient=20, periods=8)
    design_contact._kv(run)
    kv = gearcore.dynamic_factor(drive.dynamics(points=st.contact_points), [1000.0, 1500.0], transient=1, periods=1,
                                 samples_per_period=st.contact_samples * 23)
    np.testing.assert_allclose(run.summary["contact"]["kv"]["kv"], kv.kv[:, 0], rtol=1e-12)
    assert all(math.isfinite(v) and v >= 1.0 for v in kv.kv[:, 0])
    assert (tmp_path / "fig_contact_kv.png").stat().st_size > 1000


def _run(tmp_path, st):
    from gearcore.report.design import DesignRun
    from gearcore.report.document import Report

    path = tmp_path / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + EXTRA)
    os.makedirs(tmp_path / "data")
    return DesignRun(out=str(tmp_path), drive=load_drive(path), source=str(path), rated_rpm=1500.0, rpm_lo=1000.0,
                     rpm_hi=1500.0, range_reason="test", st=st, quick=True, threads=None,
                     rep=Report(str(tmp_path), "t"), summary={})


def test_a_long_excitation_period_skips_the_dynamics(tmp_path):
    """One excitation period (here a revolution, 23 mesh cycles) above contact_max_revolutions: the
    static part is reported, the dynamics say why they are not run."""
    import dataclasses

    from gearcore.report import design_contact

    run = _run(tmp_path, dataclasses.replace(ST, contact_max_revolutions=0))
    design_contact.section(run)
    md = run.rep.markdown()
    assert "Not run at this resolution: the excitation period is 23 mesh cycles (1 pinion revolutions)" in md
    assert "response" not in run.summary["contact"] and "Harris map" in md
    assert not (tmp_path / "fig_contact_response.png").exists()
