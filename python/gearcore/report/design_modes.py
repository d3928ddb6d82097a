# The design report's modes section: natural frequencies, what each mode moves, the Campbell diagram
# with the mesh orders and their crossing speeds inside the drive's speed range.
"""Design report section: modes and the Campbell diagram."""

import os

import numpy as np


def section(run):
    from ..analysis.modes import campbell, modes
    from ..plotting.modes import plot_campbell, plot_modes

    rep, s = run.rep, run.system
    m = modes(s)
    c = campbell(s, np.linspace(run.rpm_lo, run.rpm_hi, 64), orders=run.st.orders)
    run.results["modes"], run.results["campbell"] = m, c
    rep.h(2, "Natural modes and Campbell diagram")
    rep.p("Undamped modes of the drive linearised in drive-flank contact at the mean mesh stiffness "
          "(gearcore.modes); the rigid rotation is left out. 'Moves' is the element holding most of the "
          "mode's strain energy.")
    rep.p("Beyond one pair: this report models the drive as its one spur pair (the pinion and gear on their "
          "bearings). Where the motor rotor, the coupling, the axle's torsion and the wheels, a second stage, an "
          "idler or a planetary stage matter, write the drive as a drivetrain file ([[body]], [[shaft]], "
          "[[bearing]], [[mesh]], [[load]] tables, `gearcore keys`): `gearcore modes FILE` gives every mode of "
          "the train and its Campbell diagram with each mesh's orders, and `gearcore simulate`, `bifurcation`, "
          "`lyapunov` and `floquet` run its nonlinear model (docs/drivetrain.md).")
    rep.table(["mode", "frequency (Hz)", "moves", "strain-energy share"],
              [(i, f"{f:.2f}", what, f"{share:.2f}") for i, f, what, share in m.table()])
    rep.fig(plot_modes(m), "fig_modes.png", "Share of the strain energy of bearings and mesh in each mode.")
    rep.fig(plot_campbell(c), "fig_campbell.png",
            "Campbell diagram: mesh orders n Z1 rpm / 60 over the speed range, natural frequencies dashed, "
            "crossings (resonance speeds) marked.")
    rows = c.table()
    if rows:
        rep.table(["mesh order", "mode", "speed (rpm)", "frequency (Hz)"],
                  [(o, j, f"{r:.1f}", f"{f:.2f}") for o, j, r, f in rows])
    else:
        rep.p("No mesh order crosses a natural frequency inside the speed range.")
    np.savez(os.path.join(run.out, "data", "modes.npz"), frequencies=m.frequencies, shapes=m.shapes,
             energy=m.energy, orders=c.orders, crossings=c.crossings)
    run.summary["modes"] = {"frequencies": m.frequencies.tolist(), "moves": list(m.moves),
                            "crossings": [list(r) for r in rows]}
