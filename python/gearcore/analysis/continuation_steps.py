# The steps of pseudo-arclength continuation (gearcore.continuation): the extended system
# F(x, p) = P^n(x; p) - x, the tangent and the Newton corrector, the test functions of the fold,
# period-doubling, Neimark-Sacker and grazing points, their location by bisection, and the loop.
"""The continuation loop and its special-point location (see :func:`gearcore.continuation`)."""

import math
import time

import numpy as np

from .continuation_result import ContinuationResult, SpecialPoint
from .floquet import stroboscopic_map
from ..integrate.simulate import simulate
from ..integrate.errors import solver_error
from ..model.kinds import mesh_index


# ---------------------------------------------------------------------------------------------


def _sorted_eigvals(M, imag_tol):
    mu = np.linalg.eigvals(M)
    mu = np.where(np.abs(mu.imag) <= imag_tol * np.abs(mu), mu.real + 0j, mu)
    return mu[np.lexsort((-mu.imag, -mu.real, -np.abs(mu)))]


class _OutsideDomain(RuntimeError):
    """A trial parameter the model rejects (e.g. K <= 0): a failed trial point, like a solver
    failure, so the step is halved instead of the ValueError ending the branch."""


class _Problem:
    """F(z) = P^n(x; p) - x with z = (x, u), p = origin + scale * u, and its Jacobian."""

    def __init__(self, build, n, scale, origin, integ, h):
        self.build, self.n, self.scale, self.origin, self.integ = build, n, scale, origin, integ
        self.h = h  # central-difference step in p
        self.evaluations = 0

    def p(self, z):
        return self.origin + self.scale * z[-1]

    def model(self, p):
        try:
            return self.build(float(p))
        except ValueError as e:   # start and stop were validated: only a trial point gets here
            raise _OutsideDomain(str(e)) from None

    def image(self, model, x):
        r = simulate(model, transient=0, periods=self.n, samples_per_period=1, y0=x,
                     rtol=self.integ["rtol"], atol=self.integ["atol"], method=self.integ["method"],
                     bound=self.integ["bound"])
        if not r.success:
            raise solver_error(r.message)
        return r.y_final

    def evaluate(self, z):
        """(F, [M - I | dF/du], M) at z."""
        x, p = z[:-1], self.p(z)
        m = self.model(p)
        img, M = stroboscopic_map(m, x, n=self.n, **self.integ)
        plus = self.image(self.model(p + self.h), x)
        minus = self.image(self.model(p - self.h), x)
        self.evaluations += 1
        Fu = (plus - minus) / (2.0 * self.h) * self.scale
        J = np.hstack([M - np.eye(x.size), Fu[:, None]])
        return img - x, J, M


def _tangent(J, previous):
    """The unit null vector of J (d x d+1) oriented along ``previous``."""
    A = np.vstack([J, previous[None, :]])
    b = np.zeros(A.shape[0])
    b[-1] = 1.0
    try:
        t = np.linalg.solve(A, b)
    except np.linalg.LinAlgError:
        t = np.linalg.svd(J)[2][-1]
        if t @ previous < 0:
            t = -t
    return t / np.linalg.norm(t)


def _correct(prob, z, row, target, tol, max_iter):
    """Newton on (F(z), row . z - target) from z. Returns (z, J, M) or None."""
    for _ in range(max_iter + 1):
        try:
            F, J, M = prob.evaluate(z)
        except RuntimeError:  # SolverError is a RuntimeError too: the trial point failed
            return None
        x = z[:-1]
        if not np.all(np.isfinite(F)):
            return None
        if np.abs(F).max() <= tol * max(1.0, np.abs(x).max()) and abs(row @ z - target) <= 1e-12:
            return z, J, M
        A = np.vstack([J, row[None, :]])
        rhs = -np.concatenate([F, [row @ z - target]])
        try:
            dz = np.linalg.solve(A, rhs)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(dz)):
            return None
        z = z + dz
    return None


