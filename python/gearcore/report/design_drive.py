# The design report's opening: its title (the drive's name), the drive as given and its derived data
# in SI, the mesh stiffness and the static transmission error, the adhesion only where the file has it.
"""Design report sections: the drive, mesh stiffness and static TE."""

import os

import numpy as np

from .drive import flat


def _si(v):
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def _file_keys(path):
    """The section.key names a drive file sets, or None where the drive did not come from a file."""
    import os

    from ..io.drive_file import tomllib

    if not os.path.isfile(path):
        return None
    with open(path, "rb") as f:
        return {k for k, _ in flat(tomllib.load(f))}


def summary(run):
    """The key results, placed right under the title (the sections have run by then)."""
    s, res = run.summary, run.results
    rows = [("natural frequencies (Hz)", ", ".join(f"{f:.1f}" for f in s["modes"]["frequencies"]))]
    cross = s["modes"]["crossings"]
    if cross:
        rows.append(("resonance speeds in range, mesh orders (rpm)",
                     ", ".join(f"{r:.0f} (order {o}, mode {j})" for o, j, r, _ in cross)))
    kv = s.get("dynamic_factor", {})
    if "peak_kv" in kv:
        rows.append(("largest Kv (rpm)", f"{kv['peak_kv']:.3g} at {kv['peak_rpm']:.0f}"))
    classes = res.get("classes")
    if classes is not None:
        k = int(abs(res["sweep"].values - run.rated_rpm).argmin())
        rows.append(("regime near the rated speed", f"{classes[k]} at {res['sweep'].values[k]:.0f} rpm"))
        rows.append(("regime intervals over the range", " | ".join(
            f"{a:.0f}-{b:.0f}: {c}" for a, b, c, _ in s["regimes"]["intervals"])))
    if "attractors" in s:
        rows.append(("attractors at the rated speed", ", ".join(
            f"P{a['period']} ({a['fraction']:.0%})" if a["period"] else f"non-periodic ({a['fraction']:.0%})"
            for a in s["attractors"])))
    c = s.get("contact")
    if c:
        rows.append(("peak-to-peak static TE as built, perfect pair (um)",
                     f"{c['te_peak_to_peak'] * 1e6:.4g}, {c['perfect']['te_peak_to_peak'] * 1e6:.4g}"))
        rows.append(("loaded contact ratio as built, unloaded", f"{c['contact_ratio']:.4f}, "
                     f"{c['contact_ratio_unloaded']:.4f}"))
    if s.get("branch"):
        rows.append(("bifurcations on the period-1 branch (rpm)",
                     ", ".join(f"{b['kind']} {b['rpm']:.0f}" for b in s["branch"])))
    blocks = run.rep.blocks
    run.rep.blocks = []
    run.rep.h(2, "Summary")
    run.rep.table(["result", "value"], rows)
    n = run.results.get("intro_blocks", 2)
    run.rep.blocks = blocks[:n] + run.rep.blocks + blocks[n:]


def intro(run):
    st = run.st
    run.rep.h(1, f"Design report: {run.drive.name}")
    run.rep.p(f"Drive file: {run.source}. Speed range {run.rpm_lo:.0f}-{run.rpm_hi:.0f} rpm around the rated "
              f"{run.rated_rpm:.0f} rpm ({run.range_reason}). Resolution "
              f"{'quick (coarse grids, for tests)' if run.quick else 'full'}: {st.speed_points} speeds, transient "
              f"{st.transient} mesh periods, {st.samples} Poincare samples, Lyapunov exponent over "
              f"{st.lyapunov_periods} periods. All values in SI (um, N, Hz, rpm).")
    if run.drive.has_contact_sections:
        # Said in the report, where the numbers are read: which sections use the file's teeth as built.
        run.rep.p("The drive file has contact sections ([mesh_relief], [mesh_errors], [mesh_fault]): the section "
                  "'The mesh as built' computes their loaded tooth contact and runs the mesh that takes its "
                  "stiffness and transmission error from it. The other sections (mesh stiffness and static TE, "
                  "modes and Campbell diagram, Kv, speed sweep, continued branch, attractors, responses) run the "
                  "pair's model as before: the perfect pair's mesh stiffness and the sinusoidal TE of [mesh] "
                  "te_amplitude, without the reliefs, errors and faults.")
    run.results["intro_blocks"] = len(run.rep.blocks)  # the summary goes in after them


