# Tests of gearcore.regime_map: the map equals bifurcation sweeps at the same points bitwise,
# locally and on a two-process dask LocalCluster; a run killed with SIGKILL resumes without
# recomputing finished chunks and ends with the arrays of an uninterrupted run; failed points and
# dead workers are isolated; concurrent sweeps from two Python threads match sequential runs;
# the Zarr store reads with xarray; arguments are validated first.
import importlib.util
import inspect
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np

from gearcore.regime_map._testing import crash_once_at
import pytest

import gearcore
from gearcore import GearSystem, Model, Stiffness
from gearcore import analysis as A
from gearcore.regime_map import RegimeMap, plot_regime_map, regime_map, stream_bifurcation

# dask, distributed, zarr and xarray are optional dependencies: without them the tests that need
# them are skipped, the others still run.
needs_zarr = pytest.mark.skipif(importlib.util.find_spec("zarr") is None, reason="needs zarr")

RECT = Stiffness.rectangular(1.6, 1.2, 0.7)
BASE = Model(dof=1, c33=0.05, Pm=0.1, Ea=0.1, Omega=1.6, stiffness=RECT)
# Short runs: the tests compare numbers between code paths, bitwise, not against physics.
KW = dict(transient=100, samples=32, lyapunov_periods=60, method="dop853")
XS = np.array([0.6, 2.4, 0.9, 1.2, 1.5, 1.8, 2.1])  # any order: results come back in this order
YS = np.array([0.3, 0.05, 0.1, 0.2])
FIELDS = ("period", "regime", "status", "reason", "impacts", "size", "period_distance", "lyapunov",
          "lyapunov_error")
FLOQUET = ("floquet_max", "floquet_converged", "floquet_bifurcation")


def gear_system(**kw):
    p = dict(m1=29.0, m2=790.0, I1=0.123, I2=91.6, R1=0.08645, R2=0.45105, Z1=23, Z2=120,
             k1=4.5e9, k2=9e9, c1=500.0, c2=500.0, backlash=50e-6, motor_torque=3000.0,
             te_amplitude=20e-6)
    p.update(kw)
    return GearSystem(**p)


def same(a, b):
    """Bitwise equality (NaN equal to NaN), same kind of dtype."""
    a, b = np.asarray(a), np.asarray(b)
    return (a.shape == b.shape and a.dtype.kind == b.dtype.kind
            and np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"))


def assert_same_maps(a, b, fields=FIELDS):
    for f in fields:
        assert same(getattr(a, f), getattr(b, f)), f
    if a.poincare is not None and b.poincare is not None:  # both kept the samples
        assert same(a.poincare[:], b.poincare[:]), "poincare"


@pytest.fixture(scope="module")
def reference():
    """The local map every other code path must reproduce: one chunk per row."""
    return regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=XS.size, floquet=True,
                      poincare=True, progress=False, **KW)


# ---------------------------------------------------------------------------------------------
# The map is the bifurcation sweep, point for point
# ---------------------------------------------------------------------------------------------


def test_rows_are_bifurcation_sweeps_bitwise(reference):
    r = reference
    assert isinstance(r, RegimeMap) and r.shape == (YS.size, XS.size) and r.done.all()
    assert np.array_equal(r.x, XS) and np.array_equal(r.y, YS)
    # A map worth comparing: several periods, regimes and both signs of the exponent.
    assert len(np.unique(r.period)) >= 3 and len(np.unique(r.regime)) >= 3
    assert np.nanmax(r.lyapunov) > 0.05 and np.nanmin(r.lyapunov) < 0.0
    for j, pm in enumerate(YS):
        b = A.bifurcation(BASE.replace(Pm=pm), "Omega", XS, lyapunov=True, floquet=True, **KW)
        for f in FIELDS + FLOQUET:
            assert same(getattr(r, f)[j], getattr(b, f)), (f, j)
        assert same(r.poincare[j], b.poincare)
    assert r.settings["method"] == "dop853" and r.settings["version"]


