# Tests of Drivetrain.model (the reduction to a TrainModel): the paper's drive through the builder gives
# GearSystem.model's equations, the linearised train has the builder's modes, the equations equal the
# physical ones evaluated in the bodies' coordinates (an independent route), the common period, exact
# rescaling with Omega, and the refusals.
import math

import numpy as np
import pytest

import gearcore
import train_reference


def _paper_rhs(system, rpm, seed):
    """Largest relative difference of the builder's rhs and GearSystem.model's at random states."""
    t = gearcore.Drivetrain.from_system(system)
    m, g = t.model(rpm), system.model(rpm)
    assert m.Omega == pytest.approx(g.Omega, rel=1e-15)
    # GearSystem's state (w1, w1', w2, w2', w3, w3') is the train's (mesh, pinion.y, gear.y) reordered.
    perm = [4, 5, 0, 1, 2, 3] if g.dof == 3 else [0, 1]
    rng = np.random.default_rng(seed)
    err = 0.0
    for _ in range(40):
        y, tau = 2.0 * rng.normal(size=g.dim), rng.uniform(0, 60)
        ours = np.empty(g.dim)
        ours[perm] = train_reference.rhs_at(m, tau, y[perm])
        ref = g.rhs(tau, y)
        err = max(err, np.abs(ours - ref).max() / max(1.0, np.abs(ref).max()))
    return err, m, g


@pytest.mark.parametrize("changes", [{}, {"dof": 1}, {"te_amplitude": 2e-5, "harmonic_force": 300.0},
                                     {"adhesion": gearcore.Adhesion(creep=0.004)},
                                     {"motor_law": "traction", "base_speed_rpm": 1200.0}])
def test_paper_through_the_builder(changes):
    system = gearcore.presets.paper().replace(**changes)
    for rpm in (700.0, 1900.0):
        err, m, g = _paper_rhs(system, rpm, seed=int(rpm))
        assert err < 1e-12
        assert abs(m.jacobian_trace - g.jacobian_trace) < 1e-12


@pytest.mark.parametrize("name", ["two_stage", "planetary", "idler"])
def test_linearised_train_has_the_builders_modes(name):
    t = gearcore.presets.drivetrain(name)
    _, B = t.model(1000.0).linear_matrices()
    lam = np.linalg.eigvals(B)
    assert np.abs(lam.imag).max() < 1e-9 * np.abs(lam).max()
    f = np.sort(np.sqrt(lam.real)) * t.scales()["frequency"] / (2 * math.pi)
    fm = t.modes().frequencies
    fm = fm[fm > 0]
    np.testing.assert_allclose(f, fm, rtol=1e-9)


def _loaded_two_stage():
    t = gearcore.presets.drivetrain("two_stage")
    pair = t._meshes[0]
    t._meshes[0] = type(pair)(**{**pair.__dict__, "backlash": 40e-6, "te_amplitude": 8e-6, "phase": 0.3})
    pair = t._meshes[1]
    t._meshes[1] = type(pair)(**{**pair.__dict__, "backlash": 60e-6, "te_amplitude": 5e-6})
    t.add_load("motor", power=18.5e3, harmonic_torque=4.0)
    t.add_load("machine")
    return t


