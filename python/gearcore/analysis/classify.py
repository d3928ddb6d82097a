# The classification rules of sweep points by the paper's names (P1, P2, ..., chaos, QP; stable /
# unstable by Floquet), shared by the paper report and the CLI.
"""Classes of sweep points by the paper's names, and regime tables against stated intervals."""

import concurrent.futures
import os

import numpy as np

__all__ = ["CHAOS_MARGIN", "CHAOS_THRESHOLD", "REFINE_FACTOR", "class_of", "classes_of", "floquet_classes",
           "lyapunov_decided", "per_class", "period_class", "regime_table"]

# A non-periodic point is chaotic when its largest Lyapunov exponent (per unit tau) exceeds this;
# below it the response is quasi-periodic or still settling (the gear bearing mode of the paper's
# data has a damping ratio near 1e-4, so its free oscillation decays over thousands of periods).
CHAOS_THRESHOLD = 1e-4
# ... and exceeds its own convergence error (std of the block averages / sqrt(blocks)) this many
# times: a torus has exponent 0, and over a few hundred periods its estimate scatters by a few 1e-4
# either side (the metro drive's torus at 4400 rpm: 3.2e-3 +- 5.5e-3 over 300 periods, -4.5e-4 +-
# 7.9e-4 over 2400), so a fixed threshold alone calls half the tori chaos.
CHAOS_MARGIN = 3.0
# Where the exponent lies inside its error bar, the sweeps run it again over this many times the
# periods before deciding (BifurcationResult.lyapunov_refined).
REFINE_FACTOR = 8


def lyapunov_decided(lyapunov, error):
    """Whether a positive exponent is told apart from zero: ``lyapunov <= CHAOS_THRESHOLD`` (not
    chaos) or ``lyapunov > CHAOS_MARGIN * error`` (chaos). The points where this is False are those
    a longer run must decide (elementwise for arrays; a missing error counts as zero).

    Returns
    -------
    bool or ndarray of bool

    Examples
    --------
    >>> bool(lyapunov_decided(1.02e-4, 4e-4)), bool(lyapunov_decided(0.02, 4e-3))
    (False, True)
    """
    lam = np.asarray(lyapunov, dtype=float)
    err = np.asarray(error, dtype=float)
    # nan_to_num would also turn an infinite error bar (a window too short to estimate one) into
    # the largest double, whose CHAOS_MARGIN multiple overflows: infinity stays, undecided.
    err = np.where(np.isnan(err), 0.0, err)
    return ~(lam > CHAOS_THRESHOLD) | (lam > CHAOS_MARGIN * err)


def class_of(period, status="ok", lyapunov=None, error=None):
    """The paper's class names for a sweep point: P1, P2, P4, ..., chaos, QP, or failed/diverged
    (never counted as chaos).

    The class rule: a point that is periodic within the bound is P<period>. A non-periodic one is
    chaos when no exponent is given, or when its largest Lyapunov exponent (per unit tau) exceeds
    both :data:`CHAOS_THRESHOLD` and :data:`CHAOS_MARGIN` times its convergence error ``error``;
    otherwise QP (quasi-periodic, or still settling: an exponent inside its error bar is not told
    apart from a torus's zero). The sweeps re-run undecided exponents over longer windows before
    this is applied (:func:`classes_of`).

    Parameters
    ----------
    period : int
        0 not periodic, -1 failed or diverged, else the period in mesh periods.
    status : str
        "ok", "failed" or "diverged".
    lyapunov, error : float, optional
        The largest exponent (1/tau) and its convergence error (1/tau).

    Returns
    -------
    str

    Examples
    --------
    >>> class_of(2), class_of(0, lyapunov=1.0), class_of(-1, status="diverged")
    ('P2', 'chaos', 'diverged')
    >>> class_of(0, lyapunov=1.02e-4, error=4e-4), class_of(0, lyapunov=0.02, error=4e-3)
    ('QP', 'chaos')
    """
    if status != "ok":
        return str(status)
    if period == 0:
        if lyapunov is None:
            return "chaos"
        err = 0.0 if error is None or not np.isfinite(error) else float(error)
        if lyapunov > CHAOS_THRESHOLD and lyapunov > CHAOS_MARGIN * err:
            return "chaos"
        return "QP"
    return f"P{int(period)}"