def _w3_extrema(model, x, n, spp, integ):
    """(min, max) of w3 over n periods from x: the samples, refined between samples where w3'
    changes sign by the quintic Hermite interpolant of (w3, w3', w3'') (error O(h^6) on a smooth
    piece)."""
    r = simulate(model, transient=0, periods=n, samples_per_period=spp, y0=x, rtol=integ["rtol"],
                 atol=integ["atol"], method=integ["method"], bound=integ["bound"])
    if not r.success:
        raise solver_error(r.message)
    i = mesh_index(model)
    t = np.append(r.t, n * model.period)
    y = np.vstack([r.y, r.y_final])
    w, v = y[:, i], y[:, i + 1]
    lo, hi = w.min(), w.max()
    h = t[1] - t[0]
    for k in np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:])):
        a0 = model.rhs(t[k], y[k])[i + 1]
        a1 = model.rhs(t[k + 1], y[k + 1])[i + 1]
        c = _quintic(w[k], v[k] * h, a0 * h * h, w[k + 1], v[k + 1] * h, a1 * h * h)
        roots = np.roots(np.polyder(c))
        s = roots.real[(np.abs(roots.imag) < 1e-9) & (roots.real > 0) & (roots.real < 1)]
        if s.size:
            vals = np.polyval(c, s)
            lo, hi = min(lo, vals.min()), max(hi, vals.max())
    return float(lo), float(hi)


def _quintic(f0, d0, s0, f1, d1, s1):
    """Coefficients (highest first) of the quintic on [0, 1] with the given values, first and
    second derivatives at both ends."""
    a = np.array([[1, 1, 1], [3, 4, 5], [6, 12, 20]], dtype=float)
    b = np.array([f1 - f0 - d0 - s0 / 2, d1 - d0 - s0, s1 - s0])
    c3, c4, c5 = np.linalg.solve(a, b)
    return np.array([c5, c4, c3, s0 / 2, d0, f0])


class _Point:
    __slots__ = ("z", "J", "M", "t", "mu", "wmin", "wmax", "s")


def _point(prob, z, J, M, previous_t, ctx):
    pt = _Point()
    pt.z, pt.J, pt.M = z, J, M
    pt.t = _tangent(J, previous_t)
    pt.mu = _sorted_eigvals(M, ctx["imag_tol"])
    if ctx["extrema"]:
        pt.wmin, pt.wmax = _w3_extrema(prob.model(prob.p(z)), z[:-1], prob.n, ctx["spp"],
                                       prob.integ)
    else:
        pt.wmin = pt.wmax = math.nan
    return pt


def _tests(pt, ctx, backlash):
    """Test functions whose sign changes mark the special points."""
    mu, itol = pt.mu, ctx["imag_tol"]
    complex_ = np.abs(mu.imag) > itol * np.abs(mu)
    out = {"fold": pt.t[-1],
           "period-doubling": float(np.prod(1.0 + mu).real),
           # The number of complex multipliers outside the unit circle changes at a
           # Neimark-Sacker point; located by the modulus of the crossing pair.
           "neimark-sacker": int(np.sum(complex_ & (np.abs(mu) > 1.0)))}
    if backlash:
        for e, b in (("min", 1), ("min", -1), ("max", 1), ("max", -1)):
            out[f"{e} w3 = {b}"] = (pt.wmin if e == "min" else pt.wmax) - b * ctx.get("beta", 1.0)
    return out


def _ns_modulus(mu, itol, count_before):
    """The modulus of the complex multiplier that crosses: the (count_before + 1)-th largest
    complex one, minus 1."""
    c = np.sort(np.abs(mu[np.abs(mu.imag) > itol * np.abs(mu)]))[::-1]
    if c.size <= count_before:
        return math.nan
    return float(c[count_before] - 1.0)


