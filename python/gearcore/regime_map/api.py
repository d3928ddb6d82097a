# The public regime-map API: regime_map, stream_bifurcation and their result RegimeMap.
"""Regime maps over two parameters: the calls and the result."""

import functools
import os
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._internal.docstrings import figure_doc
from .._internal.result import ResultMixin
from .._internal.validate import flag, integer, real, vector
from ..model.model import Model
from .._internal.progress import Progress
from ..analysis.sweep import STATUS as _STATUS
from ..analysis.sweep import _settings, check_sweep, sweep_settings_of
from ..model.system import GearSystem
from .chunk import _fields, _run_local
from .cluster import _run_distributed
from .grid import _Blocks, _row_builder
from .plot import plot_regime_map
from .store import _fingerprint, _jsonable, _MemorySink, _open_store, _ZarrSink


@dataclass(frozen=True, repr=False)
class RegimeMap(ResultMixin):
    """A regime map over two parameters; 2-D arrays have shape ``(len(y), len(x))``.

    Attributes
    ----------
    x_name, y_name : str
        The parameters along the columns (x) and the rows (y).
    x, y : ndarray
        Their values, in the order given.
    period : ndarray int
        Period of the attractor in mesh periods (1 .. max_period), 0 not periodic (chaotic,
        quasi-periodic or of a higher period), -1 failed or diverged.
    regime : ndarray int
        Contact regime (:data:`gearcore.analysis.REGIMES`): 0 no tooth separation, 1 single-sided
        impacts, 2 double-sided impacts, -1 failed or diverged.
    status : ndarray str
        "ok", "diverged" or "failed"; ``reason`` says why (also "chunk lost: ..." for a chunk that
        every worker attempt lost, see :func:`regime_map`).
    reason : ndarray str
    impacts, size, period_distance : ndarray
        As :class:`gearcore.analysis.BifurcationResult`.
    lyapunov, lyapunov_error : ndarray or None
        Largest Lyapunov exponent (per unit of nondimensional time tau) and its convergence
        estimate; None unless computed.
    floquet_max : ndarray or None
        Largest multiplier modulus of the continued period-``floquet_n`` orbit (NaN where Newton
        did not converge); with ``floquet_converged`` and ``floquet_bifurcation``.
    poincare : ndarray (ny, nx, samples, 2*dof), zarr.Array or None
        The Poincare samples, if asked (``poincare=True``): in memory, or the store's array (read
        lazily, slice it) when the map has a store.
    done : ndarray bool
        Points computed (all True after a complete run).
    settings : dict
        Every argument that determines the numbers, with the chunk layout and the versions.
    store : str or None
        Path of the Zarr store.

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.regime_map(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), ("Omega", [0.8, 1.2]),
    ...                         ("Ea", [0.05, 0.1, 0.15]), transient=20, samples=32, progress=False)
    >>> m.shape
    (3, 2)
    """

    _XARRAY = "regime_map_to_xarray"

    x_name: str
    y_name: str
    x: np.ndarray
    y: np.ndarray
    period: np.ndarray
    regime: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    impacts: np.ndarray
    size: np.ndarray
    period_distance: np.ndarray
    lyapunov: np.ndarray
    lyapunov_error: np.ndarray
    floquet_max: np.ndarray
    floquet_converged: np.ndarray
    floquet_bifurcation: np.ndarray
    poincare: object = field(repr=False)
    done: np.ndarray = field(repr=False)
    settings: dict = field(repr=False)
    store: str = None

    @property
    def shape(self):
        """(len(y), len(x))."""
        return self.period.shape

    @property
    def ok(self):
        """Mask of the points that completed."""
        return self.status == "ok"

    @figure_doc(">>> import gearcore",
                '>>> m = gearcore.regime_map(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), ("Omega", [0.8, 1.2]),',
                '...                         ("Ea", [0.05, 0.1]), transient=20, samples=32, progress=False)',
                ">>> fig = m.plot()")
    def plot(self, kind="regime", ax=None):
        """:func:`plot_regime_map` of this map; returns the figure."""
        return plot_regime_map(self, kind=kind, ax=ax)



