#!/usr/bin/env python3
# Benchmark of one bifurcation point of the 3-DOF gear model across implementations, side by side in
# one run: gearcore (dop853, CVODE Adams) against scipy's solve_ivp through gearcore.reference (RK45,
# DOP853, LSODA), a numba-compiled DOP853 with compiled event location, and jitcode and numbalsoda,
# each where it is installed (optional: skipped and reported when absent). Each implementation gets the
# loosest tolerance that puts its Poincare samples within 1e-8 of a tight reference. Writes the table
# to BENCHMARKS.md at the repository root with the machine, the versions and the date.
"""Compare gearcore with the alternatives on one bifurcation point.

Usage: ``python bench/compare.py [--output BENCHMARKS.md] [--quick]``

The point: the nondimensional 3-DOF model with rectangular mesh stiffness (contact ratio 1.6,
levels 1.2 / 0.7) and backlash, Omega = 1.3 (a period-1 response with two separations per mesh
period), 300 transient and 100 recorded mesh periods, the Poincare samples compared with gearcore's
dop853 at rtol 1e-13 (checked against CVODE at rtol 1e-13). Every implementation holds the contact
branch fixed between located crossings of w3 = +-1 and restarts at the stiffness jumps. Exits
non-zero when an implementation cannot reach the accuracy or gearcore misses its target (at least
500 times faster than the reference's RK45).
"""

import argparse
import datetime
import math
import os
import pathlib
import platform
import sys
import tempfile
import time

import numpy as np
import scipy

import gearcore
from gearcore import Model, Stiffness, simulate

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import reference  # noqa: E402  (the scipy oracle lives with the tests)

CONTACT_RATIO, HIGH, LOW = 1.6, 1.2, 0.7
PARAMS = dict(c11=0.1, c22=0.1, c33=0.1, k11=0.8, k22=1.2, mass_ratio1=0.5, mass_ratio2=0.35,
              Pm=0.1, Ea=0.1, Omega=1.3)
TRANSIENT, PERIODS = 300, 100
TARGET = 1e-8  # the accuracy every implementation is run at (largest Poincare sample error)
LADDER = (1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 3e-11, 1e-11)  # rtol tried, loosest first; atol = rtol/100
SPEEDUP_TARGET = 500.0  # gearcore against the reference's RK45


def model():
    return Model(stiffness=Stiffness.rectangular(CONTACT_RATIO, HIGH, LOW), **PARAMS)


def package_version(name):
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "?"


def timed(fn, *args):
    t0 = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - t0, out


# ---------------------------------------------------------------------------------------------
# A branch-switching driver for integrators without event location (jitcode, numbalsoda): short
# integration calls, a sign check of w3 -+ 1 after each, bisection by re-integration on a crossing.
# ---------------------------------------------------------------------------------------------

# Dead zone per branch as (slope, offset): f(w3) = slope * w3 - offset.
DEAD_ZONE = {1: (1.0, 1.0), 0: (0.0, 0.0), -1: (1.0, -1.0)}


def crossing(mode, w_end):
    """(boundary, new branch) when w3 at the end of a call has left the branch, else None."""
    if mode == 1 and w_end < 1.0:
        return 1.0, 0
    if mode == -1 and w_end > -1.0:
        return -1.0, 0
    if mode == 0 and w_end > 1.0:
        return 1.0, 1
    if mode == 0 and w_end < -1.0:
        return -1.0, -1
    return None


