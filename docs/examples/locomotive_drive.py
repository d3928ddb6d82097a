# The walkthrough of docs/drivetrain.md: the locomotive traction drive built with gearcore.Drivetrain
# (motor rotor, coupling, the 23/120 pair on its bearings, axle torsion, two wheels with adhesion),
# its Campbell diagram (docs/images/locomotive_campbell.png) and the Floquet
# multipliers of its nonlinear model's orbit at a crossing speed.
# Run: PYTHONPATH=python python docs/examples/locomotive_drive.py
import os
import sys
import time

import numpy as np

import gearcore

IMAGES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "images")


def locomotive():
    """The drive of presets/drivetrains/locomotive.toml, with its loads and the mesh's nonlinear keys."""
    pinion = gearcore.Gear(teeth=23, module=0.008, face_width=0.14, bore_radius=0.055)
    gear = gearcore.Gear(teeth=120, module=0.008, face_width=0.14, bore_radius=0.11)
    pair = gearcore.GearPair(pinion, gear, nominal_load=55229.0)       # 750 kW at 1500 rpm (N)

    t = gearcore.Drivetrain("locomotive traction drive")
    t.add_body("rotor", inertia=12.0)                                  # motor armature (kg m^2)
    t.add_body("pinion", mass=60.0, inertia=0.6, dofs="y theta")       # on its bearing, along the line of action
    t.add_body("gear", mass=560.0, inertia=60.0, dofs="y theta")
    t.add_body("wheel_left", inertia=110.0)
    t.add_body("wheel_right", inertia=110.0)
    t.add_shaft("rotor", "pinion", stiffness=5.0e6, damping=200.0)      # flexible coupling (N m/rad)
    t.add_shaft("gear", "wheel_left", stiffness=4.0e7, damping=400.0)   # axle torsion, gear seat to wheel
    t.add_shaft("gear", "wheel_right", stiffness=4.0e7, damping=400.0)
    t.add_bearing("pinion", ky=4.5e9, cy=500.0)                         # N/m, N s/m
    t.add_bearing("gear", ky=9e9, cy=500.0)
    # The energy method's stiffness over the mesh cycle at the rated load: its mean for the modes,
    # the whole waveform for the nonlinear model; 90 um half backlash, 13 um transmission error.
    t.add_mesh("pinion", "gear", pair=pair, pressure_angle_deg=0.0, backlash=90e-6, te_amplitude=13e-6,
               damping_ratio=0.025)
    t.add_load("rotor", power=750e3, law="traction", base_speed_rpm=1500.0)
    for wheel in ("wheel_left", "wheel_right"):                        # each wheel brakes with W R mu(s)
        t.add_load(wheel, adhesion=gearcore.Adhesion(creep=0.005))
    return t


def main(transient=300):
    import matplotlib

    matplotlib.use("Agg")
    t = locomotive()
    modes = t.modes()
    print(modes)
    for k in range(1, len(modes.frequencies)):
        print(f"mode {k}: {modes.frequencies[k]:8.2f} Hz, {modes.dominant(k)}")
    c = gearcore.campbell(t, np.linspace(200.0, 3500.0, 2))
    for row in c.table():
        print("crossing", row)
    fig = c.plot()
    fig.axes[0].set_title("Locomotive drive: Campbell diagram", fontsize=10)
    fig.savefig(os.path.join(IMAGES, "locomotive_campbell.png"), dpi=110)

    # One nonlinear analysis: the periodic orbit at the speed where the third mesh order meets the
    # mesh mode, by Newton shooting, and its Floquet multipliers.
    rpm = max(r[3] for r in c.table() if r[1] == 3 and r[2] == len(c.frequencies))
    start = time.perf_counter()
    f = gearcore.floquet(t, rpm=rpm, transient=transient)
    print(f"floquet at {rpm:.1f} rpm: converged {f.converged}, |multiplier| max {f.max_modulus:.6f} "
          f"({f.bifurcation}), {time.perf_counter() - start:.1f} s")
    response = gearcore.simulate(t, rpm=rpm, y0=f.orbit, transient=0, periods=4, samples_per_period=64)
    b = t.scales(rpm)["length"]
    te = response.y[:, 0] * b * 1e6
    print(f"orbit: mesh deflection {te.min():.2f} to {te.max():.2f} um, contact {sorted(set(response.contact.tolist()))}")

if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