def test_chunk_layout_and_threads_do_not_change_the_numbers(reference, capsys):
    # Blocks of 5 points: row segments with a ragged last block, one thread.
    r = regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=5, threads=1, poincare=True, **KW)
    assert r.settings["chunk_shape"] == (1, 5) and r.settings["chunks"] == 8
    assert_same_maps(r, reference)
    bar = capsys.readouterr().err
    assert "28/28" in bar and "points/s" in bar and "done in" in bar
    # Whole rows per block (two rows per chunk of 14), two threads.
    r2 = regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=14, threads=2, progress=False,
                    **KW)
    assert r2.settings["chunk_shape"] == (2, 7)
    assert_same_maps(r2, reference)
    assert r2.poincare is None and r2.floquet_max is None


def test_gear_system_axes_are_built_as_the_one_dimensional_sweep_builds_them():
    gs = gear_system()
    kw = dict(transient=40, samples=8, max_period=4, lyapunov=False, range_samples=4,
              method="dop853")
    rpm, K = np.array([800.0, 1500.0, 2500.0]), np.array([1.0, 5.5])
    m = regime_map(gs, ("rpm", rpm), ("K", K), progress=False, chunk_size=4, **kw)
    for j, k in enumerate(K):
        b = A.bifurcation(gs.with_support_ratio(k), "rpm", rpm, **kw)
        for f in FIELDS[:7]:
            assert same(getattr(m, f)[j], getattr(b, f)), (f, j)
    # y a model coefficient (an override of GearSystem.model), x a system-level parameter: each
    # column is the sweep over the coefficient at that K.
    c = np.array([0.03, 0.08])
    m2 = regime_map(gs, ("K", K), ("c33", c), rpm=1500.0, progress=False, **kw)
    for i, k in enumerate(K):
        b = A.bifurcation(gs.with_support_ratio(k), "c33", c, rpm=1500.0, **kw)
        for f in FIELDS[:7]:
            assert same(getattr(m2, f)[:, i], getattr(b, f)), (f, i)
    # Speed along y, an integer field along x.
    m3 = regime_map(gs, ("Z1", [23.0, 25.0]), ("rpm", [900.0]), progress=False, **kw)
    b = A.bifurcation(gs, "Z1", [23.0, 25.0], rpm=900.0, **kw)
    assert same(m3.period[0], b.period) and same(m3.size[0], b.size)


# ---------------------------------------------------------------------------------------------
# Distributed: a LocalCluster of two worker processes
# ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    lc = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None)
    client = distributed.Client(lc)
    try:
        yield lc, client
    finally:
        client.close()
        lc.close()


@needs_zarr
def test_distributed_map_equals_the_local_one(cluster, reference, tmp_path):
    _, client = cluster
    # Same chunk layout as the reference, so the Floquet continuation matches too.
    r = regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=XS.size, floquet=True,
                   poincare=True, client=client, progress=False, store=tmp_path / "d.zarr", **KW)
    assert r.settings["distributed"] and r.done.all()
    assert_same_maps(r, reference, FIELDS + FLOQUET)


def test_a_worker_killed_during_a_chunk_is_retried(cluster, reference, tmp_path):
    _, client = cluster
    marker = tmp_path / "crashed"
    with crash_once_at(2, marker):
        r = regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=XS.size, floquet=True,
                       poincare=True, client=client, progress=False, **KW)
    # The first attempt of chunk 2 took its worker process down (os._exit); the scheduler ran
    # the chunk again elsewhere and the map is complete and unchanged.
    assert marker.exists()
    assert r.done.all()
    assert_same_maps(r, reference, FIELDS + FLOQUET)


@needs_zarr
def test_a_chunk_lost_for_good_is_isolated_and_resumed(cluster, reference, tmp_path):
    lc, client = cluster
    store = tmp_path / "lost.zarr"
    kw = dict(chunk_size=XS.size, floquet=True, progress=False, store=store, **KW)
    allowed = lc.scheduler.allowed_failures
    # No second chances: the first worker death gives up the chunks it was processing (the
    # crashing chunk 1 and any other already queued on that worker) with KilledWorker.
    lc.scheduler.allowed_failures = 0
    try:
        with pytest.warns(RuntimeWarning, match=r"\d chunk\(s\) of the regime map were lost"):
            with crash_once_at(1, tmp_path / "crashed"):
                r = regime_map(BASE, ("Omega", XS), ("Pm", YS), client=client, **kw)
    finally:
        lc.scheduler.allowed_failures = allowed
    lost = ~r.done.all(axis=1)  # one chunk per row
    assert lost[1] and lost.sum() < YS.size and np.array_equal(r.done.any(axis=1), ~lost)
    assert np.all(r.status[lost] == "failed")
    assert all(s.startswith("chunk lost: KilledWorker") for s in r.reason[lost].ravel())
    kept = np.flatnonzero(~lost)
    assert_same_maps(_rows(r, kept), _rows(reference, kept), FIELDS + FLOQUET)
    done = regime_map(BASE, ("Omega", XS), ("Pm", YS), resume=True, **kw)
    assert done.settings["computed_chunks"] == lost.sum() and done.done.all()
    assert_same_maps(done, reference, FIELDS + FLOQUET)