def _check_store_path(store):
    """ValueError (not NotADirectoryError later) for a store that is a file or lies under one."""
    p = os.path.abspath(store)
    if os.path.exists(p) and not os.path.isdir(p):
        raise ValueError(f"store {store}: is a file, not a store folder")
    while not os.path.exists(p) and p != os.path.dirname(p):
        p = os.path.dirname(p)
    if not os.path.isdir(p):
        raise ValueError(f"store {store}: {p} is a file, so the store cannot be created under it")


def regime_map(model_or_system, x, y, *, rpm=None, transient=300, samples=64, max_period=16,
               period_tol=1e-4, range_samples=16, lyapunov=True, lyapunov_periods=500,
               renormalize=1, floquet=False, floquet_n=1, floquet_tol=1e-10, floquet_max_iter=40,
               imag_tol=1e-9, y0=None, rtol=None, atol=None, method=None, max_steps=None,
               max_step=None, bound=None, integrator=None, poincare=False, threads=None,
               client=None, chunk_size=256, retries=2, store=None, resume=False, progress=True):
    """Regime map: the attractor's period, contact regime and largest Lyapunov exponent over a
    grid of two parameters.

    ``regime_map(model_or_system, x=(name, values), y=(name, values), *, rpm=None,
    transient=300, samples=64, max_period=16, period_tol=1e-4, range_samples=16, lyapunov=True,
    lyapunov_periods=500, renormalize=1, floquet=False, floquet_n=1, floquet_tol=1e-10,
    floquet_max_iter=40, imag_tol=1e-9, y0=None, rtol=1e-10, atol=1e-12, method="propagator",
    max_steps=10_000_000, max_step=0.0, bound=1e6, poincare=False, threads=None, client=None,
    chunk_size=256, retries=2, store=None, resume=False, progress=True) -> RegimeMap``

    Every grid point (x_i, y_j) is one model, built as :func:`gearcore.analysis.bifurcation`
    builds the points of a sweep over x for a base with y set (for a GearSystem: y applied to the
    system, or as the speed, or as a model-coefficient override), integrated from ``y0`` (default:
    its static deflection) and classified with the sweep's own C++ code: row j of the map is
    bitwise the bifurcation sweep over x at y_j with ``start="fresh"``. Arrays have shape
    ``(len(y), len(x))``.

    Parameters
    ----------
    model_or_system : gearcore.Model or gearcore.GearSystem
    x, y : (str, array)
        The two parameters and their values (any order, each axis at least one value). Names as
        for ``bifurcation``'s ``param``: a model coefficient; for a GearSystem also "rpm", "K"
        (support stiffness ratio k2/k1) or a numeric GearSystem field (SI units).
    rpm : float
        Pinion speed, for a GearSystem map when neither axis is "rpm".
    transient, samples, max_period, period_tol, range_samples, y0
        As for ``bifurcation`` (periods discarded, Poincare samples recorded, period detection).
    lyapunov : bool
        Largest Lyapunov exponent at each point over ``lyapunov_periods`` mesh periods (QR every
        ``renormalize``). On by default: it separates chaos from quasi-periodic motion among the
        points of period 0.
    floquet : bool
        Largest Floquet multiplier of the period-``floquet_n`` orbit at each point (Newton with
        ``floquet_tol``, ``floquet_max_iter``, ``imag_tol``), continued within each chunk from
        point to neighbouring point (rows by ascending y, x alternately ascending and descending).
        The continuation restarts at every chunk, so where several orbits coexist the answer can
        depend on ``chunk_size``; the chunk layout is recorded and a resume keeps it.
    rtol, atol, method, max_steps, max_step, bound
        Integrator settings, as for :func:`gearcore.bifurcation`: the default ``method`` is
        "propagator" (:data:`gearcore.integrate.options.SWEEP_METHOD`), falling back to "dop853" at a point
        whose model it refuses (the settings record ``propagator_fallback``); an explicit
        "propagator" does not fall back. "dop853", "adams" or "bdf" select those backends.
    poincare : bool
        Also keep the Poincare samples (ny, nx, samples, 2*dof). With ``store=`` they are streamed
        to the store chunk by chunk and ``.poincare`` is the store's array, so memory stays at a
        few chunks however large the map (bench/bench_memory.py).
    threads : int, optional
        OpenMP threads per chunk. Default: all cores locally; on a dask worker the host's cores
        divided among the dask threads of the workers on that host. Results do not depend on it.
    client : dask.distributed.Client, optional
        Run the chunks as tasks on this cluster (each a pure function of picklable inputs; the
        client process writes the results). Without it everything runs here, no server needed.
    chunk_size : int
        Points per chunk (the unit of scheduling, storing and resuming): blocks of whole x rows
        when ``len(x) <= chunk_size``, else row segments of ``chunk_size`` points. 50 or more keeps
        the distributed overhead under 10 % (bench/bench_regime_map.py).
    retries : int
        Times the scheduler resubmits a chunk whose task raised (a worker that dies during a chunk
        is rescheduled by the scheduler itself, up to its ``distributed.scheduler.allowed-failures``
        setting). A chunk that still fails does not stop the map: its points are "failed" with the
        reason "chunk lost: ...", are not marked done, and a RuntimeWarning tells; a resume
        recomputes them.
    store : str or os.PathLike, optional
        Zarr group (a directory) the results are written to as each chunk finishes: one array per
        result (dims (y_name, x_name), chunked like the map), the axes as coordinates, a ``done``
        mask, per-chunk ``chunk_computed`` counts and ``chunk_finished`` times, and as attributes
        every setting, the tolerances and the gearcore and SUNDIALS versions. ``xarray.open_zarr``
        reads it. A store that already holds a map needs ``resume=True``. Every file a chunk
        writes is recorded with its SHA-256 digest (``store/gearcore_checksums/``), and the run
        holds the lock file ``store/gearcore.lock``: a second writer is refused (ValueError), a
        stale lock (its process gone) is taken over with a RuntimeWarning.
    resume : bool
        Finish the map in ``store``: only the chunks not completely done are computed; the final
        arrays equal those of an uninterrupted run. The call must be the same (the store keeps a
        fingerprint of the settings, axes, base model and versions; ValueError otherwise); threads,
        client, retries and progress may differ. Without an existing store: a fresh run. The
        finished chunks are first checked against their checksums: a missing, truncated or
        altered chunk (or array) is named in a RuntimeWarning and computed again
        (:func:`gearcore.regime_map.verify_store` runs the same check alone).
    progress : bool
        Progress bar on stderr (points done, rate, time left).

    Returns
    -------
    gearcore.RegimeMap
        2-D arrays of shape ``(len(y), len(x))``.

    Raises
    ------
    ValueError
        Bad arguments (naming the parameter), before any integration; a store another writer is
        using (naming its pid and host), or one whose metadata is missing or damaged.
    KeyboardInterrupt
        Ctrl-C; the store is left resumable.

    Notes
    -----
    Failures and interruption: A point whose integration fails or diverges is stored with status
    "failed" / "diverged" and the solver's reason, period and regime -1, NaN exponents; the rest of
    the map completes. Ctrl-C stops within a fraction of a second: every finished chunk is in the
    store, the KeyboardInterrupt is re-raised and a later call with ``resume=True`` goes on from
    there.

    Performance: Each point costs what it costs in ``bifurcation``: about 2 ms on one core for the
    torsional model at transient=200, samples=32, lyapunov_periods=200 with DOP853
    (bench/bench_regime_map.py: 475 points/s on 1 thread, 820 on 2; a 2-worker LocalCluster within
    1-6 % of the 2-thread rate for chunks of 50-200 points). Held in memory: the 2-D per-point
    arrays and the chunks in flight; the models are built where the chunk runs.

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.regime_map(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), ("Omega", [0.8, 1.2]),
    ...                         ("Ea", [0.05, 0.1]), transient=20, samples=32, progress=False)
    >>> m.status.shape
    (2, 2)
    """
    # -- validation: everything before any integration ------------------------------------------
    axes = []
    for label, axis in (("x", x), ("y", y)):
        if not isinstance(axis, (tuple, list)) or len(axis) != 2:
            raise ValueError(f"{label} must be a (name, values) pair, got {axis!r}")
        name, values = axis
        if not isinstance(name, str):
            raise ValueError(f"{label} must name a parameter (str) first, got {name!r}")
        axes.append((name, vector(f"{label} values", values, min_length=1)))
    (x_name, xv), (y_name, yv) = axes
    if x_name == y_name:
        raise ValueError(f"x and y must be two different parameters, both are {x_name!r}")
    if rpm is not None and not isinstance(model_or_system, GearSystem):
        raise ValueError("rpm applies to a GearSystem map only")
    rpm = None if rpm is None else real("rpm", rpm, positive=True)
    for name, value in (("poincare", poincare), ("resume", resume), ("progress", progress)):
        flag(name, value)
    sweep = sweep_settings_of(locals())
    # Before the axis values are validated (seconds for 10^4 x 10^4): the map's arrays in memory
    # (Poincare sets only when kept without a store) and its mesh periods.
    check_sweep(f"regime_map: a {yv.size} x {xv.size} grid", xv.size * yv.size, sweep,
                2 * (len(model_or_system.dofs) if hasattr(model_or_system, "dofs") else getattr(model_or_system, "dof", 3)),
                poincare=poincare and store is None)
    row = _row_builder(model_or_system, x_name, y_name, rpm)
    nthreads = 0 if threads is None else integer("threads", threads, minimum=1, maximum=4096)
    chunk_size = integer("chunk_size", chunk_size, minimum=1, maximum=10_000_000)
    retries = integer("retries", retries, minimum=0, maximum=1000)
    if client is not None and not (hasattr(client, "submit") and hasattr(client, "scheduler_info")):
        raise ValueError(f"client must be a dask.distributed.Client, got {type(client).__name__}")
    if store is not None:
        if not isinstance(store, (str, os.PathLike)):
            raise ValueError(f"store must be a path (str or os.PathLike), got {store!r}")
        store = os.fspath(store)
        _check_store_path(store)
    if resume and store is None:
        raise ValueError("resume=True needs store= (the Zarr store to finish)")
    # Each axis value against the other axis's first value: catches every value that is invalid
    # on its own, cheaply, for grids of any size.
    try:
        first_row = row(float(yv[0]))
    except ValueError as e:
        raise ValueError(f"y values[0] = {yv[0]:g} gives an invalid model: {e}") from None
    dims = set()
    for i, v in enumerate(xv):
        try:
            dims.add(first_row(float(v)).dim)
        except ValueError as e:
            raise ValueError(f"x values[{i}] = {v:g} gives an invalid model: {e}") from None
    for j, v in enumerate(yv[1:], start=1):
        try:
            dims.add(row(float(v))(float(xv[0])).dim)
        except ValueError as e:
            raise ValueError(f"y values[{j}] = {v:g} gives an invalid model: {e}") from None
    if len(dims) != 1:
        raise ValueError("every grid point must have the same number of degrees of freedom "
                         f"(x and y give dof = {sorted(d // 2 for d in dims)})")
    dim = dims.pop()
    if y0 is not None:
        y0 = vector("y0", y0, length=dim)

    # -- the settings that determine the numbers (the resume fingerprint) ------------------------
    options = dict(sweep.as_dict(), y0=None if y0 is None else y0.tolist())
    blocks = _Blocks(yv.size, xv.size, chunk_size)
    base_desc = {"type": type(model_or_system).__name__,
                 "params": _jsonable(model_or_system.to_dict())}
    meta = _jsonable(dict(options, x_name=x_name, y_name=y_name, rpm=rpm, poincare=bool(poincare),
                          chunk_shape=[blocks.cy, blocks.cx], base=base_desc,
                          version=_core.__version__, sundials=_core.sundials_version))
    fingerprint = _fingerprint(meta, xv, yv)
    fields = _fields(options)
    poincare_shape = (sweep.samples, dim) if poincare else None

    lock = None
    if store is not None:
        # The lock is held by this process, the one that writes every chunk (dask workers only
        # compute them), from before the store is opened until the result is read back; it goes
        # however the run ends (an exception, Ctrl-C).
        group, todo, lock = _open_store(store, resume, meta, fingerprint, blocks, fields, x_name,
                                        xv, y_name, yv, poincare_shape)
    try:
        if store is not None:
            sink = _ZarrSink(group, blocks, fields, poincare, store)
        else:
            todo = list(range(blocks.count))
            sink = _MemorySink(blocks, fields, poincare_shape)
        y0_task = None if y0 is None else y0
        options_task = dict(options, y0=y0_task)
        hook = None
        from . import _testing

        if _testing.CRASH_ONCE is not None:
            # The tests' fault injection (_testing.crash_once_at), set around the call.
            hook = functools.partial(_testing.crash_once, *_testing.CRASH_ONCE)

        def task(k):
            rs, cs = blocks.slices(k)
            return {"chunk": k, "base": model_or_system, "x_name": x_name, "y_name": y_name,
                    "rpm": rpm, "x": xv[cs].copy(), "y": yv[rs].copy(), "options": options_task,
                    "settings": sweep,
                    "dim": dim, "poincare": bool(poincare), "threads": nthreads,
                    "version": (_core.__version__, _core.sundials_version),
                    "hook": hook}

        tasks = [task(k) for k in todo]
        npoints = sum(t["x"].size * t["y"].size for t in tasks)
        label = f"regime map {x_name} x {y_name}"
        lost = 0
        try:
            with Progress(npoints, label, enabled=bool(progress)) as bar:
                if client is None:
                    lost = _run_local(tasks, sink, blocks, bar)
                else:
                    lost = _run_distributed(client, tasks, sink, blocks, bar, retries, fields,
                                            poincare_shape)
        except KeyboardInterrupt:
            if store is not None:
                raise KeyboardInterrupt(f"regime_map interrupted; the finished chunks are in "
                                        f"{store}: run the same call with resume=True to finish "
                                        "it") from None
            raise
        if lost:
            warnings.warn(f"{lost} chunk(s) of the regime map were lost on the cluster after "
                          "their retries; their points are 'failed' (reason 'chunk lost: ...')"
                          + (", not done in the store: resume=True recomputes them"
                             if store else ""), RuntimeWarning, stacklevel=2)

        arrays, poincare_data, done = sink.result_arrays()
        settings = _settings(**options, x_name=x_name, y_name=y_name, rpm=rpm,
                             poincare=bool(poincare), threads=threads, chunk_size=chunk_size,
                             chunk_shape=(blocks.cy, blocks.cx), chunks=blocks.count,
                             computed_chunks=len(tasks), distributed=client is not None,
                             retries=retries, store=store, base=base_desc)
        return RegimeMap(
            x_name=x_name, y_name=y_name, x=xv.copy(), y=yv.copy(),
            period=arrays["period"].astype(int), regime=arrays["regime"].astype(int),
            status=arrays["status"].astype(_STATUS.dtype), reason=arrays["reason"],
            impacts=arrays["impacts"].astype(int), size=arrays["size"],
            period_distance=arrays["period_distance"],
            lyapunov=arrays.get("lyapunov"), lyapunov_error=arrays.get("lyapunov_error"),
            floquet_max=arrays.get("floquet_max"),
            floquet_converged=arrays.get("floquet_converged"),
            floquet_bifurcation=arrays.get("floquet_bifurcation"), poincare=poincare_data,
            done=done, settings=settings, store=store)
    finally:
        if lock is not None:
            lock.release()


