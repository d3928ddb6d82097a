# Every analysis on gear trains (issue 29): a two-mesh reducer and a planetary stage through the
# builder. Exact invariants (the Lyapunov spectrum's sum is the Jacobian's constant trace, the Floquet
# multipliers' product exp(trace x period)), the core's response against the numpy reference, the paper
# preset through the builder against GearSystem's sweep, and the sweeps, continuation, census and basins.
import math

import numpy as np
import pytest

import gearcore
import train_reference



def two_mesh(te=6e-6):
    """motor - pinion1 | gear1 - pinion2 | gear2 - load: 20/40 and 20/30 teeth, harmonics (2, 1)."""
    t = gearcore.Drivetrain("two-mesh")
    t.add_body("motor", inertia=0.05)
    t.add_body("pinion1", mass=2.0, inertia=1e-3, dofs="y theta")
    t.add_body("gear1", mass=6.0, inertia=8e-3, dofs="y theta")
    t.add_body("pinion2", mass=2.0, inertia=1e-3, dofs="y theta")
    t.add_body("gear2", mass=4.0, inertia=3e-3, dofs="y theta")
    t.add_body("load", inertia=0.2)
    t.add_shaft("motor", "pinion1", stiffness=2e5, damping=5.0)
    t.add_shaft("gear1", "pinion2", stiffness=4e5, damping=5.0)
    t.add_shaft("gear2", "load", stiffness=6e5, damping=5.0)
    for body, k in (("pinion1", 3e8), ("gear1", 5e8), ("pinion2", 4e8), ("gear2", 5e8)):
        t.add_bearing(body, ky=k, cy=400.0)
    k1 = gearcore.Stiffness.rectangular(1.6, 4.4e8, 3.0e8)
    k2 = gearcore.Stiffness.rectangular(1.5, 5.2e8, 3.4e8)
    t.add_mesh("pinion1", "gear1", stiffness=k1, base_radii=(0.02, 0.04), pressure_angle_deg=0.0, teeth=(20, 40),
               backlash=30e-6, te_amplitude=te, damping_ratio=0.03)
    t.add_mesh("pinion2", "gear2", stiffness=k2, base_radii=(0.03, 0.045), pressure_angle_deg=0.0, side=-1,
               teeth=(20, 30), backlash=40e-6, te_amplitude=te, damping_ratio=0.03, phase=0.5)
    t.add_load("motor", power=20e3, law="constant_torque", base_speed_rpm=1500.0)
    t.add_load("load")
    return t


def torsional():
    """pinion | compound gear1+pinion2 | gear2, rotations only: 2 mesh coordinates (state dim 4)."""
    t = gearcore.Drivetrain("torsional two-mesh")
    t.add_body("pinion", inertia=1e-3)
    t.add_body("compound", inertia=1e-2)
    t.add_body("gear", inertia=4e-2)
    t.add_mesh("pinion", "compound", stiffness=gearcore.Stiffness.rectangular(1.6, 4.4e8, 3.0e8), base_radii=(0.02, 0.04),
               teeth=(20, 40), backlash=30e-6, te_amplitude=8e-6, damping_ratio=0.03)
    t.add_mesh("compound", "gear", stiffness=gearcore.Stiffness.rectangular(1.5, 5.2e8, 3.4e8), base_radii=(0.03, 0.045),
               teeth=(30, 45), backlash=40e-6, te_amplitude=5e-6, damping_ratio=0.04, phase=0.5)
    t.add_load("pinion", torque=40.0)
    t.add_load("gear")
    return t


def _run(f, *args, **kw):
    """The analysis (any state size: the Lyapunov QR runs at the train's)."""
    return f(*args, **kw)


