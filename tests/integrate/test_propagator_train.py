"""method="propagator" on general trains (issue 29): a torsional two-mesh train (state dimension 4,
the run-time-size kernels, branch combinations tabulated when first met) and a one-mesh train with
three coordinates (the fixed-size kernels), in contact and with impacts, against a tight dop853
reference at Poincare samples and at samples inside the sub-intervals; the Lyapunov spectrum's sum
against the Jacobian's constant trace."""
import numpy as np
import pytest

import gearcore

pytestmark = pytest.mark.skipif(not hasattr(gearcore._core, "TrainParams"),
                                reason="the core has no general train model")


def two_mesh(torque):
    """pinion | compound gear1+pinion2 | gear2, rotations only: two mesh coordinates."""
    t = gearcore.Drivetrain("torsional two-mesh")
    t.add_body("pinion", inertia=1e-3)
    t.add_body("compound", inertia=1e-2)
    t.add_body("gear", inertia=4e-2)
    t.add_mesh("pinion", "compound", stiffness=gearcore.Stiffness.rectangular(1.6, 4.4e8, 3.0e8),
               base_radii=(0.02, 0.04), teeth=(20, 40), backlash=30e-6, te_amplitude=8e-6, damping_ratio=0.03)
    t.add_mesh("compound", "gear", stiffness=gearcore.Stiffness.rectangular(1.5, 5.2e8, 3.4e8),
               base_radii=(0.03, 0.045), teeth=(30, 45), backlash=40e-6, te_amplitude=5e-6, damping_ratio=0.04,
               phase=0.5)
    t.add_load("pinion", torque=torque)
    t.add_load("gear")
    return t


def one_mesh(torque):
    """motor - pinion (on a bearing) | gear: one mesh, three coordinates."""
    t = gearcore.Drivetrain("motor pinion gear")
    t.add_body("motor", inertia=0.02)
    t.add_body("pinion", mass=2.0, inertia=1e-3, dofs="y theta")
    t.add_body("gear", inertia=8e-3)
    t.add_shaft("motor", "pinion", stiffness=2e5, damping=5.0)
    t.add_bearing("pinion", ky=3e8, cy=400.0)
    t.add_mesh("pinion", "gear", stiffness=gearcore.Stiffness.rectangular(1.6, 4.4e8, 3.0e8), base_radii=(0.02, 0.04),
               teeth=(20, 40), backlash=30e-6, te_amplitude=20e-6, damping_ratio=0.03)
    t.add_load("motor", torque=torque)
    t.add_load("gear")
    return t


# (train, rpm, separates): in contact throughout, or with impacts (some mesh separates). The impact
# cases are periodic attractors (the larger TE of the two-mesh train is chaotic: there dop853 at
# two tolerances parts too).
CASES = {
    "two_mesh_contact": (lambda: two_mesh(40.0), 1500.0, False),
    "two_mesh_impacts": (lambda: two_mesh(10.0), 1500.0, True),
    "one_mesh_contact": (lambda: one_mesh(40.0), 1500.0, False),
    "one_mesh_impacts": (lambda: one_mesh(5.0), 3000.0, True),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_train_samples_match_tight_dop853(name):
    build, rpm, separates = CASES[name]
    model = build().model(rpm)
    assert model.dim == (4 if name.startswith("two") else 6)
    warm = gearcore.simulate(model, transient=200, periods=1, samples_per_period=1, method="dop853",
                             rtol=1e-13, atol=1e-15)
    kw = dict(transient=0, periods=20, samples_per_period=8, y0=warm.y_final)
    ref = gearcore.simulate(model, method="dop853", rtol=1e-13, atol=1e-15, **kw)
    pr = gearcore.simulate(model, method="propagator", rtol=1e-12, atol=1e-14, **kw)
    assert pr.settings["method"] == "propagator" and pr.stats["steps"] > 0
    contact = np.asarray(ref.contact)
    assert (contact == 0).any() == separates
    if separates:
        assert pr.stats["restarts"] > 0  # crossings located on the polynomials
    assert np.max(np.abs(pr.poincare - ref.poincare)) < 1e-10   # measured 1e-12 or less
    assert np.max(np.abs(pr.y - ref.y)) < 1e-10                 # samples inside the sub-intervals
    assert np.array_equal(pr.contact, ref.contact)


@pytest.mark.parametrize("name", ["two_mesh_impacts", "one_mesh_impacts"])
def test_train_lyapunov_sum_is_the_trace(name):
    build, rpm, _ = CASES[name]
    model = build().model(rpm)
    r = gearcore.lyapunov(model, transient=50, periods=100, method="propagator", rtol=1e-12, atol=1e-14)
    assert r.exponents.size == model.dim
    assert abs(r.sum - r.trace) < 1e-9 * abs(r.trace)
