# The Campbell diagram of a gear train (gearcore.campbell on a Drivetrain): its mesh-order slopes from
# the tooth counts, its crossing speeds against closed forms and against the linearised nonlinear
# model's frequencies at several speeds, and its bad input refused by name.
import math

import numpy as np
import pytest

import gearcore
from gearcore.analysis.train_campbell import TrainCampbellResult


def test_a_constant_natural_frequency_crosses_each_order_at_f_over_order_times_teeth_over_60():
    # Two inertias in mesh, torsion only: one elastic mode sqrt(k / m_e) / 2 pi with
    # m_e = 1 / (r1^2 / I1 + r2^2 / I2), written here independently of the builder.
    k, r1, r2, i1, i2 = 4e8, 0.04, 0.12, 0.015, 0.6
    t = gearcore.Drivetrain("pair")
    t.add_body("pinion", inertia=i1)
    t.add_body("gear", inertia=i2)
    t.add_mesh("pinion", "gear", stiffness=k, base_radii=(r1, r2), teeth=(20, 60))
    f = math.sqrt(k * (r1 ** 2 / i1 + r2 ** 2 / i2)) / (2 * math.pi)
    c = gearcore.campbell(t, np.linspace(100.0, 20000.0, 5), orders=[1, 2, 3])
    assert isinstance(c, TrainCampbellResult)
    assert c.frequencies == pytest.approx([f], rel=1e-12)
    assert c.slopes == pytest.approx([20 / 60], rel=1e-14)
    for k_order, n in enumerate((1, 2, 3)):
        assert c.crossings[0, k_order, 0] == pytest.approx(f / (n * 20 / 60), rel=1e-12)
    assert c.excitation[0, 1] == pytest.approx(2 * 20 / 60 * c.rpm, rel=1e-14)


def test_locomotive_crossings_meet_the_linearised_models_frequencies_at_their_speeds():
    t = gearcore.presets.drivetrain("locomotive")
    c = gearcore.campbell(t, [100.0, 4000.0])
    elastic = t.modes().frequencies[1:]          # one rigid rotation
    np.testing.assert_allclose(c.frequencies, elastic, rtol=0, atol=0)
    assert c.slopes == pytest.approx([23 / 60], rel=1e-14)   # the pinion's 23 teeth
    rows = c.table()
    expected = [(n, j) for n in (1, 2, 3) for j, f in enumerate(elastic) if 100.0 <= 60 * f / (23 * n) <= 4000.0]
    assert len(rows) == len(expected) > 10 and [r[3] for r in rows] == sorted(r[3] for r in rows)
    for mesh, order, mode, rpm, hz in rows:
        assert mesh == "pinion-gear" and 100.0 <= rpm <= 4000.0
        assert order * 23 * rpm / 60 == pytest.approx(hz, rel=1e-12)
        # Independently: the nonlinear model at that speed, linearised in contact at the mean mesh
        # stiffness (reduced coordinates, nondimensional time tau = wn t), has that frequency.
        A, B = t.model(rpm).linear_matrices()
        wn = t.scales(rpm)["frequency"]
        lam = np.linalg.eigvals(B)
        f_model = np.sort(np.sqrt(np.abs(lam.real))) * wn / (2 * math.pi)
        assert np.min(np.abs(f_model - hz)) < 1e-7 * hz
    # Outside the speed range: NaN, never a crossing.
    assert np.isnan(c.crossings).sum() == c.crossings.size - len(expected)


def test_two_stage_second_mesh_order_from_the_tooth_counts():
    t = gearcore.presets.drivetrain("two_stage")
    c = gearcore.campbell(t, [200.0, 3000.0], orders=[1, 2])
    assert c.meshes == ("pinion1-gear1", "pinion2-gear2")
    # Mesh 2 runs at the intermediate shaft's speed, 21/79 of the input, with 19 teeth.
    assert c.slopes == pytest.approx([21 / 60, 19 * 21 / 79 / 60], rel=1e-12)
    for i, s in enumerate(c.slopes):
        for k, n in enumerate(c.orders):
            expect = c.frequencies / (n * s)
            inside = (expect >= 200.0) & (expect <= 3000.0)
            np.testing.assert_allclose(c.crossings[i, k][inside], expect[inside], rtol=1e-13)
            assert np.isnan(c.crossings[i, k][~inside]).all()


def test_two_stage_campbell_as_xarray():
    pytest.importorskip("xarray")  # optional: the sanitized CI venv has none
    c = gearcore.campbell(gearcore.presets.drivetrain("two_stage"), [200.0, 3000.0], orders=[1, 2])
    ds = c.to_xarray()
    assert ds["crossing_rpm"].dims == ("mesh", "order", "mode") and ds["slope"].attrs["units"] == "Hz/rpm"
    np.testing.assert_array_equal(ds["crossing_rpm"].values, c.crossings)


def test_plot_and_repr(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    c = gearcore.campbell(gearcore.presets.drivetrain("two_stage"), [200.0, 3000.0])
    fig = c.plot()
    fig.savefig(tmp_path / "c.png")
    assert len(fig.axes[0].lines) >= 6 and "2 meshes" in repr(c)


@pytest.mark.parametrize("kwargs, name", [(dict(orders=[0]), "orders"), (dict(phase=0.3), "phase"),
                                          (dict(rpm=[-5.0, 100.0]), "rpm")])
def test_bad_input_is_refused_by_name(kwargs, name):
    rpm = kwargs.pop("rpm", [100.0, 200.0])
    with pytest.raises(ValueError, match=name):
        gearcore.campbell(gearcore.presets.drivetrain("locomotive"), rpm, **kwargs)


def test_a_train_without_tooth_counts_is_refused_before_the_modes():
    t = gearcore.Drivetrain()
    t.add_body("a", inertia=0.1)
    t.add_body("b", inertia=0.2)
    t.add_mesh("a", "b", stiffness=1e8, base_radii=(0.05, 0.1))
    with pytest.raises(ValueError, match="teeth"):
        gearcore.campbell(t, [100.0, 200.0])