def test_equations_equal_the_physical_ones():
    """The reduced rhs against M x'' = F - C_s x' - K_s x - sum G^T F_m in the bodies' coordinates."""
    t = _loaded_two_stage()
    rpm = 1480.0
    m = t.model(rpm)
    M, C, K = t.matrices()
    idx, n = t._index()
    G = t._mesh_gradients(idx, n)
    Cs = C - sum(mm.damping * np.outer(g, g) for mm, g in zip(t._meshes, G))
    Ks = K - sum(mm.stiffness * np.outer(g, g) for mm, g in zip(t._meshes, G))
    lam, V = np.linalg.eigh(np.linalg.solve(np.sqrt(M), np.linalg.solve(np.sqrt(M), K).T))
    N = np.linalg.solve(np.sqrt(M), V[:, :1])            # the rigid rotation (lam[0] = 0)
    r1 = t._meshes[0].base_radii[0]          # rotations are arcs at the first base radius
    L = np.array([np.eye(n)[t.dofs.index(s)] * (r1 if s.endswith("theta") else 1.0) for s in m.labels[2:]])
    S = np.vstack([G, L, (M @ N).T])
    sc = t.scales()
    b, wn = sc["length"], sc["frequency"]
    ex = t.excitation(rpm)
    w_ref = 2 * math.pi * rpm / 60
    assert ex["harmonics"] == [79, 19] and ex["period_s"] == pytest.approx(2 * math.pi * 79 / (21 * w_ref), rel=1e-12)
    # loads: the motor's P / w; the machine balances it (power in = power out at the machine's speed)
    T_motor = 18.5e3 / w_ref
    speed_machine = 21 / 79 * 19 / 73
    rng = np.random.default_rng(7)
    for _ in range(20):
        y, tau = rng.normal(size=m.dim), rng.uniform(0, 3 * m.period)
        t_s = tau / wn
        Q, Qd = y[0::2] * b, y[1::2] * b * wn
        e = np.zeros(n - 1)
        ed = np.zeros(n - 1)
        edd = np.zeros(n - 1)
        for i, (mm, h) in enumerate(zip(t._meshes, ex["harmonics"])):
            th = h * ex["frequency"] * t_s + mm.phase
            w = h * ex["frequency"]
            e[i], ed[i], edd[i] = (mm.te_amplitude * math.cos(th), -w * mm.te_amplitude * math.sin(th),
                                   -w * w * mm.te_amplitude * math.cos(th))
        x = np.linalg.solve(S, np.concatenate([Q + e, [0.0]]))
        xd = np.linalg.solve(S, np.concatenate([Qd + ed, [0.0]]))
        F = np.zeros(n)
        F[t.dofs.index("motor.theta")] = T_motor + 4.0 * math.cos(ex["frequency"] * 79 * t_s)
        F[t.dofs.index("machine.theta")] = -T_motor / speed_machine
        for mm, g, i in zip(t._meshes, G, range(2)):
            k = mm.stiffness
            q = g @ x - e[i]
            fq = train_reference.deadzone(q, mm.backlash)
            F -= g * (mm.damping * (g @ xd - ed[i]) + k * fq)
        xdd = np.linalg.solve(M, F - Cs @ xd - Ks @ x)
        xdd -= N @ np.linalg.solve(N.T @ M @ N, N.T @ M @ xdd)   # the rigid acceleration is not in z
        zdd = (S @ xdd)[: n - 1]
        Qdd = (zdd - edd) / (b * wn ** 2)
        ours = train_reference.rhs_at(m, tau, y)[1::2]
        np.testing.assert_allclose(ours, Qdd, rtol=1e-9, atol=1e-9 * np.abs(Qdd).max())


def test_replace_omega_equals_the_model_at_another_speed():
    """With speed-independent loads, model(rpm2) is model(rpm1).replace(Omega=...) (the TE forcing's
    Omega^1 and Omega^2 parts follow exactly)."""
    t = gearcore.presets.drivetrain("two_stage")
    t._meshes[0] = type(t._meshes[0])(**{**t._meshes[0].__dict__, "te_amplitude": 8e-6, "backlash": 4e-5})
    t.add_load("motor", torque=120.0)
    t.add_load("machine")
    m1, m2 = t.model(1000.0), t.model(1700.0)
    r = m1.replace(Omega=m2.Omega)
    for (k, fc, fs), (k2, gc, gs) in zip(r.harmonics(), m2.harmonics()):
        assert k == k2
        np.testing.assert_allclose(fc, gc, rtol=1e-13, atol=1e-13 * np.abs(gc).max())
        np.testing.assert_allclose(fs, gs, rtol=1e-13, atol=1e-13 * np.abs(gs).max())
    np.testing.assert_allclose(r.f0, m2.f0, rtol=1e-13)


