# Tests of run-ups of trains (gearcore.runup on a Drivetrain, analysis/train_runup.py): a ramp of one
# speed is gearcore.simulate of the train at that speed; the paper's pair through the builder runs up
# as the pair's own run-up (the C++ loop of runup.cpp, an independent implementation) in every sample;
# the loaded-contact train of a drive file (a pinion revolution a period) follows the ramp's phase and
# speed exactly; bad input names the parameter before any integration.
import math

import numpy as np
import pytest

import gearcore
from gearcore.analysis import train_runup as module
from gearcore.config import load_drive

# The pair's state (w1, w1', w2, w2', w3, w3') from the train's (mesh, pinion.y, gear.y).
INV = [2, 3, 4, 5, 0, 1]
PERM = [4, 5, 0, 1, 2, 3]

CONTACT = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0

[mesh_errors]
pinion_grade = 6
seed = 3
"""


def _two_stage():
    """Two meshes with backlash and TE (a common period of 79 first-mesh periods), a motor of
    constant power and the balancing machine."""
    t = gearcore.presets.drivetrain("two_stage")
    for i, (b, e) in enumerate(((40e-6, 8e-6), (60e-6, 5e-6))):
        m = t._meshes[i]
        t._meshes[i] = type(m)(**{**m.__dict__, "backlash": b, "te_amplitude": e})
    t.add_load("motor", power=18.5e3)
    t.add_load("machine")
    return t


@pytest.fixture(scope="module")
def contact_train(tmp_path_factory):
    path = tmp_path_factory.mktemp("contact") / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + CONTACT)
    return load_drive(path).dynamics()


@pytest.mark.parametrize("which, n", [("pair", 12), ("two_stage", 3)])
def test_constant_speed_is_simulate(which, n):
    t = gearcore.Drivetrain.from_system(gearcore.presets.paper()) if which == "pair" else _two_stage()
    rpm, spp = 1450.0, 8
    ex = t.excitation(rpm)
    H = ex["mesh_periods"]
    assert H == (1 if which == "pair" else 79)
    tol = dict(rtol=1e-12, atol=1e-14)
    r = gearcore.runup(t, rpm, rpm, n * ex["period_s"] * (1 + 1e-9), samples_per_period=spp, **tol)
    sim = gearcore.simulate(t, rpm=rpm, transient=0, periods=n, samples_per_period=spp * H, method="dop853", **tol)
    sc = t.scales()
    assert r.success and r.mesh_periods == H and len(r.period_rpm) == n * H and r.y.shape == sim.y.shape
    np.testing.assert_allclose(r.period_rpm, rpm, rtol=1e-12)
    np.testing.assert_allclose(r.t, sim.t * sc["time"], rtol=1e-12, atol=1e-15)
    scale = np.abs(sim.y).max()
    np.testing.assert_allclose(r.y, sim.y, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(r.force, sim.force * sc["force"], rtol=0, atol=1e-10 * np.abs(r.force).max())
    np.testing.assert_array_equal(r.contact, sim.contact)
    np.testing.assert_allclose(r.deflections, sim.y[:, 0:2 * len(r.meshes):2] * sc["length"], rtol=0,
                               atol=1e-10 * scale * sc["length"])
    np.testing.assert_array_equal(r.te, r.deflections[:, 0])


@pytest.mark.parametrize("dof", [1, 3])
def test_the_builders_pair_runs_up_as_the_pair(dof):
    """Same ramp, same load step, same start: the Python loop over simulate on the TrainModel and the
    C++ run-up of the pair's Model agree in every sample to the integrator's accuracy."""
    s = gearcore.presets.paper().replace(dof=dof)
    t = gearcore.Drivetrain.from_system(s)
    y0 = np.array(gearcore._core.default_initial_state(s.model(1000.0)._core))
    perm, inv = (PERM, INV) if dof == 3 else ([0, 1], [0, 1])
    kw = dict(samples_per_period=8, load_steps=[(0.1, 0.9)], rtol=1e-11, atol=1e-13)
    r = gearcore.runup(t, 1000.0, 1400.0, 0.25, y0=y0[perm], **kw)
    p = gearcore.runup(s, 1000.0, 1400.0, 0.25, y0=y0, **kw)
    assert r.success and r.mesh_periods == 1 and r.teeth == s.Z1 and len(r.period_rpm) == len(p.period_rpm) > 100
    np.testing.assert_allclose(r.period_start, p.period_start, rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(r.period_rpm, p.period_rpm, rtol=1e-13)
    np.testing.assert_allclose(r.t, p.t, rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(r.y[:, inv], p.y, rtol=0, atol=1e-9 * np.abs(p.y).max())
    np.testing.assert_allclose(r.te, p.te, rtol=0, atol=1e-9 * np.abs(p.te).max())
    np.testing.assert_allclose(r.force, p.force, rtol=0, atol=1e-9 * np.abs(p.force).max())
    np.testing.assert_array_equal(r.contact, p.contact)
    np.testing.assert_allclose(r.natural_frequencies, p.natural_frequencies, rtol=1e-9)
    (a_rpm, a_ord, a), (b_rpm, b_ord, b) = r.waterfall(8), p.waterfall(8)
    np.testing.assert_allclose(a_rpm, b_rpm, rtol=1e-13)
    np.testing.assert_array_equal(a_ord, b_ord)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * np.abs(b).max())
    # The load step: the torques, so the mean mesh force, scaled from t = 0.1 s on (as the pair). (A
    # step to 0.7 makes the torsional response sensitive: rounding differences then grow to 1e-7.)
    assert r.settings["load_steps"] == [(0.1, 0.9)] and r.settings["mesh_periods"] == 1


def test_a_diverging_train_ends_where_the_pair_does():
    """A bound the response passes: status 1, the arrays up to the sample where the pair's run-up
    (integrator= with its bound, as for the pair) stops too."""
    s = gearcore.presets.paper()
    y0 = np.array(gearcore._core.default_initial_state(s.model(1000.0)._core))
    io = gearcore.IntegratorOptions(method="dop853", bound=1.6)
    r = gearcore.runup(gearcore.Drivetrain.from_system(s), 1000.0, 1400.0, 0.25, y0=y0[PERM], samples_per_period=8,
                       integrator=io)
    p = gearcore.runup(s, 1000.0, 1400.0, 0.25, y0=y0, samples_per_period=8, integrator=io)
    assert r.status == p.status == 1 and not r.success and "exceeds the bound 1.6" in r.message
    assert len(r.t) == len(p.t) > 0 and len(r.period_rpm) == len(p.period_rpm) and len(r.rpm) == len(r.t)
    np.testing.assert_allclose(r.te, p.te, rtol=0, atol=1e-9 * np.abs(p.te).max())


def test_the_contact_train_follows_the_ramp(contact_train):
    """The loaded contact's period is a pinion revolution: 23 mesh periods at one speed each, whose
    starts lie where the ramp's revolutions are whole and whose speed is the ramp's mean over them."""
    r0, r1, D, spp = 1000.0, 1150.0, 0.125, 4
    r = gearcore.runup(contact_train, r0, r1, D, samples_per_period=spp, rtol=1e-8, atol=1e-10)
    H = 23
    assert r.success and r.message == "The run-up finished successfully."
    assert r.mesh_periods == H and r.teeth == 23 and r.meshes == ["mesh pinion-gear"]
    n = len(r.period_rpm) // H
    assert n == math.floor(r0 / 60 * D + (r1 - r0) / 60 * D / 2) == 2 and len(r.t) == n * H * spp
    starts = r.period_start[::H]
    revs = (r0 * starts + (r1 - r0) * starts ** 2 / (2 * D)) / 60.0
    np.testing.assert_allclose(revs, np.arange(n), rtol=0, atol=1e-12)
    ends = np.append(starts[1:], 2 * D * (-r0 + math.sqrt(r0 ** 2 + 2 * (r1 - r0) / D * 60.0 * n)) / (2 * (r1 - r0)))
    ramp = lambda t: r0 + (r1 - r0) * t / D  # noqa: E731
    speed = r.period_rpm.reshape(n, H)
    np.testing.assert_allclose(speed, np.repeat((ramp(starts) + ramp(ends))[:, None] / 2, H, axis=1), rtol=1e-12)
    # Within a revolution the mesh periods are equal and the samples uniform at its speed.
    np.testing.assert_allclose(np.diff(r.t.reshape(n, H * spp), axis=1),
                               np.repeat(60.0 / speed[:, :1] / (H * spp), H * spp - 1, axis=1), rtol=1e-9)
    np.testing.assert_allclose(r.rpm, np.repeat(r.period_rpm, spp), rtol=0)
    assert np.all(np.isfinite(r.te)) and np.abs(r.te).max() < 1e-3 and r.force.max() > 0


def test_a_run_up_of_a_train_draws():
    import matplotlib
    matplotlib.use("Agg")
    t = gearcore.Drivetrain.from_system(gearcore.presets.paper())
    r = gearcore.runup(t, 1000.0, 1200.0, 0.1, samples_per_period=8)
    assert len(r.plot(block=8).axes) >= 3 and "mesh periods" in repr(r)


@pytest.mark.parametrize("args, kw, name", [
    ((0.0, 100.0, 1.0), {}, "rpm_from"), ((100.0, -1.0, 1.0), {}, "rpm_to"),
    ((100.0, 200.0, 0.0), {}, "duration"), ((100.0, 200.0, 1e-5), {}, "duration"),
    ((100.0, 200.0, 1e9), {}, "duration"),
    ((100.0, 200.0, 1.0), dict(samples_per_period=0), "samples_per_period"),
    ((100.0, 200.0, 1.0), dict(samples_per_period=10**5), "samples_per_period"),
    ((100.0, 200.0, 1.0), dict(load_steps=[(0.1,)]), "load_steps"),
    ((100.0, 200.0, 1.0), dict(load_steps=[(0.1, -1.0)]), "load_steps factor"),
    ((100.0, 200.0, 1.0), dict(y0=[1.0]), "y0"),
    ((100.0, 200.0, 1.0), dict(method="euler"), "method")])
def test_bad_input_before_any_integration(args, kw, name, monkeypatch):
    monkeypatch.setattr(module, "simulate", lambda *a, **k: pytest.fail("simulate was entered before the refusal"))
    with pytest.raises(ValueError, match=name):
        gearcore.runup(_two_stage(), *args, **kw)


def test_a_train_model_is_refused():
    m = gearcore.Drivetrain.from_system(gearcore.presets.paper()).model(1000.0)
    with pytest.raises(ValueError, match="system: a TrainModel has no speed in rpm"):
        gearcore.runup(m, 1000.0, 1100.0, 0.1)
    with pytest.raises(ValueError, match="system must be a gearcore.GearSystem"):
        gearcore.runup("paper", 1000.0, 1100.0, 0.1)