def _locate(prob, a, b, key, ctx, backlash):
    """Locate the zero of test ``key`` between branch points a and b along a's tangent, by the
    Illinois variant of regula falsi on the arclength (bisection where a correction fails)."""
    base, t = a.z, a.t
    if key == "neimark-sacker":
        k = min(_tests(a, ctx, backlash)[key], _tests(b, ctx, backlash)[key])

        def g(pt):
            return _ns_modulus(pt.mu, ctx["imag_tol"], k)
    else:
        def g(pt):
            return float(_tests(pt, ctx, backlash)[key])

    lo, hi = (0.0, a), (float(t @ (b.z - base)), b)
    g_lo, g_hi = g(a), g(b)
    best = a if abs(g_lo) < abs(g_hi) else b
    side = 0
    for _ in range(60):
        p_lo, p_hi = prob.p(lo[1].z), prob.p(hi[1].z)
        width = hi[0] - lo[0]
        # A fold is a turning point of p(s): p is flat there, so its bracket must also be
        # narrow in the arclength for the state and the multipliers to be accurate.
        if abs(p_hi - p_lo) <= ctx["locate_tol"] and (key != "fold" or width < 1e-7):
            break
        if width < 1e-13:
            break
        s = 0.5 * (lo[0] + hi[0])
        if np.isfinite(g_lo) and np.isfinite(g_hi) and g_hi != g_lo:
            s = lo[0] - g_lo * width / (g_hi - g_lo)
            if not lo[0] + 0.01 * width < s < hi[0] - 0.01 * width:
                s = 0.5 * (lo[0] + hi[0])
        guess = lo[1].z + (s - lo[0]) / width * (hi[1].z - lo[1].z)
        res = _correct(prob, guess, t, t @ base + s, ctx["tol"], ctx["newton_iter"])
        if res is None:
            break
        pt = _point(prob, res[0], res[1], res[2], t, ctx)
        gs = g(pt)
        best = pt
        if not np.isfinite(gs):
            break
        if (gs > 0) == (g_lo > 0):
            lo, g_lo = (s, pt), gs
            if side == -1:
                g_hi *= 0.5
            side = -1
        else:
            hi, g_hi = (s, pt), gs
            if side == 1:
                g_lo *= 0.5
            side = 1
    return best


def _special(prob, pt, key, index, ctx):
    mu = pt.mu
    state = pt.z[:-1].copy()
    value = prob.p(pt.z)
    if key.startswith(("min", "max")):
        return SpecialPoint("grazing", value, index, mu.copy(), state, detail=key)
    vec = None
    if key == "period-doubling":
        w, V = np.linalg.eig(pt.M)
        j = int(np.argmin(np.abs(w + 1.0)))
        vec = np.real(V[:, j])
        vec = vec / np.linalg.norm(vec)
    return SpecialPoint(key, value, index, mu.copy(), state, eigenvector=vec)