def test_refusals():
    t = gearcore.Drivetrain()                            # power split over two idlers: a loop
    for name in ("a", "i1", "i2", "b"):
        t.add_body(name, inertia=1.0)
    for x, y in (("a", "i1"), ("i1", "b"), ("a", "i2"), ("i2", "b")):
        t.add_mesh(x, y, stiffness=1e8, base_radii=(0.05, 0.05), teeth=(20, 20))
    with pytest.raises(ValueError, match="closed loop"):
        t.model(1000.0)
    t = gearcore.Drivetrain()
    t.add_body("a", inertia=1.0)
    t.add_body("b", inertia=2.0)
    t.add_bearing("a", ctheta=3.0)                       # a damper to ground on a free rotation
    t.add_mesh("a", "b", stiffness=1e8, base_radii=(0.05, 0.1), teeth=(20, 40))
    with pytest.raises(ValueError, match="C N"):
        t.model(1000.0)
    t = gearcore.Drivetrain()
    t.add_body("a", inertia=1.0)
    t.add_body("b", inertia=2.0)
    t.add_mesh("a", "b", stiffness=1e8, base_radii=(0.05, 0.1))
    with pytest.raises(ValueError, match="teeth"):
        t.model(1000.0)
    with pytest.raises(ValueError, match="law"):
        t.add_load("a", power=1e3, law="traction")
    t.add_load("b")
    with pytest.raises(ValueError, match="balance"):
        t.add_load("a")
    with pytest.raises(ValueError, match="backlash"):
        t.add_mesh("a", "b", stiffness=1e8, base_radii=(0.05, 0.1), backlash=0.0)


def test_matrix_form_of_the_paper_drive():
    """The paper's drive written as matrices (Drivetrain.from_matrices) gives GearSystem.model's rhs."""
    s = gearcore.presets.paper().replace(te_amplitude=2e-5)
    rpm = 1300.0
    T1, _ = s.torques(rpm)
    t = gearcore.Drivetrain.from_matrices(
        np.diag([s.m1, s.I1, s.m2, s.I2]), np.diag([s.c1, 0.0, s.c2, 0.0]), np.diag([s.k1, 0.0, s.k2, 0.0]),
        meshes=[dict(gradient=[1.0, s.R1, -1.0, s.R2], stiffness=s.mesh_stiffness, order=s.Z1, backlash=s.backlash,
                     te_amplitude=s.te_amplitude, damping_ratio=s.mesh_damping_ratio, mass=s.equivalent_mass)],
        forces=[0.0, T1, 0.0, T1 * s.R2 / s.R1], labels=["pinion.y", "pinion.theta", "gear.y", "gear.theta"])
    m, g = t.model(rpm), s.model(rpm)
    assert m.labels == ["mesh 1", "pinion.y", "gear.y"] and m.Omega == pytest.approx(g.Omega, rel=1e-15)
    rng = np.random.default_rng(3)
    for _ in range(30):
        y, tau = 2.0 * rng.normal(size=6), rng.uniform(0, 60)
        ours = np.empty(6)
        ours[[4, 5, 0, 1, 2, 3]] = train_reference.rhs_at(m, tau, y[[4, 5, 0, 1, 2, 3]])
        np.testing.assert_allclose(ours, g.rhs(tau, y), rtol=1e-12, atol=1e-12)
    assert gearcore.simulate(t, rpm=rpm, transient=0, periods=1).success     # analyses take it
    with pytest.raises(ValueError, match="gradient"):
        gearcore.Drivetrain.from_matrices(np.eye(2), np.zeros((2, 2)), np.zeros((2, 2)),
                                          meshes=[dict(gradient=[1.0], stiffness=1.0, order=1)])