# The Ctrl-C tests time the uninterrupted map in the same run (it is also the reference the resumed
# map must equal). The interrupted run gets SIGINT once its store exists (the map is under way, not
# still being set up) plus 5 % of that time, and must end within 20 % of it after the signal: a map
# that ignored Ctrl-C would need the remaining 95 %, on any machine. The interrupt is polled inside
# each point's integration, so the latency is one step, not one chunk.
CTRL_C_TRANSIENT = 20000   # about 5-20 s here for the 96 points
CTRL_C_AT = 0.05
CTRL_C_WITHIN = 0.2


def _timed(run):
    start = time.monotonic()
    out = run()
    return time.monotonic() - start, out


def _interrupted(run, full, store):
    """(seconds from SIGINT to the end of ``run``, finished chunks in the store)."""
    sent = []
    done = threading.Event()

    def interrupt():
        while not os.path.exists(store) and not done.is_set():
            time.sleep(0.001)
        if not done.wait(CTRL_C_AT * full):
            sent.append(time.monotonic())
            os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=interrupt, daemon=True)
    thread.start()
    try:
        with pytest.raises(KeyboardInterrupt, match="resume=True"):
            run()
    finally:
        done.set()
        thread.join()
    return time.monotonic() - sent[0], _done_chunks(store)


@needs_zarr
def test_ctrl_c_stops_a_distributed_run_and_leaves_a_resumable_store(cluster, tmp_path):
    _, client = cluster
    store = tmp_path / "interrupted.zarr"
    args = (BASE, ("Omega", KILL_GRID["x"]), ("Pm", KILL_GRID["y"]))
    kw = dict(KILL_KW, transient=CTRL_C_TRANSIENT, store=store, progress=False)
    full, reference = _timed(lambda: regime_map(*args, client=client, **dict(kw, store=None)))
    elapsed, partial = _interrupted(lambda: regime_map(*args, client=client, **kw), full, store)
    assert elapsed < CTRL_C_WITHIN * full, (elapsed, full)
    assert partial < 8
    r = regime_map(*args, resume=True, client=client, **kw)
    assert r.settings["computed_chunks"] == 8 - partial and r.done.all()
    assert_same_maps(r, reference)


def _rows(r, rows):
    class Rows:
        poincare = None

    out = Rows()
    for f in FIELDS + FLOQUET:
        setattr(out, f, getattr(r, f)[rows])
    return out


# ---------------------------------------------------------------------------------------------
# Store, SIGKILL and resume, Ctrl-C
# ---------------------------------------------------------------------------------------------

KILL_GRID = dict(x=np.linspace(0.6, 2.4, 12), y=np.linspace(0.05, 0.3, 8))
KILL_KW = dict(transient=300, samples=32, lyapunov_periods=300, method="dop853", chunk_size=12)


def _kill_script(store):
    return textwrap.dedent(f"""
        import numpy as np
        from gearcore import Model, Stiffness
        from gearcore.regime_map import regime_map
        base = Model(dof=1, c33=0.05, Pm=0.1, Ea=0.1, Omega=1.6,
                     stiffness=Stiffness.rectangular(1.6, 1.2, 0.7))
        regime_map(base, ("Omega", np.linspace(0.6, 2.4, 12)), ("Pm", np.linspace(0.05, 0.3, 8)),
                   threads=1, progress=False, store={str(store)!r}, transient=300, samples=32,
                   lyapunov_periods=300, method="dop853", chunk_size=12)
    """)


def _done_chunks(store):
    import zarr

    try:
        g = zarr.open_group(store, mode="r")
        return int(np.asarray(g["done"][:]).all(axis=1).sum())
    except Exception:  # not created yet, or being created
        return 0


