# Loaded tooth contact (gearcore.mesh.loaded_contact) and profile modifications against the existing
# energy-method mesh (the C++ core's principal-pivoting solve) and against closed forms of an
# idealised pair with constant per-pair stiffness.
import numpy as np
import pytest

import gearcore
from gearcore.mesh import Relief, harris_map, loaded_contact

PAIR = gearcore.paper_pair()
K = 1.5e9   # N/m, the idealised pair's constant per-pair stiffness


@pytest.mark.parametrize("lam", [(1.0, 1.0), (0.75, 0.6)])
@pytest.mark.parametrize("extended", [True, False])
def test_unmodified_equals_the_energy_method(lam, extended):
    r = loaded_contact(PAIR, 60e3, points=180, extended_contact=extended, lambda_pinion=lam[0],
                       lambda_gear=lam[1])
    k = gearcore.mesh_stiffness(PAIR, 60e3, points=180, extended_contact=extended, lambda_pinion=lam[0],
                                lambda_gear=lam[1])
    assert np.max(np.abs(r.secant / k.stiffness - 1.0)) < 1e-6
    assert np.max(np.abs(r.stiffness / k.tangent - 1.0)) < 1e-6
    assert np.max(np.abs(r.load_share - k.load_share)) < 1e-6
    assert np.array_equal(r.n_contact, k.n_contact)
    np.testing.assert_allclose(r.pair_load.sum(axis=1), 60e3, rtol=1e-12)


def test_loaded_contact_ratio():
    # Without extended contact the loaded pairs are those of the path: mean = eps on a fine grid.
    r = loaded_contact(PAIR, 60e3, points=2000, extended_contact=False)
    assert abs(r.contact_ratio - PAIR.contact_ratio) < 1e-3
    # With it, pairs touch before A and after E: more pairs in contact on average.
    assert loaded_contact(PAIR, 60e3, points=200).contact_ratio > PAIR.contact_ratio + 0.1


def test_constant_pair_stiffness_closed_form():
    W = 60e3
    r = loaded_contact(PAIR, W, points=720, pair_stiffness=K, extended_contact=False)
    assert r.peak_to_peak == pytest.approx(W / (2 * K), rel=1e-12)
    assert r.te.max() == pytest.approx(W / K, rel=1e-12)
    # Double contact over the fraction eps - 1 of the period.
    assert np.mean(r.n_contact == 2) == pytest.approx(PAIR.contact_ratio - 1, abs=2 / 720)
    np.testing.assert_allclose(r.stiffness, K * r.n_contact, rtol=1e-12)


def test_nonlinear_hertz_replaces_the_constant_term():
    # Single contact: delta = the other compliances * W + 1.275 W^0.9 / (E^0.9 L^0.8) (Ma et al.).
    W, width, E, nu = 60e3, PAIR.pinion.face_width, PAIR.pinion.youngs_modulus, PAIR.pinion.poisson_ratio
    nl = loaded_contact(PAIR, W, points=90, extended_contact=False, hertz="nonlinear")
    li = loaded_contact(PAIR, W, points=90, extended_contact=False)
    single = li.n_contact == 1
    assert single.sum() > 10
    c_h = 4 * (1 - nu ** 2) / (np.pi * E * width)
    expect = li.te[single] - c_h * W + 1.275 * W ** 0.9 / (E ** 0.9 * width ** 0.8)
    np.testing.assert_allclose(nl.te[single], expect, rtol=1e-9)
    # In double contact the loads still add up and the shares differ from the linear ones.
    np.testing.assert_allclose(nl.pair_load.sum(axis=1), W, rtol=1e-12)
    assert np.max(np.abs(nl.load_share - li.load_share)) > 1e-4


def _long_relief(depth, shape="linear"):
    # Tip relief on both gears over the double-contact zones: from the highest point of single
    # contact to the tip, depth at the tip.
    sA, sE, pb, L = PAIR.path_start, PAIR.path_end, PAIR.base_pitch, PAIR.line_of_action_length
    p = Relief("tip", depth, start_roll_angle=(sA + pb) / PAIR.pinion.base_radius, shape=shape)
    g = Relief("tip", depth, start_roll_angle=(L - (sE - pb)) / PAIR.gear.base_radius, shape=shape)
    return [p], [g]


@pytest.mark.parametrize("factor", [1.0, 1.6, 3.0])
def test_long_linear_tip_relief_closed_form(factor):
    D = 20e-6
    p, g = _long_relief(D)
    W = factor * K * D
    r = loaded_contact(PAIR, W, points=720, pair_stiffness=K, extended_contact=False, pinion_relief=p,
                       gear_relief=g)
    assert r.peak_to_peak == pytest.approx((W - K * D) / (2 * K), abs=1e-12 * W / K)
    assert r.te.max() == pytest.approx(W / K, rel=1e-12)


def test_harris_map_finds_the_design_load():
    D = 20e-6
    p, g = _long_relief(D)
    loads = K * D * np.linspace(0.4, 2.0, 9)
    m = harris_map(PAIR, loads, points=360, pair_stiffness=K, extended_contact=False, pinion_relief=p,
                   gear_relief=g)
    assert m.design_load == pytest.approx(K * D, rel=0.02)
    assert m.peak_to_peak.min() < 1e-12
    # Above the design load the closed form (W - kD)/2k holds.
    hi = m.load > K * D
    np.testing.assert_allclose(m.peak_to_peak[hi], (m.load[hi] - K * D) / (2 * K), atol=1e-15)


def test_relief_depth_and_energy_method_pair():
    r = Relief("root", 10e-6, start_diameter=2 * 0.0905, shape="parabolic")
    w0 = r.start_roll(PAIR.pinion)
    form = np.sqrt(PAIR.pinion.form_radius ** 2 - PAIR.pinion.base_radius ** 2)
    np.testing.assert_allclose(r.at_roll(PAIR.pinion, [form, (form + w0) / 2, w0, w0 + 1e-3]),
                               [10e-6, 2.5e-6, 0.0, 0.0], atol=1e-18)
    # On the real pair a tip relief lowers the TE variation at the nominal load.
    p, g = _long_relief(40e-6)
    plain = loaded_contact(PAIR, PAIR.nominal_load, points=180)
    relieved = loaded_contact(PAIR, PAIR.nominal_load, points=180, pinion_relief=p, gear_relief=g)
    assert relieved.peak_to_peak < plain.peak_to_peak


def test_bad_input():
    with pytest.raises(ValueError, match="load"):
        loaded_contact(PAIR, 0.0)
    with pytest.raises(ValueError, match="pinion_relief"):
        loaded_contact(PAIR, 1e3, pinion_relief=[1.0])
    with pytest.raises(ValueError, match="start_diameter"):
        loaded_contact(PAIR, 1e3, pinion_relief=[Relief("tip", 1e-5, start_diameter=0.1)])
    with pytest.raises(ValueError, match="start_roll_angle, start_diameter"):
        Relief("tip", 1e-5)
    with pytest.raises(ValueError, match="hertz"):
        loaded_contact(PAIR, 1e3, hertz="cubic")
    with pytest.raises(ValueError, match="loads"):
        harris_map(PAIR, [-1.0])
