# Tests of drivetrain files (gearcore.load_drivetrain) and the drivetrain presets: the planetary
# preset is Lin & Parker's stage (their frequencies), a file gives the same matrices as the same
# train built in Python, a mesh given by its gears takes the energy method's mean stiffness, and
# every bad entry is refused naming its table, number and key.
import math

import numpy as np
import pytest

import gearcore
from gearcore.io.drivetrain_file import drivetrain_from_dict, is_drivetrain_file, tomllib

LP_3 = sorted([0.0, 1475.7, 1930.3, 2658.3, 7462.8, 11775.3]
              + 2 * [743.2, 1102.4, 1896.0, 2276.4, 6986.3, 9647.9])


def test_planetary_preset_is_lin_and_parkers_stage():
    f = gearcore.presets.drivetrain("planetary").modes().frequencies
    assert np.array_equal(np.round(f[1:], 1), np.round(LP_3[1:], 1))


@pytest.mark.parametrize("name", sorted(gearcore.presets.DRIVETRAINS))
def test_every_preset_loads_and_its_modes_are_mass_orthonormal(name):
    t = gearcore.presets.drivetrain(name)
    M, C, K = t.matrices()
    assert np.allclose(K, K.T) and np.allclose(C, C.T)
    modes = t.modes()
    assert np.allclose(modes.shapes.T @ M @ modes.shapes, np.eye(M.shape[0]), atol=1e-8)
    # Free trains (no torsion to the ground) keep one rigid rotation, at 0 Hz.
    assert (modes.frequencies[0] == 0.0) == (name in ("planetary", "two_stage", "locomotive"))


def test_a_file_equals_the_same_train_built_in_python():
    data = tomllib.loads("""
[drivetrain]
name = "two inertias and a pair"
[[body]]
name = "motor"
inertia = 2.0
[[body]]
name = "pinion"
mass = 10.0
inertia = 0.02
dofs = "y theta"
[[body]]
name = "gear"
mass = 40.0
inertia = 0.5
dofs = "x y theta"
[[shaft]]
between = ["motor", "pinion"]
stiffness = 3e5
damping = 5.0
[[bearing]]
body = "pinion"
ky = 1e9
[[bearing]]
body = "gear"
kx = 2e9
ky = 1e9
cy = 100.0
[[mesh]]
between = ["pinion", "gear"]
stiffness = 5e8
base_radii = [0.05, 0.15]
pressure_angle_deg = 20.0
position_angle_deg = 30.0
""")
    assert is_drivetrain_file(data)
    a = drivetrain_from_dict(data)
    b = gearcore.Drivetrain("two inertias and a pair")
    b.add_body("motor", inertia=2.0)
    b.add_body("pinion", mass=10.0, inertia=0.02, dofs="y theta")
    b.add_body("gear", mass=40.0, inertia=0.5, dofs="x y theta")
    b.add_shaft("motor", "pinion", stiffness=3e5, damping=5.0)
    b.add_bearing("pinion", ky=1e9)
    b.add_bearing("gear", kx=2e9, ky=1e9, cy=100.0)
    b.add_mesh("pinion", "gear", stiffness=5e8, base_radii=(0.05, 0.15), pressure_angle_deg=20.0,
               position_angle_deg=30.0)
    for x, y in zip(a.matrices(), b.matrices()):
        assert np.array_equal(x, y)
    assert a.dofs == b.dofs


def test_a_mesh_given_by_its_gears_takes_the_energy_methods_mean_stiffness():
    t = gearcore.presets.drivetrain("locomotive")
    pair = gearcore.paper_pair(nominal_load=55229.0)
    k = gearcore.mesh_stiffness(pair, load=55229.0).mean
    _, _, K = t.matrices()
    i = t.dofs.index("pinion.y")
    # The mesh is the only spring on pinion.y besides its bearing (4.5e9 N/m).
    assert K[i, i] == pytest.approx(4.5e9 + k, rel=1e-12)
    j = t.dofs.index("pinion.theta")
    assert K[j, j] == pytest.approx(5e6 + k * pair.pinion.base_radius ** 2, rel=1e-12)


