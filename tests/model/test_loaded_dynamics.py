# Tests of the loaded tooth contact in the dynamics (issue 30): a mesh whose stiffness and
# transmission error come from gearcore.mesh.loaded_contact, over one pinion revolution where the
# teeth differ. The TE Fourier series' forcing against its closed form -e'' (a torsional pair), the
# series against the sinusoid it replaces, the loaded route against the paper model's response, and
# the cracked pair's response: shaft-order sidebands and the condition indicators' rise.
import dataclasses
import math

import numpy as np
import pytest

import gearcore
from gearcore.mesh import RootCrack, ToothErrors, condition_indicators, loaded_contact
from gearcore.model.loaded_mesh import loaded_mesh

RPM = 500.0


def _with_mesh(train, **changes):
    train._meshes[0] = dataclasses.replace(train._meshes[0], **changes)
    return train


def test_te_fourier_forcing_is_minus_e_second_derivative():
    """Torsional pair (no other stiffness or damping): the mesh coordinate is q = delta - e, so the
    TE enters as -e'' alone: sum_h (h Omega)^2 (c_h cos(h x) + s_h sin(h x)) / b, x = Omega tau + phase."""
    system = gearcore.presets.paper().replace(dof=1, te_amplitude=0.0)
    c, s = np.array([3e-6, 0.0, 1e-6, 2e-7]), np.array([-1e-6, 5e-7, 0.0, 4e-7])
    base = _with_mesh(gearcore.Drivetrain.from_system(system), cycles=23, phase=0.4)
    forced = _with_mesh(gearcore.Drivetrain.from_system(system), cycles=23, phase=0.4, te_fourier=(c, s))
    ex = forced.excitation(RPM)
    assert ex["harmonics"] == [1] and ex["mesh_periods"] == 23
    assert ex["period_s"] == pytest.approx(23 * 2 * math.pi / ex["mesh_frequencies"][0], rel=1e-14)
    m0, m1 = base.model(RPM), forced.model(RPM)
    W, b = m1.Omega, system.backlash
    assert W == pytest.approx(system.Omega(RPM) / 23, rel=1e-12)
    rng = np.random.default_rng(3)
    for _ in range(20):
        tau, y = rng.uniform(0, 3 * m1.period), rng.normal(size=2)
        h = np.arange(1, 5)
        x = h * (W * tau + 0.4)
        expected = np.sum((h * W) ** 2 * (c * np.cos(x) + s * np.sin(x))) / b
        got = m1.rhs_at(tau, y) - m0.rhs_at(tau, y)
        assert got[0] == 0.0
        assert got[1] == pytest.approx(expected, rel=1e-10, abs=1e-12 * abs(expected).max())


def test_one_term_series_is_the_sinusoid():
    """te_fourier = ([a], [0]) over one mesh cycle is te_amplitude = a (3 DOF: the B E and A E' parts too)."""
    system = gearcore.presets.paper()
    a = system.te_amplitude
    t0 = gearcore.Drivetrain.from_system(system)
    t1 = _with_mesh(gearcore.Drivetrain.from_system(system), te_amplitude=0.0, te_fourier=([a], [0.0]))
    m0, m1 = t0.model(RPM), t1.model(RPM)
    rng = np.random.default_rng(5)
    for _ in range(20):
        tau, y = rng.uniform(0, 10), rng.normal(size=m0.dim)
        np.testing.assert_allclose(m1.rhs_at(tau, y), m0.rhs_at(tau, y), rtol=1e-12, atol=1e-12)


def test_loaded_route_reproduces_the_pair_model():
    """No modification, no error (and no extended contact, so the loaded stiffness is the energy
    method's and e = te - W / k vanishes): the train built from the contact, given the paper's
    sinusoidal TE, follows GearSystem.model's response with that stiffness table."""
    contact = loaded_contact(gearcore.paper_pair(), points=64, extended_contact=False)
    assert np.abs(contact.stiffness / contact.secant - 1.0).max() < 1e-12
    mesh = loaded_mesh(contact)
    assert not np.any(mesh["te_fourier"][0]) and not np.any(mesh["te_fourier"][1])
    paper = gearcore.presets.paper()
    system = paper.replace(mesh_stiffness=contact.to_stiffness())
    train = gearcore.Drivetrain.from_system(system.replace(te_amplitude=0.0), contact).varied(
        "mesh1.te_amplitude", paper.te_amplitude)
    rpm = 1500.0
    g, m = system.model(rpm), train.model(rpm)
    perm = [4, 5, 0, 1, 2, 3]      # (w1, w1', w2, w2', w3, w3') is the train's (mesh, pinion.y, gear.y)
    y0 = np.zeros(6)
    y0[4] = 1.0
    a = gearcore.simulate(g, transient=20, periods=10, samples_per_period=8, y0=y0)
    b = gearcore.simulate(m, transient=20, periods=10, samples_per_period=8, y0=y0[perm])
    assert np.abs(a.y).max() > 1.0
    assert np.abs(a.y[:, perm] - b.y).max() < 1e-6


