# The design report of a user's own drive (`gearcore report FILE --quick`) on two drives that are not
# the paper's (tests/data/metro.toml, tests/data/industrial.toml): the report's numbers against the
# API computed again here (modes, Campbell crossings, Kv peak, regime classes, attractors), its SI
# speed range from the file's rated speed, a title naming the drive and never the paper, no adhesion
# section for a file without one; `gearcore modes` and `gearcore runup` against the API.
import json
import os

import numpy as np
import pytest

import gearcore
from gearcore.analysis.classify import classes_of
from gearcore.cli import main
from gearcore.report.design import DesignSettings

DRIVES = {"metro": ("tests/data/metro.toml", 3000.0), "industrial": ("tests/data/industrial.toml", 1450.0)}


@pytest.fixture(scope="module", params=sorted(DRIVES))
def report(request, tmp_path_factory):
    path, rated = DRIVES[request.param]
    out = tmp_path_factory.mktemp(f"report_{request.param}")
    assert main(["report", path, "--quick", "--out", str(out)]) == 0
    with open(out / "summary.json") as f:
        summary = json.load(f)
    return path, rated, out, summary


def test_files_and_title(report):
    path, rated, out, s = report
    drive = gearcore.load_drive(path)
    for name in ("report.md", "report.html", "summary.json"):
        assert (out / name).stat().st_size > 0
    for fig in s["figures"]:
        assert (out / fig).stat().st_size > 1000
    md = (out / "report.md").read_text()
    assert md.splitlines()[0] == f"# Design report: {drive.name}"
    html = (out / "report.html").read_text()
    assert f"<title>Design report: {drive.name}</title>" in html
    assert "paper" not in md.splitlines()[0].lower() and "agreement" not in md.lower()
    assert "adhesion" not in md.lower()  # neither file has an [adhesion] section
    # Nor contact sections: no "The mesh as built" (tests/report/test_design_contact.py), no note on it.
    assert "mesh as built" not in md.lower() and "contact" not in s
    assert not any(f.startswith("fig_contact") for f in s["figures"])
    assert s["rpm_range"] == [pytest.approx(0.2 * rated), pytest.approx(1.5 * rated)]
    assert s["rated_rpm"] == rated


def test_modes_match_the_api(report):
    path, rated, out, s = report
    drive = gearcore.load_drive(path)
    m = gearcore.modes(drive)
    np.testing.assert_allclose(s["modes"]["frequencies"], m.frequencies, rtol=1e-12)
    assert s["modes"]["moves"] == list(m.moves)
    c = gearcore.campbell(drive, np.linspace(0.2 * rated, 1.5 * rated, 64))
    assert [tuple(r) for r in s["modes"]["crossings"]] == c.table()
    md = (out / "report.md").read_text()
    for i, f, what, share in m.table():
        assert f"| {i} | {f:.2f} | {what} | {share:.2f} |" in md


def test_kv_peak_matches_dynamic_factor(report):
    path, rated, out, s = report
    st = DesignSettings.quick()
    rpm = np.linspace(0.2 * rated, 1.5 * rated, st.kv_points)
    kv = gearcore.dynamic_factor(gearcore.load_drive(path), rpm, transient=st.transient, periods=st.response_periods)
    at, peak = kv.peak()
    assert s["dynamic_factor"]["peak_rpm"] == pytest.approx(at, rel=1e-12)
    assert s["dynamic_factor"]["peak_kv"] == pytest.approx(peak, rel=1e-9)
    np.testing.assert_allclose(s["dynamic_factor"]["kv_iso"], kv.kv_iso, rtol=1e-12)
    assert f"Largest Kv {peak:.4g} at {at:.0f} rpm" in (out / "report.md").read_text()


def test_regimes_match_the_sweep(report):
    path, rated, out, s = report
    st = DesignSettings.quick()
    rpm = np.linspace(0.2 * rated, 1.5 * rated, st.speed_points)
    sweep = gearcore.bifurcation(gearcore.load_drive(path).system, "rpm", rpm, transient=st.transient,
                                 samples=st.samples, start="up", lyapunov=True,
                                 lyapunov_periods=st.lyapunov_periods)
    assert s["regimes"]["classes"] == classes_of(sweep).tolist()
    # The intervals cover the grid once, in order, each of one class.
    n = sum(r[3] for r in s["regimes"]["intervals"])
    assert n == len(rpm)
    assert set(s["responses"]) == {"rated"} | {c for c in s["regimes"]["classes"] if c not in ("failed", "diverged")}


def test_attractors_at_rated_speed(report):
    path, rated, out, s = report
    census = gearcore.attractors(gearcore.load_drive(path).system, rpm=rated, starts=DesignSettings.quick().starts,
                                 transient=DesignSettings.quick().transient, samples=DesignSettings.quick().samples,
                                 lyapunov_periods=DesignSettings.quick().lyapunov_periods)
    assert s["attractors"] == [{"period": int(a.period), "fraction": pytest.approx(a.fraction)} for a in census.attractors]
    assert f"Coexisting attractors at the rated {rated:.0f} rpm" in (out / "report.md").read_text()


def test_modes_command(tmp_path):
    path = DRIVES["metro"][0]
    assert main(["modes", path, "--out", str(tmp_path)]) == 0
    data = np.load(tmp_path / "modes.npz")
    np.testing.assert_array_equal(data["frequencies"], gearcore.modes(gearcore.load_drive(path)).frequencies)
    assert (tmp_path / "campbell.png").stat().st_size > 1000


def test_runup_command(tmp_path):
    path = DRIVES["industrial"][0]
    argv = ["runup", path, "--from", "500", "--to", "1800", "--duration", "0.5", "--out", str(tmp_path),
            "--samples-per-period", "8", "--block", "8"]
    assert main(argv) == 0
    data = np.load(tmp_path / "runup.npz")
    r = gearcore.runup(gearcore.load_drive(path), 500.0, 1800.0, 0.5, samples_per_period=8)
    np.testing.assert_array_equal(data["te"], r.te)
    np.testing.assert_array_equal(data["force"], r.force)
    rpm, orders, amp = r.waterfall(8)
    np.testing.assert_array_equal(data["waterfall_amplitude"], amp)
    assert (tmp_path / "runup.png").stat().st_size > 1000


@pytest.mark.parametrize("argv, text", [
    (["runup", "tests/data/metro.toml", "--from", "500", "--to", "900", "--duration", "0"], "duration"),
    (["report", "nope.toml", "--quick"], "nope.toml"),
    (["report", "tests/data/metro.toml", "--quick", "--from", "900", "--to", "500"], "rpm_to"),
    (["modes", "tests/data/metro.toml", "--orders", "0"], "orders")])
def test_bad_input_one_line(argv, text, capsys, tmp_path):
    assert main(argv + ["--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert text in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
