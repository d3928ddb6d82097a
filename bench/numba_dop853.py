# A fair numba contender for bench/compare.py: DOP853 (scipy's coefficients, step control and
# 7th-order dense output) compiled whole by numba, with the backlash event location and the
# stiffness-jump stops compiled too, written as a numba user who knows the model would write it.
"""Numba-compiled DOP853 with compiled event location for the bench_point workload.

Optional dependency of ``bench/`` only (``pip install numba``): gearcore never imports it.
"""

import math

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _coef


def make_runner(params, contact_ratio, high, low, transient, periods):
    """A function ``run(rtol) -> Poincare samples (periods x 6)``, already compiled.

    Parameters
    ----------
    params : dict
        c11, c22, c33, k11, k22, mass_ratio1, mass_ratio2, Pm, Ea, Omega (nondimensional).
    contact_ratio, high, low : float
        The rectangular mesh stiffness (levels high for the double-contact part of the period).
    transient, periods : int
        Mesh periods run before recording, and recorded (one sample at each period's start).

    Returns
    -------
    (callable, str)
        The runner (atol = rtol / 100, as every row of the comparison) and a version string.

    Raises
    ------
    ImportError
        numba is not installed.
    """
    import numba

    c11, c22, c33 = params["c11"], params["c22"], params["c33"]
    k11, k22 = params["k11"], params["k22"]
    r1, r2 = params["mass_ratio1"], params["mass_ratio2"]
    pm, om = params["Pm"], params["Omega"]
    amp = params["Ea"] * om * om
    jump = 2.0 * math.pi * (contact_ratio - 1.0)
    n_total = transient + periods
    A = np.ascontiguousarray(_coef.A, dtype=np.float64)
    C = np.ascontiguousarray(_coef.C, dtype=np.float64)
    B = np.ascontiguousarray(_coef.A[_coef.N_STAGES, :_coef.N_STAGES], dtype=np.float64)
    E3 = np.ascontiguousarray(_coef.E3, dtype=np.float64)
    E5 = np.ascontiguousarray(_coef.E5, dtype=np.float64)
    Dm = np.ascontiguousarray(_coef.D, dtype=np.float64)
    S = _coef.N_STAGES  # 12 stages, 13 with the FSAL stage, 16 with the dense-output stages

    @numba.njit(cache=False)
    def rhs(t, y, kb, mode, out):
        # Mesh force: the dead zone of the backlash per branch (1 drive, 0 separated, -1 back).
        spring = kb * (y[4] - 1.0) if mode == 1 else (kb * (y[4] + 1.0) if mode == -1 else 0.0)
        fn = c33 * y[5] + spring
        a1 = -c11 * y[1] - k11 * y[0] - r1 * fn
        a2 = -c22 * y[3] - k22 * y[2] + r2 * fn
        out[0] = y[1]
        out[1] = a1
        out[2] = y[3]
        out[3] = a2
        out[4] = y[5]
        out[5] = pm + amp * math.cos(om * t) - fn + a1 - a2

    @numba.njit(cache=False)
    def leaves(mode, w):
        # The branch is left where g turns <= 0 (g > 0 inside): (g, branch entered, boundary w3).
        if mode == 1:
            return w - 1.0, 0, 1.0
        if mode == -1:
            return -w - 1.0, 0, -1.0
        if 1.0 - w <= w + 1.0:
            return 1.0 - w, 1, 1.0
        return w + 1.0, -1, -1.0

    @numba.njit(cache=False)
    def dense_w(F, y_old, x, i):
        # scipy's Dop853DenseOutput for component i at x in [0, 1].
        v = 0.0
        for j in range(6, -1, -1):
            v += F[j, i]
            v *= x if (6 - j) % 2 == 0 else 1.0 - x
        return v + y_old[i]

    @numba.njit(cache=False)
    def run(rtol, atol):
        n = 6
        K = np.zeros((16, n))
        F = np.zeros((7, n))
        y = np.zeros(n)
        y[4] = 1.0 + pm / (high * (contact_ratio - 1.0) + low * (2.0 - contact_ratio))
        mode = 1
        ynew = np.zeros(n)
        ys = np.zeros(n)
        f = np.zeros(n)
        out = np.empty((periods, n))
        h = 0.05
        for k in range(n_total):
            if k >= transient:
                out[k - transient, :] = y
            for piece in range(2):
                ta = (2.0 * math.pi * k + (0.0 if piece == 0 else jump)) / om
                tb = (2.0 * math.pi * k + (jump if piece == 0 else 2.0 * math.pi)) / om
                kb = high if piece == 0 else low
                t = ta
                rhs(t, y, kb, mode, f)
                rejected = False
                while tb - t > 1e-14 * max(1.0, abs(tb)):
                    hh = min(h, tb - t)
                    last = hh >= tb - t
                    for i in range(n):
                        K[0, i] = f[i]
                    for s in range(1, S):
                        for i in range(n):
                            acc = 0.0
                            for j in range(s):
                                acc += A[s, j] * K[j, i]
                            ys[i] = y[i] + hh * acc
                        rhs(t + C[s] * hh, ys, kb, mode, K[s])
                    for i in range(n):
                        acc = 0.0
                        for j in range(S):
                            acc += B[j] * K[j, i]
                        ynew[i] = y[i] + hh * acc
                    rhs(t + hh, ynew, kb, mode, K[S])
                    e5 = 0.0
                    e3 = 0.0
                    for i in range(n):
                        sc = atol + rtol * max(abs(y[i]), abs(ynew[i]))
                        a5 = 0.0
                        a3 = 0.0
                        for j in range(S + 1):
                            a5 += E5[j] * K[j, i]
                            a3 += E3[j] * K[j, i]
                        e5 += (a5 / sc) ** 2
                        e3 += (a3 / sc) ** 2
                    err = 0.0 if e5 == 0.0 and e3 == 0.0 else hh * e5 / math.sqrt((e5 + 0.01 * e3) * n)
                    if err >= 1.0:
                        h = hh * max(0.2, 0.9 * err ** (-1.0 / 8.0))
                        rejected = True
                        continue
                    factor = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-1.0 / 8.0))
                    if rejected:
                        factor = min(1.0, factor)
                    rejected = False
                    g1, to, theta = leaves(mode, ynew[4])
                    if g1 <= 0.0:
                        # A crossing in the step: the dense output (3 more stages), the root on it.
                        for s in range(S + 1, 16):
                            for i in range(n):
                                acc = 0.0
                                for j in range(s):
                                    acc += A[s, j] * K[j, i]
                                ys[i] = y[i] + hh * acc
                            rhs(t + C[s] * hh, ys, kb, mode, K[s])
                        for i in range(n):
                            dy = ynew[i] - y[i]
                            F[0, i] = dy
                            F[1, i] = hh * K[0, i] - dy
                            F[2, i] = 2.0 * dy - hh * (K[S, i] + K[0, i])
                            for r in range(4):
                                acc = 0.0
                                for j in range(16):
                                    acc += Dm[r, j] * K[j, i]
                                F[3 + r, i] = hh * acc
                        lo, hi = 0.0, 1.0
                        sgn = 1.0 if theta == 1.0 else -1.0
                        if mode != 0:
                            sgn = -sgn  # drive: w - 1 falls; back: -w - 1 falls
                        # g(x) = sgn * (theta - w(x)) with g(0) >= 0 > g(1): bisection to rounding.
                        while (hi - lo) * hh > 2e-16 * max(1.0, abs(t)):
                            mid = 0.5 * (lo + hi)
                            if sgn * (theta - dense_w(F, y, mid, 4)) > 0.0:
                                lo = mid
                            else:
                                hi = mid
                        for i in range(n):
                            ynew[i] = dense_w(F, y, hi, i)
                        ynew[4] = theta
                        t = t + hi * hh
                        mode = to
                        for i in range(n):
                            y[i] = ynew[i]
                        rhs(t, y, kb, mode, f)
                    else:
                        t = tb if last else t + hh
                        for i in range(n):
                            y[i] = ynew[i]
                            f[i] = K[S, i]
                    h = hh * factor
        return out

    run(1e-6, 1e-8)  # compiles (not timed)
    return (lambda rtol: run(rtol, rtol * 1e-2)), f"numba {numba.__version__}"