def test_loaded_mesh_excitation_is_the_geometric_te():
    """e = te - W / k_t: with a pitch error the series reconstructs it (all its lines kept), and the
    quasi-static deflection W / k_t + e is the loaded TE."""
    pair = gearcore.paper_pair()
    errors = ToothErrors(23, single_pitch=[4e-6, -4e-6] + [0.0] * 21)
    contact = loaded_contact(pair, points=16, pinion_errors=errors, extended_contact=False)
    assert contact.cycles == 23
    n = contact.te.size
    mesh = loaded_mesh(contact, harmonics=n // 2 - 1)
    c, s = mesh["te_fourier"]
    e = contact.te - contact.load / contact.stiffness
    h = np.arange(1, c.size + 1)
    x = np.outer(contact.phase, h)
    rebuilt = e.mean() + np.cos(x) @ c + np.sin(x) @ s
    # The omitted Nyquist line is all that is left.
    nyq = np.fft.rfft(e)[-1].real / n
    np.testing.assert_allclose(rebuilt + nyq * np.cos(np.pi * np.arange(n)), e, atol=1e-9 * np.abs(e).max())
    assert np.abs(e).max() > 1e-7      # the pitch error is there
    # The line at shaft order 1 (one pinion revolution) is not a mesh harmonic.
    assert math.hypot(c[0], s[0]) > 1e-3 * np.abs(e).max()


def _response(faults, revolutions=4):
    system = gearcore.presets.paper().replace(te_amplitude=0.0, dof=1)
    contact = loaded_contact(gearcore.paper_pair(), points=16, cycles=23, faults=faults, extended_contact=False)
    train = gearcore.Drivetrain.from_system(system, contact)
    r = gearcore.simulate(train, rpm=RPM, transient=4, periods=revolutions, samples_per_period=23 * 8)
    assert r.settings["mesh_periods"] == 23 and (r.contact == 1).all()
    return r.y[:, 0]


def test_cracked_tooth_gives_shaft_order_sidebands():
    """Spectrum of the dynamic TE over 4 pinion revolutions (bin 4 k = shaft order k): a cracked
    pinion tooth puts lines at orders 22, 24 (around the mesh order 23) and 1; a healthy pair's
    response repeats every mesh cycle, with nothing there but the transient's remains."""
    rev = 4
    healthy, cracked = _response([]), _response([RootCrack("pinion", 0, 4e-3)])
    for q, low in ((healthy, False), (cracked, True)):
        spec = np.abs(np.fft.rfft(q)) / q.size
        side = (spec[22 * rev] + spec[24 * rev]) / spec[23 * rev]
        shaft = spec[rev] / spec[23 * rev]
        if low:
            assert side > 5e-3 and shaft > 5e-3
        else:
            assert side < 1e-6 and shaft < 1e-6


def test_condition_indicators_rise_with_a_crack():
    """Kurtosis and FM4 (Stewart) of the simulated dynamic TE rise with a root crack (the same small
    seeded measurement noise on both: a healthy pair's difference signal is then noise, FM4 ~ 3)."""
    rev = 4
    out = {}
    for name, faults in (("healthy", []), ("cracked", [RootCrack("pinion", 0, 4e-3)])):
        q = _response(faults, rev)
        noise = 1e-4 * q.std() * np.random.default_rng(1).normal(size=q.size)
        out[name] = condition_indicators(q + noise, 23, revolutions=rev)
    assert 2.5 < out["healthy"]["fm4"] < 3.5
    assert out["cracked"]["fm4"] > 1.5 * out["healthy"]["fm4"]
    assert out["cracked"]["kurtosis"] > out["healthy"]["kurtosis"]
    assert out["cracked"]["rms"] > out["healthy"]["rms"]


def _orbit_response(faults, rpm=1500.0, revolutions=4):
    """The 3-DOF pair's steady response over ``revolutions`` pinion revolutions, started on its
    periodic orbit (Floquet shooting on the propagator): the bearing modes need no settling."""
    system = gearcore.presets.paper().replace(te_amplitude=0.0)
    contact = loaded_contact(gearcore.paper_pair(), points=16, cycles=23, faults=faults, extended_contact=False)
    model = gearcore.Drivetrain.from_system(system, contact).model(rpm)
    orbit = gearcore.floquet(model, transient=2, method="propagator")
    assert orbit.status == "ok" and orbit.stable
    r = gearcore.simulate(model, y0=orbit.orbit, transient=0, periods=revolutions, samples_per_period=23 * 8,
                          method="propagator")
    assert model.labels == ["mesh pinion-gear", "pinion.y", "gear.y"] and (r.contact == 1).all()
    # The orbit repeats: the state after the revolutions is where they began.
    np.testing.assert_allclose(r.y_final, orbit.orbit, atol=1e-10 * np.abs(orbit.orbit).max())
    return r.y[:, 0::2]


def test_cracked_tooth_sidebands_on_the_lateral_torsional_pair():
    """The 3-DOF pair (mesh deflection and both bearings' lateral motion): a cracked pinion tooth
    puts lines at shaft orders 22, 24 and 1 in the dynamic TE and in each bearing's motion; the
    healthy pair's orbit repeats every mesh cycle (lines at rounding level); kurtosis and FM4 of the
    dynamic TE rise with the crack."""
    rev = 4
    healthy, cracked = _orbit_response([], revolutions=rev), _orbit_response([RootCrack("pinion", 0, 4e-3)],
                                                                               revolutions=rev)
    for q, low in ((healthy, False), (cracked, True)):
        for j in range(3):
            spec = np.abs(np.fft.rfft(q[:, j])) / q.shape[0]
            side = (spec[22 * rev] + spec[24 * rev]) / spec[23 * rev]
            if low:
                assert side > 2e-3, (j, side)
            else:
                assert side < 1e-9 and spec[rev] / spec[23 * rev] < 1e-9, (j, side)
        spec = np.abs(np.fft.rfft(q[:, 0])) / q.shape[0]
        assert (spec[rev] / spec[23 * rev] > 5e-3) == low
    noise = np.random.default_rng(1).normal(size=healthy.shape[0])
    ci = {name: condition_indicators(q[:, 0] + 1e-4 * q[:, 0].std() * noise, 23, revolutions=rev)
          for name, q in (("healthy", healthy), ("cracked", cracked))}
    assert 2.5 < ci["healthy"]["fm4"] < 3.5
    assert ci["cracked"]["fm4"] > 1.5 * ci["healthy"]["fm4"]
    assert ci["cracked"]["kurtosis"] > ci["healthy"]["kurtosis"]


def test_refusals():
    system = gearcore.presets.paper()
    t = gearcore.Drivetrain()
    t.add_body("p", inertia=0.01)
    t.add_body("g", inertia=0.1)
    with pytest.raises(ValueError, match="cycles"):
        t.add_mesh("p", "g", stiffness=1e8, base_radii=(0.05, 0.1), cycles=0)
    with pytest.raises(ValueError, match="te_fourier"):
        t.add_mesh("p", "g", stiffness=1e8, base_radii=(0.05, 0.1), te_fourier=([1e-6, 0.0], [0.0]))
    with pytest.raises(ValueError, match="te_fourier"):
        t.add_mesh("p", "g", stiffness=1e8, base_radii=(0.05, 0.1), te_fourier=([np.nan], [0.0]))
    with pytest.raises(ValueError, match="contact"):
        gearcore.Drivetrain.from_system(system, contact="not a contact")
    other = gearcore.GearPair(gearcore.Gear(teeth=20, module=8e-3, face_width=0.08, bore_radius=0.02),
                              gearcore.Gear(teeth=40, module=8e-3, face_width=0.08, bore_radius=0.04))
    with pytest.raises(ValueError, match="contact"):
        gearcore.Drivetrain.from_system(system, loaded_contact(other, points=16))
    with pytest.raises(ValueError, match="harmonics"):
        loaded_mesh(loaded_contact(gearcore.paper_pair(), points=16), harmonics=8)


def test_a_drive_file_with_contact_sections_runs_on_the_loaded_contact(tmp_path):
    """Drive.dynamics(): the file's [mesh_relief] and [mesh_errors] give the train of the loaded
    contact (period one pinion revolution, the grade-6 pitch errors' shaft-order lines in its TE),
    a file without them the GearSystem itself."""
    path = tmp_path / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text()
                    + "\n[mesh_relief]\npinion_tip = 4e-5\npinion_tip_start_roll_deg = 23.0\n"
                    + "\n[mesh_errors]\npinion_grade = 6\nseed = 3\n")
    drive = gearcore.config.load_drive(path)
    assert drive.has_contact_sections
    train = drive.dynamics(points=16)
    contact = drive.loaded_contact(points=16)
    assert contact.cycles == 23
    ex = train.excitation(1500.0)
    assert ex["mesh_periods"] == 23 and ex["period_s"] == pytest.approx(60.0 / 1500.0, rel=1e-12)
    mesh = train._meshes[0]
    assert mesh.cycles == 23 and mesh.waveform.mean == pytest.approx(contact.stiffness.mean(), rel=1e-12)
    c, s = mesh.te_fourier
    e = contact.te - contact.load / contact.stiffness
    assert math.hypot(c[0], s[0]) == pytest.approx(2 * abs(np.fft.rfft(e)[1]) / e.size, rel=1e-12)
    assert math.hypot(c[0], s[0]) > 1e-8          # grade 6: about a micrometre of pitch deviation
    r = gearcore.simulate(train, rpm=1500.0, transient=1, periods=1, samples_per_period=23 * 4)
    assert r.success and r.settings["mesh_periods"] == 23
    plain = gearcore.presets.paper_drive()
    assert not plain.has_contact_sections and plain.dynamics() is plain.system