@needs_zarr
def test_sigkill_mid_run_then_resume_recomputes_only_the_missing_chunks(tmp_path):
    import zarr

    store = tmp_path / "killed.zarr"
    proc = subprocess.Popen([sys.executable, "-c", _kill_script(store)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while _done_chunks(store) < 1:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "no chunk finished in 60 s"
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == -signal.SIGKILL
    g = zarr.open_group(store, mode="r")
    before = np.asarray(g["done"][:]).all(axis=1)
    finished_before = np.asarray(g["chunk_finished"][:])[:, 0]
    assert 1 <= before.sum() < before.size, "the kill must land mid-run"

    r = regime_map(BASE, ("Omega", KILL_GRID["x"]), ("Pm", KILL_GRID["y"]), store=store,
                   resume=True, threads=2, progress=False, **KILL_KW)
    g = zarr.open_group(store, mode="r")
    computed = np.asarray(g["chunk_computed"][:])[:, 0]
    finished = np.asarray(g["chunk_finished"][:])[:, 0]
    # Finished chunks were neither recomputed nor rewritten; every missing one ran once more.
    assert np.all(computed[before] == 1) and np.array_equal(finished[before], finished_before[before])
    assert np.all(computed[~before] >= 1) and np.all(finished[~before] > finished_before[before].max())
    assert r.settings["computed_chunks"] == int((~before).sum()) and r.done.all()
    full = regime_map(BASE, ("Omega", KILL_GRID["x"]), ("Pm", KILL_GRID["y"]), progress=False,
                      **KILL_KW)
    assert_same_maps(r, full)


@needs_zarr
def test_ctrl_c_stops_cleanly_and_leaves_a_resumable_store(tmp_path):
    store = tmp_path / "interrupted.zarr"
    args = (BASE, ("Omega", KILL_GRID["x"]), ("Pm", KILL_GRID["y"]))
    kw = dict(KILL_KW, transient=CTRL_C_TRANSIENT, store=store, progress=False, threads=2)
    full, reference = _timed(lambda: regime_map(*args, **dict(kw, store=None)))
    elapsed, partial = _interrupted(lambda: regime_map(*args, **kw), full, store)
    assert elapsed < CTRL_C_WITHIN * full, (elapsed, full)
    assert partial < 8
    r = regime_map(*args, resume=True, **kw)
    assert r.settings["computed_chunks"] == 8 - partial and r.done.all()
    assert_same_maps(r, reference)


@needs_zarr
def test_stream_bifurcation_is_the_bifurcation_sweep_written_chunk_by_chunk(tmp_path):
    # Same defaults as bifurcation for every argument the two share.
    ours = inspect.signature(stream_bifurcation).parameters
    theirs = inspect.signature(A.bifurcation).parameters
    shared = set(ours) & set(theirs) - {"model_or_system", "param", "values"}
    assert len(shared) >= 20
    for name in shared:
        assert ours[name].default == theirs[name].default, name
    values = np.linspace(0.8, 2.2, 9)
    kw = dict(transient=60, samples=32, lyapunov=True, lyapunov_periods=60, method="adams")
    s = stream_bifurcation(BASE, "Omega", values, tmp_path / "s.zarr", chunk_size=4,
                           progress=False, **kw)
    b = A.bifurcation(BASE, "Omega", values, **kw)
    assert s.shape == (1, values.size) and s.y_name == "Pm" and s.y[0] == BASE.Pm
    assert s.settings["method"] == "adams" and s.settings["chunks"] == 3
    for f in FIELDS:
        assert same(getattr(s, f)[0], getattr(b, f)), f
    assert same(s.poincare[0, 4:8], b.poincare[4:8]) and same(s.poincare[0], b.poincare)
    gs = gear_system()
    g = stream_bifurcation(gs, "rpm", [900.0, 1400.0], tmp_path / "g.zarr", transient=20,
                           samples=8, max_period=4, method="dop853", progress=False)
    gb = A.bifurcation(gs, "rpm", [900.0, 1400.0], transient=20, samples=8, max_period=4,
                       method="dop853")
    assert same(g.poincare[0], gb.poincare) and same(g.period[0], gb.period)
    with pytest.raises(ValueError, match="rpm"):
        stream_bifurcation(gs, "K", [1.0], tmp_path / "k.zarr")


@needs_zarr
def test_store_reads_with_xarray_and_keeps_the_settings(reference, tmp_path):
    xr = pytest.importorskip("xarray")
    store = tmp_path / "map.zarr"
    r = regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=XS.size, floquet=True,
                   poincare=True, store=store, progress=False, **KW)
    assert_same_maps(r, reference, FIELDS + FLOQUET)
    ds = xr.open_zarr(store)
    assert ds["period"].dims == ("Pm", "Omega") and ds["poincare"].dims[:2] == ("Pm", "Omega")
    assert np.array_equal(ds["Omega"].values, XS) and np.array_equal(ds["Pm"].values, YS)
    assert np.array_equal(ds["period"].values, reference.period)
    assert same(ds["lyapunov"].values, reference.lyapunov)
    assert same(ds["poincare"].values, reference.poincare)
    # status is stored as strings, as in memory (all points ok).
    assert ds["status"].values.tolist() == np.full(reference.shape, "ok").tolist()
    assert ds["done"].values.all() and (ds["chunk_computed"].values == 1).all()
    meta = ds.attrs["meta"]
    assert ds.attrs["gearcore_version"] and ds.attrs["sundials_version"].startswith("SUNDIALS")
    assert meta["rtol"] == 1e-10 and meta["atol"] == 1e-12 and meta["method"] == "dop853"
    assert meta["base"]["type"] == "Model" and meta["base"]["params"]["Ea"] == 0.1
    # A finished store: resuming computes nothing and returns the same arrays.
    again = regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=XS.size, floquet=True,
                       poincare=True, store=store, resume=True, progress=False, **KW)
    assert again.settings["computed_chunks"] == 0
    assert_same_maps(again, reference, FIELDS + FLOQUET)
    with pytest.raises(ValueError, match="resume=True"):
        regime_map(BASE, ("Omega", XS), ("Pm", YS), store=store, progress=False, **KW)
    with pytest.raises(ValueError, match="differs in: .*transient"):
        regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=XS.size, floquet=True,
                   poincare=True, store=store, resume=True, progress=False,
                   **dict(KW, transient=101))
    with pytest.raises(ValueError, match="axis values"):
        regime_map(BASE, ("Omega", XS + 0.01), ("Pm", YS), chunk_size=XS.size, floquet=True,
                   poincare=True, store=store, resume=True, progress=False, **KW)


