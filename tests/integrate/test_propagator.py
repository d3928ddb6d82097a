"""method="propagator" through the public API: the paper preset against a tight dop853 reference
(Poincare samples at two periodic speeds, the largest Lyapunov exponent at a chaotic one), sweeps,
Floquet multipliers, and refusals."""
import numpy as np
import pytest

import gearcore
from gearcore import presets

# Two periodic speeds and one chaotic speed of the paper preset (docs/paper.md: chaos at
# 1640-1830 rpm, period 4 at 2230-2400 rpm).
PERIODIC_RPM = (1200.0, 2300.0)
CHAOTIC_RPM = 1750.0


@pytest.fixture(scope="module")
def paper():
    return presets.paper()


@pytest.fixture(scope="module")
def paper_before():
    # The paper's drive with the masses of before the widened calibration, chaotic at CHAOTIC_RPM,
    # so that the test does not move with the calibration.
    from gearcore.config import drive_from_dict, tomllib
    with open(presets.paper_file(), "rb") as f:
        data = tomllib.load(f)
    data["pinion"].update(extra_mass=325.0, extra_inertia=8.13)
    data["gear"].update(extra_mass=421.0, extra_inertia=0.0, mass_factor=1.0, inertia_factor=1.0)
    data["mesh"].update(backlash=1.58e-4, te_amplitude=2.9e-5, stiffness="paper_fit")
    data["motor"] = {"power": 1.225e6, "rated_speed_rpm": 1500.0}
    return drive_from_dict(data).system


@pytest.mark.parametrize("rpm", PERIODIC_RPM)
def test_paper_poincare_matches_tight_dop853(paper, rpm):
    model = paper.model(rpm)
    # The 6000-period transient from the static deflection decides at which of the period-4
    # orbit's four points a run lands (dop853 at two tolerances lands at different ones), so the
    # recorded periods start from dop853's state after it: that compares the methods on the
    # attractor itself.
    warm = gearcore.simulate(model, transient=6000, periods=1, samples_per_period=1,
                             method="dop853", rtol=1e-13, atol=1e-15)
    kw = dict(transient=0, periods=64, samples_per_period=8, y0=warm.y_final)
    ref = gearcore.simulate(model, method="dop853", rtol=1e-13, atol=1e-15, **kw)
    pr = gearcore.simulate(model, method="propagator", rtol=1e-12, atol=1e-14, **kw)
    assert np.max(np.abs(pr.poincare - ref.poincare)) < 1e-8
    assert np.max(np.abs(pr.y - ref.y)) < 1e-8  # samples at phases inside the sub-intervals
    assert np.array_equal(pr.contact, ref.contact)


def test_paper_chaotic_lyapunov_exponent(paper_before):
    model = paper_before.model(CHAOTIC_RPM)
    # The speed has coexisting attractors (dop853 at rtol 1e-12 settles on a period-1 orbit from
    # the static deflection, at 1e-10 and 1e-13 on the chaotic one): start both on the chaotic one.
    warm = gearcore.simulate(model, transient=6000, periods=1, samples_per_period=1,
                             method="dop853", rtol=1e-13, atol=1e-15)
    kw = dict(transient=0, n=1, y0=warm.y_final, rtol=1e-12, atol=1e-14)
    # Over 80 periods the two trajectories agree (they part between 80 and 100: where exactly
    # moves with the last bits of the arithmetic, e.g. how a compiler contracts the phase), so the
    # finite-time exponent is one deterministic number both must reproduce.
    short_ref = gearcore.lyapunov(model, periods=80, method="dop853", **kw)
    short = gearcore.lyapunov(model, periods=80, method="propagator", **kw)
    # (The acceptance bound is 1e-3 relative; measured 1.7e-9 at 80 periods (3e-5 at 100, where
    # they have begun to part), so 1e-5 keeps the test well inside it.)
    assert abs(short.exponents[0] - short_ref.exponents[0]) <= 1e-5 * abs(short_ref.exponents[0])
    # Over 20000 periods the orbits differ and the averages agree to their statistical error
    # (about 2% of the exponent here: a 1e-3 relative agreement would need ~1e7 periods).
    ref = gearcore.lyapunov(model, periods=20000, method="dop853", **kw)
    pr = gearcore.lyapunov(model, periods=20000, method="propagator", **kw)
    assert ref.exponents[0] > 0.01  # chaotic
    sigma = np.hypot(ref.error[0], pr.error[0])
    assert abs(pr.exponents[0] - ref.exponents[0]) < 4 * sigma


def test_full_spectrum_sums_to_trace(paper):
    model = paper.model(PERIODIC_RPM[0])
    r = gearcore.lyapunov(model, transient=200, periods=300, method="propagator", rtol=1e-12,
                          atol=1e-14)
    assert abs(r.sum - r.trace) < 1e-9


def _bench_point(Omega):
    return gearcore.Model(c11=0.1, c22=0.1, c33=0.1, k11=0.8, k22=1.2, mass_ratio1=0.5,
                          mass_ratio2=0.35, Pm=0.1, Ea=0.25, Omega=Omega,
                          stiffness=gearcore.Stiffness.rectangular(1.6, 1.2, 0.7))


def test_sweep_period_classes_match_dop853():
    base = _bench_point(1.0)
    values = [0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 1.8, 2.2]
    kw = dict(transient=600, samples=32, threads=1, rtol=1e-12, atol=1e-14)
    ref = gearcore.bifurcation(base, "Omega", values, method="dop853", **kw)
    pr = gearcore.bifurcation(base, "Omega", values, method="propagator", **kw)
    assert np.array_equal(ref.period, pr.period)
    periodic = ref.period > 0
    assert periodic.sum() >= 4
    d = np.abs(np.asarray(pr.poincare)[periodic] - np.asarray(ref.poincare)[periodic])
    assert np.nanmax(d) < 1e-9  # measured 1.3e-11


def test_floquet_multipliers_match_dop853():
    model = _bench_point(1.3)
    ref = gearcore.floquet(model, method="dop853", rtol=1e-13, atol=1e-15)
    pr = gearcore.floquet(model, method="propagator", rtol=1e-13, atol=1e-15)
    d = np.abs(np.sort_complex(pr.multipliers) - np.sort_complex(ref.multipliers))
    assert np.max(d) < 1e-10  # measured 4e-13


def test_bad_method_and_rough_stiffness_refused():
    model = _bench_point(1.3)
    with pytest.raises(ValueError, match="method"):
        gearcore.simulate(model, method="propagatr")
    phase = np.linspace(0.0, 2 * np.pi, 5001)
    values = 1.0 + 0.2 * np.cos(phase) + 0.01 * ((np.arange(5001) * 7919) % 13) / 13.0
    values[-1] = values[0]
    rough = gearcore.Model(c33=0.1, Pm=0.1, Ea=0.1, Omega=1.3, dof=1,
                           stiffness=gearcore.Stiffness.table(phase, values))
    with pytest.raises(ValueError, match="method='propagator'"):
        gearcore.simulate(rough, method="propagator", periods=2)
