"""Benchmark of the general train model against the dedicated pair: the paper preset built with the
builder (gearcore.Drivetrain.from_system) and as its GearSystem, one speed sweep each (dop853, one
thread, the same start), CPU time per point, best of interleaved repeats in one run, with the Poincare
samples of the periodic points compared. Target (issue 29): the builder's model at most 1.1x the
dedicated one. Also a two-mesh train's sweep on dop853 for scale.

    python bench/bench_train.py [--points 12] [--repeats 3]
"""
import argparse
import time

import numpy as np

import gearcore
from gearcore import presets


def sweep(drive, rpms, y0, method):
    t0 = time.process_time()
    r = gearcore.bifurcation(drive, "rpm", rpms, transient=3000, samples=64, threads=1,
                             method=method, rtol=1e-10, atol=1e-12, y0=y0)
    return time.process_time() - t0, r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=12)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    system = presets.paper()
    train = gearcore.Drivetrain.from_system(system)
    rpms = np.linspace(1000.0, 3000.0, args.points)
    # The same start in the same coordinates: the pair's w1, w2, w3 are the train's coordinates
    # (bearings' translations and the mesh deflection), in the order the train gives them.
    m_pair, m_train = system.model(rpms[0]), train.model(rpms[0])
    y0_pair = np.zeros(m_pair.dim)
    y0_pair[m_pair.dim - 2] = 1.0 + m_pair.Pm / m_pair.stiffness.mean
    y0_train = np.zeros(m_train.dim)
    y0_train[0] = y0_pair[m_pair.dim - 2]  # the mesh deflection is the train's first coordinate
    print(f"paper preset, {len(rpms)} speeds {rpms[0]:.0f}-{rpms[-1]:.0f} rpm, 3000 + 64 periods per point, "
          f"rtol 1e-10, 1 thread, CPU time per point (best of {args.repeats})")
    for method in ("dop853", "propagator"):
        best = {"pair": np.inf, "train": np.inf}
        res = {}
        for _ in range(args.repeats):
            for name, drive, y0 in (("pair", system, y0_pair), ("train", train, y0_train)):
                t, r = sweep(drive, rpms, y0, method)
                best[name] = min(best[name], t)
                res[name] = r
        both = (res["pair"].period > 0) & (res["pair"].period == res["train"].period)
        # The pair's (w1, w2, w3) against the train's (mesh, pinion.y, gear.y).
        pp = np.asarray(res["pair"].poincare)[both][..., [4, 5, 0, 1, 2, 3]]
        pt = np.asarray(res["train"].poincare)[both]
        err = float(np.abs(pp - pt).max()) if both.any() else float("nan")
        ratio = best["train"] / best["pair"]
        print(f"  {method:10s}: pair {1e3 * best['pair'] / len(rpms):8.2f} ms/point, builder "
              f"{1e3 * best['train'] / len(rpms):8.2f} ms/point, builder / dedicated {ratio:.2f}x "
              f"(target <= 1.1x); period classes equal {int(np.sum(res['pair'].period == res['train'].period))}"
              f"/{len(rpms)}; periodic points' Poincare samples apart by {err:.1e}")

if __name__ == "__main__":
    main()
