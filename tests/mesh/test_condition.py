# Condition indicators (RMS, kurtosis, FM4) against exact values of synthetic signals, and healthy
# against cracked static transmission error: kurtosis and FM4 rise with the crack, as reported in
# the fault-diagnosis literature (e.g. Wu, Zuo & Parey 2008; Stewart 1977).
import numpy as np
import pytest

import gearcore
from gearcore.mesh import RootCrack, ToothErrors, loaded_contact
from gearcore.mesh.condition import condition_indicators, difference_signal, fm4, kurtosis, rms


def test_exact_values():
    n = 1000
    t = np.arange(n) / n
    s = 3.0 * np.sin(2 * np.pi * 7 * t)
    assert rms(s) == pytest.approx(3.0 / np.sqrt(2), rel=1e-12)
    assert kurtosis(s) == pytest.approx(1.5, rel=1e-12)
    square = np.sign(np.sin(2 * np.pi * t + 0.1))
    assert kurtosis(square) == pytest.approx(1.0, rel=1e-12)
    # One impulse in N samples: kurtosis (N - 1)^2 ... exactly N(1 - 1/N)^4 + ... computed by hand.
    x = np.zeros(n)
    x[3] = 1.0
    mean = 1.0 / n
    m2 = ((1 - mean) ** 2 + (n - 1) * mean ** 2) / n
    m4 = ((1 - mean) ** 4 + (n - 1) * mean ** 4) / n
    assert kurtosis(x) == pytest.approx(m4 / m2 ** 2, rel=1e-12)
    assert np.isnan(kurtosis(np.ones(10)))


def test_difference_signal_removes_the_regular_lines():
    n, z = 2048, 23
    t = np.arange(n) / n
    regular = np.cos(2 * np.pi * z * t) + 0.5 * np.sin(2 * np.pi * (2 * z + 1) * t) + 0.3 * np.cos(2 * np.pi * (z - 1) * t)
    other = 0.2 * np.cos(2 * np.pi * 5 * t)
    np.testing.assert_allclose(difference_signal(regular + other + 4.0, z), other, atol=1e-12)
    # Over two revolutions shaft order k is bin 2k: the same lines go.
    t2 = np.arange(2 * n) / n
    np.testing.assert_allclose(difference_signal(np.cos(2 * np.pi * z * t2) + np.cos(2 * np.pi * 5 * t2), z, 2),
                               np.cos(2 * np.pi * 5 * t2), atol=1e-12)
    rng = np.random.default_rng(4)
    noise = rng.normal(size=n)
    assert 2.7 < fm4(regular + 0.05 * noise, z) < 3.3


@pytest.mark.parametrize("seed", [5, 6])
def test_crack_raises_kurtosis_and_fm4(seed):
    # Static TE over a pinion revolution of the paper pair with grade-2 pitch errors, healthy and
    # with a 6 mm root crack on tooth 7. Measured FM4 2.04 -> 2.21 (seed 5), 1.76 -> 2.66 (seed 6);
    # the residual's kurtosis (the TE less its average mesh cycle) alike. (With grade-6 errors
    # the crack's static TE is lost in theirs: FM4 2.04 -> 2.03.)
    pair = gearcore.paper_pair()
    errors = ToothErrors.iso1328(pair.pinion, 2, seed=seed)
    common = dict(points=64, pinion_errors=errors)
    healthy = loaded_contact(pair, pair.nominal_load, **common)
    cracked = loaded_contact(pair, pair.nominal_load, faults=[RootCrack("pinion", 7, 6e-3, 80.0)], **common)
    h = condition_indicators(healthy.te, 23)
    c = condition_indicators(cracked.te, 23)
    assert c["fm4"] > h["fm4"] + 0.1
    assert c["rms"] > h["rms"]

    def residual(te):
        cycles = te.reshape(23, 64)
        return (cycles - cycles.mean(axis=0)).ravel()

    assert kurtosis(residual(cracked.te)) > kurtosis(residual(healthy.te)) + 0.1


def test_bad_input():
    with pytest.raises(ValueError, match="signal"):
        rms([1.0, np.nan, 2.0, 3.0])
    with pytest.raises(ValueError, match="mesh_order"):
        fm4(np.ones(16), 0)