# ---------------------------------------------------------------------------------------------
# Failure isolation
# ---------------------------------------------------------------------------------------------


@needs_zarr
def test_failed_and_diverged_points_are_stored_with_their_reason(tmp_path):
    # c33 = 1e4 needs far more than 500 explicit steps: failed; Pa = 1e3 drives the state past
    # the bound 50: diverged. The other points complete, exactly as in the 1-D sweeps.
    c33, pa = np.array([0.05, 1e4, 0.06]), np.array([0.0, 1e3, 0.1])
    kw = dict(transient=60, samples=32, lyapunov_periods=60, method="dop853", max_steps=500,
              bound=50.0)
    r = regime_map(BASE, ("c33", c33), ("Pa", pa), store=tmp_path / "f.zarr", chunk_size=2,
                   progress=False, **kw)
    for j, v in enumerate(pa):
        b = A.bifurcation(BASE.replace(Pa=v), "c33", c33, lyapunov=True, **kw)
        for f in FIELDS:
            assert same(getattr(r, f)[j], getattr(b, f)), (f, j)
    assert r.status[0, 1] == "failed" and "max_steps = 500" in r.reason[0, 1]
    assert r.status[1, 0] == "diverged" and "bound 50" in r.reason[1, 0]
    assert r.status[0, 0] == "ok" and r.reason[0, 0] == "" and np.isfinite(r.lyapunov[0, 0])
    bad = r.status != "ok"
    assert np.all(r.period[bad] == -1) and np.all(r.regime[bad] == -1)
    assert np.all(np.isnan(r.lyapunov[bad])) and r.done.all()
    assert (~bad).sum() >= 4