def classes_of(result):
    """class_of for every point of a BifurcationResult or RegimeMap, with its exponents and their
    errors when it has them: the refined ones (``lyapunov_refined``, the longer runs of a
    bifurcation sweep at the points the first run left undecided) where there are.

    Returns
    -------
    ndarray of str

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.bifurcation(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), "Omega", [0.8], transient=50, samples=32)
    >>> classes_of(r).tolist()
    ['P1']
    """
    period, status = np.ravel(result.period), np.ravel(result.status)
    lyap = getattr(result, "lyapunov_refined", None)
    err = getattr(result, "lyapunov_refined_error", None)
    if lyap is None:
        lyap, err = result.lyapunov, result.lyapunov_error
    if lyap is None:
        lyap = err = [None] * period.size
    else:
        lyap = np.ravel(lyap)
        err = np.ravel(err) if err is not None else [None] * period.size
    out = np.array([class_of(p, s, l, e) for p, s, l, e in zip(period, status, lyap, err)])
    return out.reshape(np.shape(result.period))


def period_class(name):
    """The class a point is scored as against the paper's four (P1, P2, P4, chaos): taken from the
    period, 1, 2 and 4 as P1, P2 and P4 and anything else (another period, chaos, QP) as chaos.
    The paper's classes come from its bifurcation diagrams, where a period-8 orbit or a torus
    shows as a cloud of points like chaos. Failed and diverged points keep their name (they have
    no period and never agree).

    Returns
    -------
    str

    Examples
    --------
    >>> [period_class(c) for c in ("P1", "P2", "P3", "P4", "P8", "QP", "chaos", "failed")]
    ['P1', 'P2', 'chaos', 'P4', 'chaos', 'chaos', 'chaos', 'failed']
    """
    name = str(name)
    if name in ("P1", "P2", "P4", "failed", "diverged"):
        return name
    return "chaos"


def in_interval(values, lo, hi):
    """Whether ``values`` lie in the paper's stated interval [lo, hi], with a margin of 1e-9 for the
    rounding of grid values (a grid point on an end belongs to the interval).

    Returns
    -------
    bool or ndarray of bool
        Elementwise for an array.

    Examples
    --------
    >>> in_interval(1070.0 + 1e-12, 500.0, 1070.0)
    True
    """
    return (values >= lo - 1e-9) & (values <= hi + 1e-9)


def regime_table(values, classes, intervals, scored_as=None):
    """For each stated interval: the grid points inside it, what gearcore finds there and the
    fraction that agrees. Returns (rows, overall), rows = [(lo, hi, paper_class, n, found, frac)].

    ``found`` summarises gearcore's classes on the interval by count ("P1 x5, chaos x2"), as found;
    a point agrees when ``scored_as(class)`` (default: the class itself; :func:`period_class` for
    the paper's rule) is the interval's class.

    Returns
    -------
    rows : list of tuple
        (lo, hi, paper_class, n, found, frac) per interval.
    overall : float
        Fraction of all grid points that agree.

    Examples
    --------
    >>> rows, overall = regime_table([1.0, 2.0, 3.0], ["P1", "P1", "P2"], [(1.0, 3.0, "P1")])
    >>> round(overall, 3)
    0.667
    """
    values = np.asarray(values, dtype=float)
    classes = np.asarray(classes)
    scored = classes if scored_as is None else np.array([scored_as(c) for c in classes], dtype=str)
    rows = []
    agree = total = 0
    for lo, hi, want in intervals:
        inside = in_interval(values, lo, hi)
        n = int(inside.sum())
        got = classes[inside]
        uniq, counts = np.unique(got, return_counts=True) if n else ([], [])
        order = np.argsort(-np.asarray(counts)) if n else []
        found = ", ".join(f"{uniq[i]} x{counts[i]}" for i in order) if n else "(no grid point)"
        k = int((scored[inside] == want).sum())
        rows.append((lo, hi, want, n, found, k / n if n else float("nan")))
        agree += k
        total += n
    return rows, (agree / total if total else float("nan"))


