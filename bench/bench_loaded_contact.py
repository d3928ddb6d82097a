# The loaded tooth contact on the paper pair: the figures of docs/mesh_stiffness.md sections 13-17
# (docs/images/harris_map.png, cracked_te.png, te_spectrum.png), the numbers quoted there, and the
# time of one analysis. Run: PYTHONPATH=python python bench/bench_loaded_contact.py
import os
import time

import numpy as np, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import gearcore
from gearcore.mesh import Relief, RootCrack, ToothErrors, harris_map, loaded_contact
from gearcore.mesh.condition import condition_indicators
pair = gearcore.paper_pair()
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "images")
sA, sE, pb, L = pair.path_start, pair.path_end, pair.base_pitch, pair.line_of_action_length
def long(D):
    return dict(pinion_relief=[Relief("tip", D, start_roll_angle=(sA + pb) / pair.pinion.base_radius)],
                gear_relief=[Relief("tip", D, start_roll_angle=(L - (sE - pb)) / pair.gear.base_radius)])
loads = np.linspace(5e3, 150e3, 30)
fig, ax = plt.subplots(figsize=(7, 4.5))
for D in (0.0, 20e-6, 40e-6, 60e-6):
    m = harris_map(pair, loads, points=180, **(long(D) if D else {}))
    ax.plot(loads / 1e3, m.peak_to_peak * 1e6, label=f"D = {D*1e6:.0f} um" + (f", design load {m.design_load/1e3:.1f} kN" if D else ""))
    print("harris", D, m.design_load, m.peak_to_peak.min()*1e6, m.peak_to_peak[np.argmin(abs(loads-pair.nominal_load))]*1e6)
ax.axvline(pair.nominal_load / 1e3, color="k", ls=":", lw=1, label="nominal load")
ax.set_xlabel("load along the line of action (kN)"); ax.set_ylabel("peak-to-peak static TE (um)")
ax.set_title("Harris map, paper pair: long linear tip relief D on both gears"); ax.legend(fontsize=8)
fig.tight_layout(); fig.savefig(os.path.join(OUT, "harris_map.png"), dpi=110)
W = pair.nominal_load
h = loaded_contact(pair, W, points=90, cycles=23)
c = loaded_contact(pair, W, points=90, faults=[RootCrack("pinion", 7, 6e-3, 80.0)])
x = np.arange(h.te.size) / 90
fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
ax[0].plot(x, h.te_um, lw=0.8, label="healthy"); ax[0].plot(x, c.te_um, lw=0.8, label="6 mm root crack, pinion tooth 7")
ax[0].set_ylabel("static TE (um)"); ax[0].legend(fontsize=8)
ax[1].plot(x, h.stiffness / 1e9, lw=0.8); ax[1].plot(x, c.stiffness / 1e9, lw=0.8)
ax[1].set_ylabel("mesh stiffness (1e9 N/m)"); ax[1].set_xlabel("mesh cycles (one pinion revolution)")
ax[0].set_title(f"Paper pair at {W/1e3:.1f} kN: healthy and cracked pinion")
fig.tight_layout(); fig.savefig(os.path.join(OUT, "cracked_te.png"), dpi=110)
print("crack", h.te.max()*1e6, c.te.max()*1e6, c.stiffness.min()/h.stiffness.min(), (c.te-h.te).max()*1e6)
e = ToothErrors.iso1328(pair.pinion, 2, seed=6)
hh = loaded_contact(pair, W, points=64, pinion_errors=e)
cc = loaded_contact(pair, W, points=64, pinion_errors=e, faults=[RootCrack("pinion", 7, 6e-3, 80.0)])
print("ind", condition_indicators(hh.te, 23), condition_indicators(cc.te, 23))
fig, ax = plt.subplots(figsize=(8, 4))
for r, lab in ((hh, "healthy, grade-2 pitch errors"), (cc, "with the 6 mm crack")):
    _, co, si = r.te_fourier(3 * 23 + 5)
    ax.semilogy(np.arange(1, co.size + 1), np.hypot(co, si) * 1e6, ".-", lw=0.6, ms=3, label=lab)
for k in (1, 2, 3): ax.axvline(23 * k, color="k", ls=":", lw=0.7)
ax.set_xlabel("pinion shaft order"); ax.set_ylabel("static TE amplitude (um)"); ax.legend(fontsize=8)
ax.set_title("Spectrum of the static TE: mesh orders 23, 46, 69 and shaft-order sidebands")
fig.tight_layout(); fig.savefig(os.path.join(OUT, "te_spectrum.png"), dpi=110)
_, co, si = cc.te_fourier(30); _, ch, sh = hh.te_fourier(30)
print("sidebands", np.hypot(co,si)[[21,22,23]]*1e6, np.hypot(ch,sh)[[21,22,23]]*1e6)
t0 = time.perf_counter()
for _ in range(5):
    loaded_contact(pair, W, points=720)
print(f"time: one mesh cycle at 720 positions {1e3 * (time.perf_counter() - t0) / 5:.1f} ms")
t0 = time.perf_counter()
loaded_contact(pair, W, points=720, pinion_errors=e)
print(f"time: one pinion revolution (23 x 720 positions) {1e3 * (time.perf_counter() - t0):.0f} ms")
