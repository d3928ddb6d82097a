# The design report's section "The mesh as built", only for a drive file with [mesh_relief],
# [mesh_errors] or [mesh_fault] sections: what they say, the loaded tooth contact they give (static
# TE over the excitation period, load share, effective stiffness, loaded contact ratio) beside the
# perfect pair's, the Harris map where a relief is given, the static TE's shaft-order spectrum, and
# the response of the loaded-contact train (Drive.dynamics) at the rated speed beside the perfect
# pair's: spectra with the sidebands around the mesh orders, RMS, kurtosis and FM4; in the full
# report also its Kv over the speed range against the sinusoidal-TE pair's.
"""Design report section: the mesh as built (the drive file's contact sections)."""

import math
import os

import numpy as np

__all__ = ["section"]


def _f(v, spec):
    """``v`` formatted, or "n/a" where it is not a number (FM4 of a signal with nothing irregular)."""
    return format(v, spec) if np.isfinite(v) else "n/a"


def _contact_options(drive):
    """The keywords Drive.loaded_contact passes: the sections' and the [mesh] contact options."""
    from ..io.drive_checks import contact_options

    mesh = drive.data["mesh"]
    opts = contact_options(drive.data, drive.pair)
    opts.update(extended_contact=mesh["extended_contact"], lambda_pinion=mesh["lambda_pinion"],
                lambda_gear=mesh["lambda_gear"])
    return opts


def _what_the_sections_say(run, opts):
    from ..mesh.pitch_errors import iso1328_single_pitch_tolerance

    d, rows = run.drive, []
    for name, gear in (("pinion", d.pair.pinion), ("gear", d.pair.gear)):
        for r in opts.get(f"{name}_relief", ()):
            w = r.start_roll(gear)
            rb = gear.base_radius
            rows.append((f"{name} {r.kind} relief", f"{r.amount * 1e6:.2f} um, {r.shape}, from roll angle "
                         f"{math.degrees(w / rb):.2f} deg (roll length {w * 1e3:.3f} mm, diameter "
                         f"{2e3 * math.hypot(rb, w):.3f} mm)"))
    errs = d.data.get("mesh_errors") or {}
    for name, gear in (("pinion", d.pair.pinion), ("gear", d.pair.gear)):
        e = opts.get(f"{name}_errors")
        if e is None:
            continue
        grade = errs.get(f"{name}_grade")
        if grade is not None:
            tol = iso1328_single_pitch_tolerance(gear, grade)
            rows.append((f"{name} single pitch deviations", f"ISO 1328-1 grade {grade}, seed {errs.get('seed', 0)}: "
                         f"largest f_pt magnitude {np.abs(e.single_pitch).max() * 1e6:.2f} um (drawn within +-f_pT = "
                         f"{tol * 1e6:.2f} um, the mean removed so that the circle closes), {gear.teeth} teeth"))
        if np.any(e.profile_slope):
            rows.append((f"{name} profile slope deviation", f"{np.abs(e.profile_slope).max() * 1e6:.2f} um"))
    for fault in opts.get("faults", ()):
        rows.append((f"fault ({fault.gear} tooth {fault.tooth})", repr(fault)))
    run.rep.p("The drive file's [mesh_relief], [mesh_errors] and [mesh_fault] sections give the teeth as "
              "built; this section computes their loaded tooth contact (gearcore.mesh.loaded_contact, as "
              "`gearcore ste`) and the dynamics of the mesh that takes its stiffness and transmission error "
              "from it (Drive.dynamics()), each beside the perfect pair (the same teeth without them).")
    run.rep.table(["section entry", "as given (SI)"], rows)
    return rows


