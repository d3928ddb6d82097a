# Tooth faults: the cracked tooth's reduced-section compliance against a 2-D finite-element model of
# the same cracked tooth (tests/fem_tooth.py, the crack as a slit), and a crack and a spall in the
# loaded tooth contact (period, stiffness loss, the spall's closed form).
import math

import numpy as np
import pytest

import gearcore
from gearcore.geometry.gear import Gear, GearPair
from gearcore.mesh import RootCrack, Spall, loaded_contact
from gearcore.mesh.faults import crack_geometry, cracked_tooth_compliance

PAIR = gearcore.paper_pair()
COMMON = dict(module=5e-3, face_width=0.02, pressure_angle_deg=20.0)
SHIFTED = GearPair(Gear(31, bore_radius=0.025, profile_shift=0.2, **COMMON),
                   Gear(57, bore_radius=0.06, profile_shift=-0.1, **COMMON))


def _total(c):
    return c["bending"] + c["shear"] + c["axial"] + c["foundation"]


def test_cracked_tooth_against_fem():
    try:   # the gmsh wheel loads its shared library with ctypes: a missing library is an OSError
        import gmsh  # noqa: F401
    except (ImportError, OSError) as e:
        pytest.skip(f"gmsh unavailable: {e}")
    pytest.importorskip("skfem")
    import fem_tooth
    from gearcore import _core

    # The 31-tooth shifted pinion, where the intact tooth agrees with the FE to 1.5 % (its half
    # thickness at the crack start is 5.39 mm). Three contacts over the path; module/8 on the
    # tooth, module/64 along the crack (module/16 changes the ratios by <= 0.3 %). Measured
    # FE / energy method: 1.015-1.030 (1 mm at 70 deg), 1.024-1.054 (2.5 mm, 75 deg), 1.016-1.062
    # (4 mm, 80 deg), 0.951-1.054 (5 mm, 85 deg: the tip 0.4 mm from the centreline).
    g = SHIFTED.pinion
    betas = fem_tooth.contact_betas(SHIFTED, 0, 3)
    healthy_em = _total(_core.tooth_compliance(g.spec(), betas, g.face_width))
    healthy_fe = fem_tooth.ToothFEM(g, g.module / 8, 1.5 * g.module).compliance(betas)
    rises = []
    for depth, angle in ((1.0e-3, 70.0), (2.5e-3, 75.0), (4.0e-3, 80.0), (5.0e-3, 85.0)):
        fe = fem_tooth.ToothFEM(g, g.module / 8, 1.5 * g.module, crack=(depth, angle)).compliance(betas)
        em = _total(cracked_tooth_compliance(g, betas, depth, angle))
        assert np.all(np.abs(fe / em - 1.0) < 0.07), (depth, fe / em)
        rises.append((fe / healthy_fe)[-1])
        # The crack's effect is large against the tolerance: ignoring it fails at 2.5 mm and beyond.
        if depth >= 2.5e-3:
            assert np.max(np.abs(fe / healthy_em - 1.0)) > 0.12
    assert np.all(np.diff(rises) > 0)


def test_crack_geometry_and_limits():
    c = crack_geometry(SHIFTED.pinion, 2e-3, 60.0)
    sx, sy = c["start"]
    assert c["h_q"] == pytest.approx(sx - 2e-3 * math.sin(math.radians(60)), rel=1e-12)
    assert c["tip"][1] == pytest.approx(sy - 2e-3 * math.cos(math.radians(60)), rel=1e-12)
    assert c["y_root"] < c["tip"][1] < sy < c["y_top"]
    with pytest.raises(ValueError, match="depth"):
        crack_geometry(SHIFTED.pinion, 6e-3, 90.0)      # through the centreline
    with pytest.raises(ValueError, match="depth"):
        crack_geometry(SHIFTED.pinion, 3e-3, 45.0)      # into the body
    # A crack leaves the compliance above the crack's reach unchanged and raises it below.
    b = np.array([0.2, 0.5])
    intact = _total(cracked_tooth_compliance(SHIFTED.pinion, b, 1e-9 + 1e-4, 80.0))
    deep = _total(cracked_tooth_compliance(SHIFTED.pinion, b, 4e-3, 80.0))
    assert np.all(deep > intact)


def test_cracked_pinion_in_mesh():
    W = 60e3
    crack = RootCrack("pinion", 5, 4e-3, 70.0)
    r = loaded_contact(PAIR, W, points=40, faults=[crack])
    healthy = loaded_contact(PAIR, W, points=40)
    assert r.cycles == 23
    ref = np.tile(healthy.stiffness, 23)
    cyc = np.arange(r.te.size) // 40
    # The cracked tooth meshes in cycles 5 (entering, slot 1) and 6 (leaving, slot 2), and with
    # extended contact touches in cycle 4 (slot 0) and 7 (slot 3).
    away = (cyc < 4) | (cyc > 7)
    np.testing.assert_allclose(r.stiffness[away], ref[away], rtol=1e-12)
    near = (cyc == 5) | (cyc == 6)
    assert np.all(r.stiffness[near] <= ref[near] * (1 + 1e-12))
    assert r.stiffness[near].min() < 0.97 * ref[near].min()
    assert r.te.max() > healthy.te.max()


def test_spall_closed_form():
    # On the spall the length-scaled terms grow by L / (L - w); in single contact the TE grows by
    # (f - 1) (Hertz + bending + shear + axial of both teeth) W.
    W = 60e3
    s = Spall("pinion", 0, position=0.030, length=0.006, width=0.07)
    f = s.factor(PAIR)
    assert f == pytest.approx(2.0)
    r = loaded_contact(PAIR, W, points=120, faults=[s], extended_contact=False, cycles=2)
    base = loaded_contact(PAIR, W, points=120, extended_contact=False, cycles=2)
    single = (base.n_contact == 1)
    slot = np.argmax(base.pair_load > 0, axis=1)
    rows = np.arange(slot.size)
    q = base.position[rows, slot]
    on = single & (np.abs(q - 0.030) <= 0.003) & (np.arange(slot.size) // 120 == 0) & (slot == 1)
    assert on.sum() > 5
    scaled = sum(base.compliance[k][rows, slot] for k in
                 ("hertz", "bending_pinion", "shear_pinion", "axial_pinion", "bending_gear", "shear_gear", "axial_gear"))
    np.testing.assert_allclose(r.te[on] - base.te[on], (f - 1) * scaled[on] * W, rtol=1e-10)
    off = single & ~(np.abs(q - 0.030) <= 0.003)
    np.testing.assert_allclose(r.te[off], base.te[off], rtol=1e-12)


def test_bad_faults():
    with pytest.raises(ValueError, match="tooth"):
        loaded_contact(PAIR, 1e3, faults=[RootCrack("pinion", 23, 1e-3, 80.0)])
    with pytest.raises(ValueError, match="width"):
        loaded_contact(PAIR, 1e3, faults=[Spall("gear", 0, 0.03, 0.002, 0.2)])
    with pytest.raises(ValueError, match="faults"):
        loaded_contact(PAIR, 1e3, faults=["crack"])
    with pytest.raises(ValueError, match="pair_stiffness"):
        loaded_contact(PAIR, 1e3, pair_stiffness=1e9, faults=[Spall("gear", 0, 0.03, 0.002, 0.02)])
