# Tests of gearcore.TrainModel: argument checks naming the parameter, exact Omega scaling of the forcing,
# the Jacobian trace against finite differences of the numpy reference, copies, pickling, JSON, and the
# compiled rhs against the reference where the core has the train model.
import json
import pickle

import numpy as np
import pytest

import gearcore
import train_reference
from gearcore import Stiffness, TrainModel


def _two_mesh(Omega=1.3):
    rng = np.random.default_rng(4)
    n = 4
    return TrainModel(
        A=0.02 * rng.normal(size=(n, n)), B=np.diag([0.0, 0.0, 0.6, 1.1]) + 0.05 * rng.normal(size=(n, n)),
        f0=[0.1, 0.05, 0.0, 0.0], Omega=Omega, labels=["m1", "m2", "y1", "y2"],
        meshes=[dict(coordinate=0, stiffness=Stiffness.rectangular(1.6, 1.2, 0.7), damping=0.05, gain=rng.normal(size=n),
                     half_backlash=1.0, harmonic=3, phase=0.4),
                dict(coordinate=1, stiffness=Stiffness.fourier(0.8, cos=[0.1]), damping=0.03, gain=rng.normal(size=n),
                     half_backlash=0.7, harmonic=2, backlash=False)],
        forcing=[dict(order=3, cos=rng.normal(size=(3, n)), sin=rng.normal(size=(3, n))),
                 dict(order=2, cos=rng.normal(size=n))])


def test_checks_name_the_parameter():
    ok = dict(A=[[0.0]], B=[[0.0]], meshes=[dict(coordinate=0, gain=[1.0])])
    for change, word in ((dict(Omega=0.0), "Omega"), (dict(B=[[0.0, 1.0]]), "B"), (dict(f0=[1.0, 2.0]), "f0"),
                         (dict(meshes=[]), "meshes"), (dict(meshes=[dict(coordinate=1, gain=[1.0])]), "coordinate"),
                         (dict(meshes=[dict(coordinate=0, gain=[1.0], damping=-1.0)]), "damping"),
                         (dict(meshes=[dict(coordinate=0, gain=[1.0], harmonic=0)]), "harmonic"),
                         (dict(meshes=[dict(coordinate=0, gain=[1.0], half_backlash=0.0)]), "half_backlash"),
                         (dict(meshes=[dict(coordinate=0, gain=[1.0], stiffness=2.0)]), "stiffness"),
                         (dict(meshes=[dict(coordinate=0, gain=[1.0, 2.0])]), "gain"),
                         (dict(forcing=[dict(order=0)]), "order"), (dict(labels=["a", "b"]), "labels"),
                         (dict(A=[[np.nan]]), "A")):
        with pytest.raises(ValueError, match=word):
            TrainModel(**{**ok, **change})
    with pytest.raises(ValueError, match="unknown"):
        TrainModel(**ok).replace(omega=1.0)


def test_properties_and_trace_against_finite_differences():
    m = _two_mesh()
    assert (m.dim, m.n_meshes, m.labels) == (8, 2, ["m1", "m2", "y1", "y2"])
    assert m.period == 2 * np.pi / 1.3
    assert m.state_labels[:2] == ["m1", "m1'"]
    rng = np.random.default_rng(0)
    y, tau, h = 3 * rng.normal(size=8), 0.7, 1e-6
    J = np.array([(train_reference.rhs_at(m, tau, y + h * e) - train_reference.rhs_at(m, tau, y - h * e)) / (2 * h)
                  for e in np.eye(8)]).T
    assert abs(np.trace(J) - m.jacobian_trace) < 1e-8
    with pytest.raises(AttributeError):
        m.Omega = 2.0


def test_replace_omega_is_exact_for_each_power():
    m = _two_mesh(1.3)
    r = m.replace(Omega=2.1)
    for (k, fc, fs), h in zip(r.harmonics(), m.forcing):
        assert np.array_equal(fc, h["cos"][0] + 2.1 * h["cos"][1] + 2.1 ** 2 * h["cos"][2])
        assert np.array_equal(fs, h["sin"][0] + 2.1 * h["sin"][1] + 2.1 ** 2 * h["sin"][2])
    assert r.replace(Omega=1.3) == m and r != m


def test_pickle_json_and_equality():
    m = _two_mesh()
    assert pickle.loads(pickle.dumps(m)) == m
    d = json.loads(json.dumps(m.to_dict()))
    assert d["meshes"][0]["stiffness"]["kind"] == "rectangular" and d["meshes"][1]["backlash"] is False
    assert np.array_equal(np.array(d["A"]), m.A)


def test_core_rhs_matches_reference():
    m = _two_mesh()
    rng = np.random.default_rng(2)
    for _ in range(50):
        y, tau = 2 * rng.normal(size=m.dim), rng.uniform(0, 40)
        np.testing.assert_allclose(m.rhs_at(tau, y), train_reference.rhs_at(m, tau, y), rtol=1e-13, atol=1e-13)
    assert abs(m._core.jacobian_trace - m.jacobian_trace) < 1e-14
