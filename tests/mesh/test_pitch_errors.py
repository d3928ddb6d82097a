# Pitch and profile errors in the loaded tooth contact: ISO 1328-1:2013's single pitch tolerance by
# hand, the excitation period (a pinion revolution, the hunting period), and the Fourier lines at
# the shaft orders against the analytic coefficients of the idealised pair's piecewise-constant TE.
import math

import numpy as np
import pytest

import gearcore
from gearcore.mesh import ToothErrors, iso1328_single_pitch_tolerance, loaded_contact
from gearcore.mesh.loaded_contact import excitation_cycles

PAIR = gearcore.paper_pair()
K, W = 1.5e9, 60e3


def test_iso1328_tolerance_by_hand():
    # d = 184 mm, m_n = 8 mm: (0.184 + 3.2 + 5) * sqrt(2)^(6-5) = 11.857 um; the wheel d = 960 mm.
    assert iso1328_single_pitch_tolerance(PAIR.pinion, 6) == pytest.approx(8.384 * math.sqrt(2) * 1e-6, rel=1e-12)
    assert iso1328_single_pitch_tolerance(PAIR.gear, 4) == pytest.approx(9.16 / math.sqrt(2) * 1e-6, rel=1e-12)
    with pytest.raises(ValueError, match="grade"):
        iso1328_single_pitch_tolerance(PAIR.gear, 12)


def test_drawn_deviations_close_and_repeat_with_the_seed():
    a = ToothErrors.iso1328(PAIR.pinion, 6, seed=7)
    b = ToothErrors.iso1328(PAIR.pinion, 6, seed=7)
    np.testing.assert_array_equal(a.single_pitch, b.single_pitch)
    assert abs(a.single_pitch.sum()) < 1e-18
    assert np.abs(a.single_pitch).max() <= 2 * iso1328_single_pitch_tolerance(PAIR.pinion, 6)
    np.testing.assert_allclose(np.diff(a.position), a.single_pitch[1:], atol=1e-20)
    with pytest.raises(ValueError, match="single_pitch"):
        ToothErrors(3, single_pitch=[1e-6, 0.0, 0.0])


def test_excitation_period():
    assert excitation_cycles(PAIR, False, False) == 1
    assert excitation_cycles(PAIR, True, False) == 23
    assert excitation_cycles(PAIR, False, True) == 120
    assert excitation_cycles(PAIR, True, True) == 2760
    e = ToothErrors.iso1328(PAIR.pinion, 6, seed=1)
    r = loaded_contact(PAIR, W, points=16, pinion_errors=e)
    assert r.cycles == 23 and r.te.size == 23 * 16
    # Identical teeth (a profile slope on every tooth) keep the mesh period.
    assert loaded_contact(PAIR, W, points=16, pinion_errors=ToothErrors(23, profile_slope=3e-6)).cycles == 1


def test_fourier_lines_at_the_shaft_orders():
    z = PAIR.pinion.teeth
    e = ToothErrors.iso1328(PAIR.pinion, 6, seed=3)
    pts = 1000
    r = loaded_contact(PAIR, W, points=pts, pair_stiffness=K, extended_contact=False, pinion_errors=e)
    # In cycle c the pair of pinion tooth c enters; in double contact it shares with tooth c - 1:
    # te = (P_c + P_{c-1})/2 + W/2k, then te = P_c + W/k in single contact (both pairs loaded, the
    # deviations being far below W/k).
    P, f = e.position, PAIR.contact_ratio - 1.0
    H = 2 * z
    h = np.arange(1, H + 1)
    w = 2 * np.pi * h / z
    a, b = np.zeros(H), np.zeros(H)
    for c in range(z):
        for t0, t1, v in ((c, c + f, 0.5 * (P[c] + P[c - 1]) + W / (2 * K)), (c + f, c + 1, P[c] + W / K)):
            a += 2 / z * v * (np.sin(w * t1) - np.sin(w * t0)) / w
            b -= 2 / z * v * (np.cos(w * t1) - np.cos(w * t0)) / w
    mean, cos, sin = r.te_fourier(H)
    shaft = h % z != 0
    scale = np.abs(P).max()
    assert np.hypot(a, b)[shaft].max() > 0.3 * scale       # the lines are there and large
    # The sampled TE's coefficients against the exact ones: within the sampling error of the jumps.
    assert np.max(np.abs(cos - a)[shaft]) < 2e-3 * scale
    assert np.max(np.abs(sin - b)[shaft]) < 2e-3 * scale
    mesh_amp = np.hypot(a, b)[z - 1]
    assert abs(np.hypot(cos, sin)[z - 1] - mesh_amp) < 5e-3 * mesh_amp
    # Without the errors there are no shaft-order lines.
    r0 = loaded_contact(PAIR, W, points=pts, pair_stiffness=K, extended_contact=False, cycles=z)
    _, c0, s0 = r0.te_fourier(H)
    assert np.max(np.hypot(c0, s0)[shaft]) < 1e-12 * W / K


def test_profile_slope_error_is_a_linear_separation():
    # A profile slope f on the pinion acts like a linear relief of the whole profile: in single
    # contact the TE is shifted by f (u - 1/2), u the position between the form and tip rolls.
    f = 4e-6
    base = loaded_contact(PAIR, W, points=180, extended_contact=False)
    sl = loaded_contact(PAIR, W, points=180, extended_contact=False, pinion_errors=ToothErrors(23, profile_slope=f))
    single = base.n_contact == 1
    slot = np.argmax(base.pair_load[single] > 0, axis=1)
    q = base.position[single][np.arange(slot.size), slot]
    form = math.sqrt(PAIR.pinion.form_radius ** 2 - PAIR.pinion.base_radius ** 2)
    tip = math.sqrt(PAIR.pinion.tip_radius ** 2 - PAIR.pinion.base_radius ** 2)
    np.testing.assert_allclose(sl.te[single] - base.te[single], f * ((q - form) / (tip - form) - 0.5),
                               atol=1e-15)


def test_to_dynamics_fourier_reproduces_the_samples():
    e = ToothErrors.iso1328(PAIR.pinion, 6, seed=2)
    r = loaded_contact(PAIR, W, points=32, pinion_errors=e)
    n = r.te.size
    d = r.to_dynamics(n // 2 - 1)
    h = np.arange(1, n // 2)
    series = d["te_mean"] + d["te_cos"] @ np.cos(np.outer(h, r.phase)) + d["te_sin"] @ np.sin(np.outer(h, r.phase))
    # All harmonics below Nyquist: the series is the samples less the alternating Nyquist term.
    nyq = np.mean(r.te * (-1.0) ** np.arange(n))
    np.testing.assert_allclose(series + nyq * (-1.0) ** np.arange(n), r.te, atol=1e-13 * r.te.max())
    assert d["cycles"] == 23
    k = d["stiffness"]
    np.testing.assert_allclose(k(r.phase), r.stiffness, rtol=1e-12)