def stream_bifurcation(model_or_system, param, values, store, *, rpm=None, transient=300,
                       samples=64, max_period=16, period_tol=1e-4, range_samples=16,
                       lyapunov=False, lyapunov_periods=500, renormalize=1, floquet=False,
                       floquet_n=1, floquet_tol=1e-10, floquet_max_iter=40, imag_tol=1e-9,
                       y0=None, rtol=None, atol=None, method=None, max_steps=None,
                       max_step=None, bound=None, integrator=None, threads=None, client=None,
                       chunk_size=256, retries=2, resume=False, progress=False):
    """A bifurcation sweep streamed to a Zarr store: memory stays at a few chunks.

    ``stream_bifurcation(model_or_system, param, values, store, *, rpm=None, ...,
    method="propagator", chunk_size=256, client=None, resume=False, progress=True) -> RegimeMap``

    The same points, settings and defaults as :func:`gearcore.analysis.bifurcation` with
    ``start="fresh"`` (bitwise the same numbers), but every chunk of ``chunk_size`` values is
    written to ``store`` with its Poincare samples as soon as it is done, so a sweep of 10^4
    points x 10^3 samples needs a few MB instead of the 480 MB (dof=3) that ``bifurcation``
    holds (bench/bench_memory.py). Runs locally or on ``client``, resumes with ``resume=True``,
    isolates failures, exactly as :func:`regime_map`.

    The result is the one-row map over ``param`` at the base's own value of a second parameter
    (for a Model: "Omega", or "Pm" when sweeping Omega; for a GearSystem: "rpm" = ``rpm``, or
    "mesh_damping_ratio" when sweeping rpm), so arrays have shape ``(1, len(values))`` and
    ``.poincare`` is the store's (1, npoints, samples, 2*dof) array, read lazily. The Floquet
    continuation (``floquet=True``) runs in ascending order within each chunk and restarts at
    chunk boundaries.

    Returns
    -------
    gearcore.BifurcationResult
        Read back from the store.

    Examples
    --------
    >>> import os, tempfile, gearcore
    >>> store = os.path.join(tempfile.mkdtemp(), "sweep.zarr")
    >>> r = gearcore.stream_bifurcation(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), "Omega", [0.8, 1.2], store,
    ...                                 transient=20, samples=32, progress=False)  # doctest: +SKIP
    """
    if not isinstance(param, str):
        raise ValueError(f"param must be a parameter name (str), got {param!r}")
    if isinstance(model_or_system, GearSystem):
        if param == "rpm":
            other = ("mesh_damping_ratio", [model_or_system.mesh_damping_ratio])
        else:
            if rpm is None:
                raise ValueError(f"rpm (the pinion speed) is required to sweep {param!r} of a "
                                 "GearSystem")
            other, rpm = ("rpm", [real("rpm", rpm, positive=True)]), None
    elif isinstance(model_or_system, Model):
        name = "Pm" if param == "Omega" else "Omega"
        other = (name, [getattr(model_or_system, name)])
    else:
        raise ValueError("model_or_system must be a gearcore.Model or a gearcore.GearSystem, got "
                         f"{type(model_or_system).__name__}")
    if store is None:
        raise ValueError("store must be a path: stream_bifurcation writes to a Zarr store")
    return regime_map(model_or_system, (param, values), other, rpm=rpm, transient=transient,
                      samples=samples, max_period=max_period, period_tol=period_tol,
                      range_samples=range_samples, lyapunov=lyapunov,
                      lyapunov_periods=lyapunov_periods, renormalize=renormalize,
                      floquet=floquet, floquet_n=floquet_n, floquet_tol=floquet_tol,
                      floquet_max_iter=floquet_max_iter, imag_tol=imag_tol, y0=y0, rtol=rtol,
                      atol=atol, method=method, max_steps=max_steps, max_step=max_step,
                      bound=bound, integrator=integrator, poincare=True, threads=threads, client=client,
                      chunk_size=chunk_size, retries=retries, store=store, resume=resume,
                      progress=progress)