def _static(run, opts):
    from ..mesh.loaded_contact import loaded_contact
    from ..plotting.loaded_contact import plot_loaded_contact

    d, rep, pts = run.drive, run.rep, run.st.contact_points
    contact = d.loaded_contact(points=pts)
    plain = {k: opts[k] for k in ("extended_contact", "lambda_pinion", "lambda_gear")}
    perfect = loaded_contact(d.pair, contact.load, pts, **plain)
    fig = plot_loaded_contact(contact, title=f"Loaded contact as built at {contact.load / 1e3:.4g} kN: TE p-p "
                              f"{contact.peak_to_peak * 1e6:.4g} um (perfect pair {perfect.peak_to_peak * 1e6:.4g} um)")
    x = np.arange(contact.te.size) / pts
    reps = contact.te.size // perfect.te.size
    fig.axes[0].plot(x, np.tile(perfect.te_um, reps), "k--", lw=0.8, label="perfect pair")
    fig.axes[0].legend(loc="best", fontsize=8)
    z1 = d.pair.pinion.teeth
    span = (f"one pinion revolution ({contact.cycles} mesh cycles)" if contact.cycles == z1
            else f"the excitation period of {contact.cycles} mesh cycles")
    rep.fig(fig, "fig_contact_ste.png",
            f"Static transmission error (perfect pair dashed), load share of each pair slot and effective "
            f"(tangent) and secant mesh stiffness over {span}, at the rated load {contact.load:.4g} N; "
            f"{pts} positions a mesh cycle.")
    np.savez(os.path.join(run.out, "data", "contact.npz"), phase=contact.phase, te=contact.te,
             load_share=contact.load_share, stiffness=contact.stiffness, secant=contact.secant,
             n_contact=contact.n_contact, perfect_te=perfect.te, perfect_stiffness=perfect.stiffness)
    k, k0 = float(contact.stiffness.mean()), float(perfect.stiffness.mean())
    rows = [("peak-to-peak static TE (um)", f"{contact.peak_to_peak * 1e6:.4g}", f"{perfect.peak_to_peak * 1e6:.4g}"),
            ("mean static TE (um)", f"{contact.te.mean() * 1e6:.4g}", f"{perfect.te.mean() * 1e6:.4g}"),
            ("loaded contact ratio", f"{contact.contact_ratio:.4f}", f"{perfect.contact_ratio:.4f}"),
            ("mean effective mesh stiffness dW/dTE (N/m)", f"{k:.4g}", f"{k0:.4g}"),
            ("effective mesh stiffness min-max (N/m)", f"{contact.stiffness.min():.4g}-{contact.stiffness.max():.4g}",
             f"{perfect.stiffness.min():.4g}-{perfect.stiffness.max():.4g}")]
    rep.table(["loaded contact at the rated load", "as built", "perfect pair"], rows)
    rep.p(f"Loaded contact ratio {contact.contact_ratio:.4f} against the unloaded (geometric) "
          f"{d.pair.contact_ratio:.4f}; mean effective mesh stiffness {k:.4g} N/m, "
          f"{(k / k0 - 1.0) * 100:+.1f} % against the perfect pair's {k0:.4g} N/m.")
    run.summary["contact"] = {"points": pts, "load": contact.load, "cycles": contact.cycles,
                              "te_peak_to_peak": contact.peak_to_peak, "te_mean": float(contact.te.mean()),
                              "contact_ratio": contact.contact_ratio, "contact_ratio_unloaded": d.pair.contact_ratio,
                              "stiffness_mean": k, "perfect": {"te_peak_to_peak": perfect.peak_to_peak,
                                                               "contact_ratio": perfect.contact_ratio,
                                                               "stiffness_mean": k0}}
    return contact, perfect


