"""Benchmark of method="propagator" on a general train (issue 29): a speed sweep of a torsional
two-mesh train (20/40 and 30/45 teeth, backlash on both meshes, state dimension 4: the run-time-size
kernels, branch combinations tabulated when first met), 2000 transient + 64 recorded periods per
point, one thread, CPU time per point (best of repeats, both methods in one run), against the dop853
backend, with the period classes and the Poincare samples of the periodic points compared with a
dop853 reference at rtol 1e-13. Optionally the 10-coordinate two-mesh reducer of the train tests
(state dimension 18).

    python bench/bench_propagator_train.py [--points 12] [--repeats 3] [--reducer]
"""
import argparse
import os
import sys
import time

import numpy as np

import gearcore

sys.path[:0] = [os.path.join(os.path.dirname(__file__), "..", "tests"),
                os.path.join(os.path.dirname(__file__), "..", "tests", "analysis")]


def torsional():
    t = gearcore.Drivetrain("torsional two-mesh")
    t.add_body("pinion", inertia=1e-3)
    t.add_body("compound", inertia=1e-2)
    t.add_body("gear", inertia=4e-2)
    t.add_mesh("pinion", "compound", stiffness=gearcore.Stiffness.rectangular(1.6, 4.4e8, 3.0e8),
               base_radii=(0.02, 0.04), teeth=(20, 40), backlash=30e-6, te_amplitude=8e-6, damping_ratio=0.03)
    t.add_mesh("compound", "gear", stiffness=gearcore.Stiffness.rectangular(1.5, 5.2e8, 3.4e8),
               base_radii=(0.03, 0.045), teeth=(30, 45), backlash=40e-6, te_amplitude=5e-6, damping_ratio=0.04,
               phase=0.5)
    t.add_load("pinion", torque=10.0)
    t.add_load("gear")
    return t


def sweep(train, rpms, method, rtol, transient):
    t0 = time.process_time()
    r = gearcore.bifurcation(train, "rpm", rpms, transient=transient, samples=64, threads=1,
                             method=method, rtol=rtol, atol=rtol * 1e-2)
    return time.process_time() - t0, r


def run(label, train, rpms, repeats, transient):
    _, ref = sweep(train, rpms, "dop853", 1e-13, transient)
    periodic = ref.period > 0
    rows = []
    for method, rtol in (("dop853", 1e-10), ("propagator", 1e-10), ("propagator", 1e-12)):
        best = np.inf
        for _ in range(repeats):
            t, r = sweep(train, rpms, method, rtol, transient)
            best = min(best, t)
        if periodic.any():
            err = np.nanmax(np.abs(np.asarray(r.poincare)[periodic] - np.asarray(ref.poincare)[periodic]))
        else:
            err = float("nan")
        same = int(np.sum(r.period == ref.period))
        rows.append((method, rtol, best / len(rpms), err, same))
    base = rows[0][2]
    print(f"{label}, {len(rpms)} speeds {rpms[0]:.0f}-{rpms[-1]:.0f} rpm, {transient} + 64 periods per point, "
          f"1 thread, CPU time per point (best of {repeats}); reference dop853 rtol 1e-13 "
          f"({int(periodic.sum())} periodic points)")
    for method, rtol, t, err, same in rows:
        print(f"  {method:10s} rtol {rtol:.0e}: {1e3 * t:8.2f} ms/point  speed-up vs dop853 "
              f"{base / t:5.2f}x  max Poincare error (periodic points) {err:.1e}  period classes "
              f"equal to the reference {same}/{len(rpms)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=12)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--reducer", action="store_true", help="also the 10-coordinate two-mesh reducer")
    args = ap.parse_args()
    run("torsional two-mesh train (state dim 4)", torsional(), np.linspace(800.0, 3000.0, args.points),
        args.repeats, 2000)
    if args.reducer:
        from test_train_analyses import two_mesh
        run("two-mesh reducer (state dim 18)", two_mesh(), np.linspace(800.0, 2000.0, args.points),
            args.repeats, 500)


if __name__ == "__main__":
    main()