def test_a_point_whose_axis_values_combine_into_an_invalid_model_fails_alone():
    # R1 = 1e140 and I1 = 1e-20 are each valid, together the equivalent mass underflows.
    gs = gear_system()
    r = regime_map(gs, ("R1", [0.08645, 1e140]), ("I1", [0.123, 1e-20]), rpm=1500.0,
                   transient=1, samples=2, max_period=1, lyapunov=False, max_steps=1000,
                   progress=False)
    assert r.status[1, 1] == "failed" and r.reason[1, 1].startswith("invalid model: ")
    assert "natural frequency" in r.reason[1, 1] and r.status[0, 0] == "ok"


# ---------------------------------------------------------------------------------------------
# Thread safety
# ---------------------------------------------------------------------------------------------


def test_two_python_threads_sweeping_at_once_match_sequential_runs():
    lateral = Model(dof=3, c11=0.02, c22=0.03, c33=0.05, k11=0.8, k22=1.5, mass_ratio1=0.3,
                    mass_ratio2=0.2, Pm=0.1, Ea=0.1, Omega=1.6, stiffness=RECT)
    kw = dict(transient=60, samples=32, lyapunov=True, lyapunov_periods=60, floquet=True,
              threads=2)
    jobs = [
        lambda: A.bifurcation(lateral, "Omega", np.linspace(0.5, 2.0, 24), method="dop853", **kw),
        lambda: A.bifurcation(lateral, "Pm", np.linspace(0.05, 0.3, 8), method="adams", **kw),
        lambda: regime_map(BASE, ("Omega", XS), ("Pm", YS), chunk_size=7, threads=2,
                           floquet=True, progress=False, **KW),
    ]
    sequential = [job() for job in jobs]
    for _ in range(2):
        out = [None] * len(jobs)
        errors = []

        def run(i):
            try:
                out[i] = jobs[i]()
            except BaseException as e:  # surfaced below, not lost in the thread
                errors.append(e)

        workers = [threading.Thread(target=run, args=(i,)) for i in range(len(jobs))]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        assert not errors, errors
        for a, b in zip(sequential[:2], out[:2]):
            for f in ("poincare", "period", "regime", "lyapunov", "y_final", "floquet_max",
                      "floquet_multipliers"):
                assert same(getattr(a, f), getattr(b, f)), f
        assert_same_maps(sequential[2], out[2], FIELDS + FLOQUET)


# ---------------------------------------------------------------------------------------------
# Figures, validation, optional dependencies
# ---------------------------------------------------------------------------------------------


def test_plots_show_the_sorted_map_with_labelled_axes(reference):
    fig = reference.plot("regime")
    ax = fig.axes[0]
    assert "Omega" in ax.get_xlabel() and "P_m" in ax.get_ylabel()
    mesh = ax.collections[0]
    ix, iy = np.argsort(XS), np.argsort(YS)
    assert np.array_equal(np.asarray(mesh.get_array()).reshape(YS.size, XS.size),
                          reference.regime[np.ix_(iy, ix)])
    fig = plot_regime_map(reference, kind="lyapunov")
    drawn = np.ma.filled(fig.axes[0].collections[0].get_array(), np.nan)
    assert same(drawn.reshape(YS.size, XS.size), reference.lyapunov[np.ix_(iy, ix)])
    assert "Lyapunov" in fig.axes[1].get_ylabel()
    for kind in ("period", "floquet"):
        assert reference.plot(kind).axes[0].get_title()
    with pytest.raises(ValueError, match="kind"):
        reference.plot("spectrum")


@pytest.mark.parametrize("change, match", [
    (dict(x="Omega"), "x must be a"),
    (dict(x=(3, [1.0])), "x must name"),
    (dict(x=("Omega", [])), "x values"),
    (dict(y=("Pm", [0.1, np.nan])), "y values"),
    (dict(x=("Pm", [1.0])), "different parameters"),
    (dict(x=("nope", [1.0])), "x = .nope.: param must be one of"),
    (dict(x=("Omega", [1.0, -1.0])), r"x values\[1\]"),
    (dict(y=("c33", [-0.1])), r"y values\[0\]"),
    (dict(rpm=1000.0), "rpm"),
    (dict(samples=10), "samples"),
    (dict(transient=-1), "transient"),
    (dict(method="rk4"), "method"),
    (dict(rtol=0.0), "rtol"),
    (dict(lyapunov="yes"), "lyapunov"),
    (dict(chunk_size=0), "chunk_size"),
    (dict(threads=0), "threads"),
    (dict(retries=-1), "retries"),
    (dict(client=object()), "client"),
    (dict(store=3), "store"),
    (dict(resume=True), "resume"),
    (dict(y0=[0.0]), "y0"),
    (dict(floquet_n=0), "n must be"),
    (dict(renormalize=100), "renormalize"),
])
def test_arguments_are_validated_first(change, match):
    kw = dict(x=("Omega", [1.0, 1.2]), y=("Pm", [0.1]), progress=False, **KW)
    kw.update(change)
    with pytest.raises(ValueError, match=match):
        regime_map(BASE, **kw)