def planetary():
    """The Lin & Parker stage (the preset's bodies, bearings and mesh geometry) with mesh stiffness
    variation, backlash, TE and damping per mesh added through add_mesh, and a torque through it."""
    p = gearcore.presets.drivetrain("planetary")
    t = gearcore.Drivetrain("planetary, nonlinear")
    t._bodies, t._frames = dict(p._bodies), dict(p._frames)
    t._springs = [s for s in p._springs if not s[0].startswith("mesh")]
    for i, m in enumerate(p._meshes):
        t.add_mesh(m.a, m.b, stiffness=gearcore.Stiffness.rectangular(1.6, 5.6e8, 4.1e8), base_radii=m.base_radii,
                   pressure_angle_deg=m.pressure_angle_deg, position_angle_deg=m.position_angle_deg, side=m.side,
                   internal=m.internal, teeth=m.teeth, backlash=20e-6, te_amplitude=3e-6, damping_ratio=0.03,
                   phase=0.4 * i)
    t.add_load("sun", torque=60.0)
    t.add_load("carrier")
    return t


@pytest.fixture(scope="module")
def trains():
    return {"two_mesh": (two_mesh(), 1200.0), "planetary": (planetary(), 2000.0), "torsional": (torsional(), 1500.0)}


def test_excitation_periods(trains):
    ex = trains["two_mesh"][0].excitation(1200.0)
    assert ex["harmonics"] == [2, 1] and ex["mesh_periods"] == 2
    assert ex["period_s"] == pytest.approx(2 * math.pi * 2 / (20 * 1200 * math.pi / 30), rel=1e-14)
    assert trains["planetary"][0].excitation(2000.0)["harmonics"] == [1] * 6


def test_response_matches_the_numpy_reference(trains):
    """Smooth waveforms, no TE and a start that keeps both meshes in contact (the reversed second
    stage on its back flank): scipy's DOP853 on the numpy rhs is then accurate to its tolerance (it
    has no events for the dead zone or stiffness jumps)."""
    t, rpm = trains["two_mesh"]
    m = t.model(rpm)
    meshes = m.meshes
    for mm, c in zip(meshes, (0.12, 0.08)):
        mm["stiffness"] = gearcore.Stiffness.fourier(mm["stiffness"].mean, cos=[c], sin=[0.05])
    m = m.replace(meshes=meshes, forcing=[])       # no TE: the static start stays in contact
    y0 = m.static_state()
    y0[1::2] += 0.005
    r = gearcore.simulate(m, transient=0, periods=2, samples_per_period=4, y0=y0, rtol=1e-12, atol=1e-13)
    ref = train_reference.simulate(m, y0, 2, 4, rtol=1e-12, atol=1e-13)
    assert (ref[:, 0] > 1.0).all() and (ref[:, 2] < -meshes[1]["half_backlash"]).all()   # in contact
    np.testing.assert_allclose(r.y, ref[:-1], rtol=0, atol=1e-9 * np.abs(ref).max())
    assert r.w3.tolist() == r.y[:, 0].tolist()


@pytest.mark.parametrize("name", ["torsional", "two_mesh", "planetary"])
def test_lyapunov_sum_is_the_mean_trace(trains, name):
    t, rpm = trains[name]
    m = t.model(rpm)
    spec = _run(gearcore.lyapunov, t, rpm=rpm, transient=10, periods=30)
    assert spec.exponents.size == m.dim
    assert abs(spec.exponents.sum() - m.jacobian_trace) < 1e-6 * abs(m.jacobian_trace)


@pytest.mark.parametrize("name", ["torsional", "two_mesh"])
def test_floquet_product_is_exp_trace_times_period(trains, name):
    t, rpm = trains[name]
    m = t.model(rpm)
    f = _run(gearcore.floquet, m, transient=300)
    assert f.converged
    assert abs(np.prod(f.multipliers).real / math.exp(m.jacobian_trace * m.period) - 1.0) < 1e-6


def test_sweeps_run_on_trains(trains):
    t, rpm = trains["two_mesh"]
    a = gearcore.bifurcation(t, "rpm", [900.0, 1200.0], transient=100, samples=32)
    m = t.model(rpm)
    b = gearcore.bifurcation(m, "Omega", [m.Omega], transient=100, samples=32)
    assert a.poincare.shape == (2, 32, m.dim) and b.poincare.shape == (1, 32, m.dim)
    assert a.coordinate("w3") == 0 and a.coordinate("pinion1.y") == 4
    assert a.settings["mesh_periods"] == 2 and a.settings["period_s"][1] == t.excitation(1200.0)["period_s"]
    assert gearcore.simulate(t, rpm=rpm, transient=0, periods=1).settings["mesh_periods"] == 2
    with pytest.raises(ValueError, match="param must be 'rpm'"):
        gearcore.bifurcation(t, "Omega", [1.0])
    with pytest.raises(ValueError, match="param must be 'Omega'"):
        gearcore.bifurcation(m, "Pm", [1.0])


