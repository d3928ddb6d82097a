# The one set of defaults of the CLI and the Python functions (issue 27, item 10), and the settings
# chosen for a drive from its linear modes: a transient long enough for its slowest mode to decay,
# sampling and a spectrum that reach its fastest natural frequency; and the "still settling" check.
"""Defaults, and settings chosen for a model from its modes: :data:`DEFAULTS`, :func:`modes`,
:func:`settle_transient`, :func:`samples_per_period_for`, :func:`harmonics_for`, :func:`still_settling`."""

import math

import numpy as np

from .kinds import mesh_index
from .units import static_state

__all__ = ["DEFAULTS", "harmonics_for", "modes", "samples_per_period_for", "settle_transient", "still_settling"]

# The defaults every surface shares (the CLI's options show these; the Python functions' keyword
# defaults are the same numbers). "auto" values are chosen for the drive by the functions below.
DEFAULTS = {
    "method": "dop853",            # one-point runs (simulate, lyapunov, floquet, kv)
    "sweep_method": "propagator",  # sweeps (bifurcation, regime maps): same classes, ~5-15x faster
    "transient": 300,              # the least transient "auto" chooses (mesh periods)
    "samples": 64,                 # Poincare samples per sweep point
    "periods": 100,                # recorded periods of one response
    "samples_per_period": 32,      # the least sampling "auto" chooses
    "lyapunov_periods": 500,       # averaging window of a sweep's largest exponent
}

# The transient lets the slowest free oscillation decay by this factor.
SETTLE_DECAY = 1e-6
# Samples per cycle of the fastest natural oscillation: a smooth phase portrait, not a polygon
# (the response carries the mesh harmonics too, so a few times Nyquist's two).
SAMPLES_PER_CYCLE = 48


def modes(model):
    """Natural frequencies and decay rates of ``model`` linearised about its static state in
    contact, with the mesh stiffness at its mean (per unit tau).

    Returns
    -------
    frequency, decay : ndarray
        Damped angular frequencies (rad per unit tau, >= 0) and decay rates (1/tau) of the
        eigenvalues, one entry per complex pair or real eigenvalue, fastest first.

    Examples
    --------
    >>> import gearcore
    >>> f, d = modes(gearcore.Model(dof=1, c33=0.1))
    >>> round(float(f[0]), 4), round(float(d[0]), 4)  # sqrt(1 - 0.05^2), c33 / 2
    (0.9987, 0.05)
    """
    if hasattr(model, "linear_matrices"):   # a TrainModel: its mean-stiffness matrices
        A, B = model.linear_matrices()
        n = model.n
        J = np.zeros((2 * n, 2 * n))
        J[0::2, 1::2] = np.eye(n)
        J[1::2, 0::2], J[1::2, 1::2] = -B, -A
        lam = np.linalg.eigvals(J)
        lam = lam[lam.imag >= 0]
        order = np.argsort(-np.abs(lam.imag))
        return np.abs(lam.imag[order]), -lam.real[order]
    y = static_state(model)
    dim = y.size
    T = 2.0 * math.pi / model.Omega
    J = np.zeros((dim, dim))
    taus = np.linspace(0.0, T, 16, endpoint=False)
    h = 1e-6
    for tau in taus:  # the Jacobian averaged over a mesh period: the mean stiffness
        for j in range(dim):
            e = np.zeros(dim)
            e[j] = h
            J[:, j] += (model.rhs(tau, y + e, 1) - model.rhs(tau, y - e, 1)) / (2 * h)
    lam = np.linalg.eigvals(J / taus.size)
    lam = lam[lam.imag >= 0]
    order = np.argsort(-np.abs(lam.imag))
    return np.abs(lam.imag[order]), -lam.real[order]


def settle_transient(model, floor=None, cap=200_000):
    """Mesh periods for the slowest free oscillation of ``model`` to decay by 1e-6, at least
    ``floor`` (default ``DEFAULTS["transient"]``), at most ``cap``.

    Returns
    -------
    int

    Examples
    --------
    >>> import gearcore
    >>> settle_transient(gearcore.Model(dof=1, c33=0.01, Omega=1.0))  # ln(1e6) / 0.005 / 2 pi
    440
    """
    floor = DEFAULTS["transient"] if floor is None else floor
    _, decay = modes(model)
    slow = float(np.min(decay)) if decay.size else 0.0
    if not slow > 0:
        return int(cap)
    periods = math.log(1.0 / SETTLE_DECAY) / slow * model.Omega / (2.0 * math.pi)
    return int(min(cap, max(floor, math.ceil(periods))))


def samples_per_period_for(model, floor=None):
    """Samples per mesh period that give the fastest natural oscillation ``SAMPLES_PER_CYCLE``
    (48) samples per cycle, at least ``floor`` (default ``DEFAULTS["samples_per_period"]``),
    rounded up to a multiple of 8.

    Returns
    -------
    int

    Examples
    --------
    >>> import gearcore
    >>> samples_per_period_for(gearcore.Model(dof=1, Omega=0.2))  # 5 natural cycles a mesh period
    240
    """
    floor = DEFAULTS["samples_per_period"] if floor is None else floor
    freq, _ = modes(model)
    cycles = float(np.max(freq)) / model.Omega if freq.size else 0.0
    n = max(floor, math.ceil(SAMPLES_PER_CYCLE * cycles))
    return int(8 * math.ceil(n / 8))


def harmonics_for(model, floor=4.0):
    """The highest frequency of a response's spectrum, in mesh harmonics: 1.5 times the fastest
    natural frequency over the mesh frequency, at least ``floor``.

    Returns
    -------
    float

    Examples
    --------
    >>> import gearcore
    >>> round(harmonics_for(gearcore.Model(dof=1, Omega=0.2, c33=0.0)), 3)
    7.5
    """
    freq, _ = modes(model)
    return float(max(floor, 1.5 * float(np.max(freq)) / model.Omega)) if freq.size else float(floor)


def still_settling(result, blocks=8):
    """Why a recorded response is still settling, or "" if it is not: the spread of its Poincare
    points (w3) shrinks from each of the last six of ``blocks`` equal parts of the record to the
    next, by a factor above 1.5 overall (a stationary response, periodic, quasi-periodic or chaotic,
    does that by chance with probability about 1/6! = 1.4e-3).

    Returns
    -------
    str

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.Model(dof=1, c33=0.01, Pm=0.1, Ea=0.02, Omega=0.5)
    >>> bool(still_settling(gearcore.simulate(m, transient=0, periods=64, y0=[1.6, 0.0])))
    True
    >>> bool(still_settling(gearcore.simulate(m, transient=3000, periods=64)))
    False
    """
    p = np.asarray(result.poincare)
    if p.shape[0] < 2 * blocks:
        return ""
    w = p[:, mesh_index(result.model) if getattr(result, "model", None) is not None else p.shape[1] - 2]
    spread = np.array([np.ptp(b) for b in np.array_split(w, blocks)])
    # Below the integrator's accuracy a converged orbit's points scatter by round-off that may
    # shrink too: not settling.
    noise = 1e-7 * max(1.0, float(np.max(np.abs(w))))
    # The first parts may still hold the start's own swing: the last six decide.
    tail = spread[-6:]
    if not (np.all(np.diff(tail) < 0) and tail[0] > 1.5 * tail[-1] and tail[0] > noise):
        return ""
    return (f"the response is still settling: the spread of its Poincare points shrinks from "
            f"{tail[0]:.3g} to {tail[-1]:.3g} (units of b) over the recorded periods")
