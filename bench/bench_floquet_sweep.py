# Benchmark: the Floquet multipliers of the report's up-sweep over speed (both presets, 10-rpm grid,
# 6000 + 64 periods, the propagator), against the same sweep without them, timed in one run.
"""Usage: python bench/bench_floquet_sweep.py [--repeat 1] [--target 2.0]

Prints, per preset, the sweep's wall time without and with floquet=True, their ratio, and the
Floquet statuses: converged on the forward pass, recovered on the pass back down, failed (and
whether CVODE Adams was retried). Exits non-zero when a recovered orbit is not a fixed point of
the mesh-period map (|P(x) - x| > 1e-9), a point fails with a CVODE Adams retry that could not
change the stall, or the ratio exceeds --target (before the retry was skipped, 16 s of the
report's 19 s speed sweep went into two CVODE Adams retries that reached the same residuals).
"""

import argparse
import sys

import numpy as np

import gearcore
from timing import timed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--target", type=float, default=2.0, help="with / without Floquet, at most")
    a = ap.parse_args()
    speeds = np.arange(500.0, 3000.0 + 1e-9, 10.0)
    kw = dict(start="up", transient=6000, samples=64, lyapunov=True, lyapunov_periods=500, threads=1,
              method="propagator", progress=False)
    ok = True
    for preset in gearcore.presets.NAMES:
        system = gearcore.presets.paper(preset=preset)
        t0, _ = timed(a.repeat, lambda: gearcore.bifurcation(system, "rpm", speeds, **kw))
        t1, r = timed(a.repeat, lambda: gearcore.bifurcation(system, "rpm", speeds, floquet=True, **kw))
        back = np.array(["on the backward pass" in why for why in r.floquet_reason])
        failed = r.floquet_status == "failed"
        retried = np.array(["; CVODE Adams fallback: " in why for why in r.floquet_reason]) & failed
        bad = 0
        for rpm, orbit in zip(speeds[back], r.floquet_orbit[back]):
            x, _ = gearcore.stroboscopic_map(system, orbit, rpm=rpm, method="propagator")
            bad += np.abs(x - orbit).max() > 1e-9
        print(f"{preset}: {speeds.size} points, up-sweep {t0:6.2f} s, with Floquet {t1:6.2f} s "
              f"({t1 / t0:.2f}x); forward {int((~back & ~failed).sum())}, back down {int(back.sum())} "
              f"(not fixed points: {bad}), failed {int(failed.sum())} at {list(speeds[failed])} "
              f"(CVODE Adams retried at {int(retried.sum())})")
        ok &= bad == 0 and not retried.any() and t1 / t0 <= a.target
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