def run_piecewise(advance, checks_per_period=64):
    """Poincare samples (PERIODS x 6) with advance(y, t0, t1, kbar, mode) -> y(t1)."""
    omega = PARAMS["Omega"]
    period = 2.0 * math.pi / omega
    dt = period / checks_per_period
    y = np.zeros(6)
    y[4] = 1.0 + PARAMS["Pm"] / (HIGH * (CONTACT_RATIO - 1.0) + LOW * (2.0 - CONTACT_RATIO))
    mode = 1
    out = []
    jump = 2.0 * math.pi * (CONTACT_RATIO - 1.0)
    for k in range(TRANSIENT + PERIODS):
        if k >= TRANSIENT:
            out.append(y.copy())
        t_k, t_j, t_n = (2 * math.pi * k) / omega, (2 * math.pi * k + jump) / omega, (2 * math.pi * (k + 1)) / omega
        for ta, tb, kb in ((t_k, t_j, HIGH), (t_j, t_n, LOW)):
            t = ta
            while t < tb:
                t1 = min(t + dt, tb)
                y1 = advance(y, t, t1, kb, mode)
                hit = crossing(mode, y1[4])
                if hit is None:
                    y, t = y1, t1
                    continue
                # Bisection, re-integrating from the last point before the crossing.
                a, ya, b = t, y, t1
                while b - a > 1e-13 * max(1.0, abs(b)):
                    m = 0.5 * (a + b)
                    ym = advance(ya, a, m, kb, mode)
                    if crossing(mode, ym[4]) is None:
                        a, ya = m, ym
                    else:
                        b = m
                y = advance(ya, a, b, kb, mode)
                y[4] = hit[0]
                t, mode = b, hit[1]
    return np.array(out)


def numba_runner():
    sys.path.insert(0, str(ROOT / "bench"))
    import numba_dop853  # optional: needs numba

    return numba_dop853.make_runner(PARAMS, CONTACT_RATIO, HIGH, LOW, TRANSIENT, PERIODS)


def numbalsoda_runner():
    import numba
    import numbalsoda
    from numba import carray, cfunc

    c11, c22, c33 = PARAMS["c11"], PARAMS["c22"], PARAMS["c33"]
    k11, k22, r1, r2 = PARAMS["k11"], PARAMS["k22"], PARAMS["mass_ratio1"], PARAMS["mass_ratio2"]
    pm, om = PARAMS["Pm"], PARAMS["Omega"]
    amp = PARAMS["Ea"] * om * om

    @cfunc(numbalsoda.lsoda_sig)
    def rhs(t, u_, du_, p_):
        u = carray(u_, (6,))
        du = carray(du_, (6,))
        p = carray(p_, (3,))  # kbar, dead-zone slope, offset
        fn = c33 * u[5] + p[0] * (p[1] * u[4] - p[2])
        a1 = -c11 * u[1] - k11 * u[0] - r1 * fn
        a2 = -c22 * u[3] - k22 * u[2] + r2 * fn
        du[0] = u[1]
        du[1] = a1
        du[2] = u[3]
        du[3] = a2
        du[4] = u[5]
        du[5] = pm + amp * math.cos(om * t) - fn + a1 - a2

    address = rhs.address

    def run(rtol):
        def advance(y, t0, t1, kb, mode):
            slope, offset = DEAD_ZONE[mode]
            u, ok = numbalsoda.dop853(address, y, np.array([t0, t1]), data=np.array([kb, slope, offset]),
                                      rtol=rtol, atol=rtol * 1e-2, mxstep=1_000_000)
            if not ok:
                raise RuntimeError("numbalsoda dop853 failed")
            return u[-1].copy()

        return run_piecewise(advance)

    return run, f"numbalsoda {package_version('numbalsoda')}, numba {numba.__version__}"


def jitcode_runner():
    import symengine
    from jitcode import jitcode as make_ode
    from jitcode import t as T
    from jitcode import y as Y

    kb, slope, offset = symengine.symbols("kb slope offset")
    p = PARAMS
    amp = p["Ea"] * p["Omega"] ** 2
    fn = p["c33"] * Y(5) + kb * (slope * Y(4) - offset)
    a1 = -p["c11"] * Y(1) - p["k11"] * Y(0) - p["mass_ratio1"] * fn
    a2 = -p["c22"] * Y(3) - p["k22"] * Y(2) + p["mass_ratio2"] * fn
    f = [Y(1), a1, Y(3), a2, Y(5), p["Pm"] + amp * symengine.cos(p["Omega"] * T) - fn + a1 - a2]
    ode = make_ode(f, control_pars=[kb, slope, offset], verbose=False)
    # setuptools builds the module and reads the working directory's project files: build elsewhere.
    here = os.getcwd()
    with tempfile.TemporaryDirectory() as build:
        os.chdir(build)
        try:
            ode.compile_C(omp=False)
        finally:
            os.chdir(here)

    def run(rtol):
        ode.set_integrator("dop853", rtol=rtol, atol=rtol * 1e-2, nsteps=1_000_000)

        def advance(y, t0, t1, kbar, mode):
            ode.set_parameters(kbar, *DEAD_ZONE[mode])
            ode.set_initial_value(y, t0)
            return np.array(ode.integrate(t1))

        return run_piecewise(advance)

    return run, f"jitcode {package_version('jitcode')}, symengine {symengine.__version__}"


