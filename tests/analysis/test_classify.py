# The class rule that knows its error (issue 27, item 2): a torus, whose exponent is zero within its
# error bar, is quasi-periodic; a chaotic point stays chaos; the undecided ones are re-run longer.
import os

import numpy as np
import pytest

import gearcore
from gearcore.analysis.classify import (CHAOS_MARGIN, CHAOS_THRESHOLD, class_of, classes_of,
                                        lyapunov_decided)
from gearcore import Model, Stiffness

METRO = os.path.join(os.path.dirname(__file__), "..", "data", "metro.toml")


@pytest.fixture(scope="module")
def metro_sweep():
    """The metro drive past its Neimark-Sacker point (3908 rpm): 4400 rpm a torus, 4600 chaos, at
    the CLI's settings (300 Lyapunov periods)."""
    drive = gearcore.load_drive(METRO)
    return drive, gearcore.bifurcation(drive.system, "rpm", [4400.0, 4600.0], transient=3000, samples=64,
                                       lyapunov=True, lyapunov_periods=300)


def test_rule_needs_the_exponent_outside_its_error_bar():
    # The numbers: 1.02e-4 +- 4e-4 passed the bare threshold.
    assert class_of(0, "ok", 1.02e-4) == "chaos"  # no error given: the threshold alone, as before
    assert class_of(0, "ok", 1.02e-4, 4e-4) == "QP"
    assert class_of(0, "ok", 6.5e-6, 1e-6) == "QP"  # below the threshold however small its error
    lam = CHAOS_MARGIN * 1e-3
    assert class_of(0, "ok", lam * 1.01, 1e-3) == "chaos" and class_of(0, "ok", lam * 0.99, 1e-3) == "QP"
    assert not lyapunov_decided(lam * 0.99, 1e-3) and lyapunov_decided(CHAOS_THRESHOLD / 2, 1.0)
    assert class_of(3, "ok", 1.0, 0.0) == "P3" and class_of(-1, "failed", 1.0, 0.0) == "failed"


def test_an_infinite_error_bar_is_undecided_without_overflow():
    # A one-period window has no error estimate (inf): the exponent is undecided, not chaos, and
    # no overflow (inf had been turned into the largest double, whose multiple overflowed).
    with np.errstate(over="raise"):
        got = lyapunov_decided(np.array([0.5, CHAOS_THRESHOLD / 2, 0.5]), np.array([np.inf, np.inf, np.nan]))
    assert got.tolist() == [False, True, True]


def test_metro_torus_is_quasi_periodic_and_chaos_stays_chaos(metro_sweep):
    drive, r = metro_sweep
    assert r.period.tolist() == [0, 0]
    # The bare threshold on the 300-period exponent called the torus chaos (the defect).
    assert r.lyapunov[0] > CHAOS_THRESHOLD and class_of(0, "ok", r.lyapunov[0]) == "chaos"
    assert not lyapunov_decided(r.lyapunov[0], r.lyapunov_error[0])
    # The longer run brings the torus's exponent to zero within its error bar ...
    assert r.lyapunov_refined_mask[0]
    assert abs(r.lyapunov_refined[0]) < CHAOS_MARGIN * r.lyapunov_refined_error[0]
    assert r.lyapunov_refined_error[0] < r.lyapunov_error[0] / 2
    # ... and agrees with an independent long run (9600 periods from the end of the sweep's).
    long = gearcore.lyapunov(r.models[0], transient=0, periods=9600, n=1, y0=r.y_final[0])
    # (-5.2e-4 +- 1.5e-4: near zero on the scale of the chaotic point's 2e-2, not positive)
    assert abs(long.largest) < 1e-3 and long.largest < CHAOS_THRESHOLD
    assert classes_of(r).tolist() == ["QP", "chaos"]
    # The chaotic point was decided at once and stays where it was.
    assert not r.lyapunov_refined_mask[1] and r.lyapunov_refined[1] == r.lyapunov[1]


def test_torus_poincare_set_is_a_curve_and_chaos_is_not(metro_sweep):
    """A torus's Poincare set is a closed curve: its points fill far fewer boxes of a fine grid than a
    chaotic set's (box count of N points ~ N^(d/2) for a set of dimension d at this scale)."""
    drive, _ = metro_sweep
    counts = []
    for rpm in (4400.0, 4600.0):
        p = gearcore.simulate(drive.system.model(rpm), transient=3000, periods=2000, samples_per_period=4).poincare
        xy = p[:, 4:6]
        span = xy.max(0) - xy.min(0)
        cells = np.floor((xy - xy.min(0)) / span * 60).astype(int)
        counts.append(len({tuple(c) for c in cells}))
    assert counts[0] < 0.6 * counts[1]


def test_dof1_chaotic_model_stays_chaos():
    m = Model(dof=1, c33=0.05, Pm=0.1, Ea=0.1, Omega=1.6, stiffness=Stiffness.rectangular(1.6, 1.2, 0.7))
    r = gearcore.bifurcation(m, "Omega", [1.6], transient=300, samples=64, lyapunov=True, lyapunov_periods=300)
    assert r.period[0] == 0 and classes_of(r).tolist() == ["chaos"]
    assert r.lyapunov[0] > CHAOS_MARGIN * r.lyapunov_error[0]


def test_refinement_off_keeps_first_estimate(metro_sweep):
    drive, _ = metro_sweep
    r = gearcore.bifurcation(drive.system, "rpm", [4400.0], transient=3000, samples=64, lyapunov=True,
                             lyapunov_periods=300, lyapunov_refine=0)
    assert r.lyapunov_refined[0] == r.lyapunov[0] and not r.lyapunov_refined_mask[0]
    assert classes_of(r).tolist() == ["QP"]  # still inside its error bar: not chaos
    with pytest.raises(ValueError, match="lyapunov_refine"):
        gearcore.bifurcation(drive.system, "rpm", [4400.0], lyapunov_refine=-1)


def test_refinement_does_not_depend_on_the_threads():
    drive = gearcore.load_drive(METRO)
    runs = [gearcore.bifurcation(drive.system, "rpm", [4200.0, 4400.0], transient=3000, samples=64, lyapunov=True,
                                 lyapunov_periods=300, threads=t) for t in (1, 2)]
    assert runs[0].lyapunov_refined_mask.all()
    np.testing.assert_array_equal(runs[0].lyapunov_refined, runs[1].lyapunov_refined)
    np.testing.assert_array_equal(runs[0].lyapunov_refined_error, runs[1].lyapunov_refined_error)