def section(run):
    """The drive's data as given, the derived quantities, the mesh stiffness and the static TE."""
    from ..mesh.energy_method import mesh_stiffness
    from ..plotting.mesh import plot_mesh_stiffness

    rep, s, d = run.rep, run.system, run.drive
    rep.h(2, "The drive")
    given = _file_keys(run.source)
    rows = [(k, _si(v)) for k, v in flat(d.data) if given is None or k in given]
    rep.p("The keys the drive file sets (SI: m, kg, kg m^2, N/m, N s/m, W, rpm)"
          + ("; every other key has its default (`gearcore keys`)." if given is not None else "."))
    rep.table(["parameter", "value"], rows)
    T1, T2 = s.torques(run.rated_rpm)
    Fm = s.mean_mesh_force(run.rated_rpm)
    static = Fm / s.mean_mesh_stiffness
    v_pitch = s.pinion_speed(run.rated_rpm) * d.pair.pinion.pitch_radius
    rows = [("pinion mass m1 (kg)", f"{s.m1:.4g}"), ("gear mass m2 (kg)", f"{s.m2:.4g}"),
            ("pinion inertia I1 (kg m^2)", f"{s.I1:.4g}"), ("gear inertia I2 (kg m^2)", f"{s.I2:.4g}"),
            ("base radii R1, R2 (mm)", f"{s.R1 * 1e3:.2f}, {s.R2 * 1e3:.2f}"),
            ("equivalent mass me (kg)", f"{s.equivalent_mass:.4g}"),
            ("mean mesh stiffness (N/m)", f"{s.mean_mesh_stiffness:.4g}"),
            ("torsional natural frequency sqrt(k/me)/(2 pi) (Hz)", f"{s.natural_frequency / (2 * np.pi):.1f}"),
            ("rated pinion speed (rpm)", f"{run.rated_rpm:.0f}"),
            ("mesh frequency at the rated speed (Hz)", f"{s.mesh_frequency(run.rated_rpm) / (2 * np.pi):.1f}"),
            ("motor torque T1 at the rated speed (N m)", f"{T1:.4g}"),
            ("load torque T2 at the rated speed (N m)", f"{T2:.4g}"),
            ("static mesh force Fm at the rated speed (N)", f"{Fm:.4g}"),
            ("static mesh deflection Fm / k (um)", f"{static * 1e6:.3f}"),
            ("half backlash b (um)", f"{s.backlash * 1e6:.1f}"),
            ("contact ratio", f"{d.pair.contact_ratio:.3f}"),
            ("pitch-line speed at the rated speed (m/s)", f"{v_pitch:.2f}")]
    rep.table(["derived quantity (SI)", "value"], rows)
    load = "constant power (the torque falls as 1/speed)" if s.motor_power is not None else "constant torque"
    rep.p(f"Load law: [motor] gives {load}; the mesh stiffness is computed once, at the rated load.")
    run.summary["drive"] = {"name": d.name, "rated_rpm": run.rated_rpm, "mesh_stiffness_mean": s.mean_mesh_stiffness,
                            "static_mesh_force": Fm, "static_deflection": static}

    rep.h(2, "Mesh stiffness and static transmission error")
    if d.mesh is not None:
        ms = mesh_stiffness(d.pair, points=180 if run.quick else 720)
        rep.fig(plot_mesh_stiffness(ms), "fig_mesh_stiffness.png",
                f"Mesh stiffness of the pair by the potential energy method at {d.pair.nominal_load:.4g} N "
                "(the rated load).")
        np.savez(os.path.join(run.out, "data", "mesh_stiffness.npz"), phase=ms.phase, stiffness=ms.stiffness)
        rep.p(f"Mean {ms.mean:.4g} N/m, max {ms.max:.4g}, min {ms.min:.4g} N/m; peak-to-peak variation "
              f"{(ms.max - ms.min) / ms.mean * 100:.1f} % of the mean.")
    else:
        k = s.mesh_stiffness
        rep.p(f"The file uses the paper's fitted waveform: mean {k.mean:.4g} N/m, max {k.max:.4g}, min {k.min:.4g} N/m.")
    built = ("here: the section The mesh as built computes the static TE of the teeth as built"
             if d.has_contact_sections else "yet")
    rep.p(f"Static transmission error: e(t) = e_a cos(w_mesh t) with e_a = {s.te_amplitude * 1e6:.2f} um, the "
          f"amplitude given in the file ([mesh] te_amplitude; not computed from the tooth geometry {built}). That is "
          f"{s.te_amplitude / static if static > 0 else float('inf'):.2f} times the static deflection and "
          f"{s.te_amplitude / s.backlash:.2f} times the half backlash.")
    if s.adhesion is not None:
        a = s.adhesion
        rep.h(3, "Wheel/rail adhesion")
        rep.p(f"The file's [adhesion]: creep {a.creep:g}, peak coefficient {a.f_m:g} at creep {a.critical_creep:g}, "
              f"slope {a.k_f:g} past the peak, axle load {a.axle_load:.4g} N, wheel radius {a.wheel_radius:g} m: "
              f"load torque {a.torque():.4g} N m.")