def floquet_classes(result):
    """stable / unstable for every point of a sweep with floquet=True (failed where Newton did not
    converge).

    Returns
    -------
    ndarray of str

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.bifurcation(gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05), "Omega", [0.8], transient=50,
    ...                          samples=32, floquet=True)
    >>> floquet_classes(r).tolist()
    ['stable']
    """
    out = []
    for conv, mod in zip(result.floquet_converged, result.floquet_max):
        out.append("failed" if not conv or not np.isfinite(mod) else ("stable" if mod < 1.0 else "unstable"))
    return np.array(out)


_floquet_class = floquet_classes  # the name paper.py used


def per_class(rows):
    """Agreement per paper class: over the grid points of all of that class's intervals, the
    fraction that agrees (``rows`` as :func:`regime_table` returns them; classes without a grid
    point are left out).

    Returns
    -------
    dict
        class name -> fraction in [0, 1], in the order the classes first appear.

    Examples
    --------
    >>> rows, _ = regime_table([1.0, 2.0, 3.0], ["P1", "P2", "P2"], [(1.0, 2.0, "P1"), (3.0, 3.0, "P2")])
    >>> per_class(rows)
    {'P1': 0.5, 'P2': 1.0}
    """
    acc = {}
    for lo, hi, want, n, found, frac in rows:
        if n:
            a, t = acc.get(want, (0.0, 0))
            acc[want] = (a + frac * n, t + n)
    return {k: a / t for k, (a, t) in acc.items()}



def refine_lyapunov(models, period, status, lyapunov, error, y_final, *, periods, factor=REFINE_FACTOR,
                    integrator=None, threads=None):
    """The exponents of a sweep with the undecided ones run again: at each ok, non-periodic point
    whose exponent :func:`lyapunov_decided` cannot tell from zero, the largest exponent over
    ``factor * periods`` mesh periods from the point's final state, and where that is still
    undecided over ``4 * factor * periods`` (the sweep's own exponent came
    from the ``periods`` before it). Returns (lyapunov, error, refined mask), copies.

    The longer window is what makes the error bar shrink (as 1/sqrt(periods) for a stationary
    average): a torus's exponent settles on zero, a chaotic one stays where it was.
    """
    from .lyapunov import lyapunov as run_lyapunov  # same stage; late to keep classify light

    lam = np.array(lyapunov, dtype=float)
    err = np.array(error, dtype=float)
    todo = (np.asarray(status) == "ok") & (np.asarray(period) == 0) & ~lyapunov_decided(lam, err)
    method = None if integrator is None else integrator.method
    kw = {} if integrator is None else dict(rtol=integrator.rtol, atol=integrator.atol, bound=integrator.bound)
    # The propagator has no tangent flow: the refinement integrates with the one-step default.
    kw["method"] = None if method in (None, "propagator") else method

    def decide(i):
        # A second round, four times longer again, for what the first leaves inside its error bar
        # (the metro drive at 4200 rpm: 2.8e-3 +- 1.2e-3 over 2400 periods, 3.2e-3 +- 3e-4 over 9600).
        got = None
        for n in (factor * periods, 4 * factor * periods):
            try:
                r = run_lyapunov(models[i], transient=0, periods=int(n), n=1, y0=y_final[i], **kw)
            except (RuntimeError, ValueError):  # diverged or failed on the long run: keep what we have
                break
            got = (r.largest, float(r.error[0]))
            if lyapunov_decided(*got):
                break
        return i, got

    # The core releases the GIL: the points run side by side, each from its own inputs alone, so
    # the numbers do not depend on the thread count.
    points = np.flatnonzero(todo)
    workers = max(1, min(len(points), threads or os.cpu_count() or 1))
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        for i, got in pool.map(decide, points):
            if got is None:
                todo[i] = False
            else:
                lam[i], err[i] = got
    return lam, err, todo
