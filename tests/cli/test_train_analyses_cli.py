# The CLI's kv, continue, attractors, basins and regime-map on trains (cli/train_analyses.py): a
# torsional two-mesh drivetrain file and a one-pair drive file with tip relief and a grade-6 pitch
# error (its loaded contact as a one-mesh train). Each command's arrays against the library on the same
# train (Kv, the census, the basins' labels, the map's rows as sweeps of the varied train), the branch
# points as fixed points of the period map, the SI arrays from train.scales, and the one-line refusals.
import matplotlib
import numpy as np
import pytest

import gearcore
from gearcore.cli import main
from gearcore.config import load_drive

matplotlib.use("Agg")

TORSIONAL = """# pinion | compound gear | gear, rotations only: two mesh coordinates (state dimension 4)
[drivetrain]
name = "torsional two-mesh"

[[body]]
name = "pinion"
inertia = 1e-3

[[body]]
name = "compound"
inertia = 1e-2

[[body]]
name = "gear"
inertia = 4e-2

[[mesh]]
between = ["pinion", "compound"]
stiffness = 3.7e8
base_radii = [0.02, 0.04]
teeth = [20, 40]
backlash = 30e-6
te_amplitude = 8e-6
damping_ratio = 0.03

[[mesh]]
between = ["compound", "gear"]
stiffness = 4.3e8
base_radii = [0.03, 0.045]
teeth = [30, 45]
backlash = 40e-6
te_amplitude = 5e-6
damping_ratio = 0.04
phase = 0.5

[[load]]
body = "pinion"
torque = 40.0

[[load]]
body = "gear"
"""

CONTACT = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0