@pytest.mark.parametrize("text, match", [
    ('[[body]]\nname = "a"\ninertia = 1.0\ncolour = 1', r"\[\[body\]\] 1 colour: unknown key"),
    ('[[body]]\ninertia = 1.0', r"\[\[body\]\] 1 name: missing"),
    ('[[body]]\nname = "a"\ninertia = "heavy"', r"\[\[body\]\] 1 inertia: must be a finite number"),
    ('[[body]]\nname = "a"\ninertia = inf', r"\[\[body\]\] 1 inertia: must be a finite number"),
    ('[[body]]\nname = "a"\ninertia = 1.0\n[[shaft]]\nbetween = ["a", "b"]\nstiffness = 1.0',
     r"\[\[shaft\]\] 1: b: no body named 'b'"),
    ('[[body]]\nname = "a"\ninertia = 1.0\n[[body]]\nname = "b"\ninertia = 1.0\n[[mesh]]\n'
     'between = ["a", "b"]\nbase_radii = [0.1, 0.1]', r"\[\[mesh\]\] 1: give stiffness and base_radii"),
    ('[[body]]\nname = "a"\ninertia = 1.0\n[[body]]\nname = "b"\ninertia = 1.0\n[[mesh]]\n'
     'between = ["a", "b"]\nstiffness = 1e8\nbase_radii = [0.1, 0.1]\nside = 2',
     r"\[\[mesh\]\] 1: side must be \+1 or -1"),
    ('[gearbox]\nx = 1', r"gearbox: unknown table"),
    ('[drivetrain]\nname = "empty"', r"needs at least one body"),
])
def test_bad_entries_are_refused_naming_table_number_and_key(text, match):
    with pytest.raises(ValueError, match=match):
        drivetrain_from_dict(tomllib.loads(text))


def test_load_drivetrain_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such drivetrain file"):
        gearcore.load_drivetrain(tmp_path / "none.toml")
    with pytest.raises(ValueError, match="path must be a file path"):
        gearcore.load_drivetrain(123)
    bad = tmp_path / "bad.toml"
    bad.write_text("[[body]\n")
    with pytest.raises(ValueError, match="not valid TOML"):
        gearcore.load_drivetrain(bad)
    with pytest.raises(ValueError, match="is a folder"):
        gearcore.load_drivetrain(tmp_path)
    with pytest.raises(ValueError, match="name must be one of"):
        gearcore.presets.drivetrain_file("nope")


def test_the_idler_reverses_the_gear():
    # The rigid motion of an idler train (no ground torsion): pinion and gear turn the same way.
    data = tomllib.loads(gearcore.presets.drivetrain_file("idler").read_text().replace("ktheta", "# ktheta"))
    t = drivetrain_from_dict(data)
    modes = t.modes()
    assert modes.frequencies[0] == 0.0
    v = modes.shapes[:, 0]
    th = {b: v[t.dofs.index(f"{b}.theta")] for b in ("pinion", "idler", "gear")}
    assert th["pinion"] * th["idler"] < 0 < th["pinion"] * th["gear"]
    # Base radii set the speed ratio: theta_gear / theta_pinion = r_b,pinion / r_b,gear = 20 / 47.
    assert th["gear"] / th["pinion"] == pytest.approx(20 / 47, rel=1e-9)
    assert math.isclose(sum(modes.kinetic[b][0] for b in th), 1.0, rel_tol=1e-12)


def test_a_file_with_loads_and_nonlinear_mesh_keys_gives_the_same_model():
    """[[load]] tables and the meshes' backlash, TE, damping ratio, phase and teeth give the model of
    the same train built in Python (the paper's drive with a wheel's adhesion)."""
    s = gearcore.presets.paper()
    text = f"""
[[body]]
name = "pinion"
mass = {s.m1!r}
inertia = {s.I1!r}
dofs = "y theta"
[[body]]
name = "gear"
mass = {s.m2!r}
inertia = {s.I2!r}
dofs = "y theta"
[[bearing]]
body = "pinion"
ky = {s.k1!r}
cy = {s.c1!r}
[[bearing]]
body = "gear"
ky = {s.k2!r}
cy = {s.c2!r}
[[mesh]]
between = ["pinion", "gear"]
stiffness = 1.4e9
base_radii = [{s.R1!r}, {s.R2!r}]
pressure_angle_deg = 0.0
teeth = [23, 120]
backlash = 1e-4
te_amplitude = 2e-5
damping_ratio = 0.03
phase = 0.2
[[load]]
body = "pinion"
power = 5e5
law = "traction"
base_speed_rpm = 1200.0
harmonic_torque = 30.0
[[load]]
body = "gear"
adhesion = {{ creep = 0.004 }}
"""
    t = drivetrain_from_dict(tomllib.loads(text))
    u = gearcore.Drivetrain.from_system(s.replace(mesh_stiffness=gearcore.Stiffness.constant(1.4e9), backlash=1e-4,
                                                  te_amplitude=2e-5, mesh_damping_ratio=0.03, motor_power=5e5,
                                                  motor_law="traction", base_speed_rpm=1200.0,
                                                  adhesion=gearcore.Adhesion(creep=0.004)))
    u._meshes[0] = type(u._meshes[0])(**{**u._meshes[0].__dict__, "phase": 0.2})
    u._loads[0]["harmonic"] = 30.0
    u._loads[1]["harmonic"] = 0.0
    assert t.model(1500.0) == u.model(1500.0)
    with pytest.raises(ValueError, match=r"\[\[load\]\] 2: adhesion"):
        drivetrain_from_dict(tomllib.loads(text.replace("creep = 0.004", "slip = 0.004")))
