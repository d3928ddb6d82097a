# A train's long forcing series (the loaded TE over a pinion revolution: 183 lines) is evaluated in
# the core by rotation from order to order, restarted directly every few orders: its right-hand side
# against the series summed here term by term with numpy's cos and sin, over the whole period and far
# along tau, with gaps in the orders (dropped lines) and orders out of order.
import numpy as np

import gearcore


def _series_model(orders, rng, Omega=0.37, n=2):
    A, B = np.diag(rng.uniform(0.01, 0.1, n)), np.diag(rng.uniform(0.5, 2.0, n))
    forcing = [dict(order=int(k), cos=rng.normal(size=(3, n)), sin=rng.normal(size=(3, n))) for k in orders]
    return gearcore.TrainModel(A=A, B=B, Omega=Omega, forcing=forcing,
                               meshes=[dict(coordinate=0, gain=[1.0] + [0.0] * (n - 1))])


def test_rotated_series_equals_the_direct_sum():
    rng = np.random.default_rng(11)
    # 1..40 with gaps of 2, 3 and 6, then isolated high orders, shuffled (the core sorts them).
    orders = [k for k in range(1, 41) if k not in (7, 12, 13, 20, 21, 22, 23, 24)] + [57, 58, 183, 2760]
    rng.shuffle(orders)
    m = _series_model(orders, rng)
    bare = m.replace(forcing=[])
    terms = m.harmonics()
    eps = np.finfo(float).eps
    for tau in np.concatenate([rng.uniform(0, m.period, 20), rng.uniform(1e3, 1e4, 20)]):
        y = rng.normal(size=m.dim)
        got = (m.rhs_at(tau, y) - bare.rhs_at(tau, y))[1::2]
        # The reference in extended precision; either double evaluation carries the rounding of its
        # argument k Omega tau (a few eps of it, times the term), plus a few dozen eps of the term.
        x = np.array([np.longdouble(k) * np.longdouble(m.Omega) * np.longdouble(tau) for k, _, _ in terms])
        ref = sum(fc * np.cos(xi) + fs * np.sin(xi) for (k, fc, fs), xi in zip(terms, x))
        bound = sum((np.abs(fc) + np.abs(fs)) * (4 * float(xi) * eps + 64 * eps) for (k, fc, fs), xi in zip(terms, x))
        assert np.all(np.abs(got - ref.astype(float)) <= bound), (tau, got - ref.astype(float), bound)


def test_short_series_keeps_the_direct_evaluation():
    """Below eight lines the terms are evaluated one by one, as before (bit for bit)."""
    rng = np.random.default_rng(2)
    m = _series_model([1, 2, 5], rng)
    bare = m.replace(forcing=[])
    for tau in rng.uniform(0, 50, 10):
        y = rng.normal(size=m.dim)
        got = (m.rhs_at(tau, y) - bare.rhs_at(tau, y))[1::2]
        parts = sum(fc * np.cos(k * m.Omega * tau) + fs * np.sin(k * m.Omega * tau) for k, fc, fs in m.harmonics())
        np.testing.assert_allclose(got, parts, rtol=1e-14, atol=1e-15 * np.abs(parts).max())