[mesh_errors]
pinion_grade = 6
seed = 3
"""

# The loaded-contact train's period is a pinion revolution (23 mesh periods, 368 stiffness pieces):
# a branch step there takes about 20 s, the census about 10 s; GEARCORE_SLOW=1 runs them.
@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("trains")
    (d / "torsional.toml").write_text(TORSIONAL)
    (d / "relief.toml").write_text(gearcore.presets.paper_file().read_text() + CONTACT)
    return {"torsional": d / "torsional.toml", "contact": d / "relief.toml"}


def _train(path):
    return gearcore.load_drivetrain(path) if path.name == "torsional.toml" else load_drive(path).dynamics()


def _run(argv, out, capsys):
    assert main([str(a) for a in argv] + ["--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning" not in err, err     # no "runs the pair's model with the sinusoidal TE"
    return out


def _one_line(capsys):
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


@pytest.mark.parametrize("name, rpm, settings", [
    ("torsional", (1400.0, 1600.0, 3), dict(transient=20, periods=4, samples_per_period=16)),
    ("contact", (1500.0, 2000.0, 2), dict(transient=1, periods=1, samples_per_period=16)),
])
def test_kv_is_the_librarys_per_mesh(files, tmp_path, capsys, name, rpm, settings):
    f = files[name]
    out = _run(["kv", f, "--from", rpm[0], "--to", rpm[1], "--points", rpm[2], "--transient", settings["transient"],
                "--periods", settings["periods"], "--samples-per-period", settings["samples_per_period"],
                "--format", "csv", "--no-progress"], tmp_path / "kv", capsys)
    data = np.load(out / "dynamic_factor.npz")
    t = _train(f)
    r = gearcore.dynamic_factor(t, np.linspace(*rpm), **settings)
    np.testing.assert_allclose(data["kv"], r.kv, rtol=1e-12, atol=0)
    np.testing.assert_allclose(data["static_force_N"], r.static_force, rtol=1e-12, atol=0)
    assert data["kv"].shape == (rpm[2], 2 if name == "torsional" else 1) and np.all(data["kv"] >= 1.0)
    assert list(data["meshes"]) == r.meshes and (data["status"] == "ok").all()
    md = (out / "kv.md").read_text()
    assert "ISO 6336-1's Kv is not given here" in md and md.count("| ok |") == rpm[2]
    assert (out / "dynamic_factor.png").stat().st_size > 0
    csv = (out / "dynamic_factor.csv").read_text().splitlines()
    assert len(csv) == rpm[2] + 1 and abs(float(csv[1].split(",")[1]) - r.kv[0, 0]) < 1e-9 * r.kv[0, 0]


def _branch_points_are_periodic(out, t):
    data = np.load(out / "continuation.npz")
    assert data["values"].size >= 2 and (np.diff(data["values"]) > 0).all()
    for rpm, x in zip(data["values"], data["states"]):
        y = gearcore.simulate(t.model(float(rpm)), transient=0, periods=1, samples_per_period=1, y0=x,
                              method="dop853").y_final
        assert np.abs(y - x).max() < 1e-6 * max(1.0, np.abs(x).max())   # P(x) = x
    si = np.load(out / "continuation_si.npz")
    b = t.scales()["length"]
    np.testing.assert_allclose(si["first_mesh_phase0_um"], data["states"][:, 0] * b * 1e6, rtol=1e-14)
    np.testing.assert_allclose(si["first_mesh_max_um"], data["w3_max"] * b * 1e6, rtol=1e-14)
    assert "Branch stopped: step limit" in (out / "special_points.md").read_text()


def test_continue_follows_the_trains_orbit_in_rpm(files, tmp_path, capsys):
    out = _run(["continue", files["torsional"], "--param", "rpm", "--from", 1500, "--to", 1550, "--max-steps", 4,
                "--sweep-points", 2, "--transient", 50, "--no-progress"], tmp_path / "c", capsys)
    _branch_points_are_periodic(out, _train(files["torsional"]))
    assert (out / "continuation_phase0.png").stat().st_size > 0
    # The phase-0 figure draws the first mesh's deflection (state 0), not the last coordinate pair's.
    from gearcore.plotting.continuation import plot_continuation

    r = gearcore.load(out / "continuation_result.npz")
    assert r.settings["mesh_index"] == 0 and r.values.size == np.load(out / "continuation.npz")["values"].size
    line = next(ln for ln in plot_continuation(r, coord="w3").axes[0].lines if len(ln.get_xdata()) > 1)
    np.testing.assert_array_equal(line.get_ydata(), r.states[:len(line.get_ydata()), 0])


def test_continue_on_the_loaded_contact(files, tmp_path, capsys):
    out = _run(["continue", files["contact"], "--param", "rpm", "--from", 1500, "--to", 1550, "--max-steps", 1,
                "--no-progress"], tmp_path / "c", capsys)
    _branch_points_are_periodic(out, _train(files["contact"]))


def _census(f, out, capsys, **kw):
    out = _run(["attractors", f, "--rpm", 1500, "--starts", kw["starts"], "--transient", kw["transient"],
                "--samples", 32, "--lyapunov-periods", 10, "--threads", 1], out, capsys)
    t = _train(f)
    ref = gearcore.attractors(t, rpm=1500.0, starts=kw["starts"], transient=kw["transient"], samples=32,
                              lyapunov_periods=10, threads=1, method="propagator")
    got = gearcore.load(out / "attractors_result.npz")
    assert [a.period for a in got.attractors] == [a.period for a in ref.attractors]
    assert [a.fraction for a in got.attractors] == [a.fraction for a in ref.attractors]
    for a, b in zip(got.attractors, ref.attractors):
        np.testing.assert_allclose(a.state, b.state, rtol=0, atol=1e-12 * max(1.0, np.abs(b.state).max()))
    si = np.load(out / "attractors_si.npz")
    sc = t.scales()
    np.testing.assert_allclose(si["first_mesh_um"], [a.state[0] * sc["length"] * 1e6 for a in ref.attractors],
                               rtol=1e-14)
    np.testing.assert_allclose(si["lyapunov_per_s"], [a.lyapunov * sc["frequency"] for a in ref.attractors],
                               rtol=1e-14)
    assert (out / "attractors.png").stat().st_size > 0
    # The census figure of a train: each attractor's Poincare points of the first mesh and its rate.
    from gearcore.plotting.results import plot_census

    for ln, a in zip(plot_census(ref).axes[0].lines, ref.attractors):
        np.testing.assert_array_equal(ln.get_xdata(), a.poincare[:, 0])
        np.testing.assert_array_equal(ln.get_ydata(), a.poincare[:, 1])
    return ref


def test_attractors_census_is_the_librarys(files, tmp_path, capsys):
    ref = _census(files["torsional"], tmp_path / "a", capsys, starts=4, transient=100)
    assert len(ref.attractors) >= 1 and ref.diverged == 0.0


def test_attractors_on_the_loaded_contact(files, tmp_path, capsys):
    _census(files["contact"], tmp_path / "a", capsys, starts=2, transient=2)


@pytest.mark.parametrize("name", ["torsional", "contact"])
def test_basins_span_the_first_mesh_deflection_and_rate(files, tmp_path, capsys, name):
    f = files[name]
    transient, grid = (100, (3, 2)) if name == "torsional" else (1, (2, 1))
    out = _run(["basins", f, "--rpm", 1500, "--w3", 0.5, 2.0, grid[0], "--dw3", -0.4, 0.4, grid[1], "--transient",
                transient, "--samples", 32, "--lyapunov-periods", 10, "--threads", 1], tmp_path / "b", capsys)
    got = gearcore.load(out / "basins_result.npz")
    t = _train(f)
    model = t.model(1500.0)
    # The grid's starts: the first mesh deflection and its rate over the axes, the rest static.
    X, V = np.meshgrid(np.linspace(0.5, 2.0, grid[0]), np.linspace(-0.4, 0.4, grid[1]))
    i = 2 * model.meshes[0]["coordinate"]
    np.testing.assert_array_equal(got.census.starts[:, i], X.ravel())
    np.testing.assert_array_equal(got.census.starts[:, i + 1], V.ravel())
    assert got.labels.shape == (grid[1], grid[0]) and (got.labels >= 0).all()
    si = np.load(out / "basins_si.npz")
    sc = t.scales()
    np.testing.assert_allclose(si["first_mesh_um"], got.w3 * sc["length"] * 1e6, rtol=1e-14)
    np.testing.assert_allclose(si["first_mesh_rate_m_per_s"], got.dw3 * sc["velocity"], rtol=1e-14)
    if name == "torsional":
        ref = gearcore.basins(t, rpm=1500.0, w3=(0.5, 2.0, grid[0]), dw3=(-0.4, 0.4, grid[1]), transient=transient,
                              samples=32, lyapunov_periods=10, threads=1, method="propagator")
        np.testing.assert_array_equal(got.labels, ref.labels)


def test_regime_map_rows_are_sweeps_of_the_varied_train(files, tmp_path, capsys):
    f = files["torsional"]
    out = _run(["regime-map", f, "--x", "rpm", 1400, 2000, 2, "--y", "mesh1.te_amplitude", 4e-6, 4e-5, 2,
                "--transient", 50, "--samples", 32, "--lyapunov-periods", 10, "--method", "dop853", "--no-progress",
                "--threads", 1], tmp_path / "r", capsys)
    r = gearcore.load(out / "regime_map_result.npz")
    t = _train(f)
    # At 40 um of TE the first mesh separates at 2000 rpm (not periodic, regime 2): the rows differ.
    assert (np.asarray(r.period[0]) != np.asarray(r.period[1])).any()
    for j, y in enumerate([4e-6, 4e-5]):
        b = gearcore.bifurcation(t.varied("mesh1.te_amplitude", y), "rpm", [1400.0, 2000.0], transient=50,
                                 samples=32, method="dop853")
        np.testing.assert_array_equal(r.period[j], b.period)
        np.testing.assert_array_equal(r.regime[j], b.regime)
    si = np.load(out / "regime_map_si.npz")
    np.testing.assert_allclose(si["lyapunov_per_s"], np.asarray(r.lyapunov) * t.scales()["frequency"], rtol=1e-14)
    assert str(si["y_unit"]) == "m"
    assert "y: mesh1.te_amplitude (m)" in (out / "classes.md").read_text()


def test_regime_map_of_the_loaded_contact_over_motor_power(files, tmp_path, capsys):
    out = _run(["regime-map", files["contact"], "--x", "rpm", 1500, 1500, 1, "--y", "load1.power", 5e5, 7.5e5, 2,
                "--transient", 1, "--samples", 32, "--lyapunov-periods", 10, "--no-progress", "--threads", 1],
               tmp_path / "r", capsys)
    r = gearcore.load(out / "regime_map_result.npz")
    assert np.asarray(r.period).shape == (2, 1)
    si = np.load(out / "regime_map_si.npz")
    np.testing.assert_array_equal(si["y"], [5e5, 7.5e5])
    assert str(si["y_unit"]) == "W" and sum(int(row.split("|")[2]) for row in (out / "classes.md").read_text()
                                            .splitlines() if row.startswith("| ") and "class" not in row) == 2


@pytest.mark.parametrize("argv, says", [
    (["continue", "{f}", "--param", "K", "--from", "1", "--to", "2"], "--param K: a drivetrain file is followed in rpm"),
    (["regime-map", "{f}", "--x", "K", "1", "2", "2", "--y", "mesh1.phase", "0", "1", "2"],
     "--x K: a drivetrain file is mapped with --x rpm"),
    (["regime-map", "{f}", "--x", "rpm", "1400", "1500", "2", "--y", "K", "1", "2", "2"],
     "--y K: a drivetrain file is mapped over mesh<i>"),
    (["regime-map", "{f}", "--x", "rpm", "1400", "1500", "2", "--y", "mesh3.backlash", "1e-5", "2e-5", "2"],
     "--y mesh3.backlash:"),
    (["regime-map", "{f}", "--x", "rpm", "1400", "1500", "2", "--y", "load1.power", "1", "2", "2"], "--y load1.power:"),
    (["regime-map", "{f}", "--x", "rpm", "1400", "x", "2", "--y", "mesh1.phase", "0", "1", "2"], "must be numbers"),
    (["kv", "{f}", "--from", "1400", "--to", "1500", "--points", "1"], "--points must be at least 2"),
    (["kv", "{f}", "--from", "0", "--to", "1500"], "--from 0: the speed of pinion must be positive"),
    (["kv", "{f}", "--from", "1400", "--to", "1500", "--format", "netcdf"], "--format netcdf"),
])
def test_bad_input_on_a_train_is_one_line(files, tmp_path, capsys, argv, says):
    argv = [a.replace("{f}", str(files["torsional"])) for a in argv] + ["--out", str(tmp_path / "o")]
    assert main(argv) == 2
    assert says in _one_line(capsys)
    assert not (tmp_path / "o").exists()


def test_the_contact_file_is_refused_the_pairs_axes(files, tmp_path, capsys):
    assert main(["regime-map", str(files["contact"]), "--x", "rpm", "1400", "1500", "2", "--y", "K", "2", "2", "1",
                 "--out", str(tmp_path / "o")]) == 2
    assert "--y K: a drive file's loaded-contact train is mapped over mesh<i>" in _one_line(capsys)
