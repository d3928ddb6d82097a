# The loaded tooth contact in the dynamics (issue 30): the paper pair (torsional, the paper's damping)
# at 500 rpm, healthy and with a root crack on one pinion tooth, simulated over pinion revolutions
# with the loaded contact's stiffness and TE; the spectrum of the dynamic TE with its shaft-order
# sidebands (docs/images/response_sidebands.png), the indicators and the times quoted in
# docs/mesh_stiffness.md section 18. Run: PYTHONPATH=python python bench/bench_loaded_dynamics.py
import os
import time

import numpy as np, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import gearcore
from gearcore.mesh import RootCrack, loaded_contact
from gearcore.mesh.condition import condition_indicators

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "images")
RPM, REV, Z1 = 500.0, 8, 23
system = gearcore.presets.paper().replace(te_amplitude=0.0, dof=1)
pair = gearcore.paper_pair()
fig, ax = plt.subplots(figsize=(8, 4.5))
# The cracked pair first, so that the healthy one's lines (drawn over it) show where they coincide.
for name, faults, colour in (("4 mm root crack, pinion tooth 0", [RootCrack("pinion", 0, 4e-3)], "r"), ("healthy", [], "k")):
    # The contact at the mean mesh force the motor gives at this speed, the state the model linearises about.
    contact = loaded_contact(pair, system.mean_mesh_force(RPM), points=32, cycles=Z1, faults=faults)
    train = gearcore.Drivetrain.from_system(system, contact)
    t0 = time.perf_counter()
    r = gearcore.simulate(train, rpm=RPM, transient=4, periods=REV, samples_per_period=Z1 * 16)
    dt = time.perf_counter() - t0
    q = r.y[:, 0] * system.backlash * 1e6            # dynamic mesh deflection less e(t), um
    spec = 2 * np.abs(np.fft.rfft(q)) / q.size
    orders = np.arange(spec.size) / REV
    noise = 1e-4 * q.std() * np.random.default_rng(1).normal(size=q.size)
    ind = condition_indicators(q + noise, Z1, revolutions=REV)
    side = (spec[(Z1 - 1) * REV] + spec[(Z1 + 1) * REV]) / spec[Z1 * REV]
    print(f"{name}: {dt:.2f} s for {4 + REV} revolutions ({r.settings['mesh_periods']} mesh periods each); "
          f"mesh line {spec[Z1 * REV]:.4g} um, sidebands/mesh {side:.3g}, shaft order 1 {spec[REV]:.3g} um; "
          f"rms {ind['rms']:.5g} um, kurtosis {ind['kurtosis']:.5g}, FM4 {ind['fm4']:.4g}")
    keep = orders <= 3.2 * Z1
    ax.semilogy(orders[keep], np.maximum(spec[keep], 1e-9), colour, lw=0.8 if colour == "r" else 1.4, label=name)
ax.set_xlabel("order (cycles per pinion revolution)")
ax.set_ylabel("dynamic TE amplitude (um)")
ax.set_ylim(1e-7, 1e2)
ax.set_title(f"Paper pair, torsional, {RPM:g} rpm: response spectrum over {REV} pinion revolutions")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(OUT, "response_sidebands.png"), dpi=110)