def _run(ctx, settings, *, z0, t0, first_step, origin_text):
    """The continuation loop from z0 (a point of the branch, or a branch point when t0 is given)."""
    n = settings["n"]
    scale = ctx["scale"]
    prob = _Problem(ctx["build"], n, scale, ctx["origin"], ctx["integ"],
                    ctx["dp_rel"] * ctx["span"])
    lo_u, hi_u = (ctx["lo"] - ctx["origin"]) / scale, (ctx["hi"] - ctx["origin"]) / scale
    ds_min, ds_max = settings["min_step"] / scale, settings["max_step"] / scale
    backlash = ctx["backlash"]
    t_start = time.perf_counter()
    pts, special = [], []
    if t0 is None:
        res = _correct(prob, z0, np.eye(z0.size)[-1], z0[-1], ctx["tol"], ctx["newton_iter"])
        if res is None:
            raise solver_error(f"no period-{n} orbit at the start {settings['param']} = "
                               f"{prob.p(z0):g}: the corrector did not converge")
        guess_t = np.zeros(z0.size)
        guess_t[-1] = ctx["direction"]
        pts.append(_point(prob, *res, guess_t, ctx))
        if pts[0].t[-1] * ctx["direction"] < 0:
            pts[0].t = -pts[0].t
        ds = first_step
    else:
        # Branch switching: the first step leaves the pitchfork along t0 (the orbit at z0 is a
        # solution of the period-2n problem, but its tangent there is degenerate).
        res = None
        ds = first_step
        while ds >= ds_min:
            res = _correct(prob, z0 + ds * t0, t0, t0 @ z0 + ds, ctx["tol"], ctx["newton_iter"])
            if res is not None and np.abs(res[0][:-1] - z0[:-1]).max() > 0.1 * ds:
                break
            res = None
            ds *= 0.5
        if res is None:
            raise solver_error(f"no period-{n} branch found next to the period doubling at "
                               f"{prob.p(z0):g}")
        pts.append(_point(prob, *res, t0, ctx))
        ds = first_step
    reason = "step limit"
    count = 0
    while True:
        if count >= settings["max_steps"]:
            reason = f"step limit ({settings['max_steps']} steps)"
            break
        a = pts[-1]
        res = None
        while res is None:
            pred = a.z + ds * a.t
            res = _correct(prob, pred, a.t, a.t @ a.z + ds, ctx["tol"], ctx["newton_iter"])
            if res is not None and ds > 2.0 * ds_min:
                # Reject a corrector that went far from the predictor or a sharp turn of the
                # tangent: the sign of a jump onto another part of the branch across a fold.
                turn = float(a.t @ _tangent(res[1], a.t))
                if np.linalg.norm(res[0] - pred) > 0.3 * ds or turn < 0.9:
                    res = None
            if res is None:
                ds *= 0.5
                if ds < ds_min:
                    break
        if res is None:
            reason = (f"the corrector did not converge with the smallest step "
                      f"{settings['min_step']:g} after {settings['param']} = {prob.p(a.z):.8g}")
            break
        z, J, M = res
        leaving = z[-1] < lo_u or z[-1] > hi_u
        if leaving:
            # Land the last point on the boundary of the interval (p fixed there).
            ub = hi_u if z[-1] > hi_u else lo_u
            frac = (ub - a.z[-1]) / (z[-1] - a.z[-1])
            res2 = _correct(prob, a.z + frac * (z - a.z), np.eye(z.size)[-1], ub, ctx["tol"],
                            ctx["newton_iter"])
            if res2 is not None:
                z, J, M = res2
        b = _point(prob, z, J, M, a.t, ctx)
        pts.append(b)
        count += 1
        # Special points between a and b.
        ta, tb = _tests(a, ctx, backlash), _tests(b, ctx, backlash)
        for key in ta:
            if key == "neimark-sacker":
                changed = ta[key] != tb[key]
                crossing_real = _real_crossing(a.mu, b.mu, ctx["imag_tol"])
                changed = changed and not crossing_real
            else:
                changed = np.isfinite(ta[key]) and np.isfinite(tb[key]) and \
                    (ta[key] > 0) != (tb[key] > 0)
            if changed:
                loc = _locate(prob, a, b, key, ctx, backlash)
                special.append(_special(prob, loc, key, len(pts) - 1, ctx))
        if leaving:
            reason = f"{settings['param']} left [{ctx['lo']:g}, {ctx['hi']:g}]"
            break
        if np.abs(b.z[:-1]).max() > settings["max_amplitude"]:
            reason = (f"the orbit's state passed max_amplitude = {settings['max_amplitude']:g} at "
                      f"{settings['param']} = {prob.p(b.z):.8g}")
            break
        # Step control: grow after an easy step, keep the predictor's angle moderate.
        cosang = float(a.t @ b.t)
        if cosang < 0.95:
            ds = max(ds * 0.5, ds_min)
        elif cosang > 0.995:
            ds = min(ds * 1.5, ds_max)
    special.sort(key=lambda s: (s.index, 0))
    values = np.array([prob.p(p.z) for p in pts])
    states = np.array([p.z[:-1] for p in pts])
    mult = np.array([p.mu for p in pts])
    arc = np.concatenate([[0.0], np.cumsum([np.linalg.norm(q.z - p.z)
                                            for p, q in zip(pts[:-1], pts[1:])])])
    st = dict(settings, origin=origin_text, seconds=time.perf_counter() - t_start,
              evaluations=prob.evaluations)
    return ContinuationResult(
        param=settings["param"], n=n, values=values, states=states,
        stable=np.abs(mult).max(axis=1) < 1.0, multipliers=mult,
        w3_min=np.array([p.wmin for p in pts]), w3_max=np.array([p.wmax for p in pts]),
        arclength=arc, special=special, reason=reason, settings=st, _context=ctx)


def _real_crossing(mu_a, mu_b, itol):
    """Whether the count of complex multipliers outside the circle changed only because a pair
    became real (or two reals a pair) outside the circle, not by crossing the circle."""
    def outside_total(mu):
        return int(np.sum(np.abs(mu) > 1.0))

    def outside_complex(mu):
        return int(np.sum((np.abs(mu.imag) > itol * np.abs(mu)) & (np.abs(mu) > 1.0)))

    # A crossing of the circle by a complex pair changes the total count outside by 2 with the
    # complex count; a collision on the real axis leaves the total unchanged.
    d_total = outside_total(mu_b) - outside_total(mu_a)
    d_complex = outside_complex(mu_b) - outside_complex(mu_a)
    return d_total != d_complex