# ---------------------------------------------------------------------------------------------


def machine():
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return cpu, os.cpu_count()


def calibrate(run, ref, repeat):
    """(rtol, seconds, error) at the loosest tolerance of LADDER that reaches TARGET."""
    for rtol in LADDER:
        seconds, p = timed(run, rtol)
        err = float(np.max(np.abs(p - ref)))
        if err <= TARGET:
            for _ in range(repeat - 1):
                seconds = min(seconds, timed(run, rtol)[0])
            return rtol, seconds, err
    return rtol, seconds, err


# What the peer rows measure, said plainly.
FAIR_PEERS = (
    "The numba DOP853 row is the peer written as its best users would: the whole integration (scipy's"
    " DOP853 coefficients, error norm and step control, its 7th-order dense output) compiled by numba"
    " with the backlash crossing located on the dense output and the stiffness-jump stops inside the"
    " compiled loop (`bench/numba_dop853.py`; compile time excluded, a few seconds once). The numbalsoda"
    " and jitcode rows measure those tools as driven here: a compiled right-hand side, but the"
    " integration called piece by piece from a Python loop that locates the crossings by bisection"
    " (neither package offers event location), so each includes thousands of Python-level calls per"
    " point: they measure that driver, not the tools' compiled speed. Every row's Poincare samples are"
    " checked against the reference (the error column).")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--output", default=str(ROOT / "BENCHMARKS.md"))
    ap.add_argument("--quick", action="store_true", help="fewer repetitions of the fast implementations")
    args = ap.parse_args()
    m = model()
    run_args = dict(transient=TRANSIENT, periods=PERIODS, samples_per_period=1)
    ref = simulate(m, rtol=1e-13, atol=1e-15, method="dop853", **run_args).poincare
    cvode_ref = simulate(m, rtol=1e-13, atol=1e-15, method="adams", **run_args).poincare
    ref_gap = float(np.max(np.abs(ref - cvode_ref)))
    if ref_gap > 1e-9:
        sys.exit(f"the references disagree: dop853 and CVODE at rtol 1e-13 differ by {ref_gap:.2e}")

    fast_repeat = 5 if args.quick else 30
    impls = [
        ("gearcore dop853 (C++)", "simulate(method='dop853')",
         lambda r: simulate(m, rtol=r, atol=r * 1e-2, method="dop853", **run_args).poincare, fast_repeat),
        ("gearcore propagator (C++)", "simulate(method='propagator'), its precomputation included",
         lambda r: simulate(m, rtol=r, atol=r * 1e-2, method="propagator", **run_args).poincare, fast_repeat),
        ("gearcore CVODE Adams (C++)", "simulate(method='adams')",
         lambda r: simulate(m, rtol=r, atol=r * 1e-2, method="adams", **run_args).poincare, 3),
    ]
    for method in ("RK45", "DOP853", "LSODA"):
        impls.append((f"scipy solve_ivp {method}", "gearcore.reference.simulate, Python right-hand side",
                      lambda r, method=method: reference.simulate(m, rtol=r, atol=r * 1e-2, method=method,
                                                                  **run_args).poincare, 1))
    skipped = []
    for name, factory, what in (("numba DOP853 (compiled events)", numba_runner,
                                 "numba njit: scipy's DOP853 step control and dense output, the crossing"
                                 " located on the dense output and the stiffness stops, all compiled"
                                 " (bench/numba_dop853.py); compile time excluded"),
                                ("numbalsoda dop853", numbalsoda_runner,
                                 "numba cfunc rhs; piecewise calls, crossings by bisection (Python loop)"),
                                ("jitcode dop853", jitcode_runner,
                                 "generated C rhs, scipy ode dop853; piecewise calls, bisection (Python)")):
        try:
            run, version = factory()
        except (Exception, SystemExit) as e:  # not installed, no compiler: reported, not fatal
            skipped.append(f"{name}: {type(e).__name__}: {e}".splitlines()[0])
            continue
        impls.append((name, f"{what}; {version}", run, fast_repeat if name.startswith("numba DOP853") else 2))

    rows = []
    for name, what, run, repeat in impls:
        print(f"{name} ...", flush=True)
        rtol, seconds, err = calibrate(run, ref, repeat)
        rows.append((name, what, rtol, seconds, err))
        print(f"  rtol {rtol:.0e}: {seconds:.4f} s, error {err:.1e}", flush=True)
    # gearcore again after the slow runs: side by side, the best of both measurements.
    for i, (name, what, rtol, seconds, err) in enumerate(rows[:1]):
        again = min(timed(impls[0][2], rtol)[0] for _ in range(fast_repeat))
        rows[i] = (name, what, rtol, min(seconds, again), err)

    base = rows[0][3]
    rk45 = next(r[3] for r in rows if r[0] == "scipy solve_ivp RK45")
    speedup = rk45 / base
    cpu, ncpu = machine()
    lines = [
        "# Benchmarks",
        "",
        "One bifurcation point of the nondimensional 3-DOF gear model, written by `bench/compare.py`.",
        "",
        f"- Date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}",
        f"- Machine: {cpu}, {ncpu} cores (nproc), {platform.system()} {platform.machine()}; shared with other"
        " work while measured: each time is the best of the repetitions",
        f"- Versions: Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__},"
        f" {gearcore._core.sundials_version} (gearcore's CVODE), gearcore {gearcore.__version__}",
        f"- Point: rectangular stiffness (contact ratio {CONTACT_RATIO}, levels {HIGH} / {LOW}), backlash, "
        + ", ".join(f"{k}={v}" for k, v in PARAMS.items())
        + f"; {TRANSIENT} transient + {PERIODS} recorded mesh periods (period 1, two separations per period)",
        f"- Accuracy: each implementation at the loosest rtol of {', '.join(f'{t:.0e}' for t in LADDER)}"
        f" (atol = rtol/100) whose Poincare samples are within {TARGET:.0e} of the reference"
        f" (gearcore dop853 at rtol 1e-13; CVODE Adams at rtol 1e-13 agrees to {ref_gap:.1e})",
        "",
        "| implementation | how | rtol | seconds per point | error | relative to gearcore dop853 |",
        "|---|---|---|---|---|---|",
    ]
    ok = True
    for name, what, rtol, seconds, err in rows:
        reached = err <= TARGET
        ok &= reached
        rel = seconds / base
        rel_text = f"{rel:.0f}x" if rel >= 10 else f"{rel:.2f}x"
        lines.append(f"| {name} | {what} | {rtol:.0e} | {seconds:.4g} | {err:.1e}{'' if reached else ' (missed)'} |"
                     f" {rel_text} |")
    lines += [
        "",
        f"gearcore dop853 is {speedup:.0f}x faster than the reference's RK45 (target: at least"
        f" {SPEEDUP_TARGET:.0f}x) and {rows[2][3] / base:.0f}x faster than gearcore on CVODE Adams.",
        "",
        FAIR_PEERS,
    ]
    if skipped:
        lines += ["", "Not measured (not importable here): " + "; ".join(skipped) + "."]
    lines += [
        "",
        "The C++ benchmarks (`bench/README.md`) compare the dop853 backend with a plain C++ DOP853 kept in"
        " `bench/bench_point.cpp`, and time the variational equations (`bench/bench_tangent.cpp`).",
        "",
    ]
    # Hand-written sections of the existing file ("## ..." onwards) are kept after the table.
    out = pathlib.Path(args.output)
    if out.exists():
        kept = out.read_text().split("\n## ", 1)
        if len(kept) == 2:
            lines += ["## " + kept[1].rstrip("\n"), ""]
    out.write_text("\n".join(lines))
    print("\n".join(lines))
    if speedup < SPEEDUP_TARGET:
        print(f"FAILED: gearcore is {speedup:.0f}x faster than RK45, the target is {SPEEDUP_TARGET:.0f}x")
        ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
