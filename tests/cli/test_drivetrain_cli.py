# The command line on drivetrain files ([[body]] tables): modes with the Campbell diagram, simulate,
# bifurcation, lyapunov and floquet give what the library gives on the same train (kv, continue,
# attractors, basins and regime-map: tests/cli/test_train_analyses_cli.py); every other command, the
# options only the one-pair model has, and bad files are refused: exit 2, one line.
import numpy as np
import pytest

import gearcore
from gearcore.cli import main

@pytest.fixture
def train_file(tmp_path):
    """The locomotive preset (its backlash, transmission error, traction motor and the two wheels'
    adhesion are what the nonlinear model needs) as a user's file."""
    text = gearcore.presets.drivetrain_file("locomotive").read_text()
    assert "[[load]]" in text and "backlash" in text
    path = tmp_path / "loco.toml"
    path.write_text(text)
    return path


def _one_line(capsys):
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


def test_modes_writes_the_campbell_crossings_of_the_library(train_file, tmp_path):
    out = tmp_path / "m"
    assert main(["modes", str(train_file), "--from", "200", "--to", "4000", "--out", str(out)]) == 0
    data = np.load(out / "modes.npz")
    c = gearcore.campbell(gearcore.load_drivetrain(train_file), np.linspace(200.0, 4000.0, 64))
    np.testing.assert_array_equal(data["crossing_rpm"], c.crossings)
    np.testing.assert_allclose(data["slopes_hz_per_rpm"], [23 / 60], rtol=1e-14)
    assert (out / "campbell.png").stat().st_size > 0
    text = (out / "modes.md").read_text()
    assert "mesh pinion-gear" in text and text.count("| pinion-gear |") == len(c.table())


def test_modes_needs_the_speed_range(train_file, tmp_path, capsys):
    assert main(["modes", str(train_file), "--out", str(tmp_path / "m")]) == 2
    assert "--from and --to" in _one_line(capsys)


def test_simulate_is_the_librarys_response(train_file, tmp_path):
    out = tmp_path / "s"
    assert main(["simulate", str(train_file), "--rpm", "1500", "--transient", "20", "--periods", "4",
                 "--samples-per-period", "16", "--out", str(out)]) == 0
    data = np.load(out / "response.npz")
    t = gearcore.load_drivetrain(train_file)
    r = gearcore.simulate(t, rpm=1500.0, transient=20, periods=4, samples_per_period=16)
    np.testing.assert_array_equal(data["y"], r.y)
    si = np.load(out / "response_si.npz")
    sc = t.scales(1500.0)
    np.testing.assert_allclose(si["mesh_deflection_um"][:, 0], r.y[:, 0] * 90e-6 * 1e6, rtol=1e-14)
    assert sc["length"] == 90e-6
    np.testing.assert_allclose(si["t_s"][1] - si["t_s"][0], t.excitation(1500.0)["period_s"] / 16, rtol=1e-12)


def test_bifurcation_lyapunov_floquet_on_the_train(train_file, tmp_path):
    out = tmp_path / "b"
    assert main(["bifurcation", str(train_file), "--param", "rpm", "--from", "1200", "--to", "1800", "--points",
                 "2", "--transient", "10", "--samples", "32", "--lyapunov-periods", "10", "--no-progress",
                 "--out", str(out)]) == 0
    data = np.load(out / "bifurcation.npz")
    np.testing.assert_array_equal(data["values"], [1200.0, 1800.0])
    # The CLI's sweep runs on the propagator (its default), which covers trains: the API's sweep on
    # it bit for bit, and dop853's within the two integrators' accuracy.
    kw = dict(transient=10, samples=32, lyapunov=True, lyapunov_periods=10, floquet=True)
    train = gearcore.load_drivetrain(train_file)
    r = gearcore.bifurcation(train, "rpm", [1200.0, 1800.0], method="propagator", **kw)
    np.testing.assert_array_equal(data["poincare"], r.poincare)
    d = gearcore.bifurcation(train, "rpm", [1200.0, 1800.0], method="dop853", **kw)
    np.testing.assert_allclose(d.poincare, r.poincare, rtol=0, atol=1e-8 * np.abs(r.poincare).max())
    np.testing.assert_array_equal(d.period, r.period)
    assert (out / "regimes.md").exists()

    assert main(["lyapunov", str(train_file), "--rpm", "1500", "--transient", "10", "--periods", "20",
                 "--out", str(tmp_path / "l")]) == 0
    lyap = gearcore.load(tmp_path / "l" / "lyapunov_result.npz")
    assert len(lyap.exponents) == 12          # 6 reduced coordinates
    assert main(["floquet", str(train_file), "--rpm", "1500", "--transient", "10",
                 "--out", str(tmp_path / "f")]) == 0
    fl = gearcore.load(tmp_path / "f" / "floquet_result.npz")
    assert fl.converged and len(fl.multipliers) == 12


@pytest.mark.parametrize("argv, says", [
    (["bifurcation", "{f}", "--param", "K", "--from", "1", "--to", "2"], "--param K: a drivetrain file is swept in rpm"),
    (["continue", "{f}", "--param", "K", "--from", "1", "--to", "2"], "--param K: a drivetrain file is followed in rpm"),
    (["regime-map", "{f}", "--x", "rpm", "800", "900", "2", "--y", "K", "1", "2", "2"],
     "--y K: a drivetrain file is mapped over mesh<i>"),
    (["report", "{f}"], "`gearcore report` takes"),
    (["stiffness", "{f}"], "`gearcore stiffness` takes"),
])
def test_what_does_not_apply_to_a_train_is_one_line(train_file, tmp_path, capsys, argv, says):
    argv = [a.replace("{f}", str(train_file)) for a in argv] + ["--out", str(tmp_path / "o")]
    assert main(argv) == 2
    assert says in _one_line(capsys)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("edit, key", [
    (("side = 1\n", 'side = "left"\n'), "[[mesh]] 1 side"),
    (("stiffness = 5.0e6", "stifness = 5.0e6"), "[[shaft]] 1 stifness"),
    (('name = "wheel_right"\ninertia = 110.0', 'name = "wheel_right"\ninertia = -1.0'), "[[body]] 5"),
    (('body = "pinion"\nky', 'body = "pinon"\nky'), "[[bearing]] 1"),
    (("creep = 0.005 }", "creep = 0.005, grip = 1 }"), "[[load]] 2"),
])
def test_a_bad_drivetrain_file_is_one_line_naming_the_key(train_file, tmp_path, capsys, edit, key):
    text = train_file.read_text()
    assert edit[0] in text
    train_file.write_text(text.replace(edit[0], edit[1], 1))
    assert main(["simulate", str(train_file), "--rpm", "1500", "--out", str(tmp_path / "o")]) == 2
    err = _one_line(capsys)
    assert key in err and str(train_file) in err


def test_keys_documents_the_drivetrain_tables_with_units(capsys):
    assert main(["keys"]) == 0
    out = capsys.readouterr().out
    for row in ("| [[body]] | inertia | number | 0 | kg m^2 |", "| [[shaft]] | stiffness | number | required | N m/rad |",
                "| [[bearing]] | ky | number | 0 | N/m |", "| [[mesh]] | backlash | number | (none) | m |",
                "| [[load]] | power | number | (none) | W |"):
        assert row in out