def test_paper_through_the_builder_sweeps_as_gearsystem():
    s = gearcore.presets.paper()
    t = gearcore.Drivetrain.from_system(s)
    rpms = [1100.0, 1700.0]
    perm, inv = [4, 5, 0, 1, 2, 3], [2, 3, 4, 5, 0, 1]
    y0 = gearcore.model.static_state(s.model(1500.0))
    kw = dict(transient=1500, samples=32, method="dop853")
    a = gearcore.bifurcation(t, "rpm", rpms, y0=y0[perm], **kw)
    b = gearcore.bifurcation(s, "rpm", rpms, y0=y0, **kw)
    periodic = (b.period > 0) & (a.period == b.period)
    assert periodic.all()
    np.testing.assert_allclose(a.poincare[:, :, inv], b.poincare, rtol=0, atol=1e-10)


def test_census_and_basins_on_a_train(trains):
    t, rpm = trains["two_mesh"]
    c = gearcore.attractors(t, rpm=rpm, starts=2, transient=100, samples=32, lyapunov_periods=20)
    assert len(c.attractors) >= 1
    b = gearcore.basins(t, rpm=rpm, w3=(0.5, 2.5, 2), dw3=(-0.5, 0.5, 1), transient=100, samples=32,
                        lyapunov_periods=20)
    assert b.labels.size == 2


def test_continuation_on_a_train(trains):
    """Along the branch (in rpm of the drivetrain) each multipliers' product is exp(trace x period)
    at that point's speed and each state returns to itself after one period."""
    t, _ = trains["torsional"]
    r = _run(gearcore.continuation, t, "rpm", 1500.0, 1600.0, max_steps=8, extrema=False)
    assert r.values.size >= 5 and r.values.max() > 1500.0
    for rpm, mu, x in zip(r.values, r.multipliers, r.states):
        m = t.model(float(rpm))
        assert abs(np.prod(mu).real / math.exp(m.jacobian_trace * m.period) - 1.0) < 1e-6
        y = gearcore.simulate(m, transient=0, periods=1, samples_per_period=1, y0=x).y_final
        assert np.abs(y - x).max() < 1e-7 * max(1.0, np.abs(x).max())


def test_dynamic_factor_per_mesh(trains):
    """The paper's drive through the builder gives GearSystem's Kv and static force; a two-mesh train
    one Kv per mesh, each at least 1 with its TE."""
    s = gearcore.presets.paper()
    t = gearcore.Drivetrain.from_system(s)
    rpm = [1300.0, 1500.0]
    a = gearcore.dynamic_factor(t, rpm, transient=150, periods=10)
    with pytest.warns(UserWarning, match="kv_iso"):
        b = gearcore.dynamic_factor(s.replace(pair=None), rpm, transient=150, periods=10)
    np.testing.assert_allclose(a.kv[:, 0], b.kv, rtol=1e-9)
    np.testing.assert_allclose(a.static_force[:, 0], b.static_force, rtol=1e-12)
    t2, rpm2 = trains["two_mesh"]
    r = gearcore.dynamic_factor(t2, [rpm2], transient=100, periods=8)
    assert r.kv.shape == (1, 2) and np.all(r.kv >= 1.0) and r.meshes == ["mesh pinion1-gear1", "mesh pinion2-gear2"]
    assert r.static_force[0, 1] < 0 < r.static_force[0, 0]        # the reversed stage on its back flank


