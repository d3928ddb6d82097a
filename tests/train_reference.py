# Pure-numpy reference of the nondimensional train model (gearcore.TrainModel), written from the
# equations alone so that the compiled core's rhs and the analyses on trains can be checked against it.
"""Reference right-hand side and integrator of the train model.

Reads only plain attributes of the model (``n, A, B, f0, Omega, meshes, forcing``) and evaluates the
stiffness waveforms with tests/reference.py (independent of the core)::

    q'' = -A q' - B q - sum_m gain_m F_m + f0 + sum_h (fc_h cos(k_h Omega tau) + fs_h sin(k_h Omega tau))
    F_m = damping_m q_{i_m}' + kbar_m(harmonic_m Omega tau + phase_m) f_m(q_{i_m})
"""

import numpy as np
from scipy.integrate import solve_ivp

from reference import stiffness_value

__all__ = ["rhs_at", "simulate", "deadzone"]


def deadzone(w, beta, backlash=True):
    """f(w): the dead zone of half width beta (w itself without backlash)."""
    if not backlash:
        return w
    return w - beta if w > beta else (w + beta if w < -beta else 0.0)


def rhs_at(model, tau, y):
    """dy/dtau of ``model`` at ``tau``, ``y`` (interleaved state), branches from the state."""
    y = np.asarray(y, dtype=float)
    q, v = y[0::2], y[1::2]
    W = model.Omega
    acc = -model.A @ v - model.B @ q + model.f0
    for h in model.forcing:
        scale = np.array([1.0, W, W * W])
        acc = acc + (scale @ h["cos"]) * np.cos(h["order"] * W * tau) + (scale @ h["sin"]) * np.sin(h["order"] * W * tau)
    for m in model.meshes:
        i = m["coordinate"]
        k = stiffness_value(m["stiffness"], m["harmonic"] * W * tau + m["phase"])
        F = m["damping"] * v[i] + k * deadzone(q[i], m["half_backlash"], m["backlash"])
        acc = acc - m["gain"] * F
    out = np.empty_like(y)
    out[0::2], out[1::2] = v, acc
    return out


def simulate(model, y0, periods, samples_per_period=1, rtol=1e-11, atol=1e-12):
    """Integrate ``periods`` excitation periods from ``y0`` with scipy's DOP853 (no events: accurate
    for smooth stiffness waveforms and orbits that stay on one contact branch); returns the states at
    the sample times (periods * samples_per_period + 1, 2 n)."""
    T = model.period
    t_eval = np.linspace(0.0, periods * T, periods * samples_per_period + 1)
    sol = solve_ivp(lambda t, y: rhs_at(model, t, y), (0.0, periods * T), np.asarray(y0, float),
                    method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
    return sol.y.T