def _harris(run, opts):
    from ..mesh.harris import harris_map
    from ..plotting.loaded_contact import plot_harris_map

    d, rep, st = run.drive, run.rep, run.st
    nominal = d.pair.nominal_load
    loads = np.linspace(0.1 * nominal, 2.0 * nominal, st.harris_loads)
    m = harris_map(d.pair, loads, st.contact_points, **opts)
    rep.h(3, "Harris map")
    rep.fig(plot_harris_map(m, title=f"{d.name}: Harris map"), "fig_contact_harris.png",
            f"Peak-to-peak static TE over the load along the line of action ({st.harris_loads} loads, 0.1 to 2 "
            "times the rated load) with the file's reliefs and errors; the design load (least TE) marked.")
    np.savez(os.path.join(run.out, "data", "harris.npz"), design_load=m.design_load, **m.table())
    end = m.design_load in (m.load[0], m.load[-1])
    rep.p(f"Design load (least peak-to-peak TE, {m.peak_to_peak.min() * 1e6:.4g} um on the grid): "
          f"{m.design_load:.4g} N, {m.design_load / nominal:.3g} times the rated load {nominal:.4g} N"
          + (": an end of the grid, so the least TE lies there or beyond (the relief does not match a load "
             "inside the range)." if end else "."))
    run.summary["contact"]["design_load"] = m.design_load


def _spectrum(x, mesh_cycles, z1):
    """One-sided amplitudes of ``x`` (mean removed) and their pinion shaft orders, for a signal
    sampled uniformly over ``mesh_cycles`` mesh cycles (``z1`` a pinion revolution)."""
    a = 2.0 * np.abs(np.fft.rfft(x - x.mean())) / x.size
    return np.arange(a.size) * z1 / mesh_cycles, a


def _excitation(run, contact):
    import matplotlib.pyplot as plt

    z1, rep = run.drive.pair.pinion.teeth, run.rep
    orders, amp = _spectrum(contact.te, contact.cycles, z1)
    rep.h(3, "Excitation: shaft orders of the static TE")
    keep = orders <= 3.2 * z1
    fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
    ax.semilogy(orders[keep][1:], np.maximum(amp[keep][1:] * 1e6, 1e-6), ".-", lw=0.7, ms=3)
    for m in (1, 2, 3):
        ax.axvline(m * z1, color="0.6", ls=":", lw=0.8)
    ax.set(xlabel="pinion order (cycles per pinion revolution)", ylabel="static TE amplitude (um)",
           title="Shaft-order spectrum of the static TE (mesh orders dotted)")
    rep.fig(fig, "fig_contact_excitation.png",
            "Amplitudes of the static TE's Fourier lines over the pinion shaft orders: the mesh orders "
            f"({z1}, {2 * z1}, ...) and, from the pitch errors, lines at the orders in between.")
    on_mesh = np.isclose(np.mod(orders, z1), 0.0) | np.isclose(np.mod(orders, z1), z1)
    rows = [(f"{o:g}", f"{a * 1e6:.4g}") for o, a in zip(orders, amp) if o in (1, 2, 3) or o in (z1, 2 * z1)]
    off = np.flatnonzero(~on_mesh & (orders > 0))
    if off.size:
        j = off[np.argmax(amp[off])]
        rep.p(f"Largest line off the mesh orders: order {orders[j]:g}, {amp[j] * 1e6:.4g} um; the mesh order "
              f"{z1}: {amp[np.argmin(np.abs(orders - z1))] * 1e6:.4g} um.")
    rep.table(["pinion order", "static TE amplitude (um)"], rows)


def _response(train, rpm, revolutions, transient, samples, z1):
    """The train's steady response at ``rpm`` over ``revolutions`` pinion revolutions after
    ``transient`` ones: the mesh deflection on the driving flank (m), the mesh cycles it spans, the
    result."""
    from ..integrate.simulate import simulate

    cycles = train.excitation(rpm)["mesh_periods"]
    per = max(1, math.ceil(revolutions * z1 / cycles))
    r = simulate(train, rpm=rpm, transient=max(0, math.ceil(transient * z1 / cycles)), periods=per,
                 samples_per_period=samples * cycles)
    # The mesh coordinate counts the half backlash (the dead zone is |w| <= beta): less it, the
    # deflection of the loaded flank, whose mean is the static deflection (negative: teeth apart).
    mesh = r.model.meshes[0]
    beta = mesh["half_backlash"] if mesh["backlash"] else 0.0
    return (r.y[:, 0] - beta) * train.scales(rpm)["length"], per * cycles, r