@needs_zarr
def test_gear_system_and_store_validation(tmp_path):
    gs = gear_system()
    with pytest.raises(ValueError, match="rpm .*required"):
        regime_map(gs, ("K", [1.0]), ("c33", [0.05]))
    with pytest.raises(ValueError, match="rpm must not be given"):
        regime_map(gs, ("rpm", [1000.0]), ("K", [1.0]), rpm=1000.0)
    with pytest.raises(ValueError, match="degrees of freedom"):
        regime_map(gs, ("dof", [1.0, 3.0]), ("rpm", [1000.0]))
    with pytest.raises(ValueError, match="model_or_system"):
        regime_map("gear", ("Omega", [1.0]), ("Pm", [0.1]))
    foreign = tmp_path / "notes"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("mine")
    with pytest.raises(ValueError, match="not a Zarr group"):
        regime_map(BASE, ("Omega", [1.0]), ("Pm", [0.1]), store=foreign, **KW)
    assert (foreign / "keep.txt").read_text() == "mine"


def test_imports_without_dask_or_zarr():
    # None in sys.modules makes any import of the package fail, as if it were not installed.
    code = textwrap.dedent("""
        import sys
        for name in ("dask", "distributed", "zarr", "xarray"):
            sys.modules[name] = None
        import importlib
        # gearcore.regime_map is also the top-level function: take the module itself.
        rm = importlib.import_module("gearcore.regime_map")
        from gearcore import Model
        r = rm.regime_map(Model(dof=1, Pm=0.1, Ea=0.1), ("Omega", [1.0, 1.5]), ("Pm", [0.1]),
                          transient=10, samples=8, max_period=2, lyapunov_periods=10,
                          progress=False)
        assert r.status.tolist() == [["ok", "ok"]]
        print("ok")
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


def _torsional_train():
    """Two meshes, rotations only (a state of 4): small enough for a map on the cluster."""
    t = gearcore.Drivetrain("torsional two-mesh")
    t.add_body("pinion", inertia=1e-3)
    t.add_body("compound", inertia=1e-2)
    t.add_body("gear", inertia=4e-2)
    t.add_mesh("pinion", "compound", stiffness=gearcore.Stiffness.rectangular(1.6, 4.4e8, 3.0e8),
               base_radii=(0.02, 0.04), teeth=(20, 40), backlash=30e-6, te_amplitude=8e-6, damping_ratio=0.03)
    t.add_mesh("compound", "gear", stiffness=gearcore.Stiffness.rectangular(1.5, 5.2e8, 3.4e8),
               base_radii=(0.03, 0.045), teeth=(30, 45), backlash=40e-6, te_amplitude=5e-6, damping_ratio=0.04,
               phase=0.5)
    t.add_load("pinion", torque=40.0)
    t.add_load("gear")
    return t


def test_a_drivetrain_map_on_the_cluster_equals_the_local_one(cluster):
    """A Drivetrain travels to the workers (it pickles) and their map is the local one, bit for bit."""
    _, client = cluster
    t = _torsional_train()
    kw = dict(transient=40, samples=16, max_period=8, poincare=True, progress=False, chunk_size=2)
    axes = (("rpm", [1400.0, 1600.0, 1800.0]), ("mesh1.te_amplitude", [4e-6, 8e-6]))
    local = regime_map(t, *axes, **kw)
    remote = regime_map(t, *axes, client=client, **kw)
    assert remote.settings["distributed"] and remote.done.all()
    np.testing.assert_array_equal(remote.poincare, local.poincare)
    np.testing.assert_array_equal(remote.period, local.period)