def test_regime_map_rows_are_the_sweeps_of_the_varied_train(trains):
    t, _ = trains["torsional"]
    xs, ys = [1400.0, 1600.0], [4e-6, 8e-6]
    kw = dict(transient=50, samples=32)
    r = gearcore.regime_map(t, ("rpm", xs), ("mesh1.te_amplitude", ys), poincare=True, progress=False, **kw)
    for j, y in enumerate(ys):
        b = gearcore.bifurcation(t.varied("mesh1.te_amplitude", y), "rpm", xs, **kw)
        np.testing.assert_array_equal(r.poincare[j], b.poincare)
        np.testing.assert_array_equal(r.period[j], b.period)
    with pytest.raises(ValueError, match="mesh<i>"):
        gearcore.regime_map(t, ("rpm", xs), ("mesh3.te_amplitude", ys), **kw)


def test_xarray_views_name_the_trains_coordinates(trains):
    pytest.importorskip("xarray")
    t, rpm = trains["torsional"]
    ds = gearcore.simulate(t, rpm=rpm, transient=0, periods=2).to_xarray()
    assert list(ds["state"].values) == ["mesh pinion-compound", "mesh pinion-compound'",
                                        "mesh compound-gear", "mesh compound-gear'"]
    b = gearcore.bifurcation(t, "rpm", [rpm], transient=10, samples=32).to_xarray()
    assert list(b["state"].values)[0] == "mesh pinion-compound"


@pytest.mark.parametrize("name", ["torsional", "planetary"])
def test_stroboscopic_map_of_a_train(trains, name):
    """The map's image is the response after one period; its Jacobian's determinant exp(trace x T)
    (the planetary stage's 34 x 34: log det -39.07)."""
    t, rpm = trains[name]
    m = t.model(rpm)
    x = m.static_state() + 0.01
    image, jac = gearcore.stroboscopic_map(t, x, rpm=rpm)
    y = gearcore.simulate(m, transient=0, periods=1, samples_per_period=1, y0=x).y_final
    np.testing.assert_allclose(image, y, rtol=0, atol=1e-8 * np.abs(y).max())
    sign, logdet = np.linalg.slogdet(jac)
    assert sign == 1.0 and abs(logdet - m.jacobian_trace * m.period) < 1e-6


@pytest.mark.parametrize("name", ["two_mesh", "planetary", "torsional"])
def test_core_rhs_of_the_built_trains_matches_the_reference(trains, name):
    t, rpm = trains[name]
    m = t.model(rpm)
    rng = np.random.default_rng(5)
    for _ in range(20):
        y, tau = 2.0 * rng.normal(size=m.dim), rng.uniform(0, 3 * m.period)
        ref = train_reference.rhs_at(m, tau, y)
        np.testing.assert_allclose(m.rhs_at(tau, y), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_folds_of_a_two_mesh_train_located_and_confirmed_by_sweeps(trains):
    """Continuation of the torsional two-mesh train in rpm turns twice (an S-shaped branch): two
    folds. Sweeps up and down confirm them independently: each follows its stable branch until that
    branch ends at its fold, so the up-sweep jumps between the grid speeds around the upper fold, the
    down-sweep around the lower one, and the two disagree only between the folds (hysteresis)."""
    t, _ = trains["torsional"]
    r = gearcore.continuation(t, "rpm", 1360.0, 1400.0, max_steps=80)
    folds = sorted(float(s.value) for s in r.points("fold"))
    assert len(folds) == 2 and 0.1 < folds[1] - folds[0] < 5.0
    lo, hi = folds
    rpms = np.linspace(1372.0, 1384.0, 13)  # 1 rpm apart, the folds between 1377 and 1379
    kw = dict(transient=300, samples=16, max_period=8, method="dop853")
    up = gearcore.bifurcation(t, "rpm", rpms, start="up", **kw)
    down = gearcore.bifurcation(t, "rpm", rpms, start="down", **kw)
    assert (up.period == 1).all() and (down.period == 1).all()
    w_up = np.asarray(up.poincare)[:, 0, 0]
    w_down = np.asarray(down.poincare)[:, 0, 0]
    apart = np.abs(w_up - w_down) > 1e-3
    assert apart.any() and (rpms[apart] > lo).all() and (rpms[apart] < hi).all()
    jump_up = np.argmax(np.abs(np.diff(w_up)))
    jump_down = np.argmax(np.abs(np.diff(w_down)))
    assert rpms[jump_up] < hi < rpms[jump_up + 1]
    assert rpms[jump_down] < lo < rpms[jump_down + 1]