def _indicators(q, mesh_cycles, z1):
    from ..mesh.condition import condition_indicators, kurtosis, rms

    if mesh_cycles % z1 == 0:
        return condition_indicators(q, z1, revolutions=mesh_cycles // z1)
    return {"rms": rms(q), "kurtosis": kurtosis(q), "fm4": float("nan")}


def _dynamics(run, contact, perfect):
    import matplotlib.pyplot as plt

    from ..model.drivetrain import Drivetrain

    d, rep, st, rpm = run.drive, run.rep, run.st, run.rated_rpm
    z1 = d.pair.pinion.teeth
    built = d.dynamics(points=st.contact_points)
    ideal = Drivetrain.from_system(d.system, perfect)
    rep.h(3, f"Dynamic response at the rated {rpm:.0f} rpm")
    out, lines = {}, {}
    for name, train in (("as built", built), ("perfect pair", ideal)):
        q, cycles, r = _response(train, rpm, st.contact_revolutions, st.contact_transient, st.contact_samples, z1)
        orders, amp = _spectrum(q, cycles, z1)
        out[name] = {"q": q, "cycles": cycles, "orders": orders, "amp": amp, "ok": bool(r.success),
                     "ind": _indicators(q, cycles, z1), "impacts": int(r.stats.get("impacts", 0))}
    fig, ax = plt.subplots(2, 1, figsize=(8.5, 7), layout="constrained")
    for name, style in (("as built", "r-"), ("perfect pair", "k-")):
        o = out[name]
        n = o["q"].size * z1 // o["cycles"]        # the last pinion revolution
        ax[0].plot(np.arange(n) / n, o["q"][-n:] * 1e6, style, lw=0.8, label=name)
        keep = (o["orders"] > 0) & (o["orders"] <= 3.2 * z1)
        ax[1].semilogy(o["orders"][keep], np.maximum(o["amp"][keep] * 1e6, 1e-7), style,
                       lw=1.3 if name == "perfect pair" else 0.8, label=name)
    ax[0].set(xlabel="pinion revolution (fraction, the last recorded)", ylabel="dynamic mesh deflection (um)",
              title=f"Loaded-contact train at {rpm:.0f} rpm, as built and perfect")
    ax[0].legend(loc="best", fontsize=8)
    ax[1].set(xlabel="pinion order", ylabel="amplitude (um)", title="spectrum (mesh orders and their sidebands)")
    ax[1].legend(loc="best", fontsize=8)
    rep.fig(fig, "fig_contact_response.png",
            f"Dynamic mesh deflection (the loaded flank's deflection less the geometric excitation e(t), um; "
            f"negative: the teeth apart) of the "
            f"loaded-contact train (Drive.dynamics(), {st.contact_points} positions a mesh cycle) and of the "
            f"perfect pair's, both over {st.contact_revolutions} pinion revolution(s) after "
            f"{st.contact_transient}; its spectrum over the pinion orders.")
    rows = []
    for name in ("as built", "perfect pair"):
        o = out[name]
        at = {k: float(o["amp"][np.argmin(np.abs(o["orders"] - k))]) for k in (1, z1 - 1, z1, z1 + 1, 2 * z1)}
        side = (at[z1 - 1] + at[z1 + 1]) / at[z1] if at[z1] > 0 else float("nan")
        ind = o["ind"]
        lines[name] = {"order_1": at[1], "mesh": at[z1], "sidebands": [at[z1 - 1], at[z1 + 1]], "sideband_ratio": side,
                       **ind, "impacts": o["impacts"], "success": o["ok"]}
        rows.append((name, f"{at[1] * 1e6:.3g}", f"{at[z1 - 1] * 1e6:.3g}", f"{at[z1] * 1e6:.4g}",
                     f"{at[z1 + 1] * 1e6:.3g}", f"{side:.3g}", f"{ind['rms'] * 1e6:.4g}", _f(ind["kurtosis"], ".4g"),
                     _f(ind["fm4"], ".4g"), str(o["impacts"])))
    rep.table(["mesh", "order 1 (um)", f"order {z1 - 1} (um)", f"order {z1} (um)", f"order {z1 + 1} (um)",
               "sidebands / mesh line", "RMS (um)", "kurtosis", "FM4", "contact losses"], rows)
    rep.p("RMS, kurtosis and FM4 (Stewart: the kurtosis of the signal less the mesh orders and their first "
          "sidebands; gearcore.mesh.condition) of the dynamic mesh deflection over the recorded revolutions; "
          "contact losses are the located separations of the teeth.")
    run.summary["contact"]["response"] = lines


def _kv(run):
    from ..analysis.dynamic_factor import dynamic_factor
    from ..plotting.dynamic_factor import plot_dynamic_factor

    rep, st = run.rep, run.st
    rep.h(3, "Dynamic factor of the loaded-contact train")
    if st.contact_kv_points < 2:
        rep.p("Not computed at this resolution (each speed integrates pinion revolutions, not mesh periods): "
              "the full report gives it. The section 'Dynamic factor Kv beside ISO 6336-1' above runs the pair "
              "with the sinusoidal TE.")
        return
    kv0 = run.results["kv"]
    rpm = np.linspace(run.rpm_lo, run.rpm_hi, st.contact_kv_points)
    train = run.drive.dynamics(points=st.contact_points)
    z1 = run.drive.pair.pinion.teeth
    cycles = train.excitation(run.rated_rpm)["mesh_periods"]
    r = dynamic_factor(train, rpm, transient=math.ceil(st.contact_kv_transient * z1 / cycles),
                       periods=max(1, math.ceil(st.contact_kv_revolutions * z1 / cycles)),
                       samples_per_period=st.contact_samples * cycles)
    kv = r.kv[:, 0]
    fig = plot_dynamic_factor(kv0)
    ax = fig.axes[0]
    ax.plot(rpm[r.ok], kv[r.ok], "rs-", ms=4, lw=1.0, label="loaded-contact train (as built)")
    ax.legend(loc="best", fontsize=8)
    rep.fig(fig, "fig_contact_kv.png",
            "Kv of the loaded-contact train (squares) over the speed range beside the sinusoidal-TE pair's Kv "
            "and ISO 6336-1 of the section above.")
    np.savez(os.path.join(run.out, "data", "contact_kv.npz"), rpm=rpm, kv=kv, status=r.status.astype(str))
    rows = [(f"{v:.0f}", _f(k, ".4g"), _f(float(np.interp(v, kv0.rpm, kv0.kv)), ".4g"), s)
            for v, k, s in zip(rpm, kv, r.status)]
    rep.table(["speed (rpm)", "Kv as built", "Kv sinusoidal TE (interpolated)", "status"], rows)
    run.summary["contact"]["kv"] = {"rpm": rpm.tolist(), "kv": kv.tolist()}


def section(run):
    """The section 'The mesh as built' where the drive has contact sections; nothing otherwise."""
    d = run.drive
    if not d.has_contact_sections:
        return
    opts = _contact_options(d)
    run.rep.h(2, "The mesh as built")
    _what_the_sections_say(run, opts)
    contact, perfect = _static(run, opts)
    if opts.get("pinion_relief") or opts.get("gear_relief"):
        _harris(run, opts)
    _excitation(run, contact)
    revolutions = contact.cycles / d.pair.pinion.teeth
    if revolutions > run.st.contact_max_revolutions:
        # Errors on both gears repeat only over the hunting period (lcm(Z1, Z2) mesh cycles): one
        # period of the train is that many pinion revolutions, each as costly as 23-odd mesh periods.
        run.rep.h(3, "Dynamics of the mesh as built")
        run.rep.p(f"Not run at this resolution: the excitation period is {contact.cycles} mesh cycles "
                  f"({revolutions:.3g} pinion revolutions), above the {run.st.contact_max_revolutions} "
                  "revolutions it allows a period of the loaded-contact train (contact_max_revolutions of "
                  "DesignSettings).")
        return
    _dynamics(run, contact, perfect)
    _kv(run)
