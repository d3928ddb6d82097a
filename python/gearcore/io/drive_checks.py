# The checks of a drive file beyond its types: the range of every integer key (inf, nan and 1e400
# refused by name, never an OverflowError), the physical range of the numbers whose slips the
# model cannot survive (damping ratio, TE against backlash and module, face width against module,
# power and load against the pair's size, bearing stiffness) and the speeds a pair can turn at
# (pitch-line speed). Impossible values are ValueErrors naming the key and the expected range;
# possible but unusual ones are warnings, raised through the caller's `warn`. The GearSystem's own
# messages name its fields (m1, mesh_damping_ratio): `drive_key` says them as drive-file keys.
"""Range and plausibility checks of drive files (used by :mod:`gearcore.io.drive_file`)."""

import math
import re

__all__ = ["INTEGER_RANGES", "check_bearings", "check_integer", "check_load", "check_ranges", "check_speed", "drive_key",
           "pitch_line_speed", "contact_options"]

# (least, largest) of each integer key; harmonics are also bounded by the points (Nyquist).
INTEGER_RANGES = {
    ("drive", "dof"): (1, 3),
    ("pinion", "teeth"): (1, 100_000),
    ("gear", "teeth"): (1, 100_000),
    # The memory estimate (GEARCORE_MAX_MEMORY) bounds the points; each harmonic costs every
    # evaluation of the model, and past some hundreds the Chebyshev waveform is the better choice.
    ("mesh", "points"): (2, 2**62),
    ("mesh", "harmonics"): (0, 1000),
    ("mesh_errors", "pinion_grade"): (1, 11),
    ("mesh_errors", "gear_grade"): (1, 11),
    ("mesh_errors", "seed"): (0, 2**62),
    ("mesh_fault", "crack_tooth"): (0, 100_000),
    ("mesh_fault", "spall_tooth"): (0, 100_000),
}
# Unit loads (transmitted force / face width, N/mm): steel spur gears carry some 10-1000.
UNIT_LOAD_LOW, UNIT_LOAD_HIGH, UNIT_LOAD_IMPOSSIBLE = 1.0, 3000.0, 30000.0
# Pitch-line speeds (m/s): spur gears run below about 40, the fastest turbo gears near 200.
SPEED_HIGH, SPEED_IMPOSSIBLE = 100.0, 500.0


def check_integer(section, key, value):
    """``value`` (an int, or an integral float) as an int within :data:`INTEGER_RANGES`;
    ValueError naming ``[section] key`` and the range otherwise."""
    where = f"[{section}] {key}"
    lo, hi = INTEGER_RANGES.get((section, key), (0, 10**9))
    span = f"from {lo} to {hi:g}" if hi < 2**62 else f"of at least {lo}"
    if isinstance(value, float):
        if not math.isfinite(value) or value != int(value):
            raise ValueError(f"{where}: must be a whole number {span}, got {value!r}")
        value = int(value)
    if not lo <= value <= hi:
        shown = value if abs(value) < 10**15 else f"a {len(str(abs(value)))}-digit number"
        raise ValueError(f"{where}: must be a whole number {span}, got {shown}")
    return value


def check_ranges(sec, given_mesh, warn):
    """The physical ranges of validated sections ``sec`` (SI); ``given_mesh`` maps the keys the
    file's [mesh] section holds to their defaults; ``warn(text)`` for the unusual (None: no
    warnings). ValueError for the impossible."""
    warn = warn or (lambda text: None)
    drive, mesh = sec["drive"], sec["mesh"]
    if drive["dof"] not in (1, 3):
        raise ValueError(f"[drive] dof: must be 1 (torsional) or 3 (lateral-torsional), got {drive['dof']}")
    z = mesh["damping_ratio"]
    if not 0.0 <= z <= 1.0:
        raise ValueError(f"[mesh] damping_ratio: must be in [0, 1] (0.02-0.1 usual), got {z:g}")
    if z > 0.2:
        warn(f"[mesh] damping_ratio: {z:g} is high for a gear mesh (0.02-0.1 usual)")
    if mesh["waveform"] not in ("chebyshev", "table", "fourier"):
        raise ValueError(f"[mesh] waveform: must be 'chebyshev', 'table' or 'fourier', got {mesh['waveform']!r}")
    if mesh["stiffness"] == "paper_fit":
        for key in ("waveform", "harmonics", "points", "load", "extended_contact", "lambda_pinion", "lambda_gear"):
            if key in given_mesh and mesh[key] != given_mesh[key]:
                raise ValueError(f"[mesh] {key}: applies to the computed stiffness only, not to stiffness = "
                                 "'paper_fit' (remove the key)")
    if mesh["harmonics"] > mesh["points"] // 2:
        raise ValueError(f"[mesh] harmonics: {mesh['harmonics']} exceeds half the points ({mesh['points']} "
                         f"positions resolve at most {mesh['points'] // 2} harmonics)")
    m = min(sec["pinion"]["module"], sec["gear"]["module"])
    for name in ("pinion", "gear"):
        g = sec[name]
        if not 1e8 <= g["youngs_modulus"] <= 2e12:
            raise ValueError(f"[{name}] youngs_modulus: {g['youngs_modulus']:g} Pa is outside 1e8-2e12 Pa (steel "
                             "2.1e11 Pa); pascals expected (GPa would be 1e9 times smaller)")
        if g["module"] > 0 and g["face_width"] < 0.5 * g["module"]:
            raise ValueError(f"[{name}] face_width: {g['face_width']:g} m is under half a module ({g['module']:g} m); "
                             "no spur gear is that narrow (2-60 modules usual; both in metres)")
    te, bl = mesh["te_amplitude"], mesh["backlash"]
    if not (m > 0 and bl > 0):
        return  # the Gear and GearSystem checks name these
    if te >= m:
        raise ValueError(f"[mesh] te_amplitude: {te:g} m is at least the module {m:g} m; it is a length in metres "
                         f"(usual: 1-50 um, here below {0.02 * m:.3g} m)")
    if te > 0.02 * m or te > 20 * bl:
        warn(f"[mesh] te_amplitude: {te:g} m is {te / m:.2g} modules and {te / bl:.3g} half "
             "backlashes (1-50 um usual); metres expected")
    for key in ("k1", "k2"):
        k = sec["supports"][key]
        if 1e5 <= k < 1e7:
            warn(f"[supports] {key}: {k:g} N/m is soft for a bearing (1e7-1e11 usual); N/m expected "
                 "(N/mm would be 1000 times larger)")


def check_bearings(system, warn=None):
    """Refuse bearing damping no bearing has (a damping ratio c / (2 sqrt(k m)) above 5, which
    also makes the model too stiff to integrate: c1 = 1e30 ran for ever); warn above 0.5."""
    if system.dof == 1:
        return
    for key, c, k, m in (("c1", system.c1, system.k1, system.m1), ("c2", system.c2, system.k2, system.m2)):
        if k > 0 and c > 0:
            zeta = c / (2.0 * math.sqrt(k * m))
            if zeta > 5.0:
                raise ValueError(f"[supports] {key}: {c:g} N s/m is a bearing damping ratio of {zeta:.3g} (0.01-0.1 "
                                 f"usual, 5 at most: below {10.0 * math.sqrt(k * m):.3g} N s/m here)")
            if warn is not None and zeta > 0.5:
                warn(f"[supports] {key}: {c:g} N s/m is a bearing damping ratio of {zeta:.3g} (0.01-0.1 usual)")


def check_load(where, load, face_width, warn=None):
    """Refuse a transmitted force ``load`` (N) no tooth of ``face_width`` (m) can carry; warn (if
    ``warn`` is given) for one far below any design load (a power in kW given as W)."""
    unit = load / (face_width * 1e3)
    if unit > UNIT_LOAD_IMPOSSIBLE:
        raise ValueError(f"{where}: {load:g} N is {unit:.3g} N/mm of face width, beyond what any steel tooth "
                         f"carries (10-1000 N/mm usual; below {UNIT_LOAD_IMPOSSIBLE:g})")
    if warn is not None and unit > UNIT_LOAD_HIGH:
        warn(f"{where}: {load:g} N is {unit:.3g} N/mm of face width (10-1000 N/mm usual)")
    if warn is not None and 0 < unit < UNIT_LOAD_LOW:
        warn(f"{where}: {load:g} N is {unit:.3g} N/mm of face width (10-1000 N/mm usual): a power in W "
             "given in kW, or a torque in kN m?")


def pitch_line_speed(system, rpm):
    """Speed of the pinion's base circle (m/s) at ``rpm``: the pitch-line speed times cos(alpha)."""
    return 2.0 * math.pi * rpm / 60.0 * system.R1


def check_speed(system, rpm, option="rpm", warn=None):
    """Refuse a pinion speed whose pitch-line speed no gear survives; warn above usual ones."""
    v = pitch_line_speed(system, rpm)
    if v > SPEED_IMPOSSIBLE:
        raise ValueError(f"{option}: {rpm:g} rpm is a pitch-line speed of about {v:.3g} m/s, beyond any gear "
                         f"(below 40 m/s usual for spur gears, {SPEED_IMPOSSIBLE:g} at most)")
    if warn is not None and v > SPEED_HIGH:
        warn(f"{option}: {rpm:g} rpm is a pitch-line speed of about {v:.3g} m/s (below 40 m/s usual for spur gears)")


# GearSystem field -> drive-file key, for messages from GearSystem(...).
_KEYS = {"m1": "[pinion] mass", "m2": "[gear] mass", "I1": "[pinion] inertia", "I2": "[gear] inertia",
         "R1": "[pinion] base radius", "R2": "[gear] base radius", "k1": "[supports] k1", "k2": "[supports] k2",
         "c1": "[supports] c1", "c2": "[supports] c2", "backlash": "[mesh] backlash",
         "te_amplitude": "[mesh] te_amplitude", "mesh_damping_ratio": "[mesh] damping_ratio",
         "harmonic_force": "[mesh] harmonic_force", "motor_torque": "[motor] torque",
         "motor_power": "[motor] power", "load_torque": "[load] torque", "dof": "[drive] dof",
         "mesh_stiffness": "[mesh] stiffness", "c33": "[mesh] damping_ratio"}


def drive_key(message):
    """A GearSystem or Model message with its field names said as drive-file keys."""
    names = "|".join(sorted(map(re.escape, _KEYS), key=len, reverse=True))
    return re.sub(rf"(?<![\w\[])({names})(?![\w\]])", lambda m: _KEYS[m.group(1)], message)


def contact_options(data, pair):
    """The keywords of :func:`gearcore.mesh.loaded_contact` that the drive data's [mesh_relief],
    [mesh_errors] and [mesh_fault] sections give (validated, sections absent: none); ValueError
    naming the section and key.

    Returns
    -------
    dict
        ``pinion_relief``, ``gear_relief``, ``pinion_errors``, ``gear_errors``, ``faults`` (only
        those given).

    Examples
    --------
    >>> import gearcore
    >>> contact_options({"mesh_relief": {"pinion_tip": 2e-5, "pinion_tip_start_roll_deg": 30.0}},
    ...                 gearcore.paper_pair())["pinion_relief"]
    [Relief('tip', 2e-05, start_roll_angle=0.523599, shape='linear')]
    """
    from ..mesh import Relief, RootCrack, Spall, ToothErrors

    def wrap(section, key, fn):
        try:
            return fn()
        except ValueError as e:
            raise ValueError(f"[{section}] {key}: {e}") from None

    out = {}
    rel = data.get("mesh_relief") or {}
    for g, gear in (("pinion", pair.pinion), ("gear", pair.gear)):
        items = []
        for kind in ("tip", "root"):
            key = f"{g}_{kind}"
            depth = rel.get(key, 0.0) or 0.0
            if depth <= 0.0:
                if depth < 0.0:
                    raise ValueError(f"[mesh_relief] {key}: must be >= 0 (m), got {depth!r}")
                continue
            deg = rel.get(f"{key}_start_roll_deg")
            r = wrap("mesh_relief", key, lambda: Relief(
                kind, depth, start_diameter=rel.get(f"{key}_start_diameter"),
                start_roll_angle=None if deg is None else math.radians(deg),
                shape=rel.get(f"{key}_shape", "linear")))
            wrap("mesh_relief", key, lambda: r.start_roll(gear))
            items.append(r)
        if items:
            out[f"{g}_relief"] = items
    err = data.get("mesh_errors") or {}
    for g, gear in (("pinion", pair.pinion), ("gear", pair.gear)):
        grade, slope = err.get(f"{g}_grade"), err.get(f"{g}_profile_slope", 0.0) or 0.0
        if grade is not None:
            out[f"{g}_errors"] = wrap("mesh_errors", f"{g}_grade", lambda: ToothErrors.iso1328(
                gear, grade, err.get("seed", 0) or 0, profile_slope=slope))
        elif slope:
            out[f"{g}_errors"] = ToothErrors(gear.teeth, profile_slope=slope)
    flt = data.get("mesh_fault") or {}
    faults = []
    if (flt.get("crack_depth") or 0.0) != 0.0:
        c = wrap("mesh_fault", "crack_depth", lambda: RootCrack(
            flt.get("crack_gear", "pinion"), flt.get("crack_tooth", 0), flt["crack_depth"],
            flt.get("crack_angle_deg", 75.0)))
        wrap("mesh_fault", "crack_depth", lambda: c.check(pair))
        faults.append(c)
    if (flt.get("spall_width") or 0.0) != 0.0:
        for key in ("spall_position", "spall_length"):
            if flt.get(key) is None:
                raise ValueError(f"[mesh_fault] {key}: missing (a spall needs its position and length)")
        s = wrap("mesh_fault", "spall_width", lambda: Spall(
            flt.get("spall_gear", "pinion"), flt.get("spall_tooth", 0), flt["spall_position"],
            flt["spall_length"], flt["spall_width"]))
        wrap("mesh_fault", "spall_width", lambda: s.check(pair))
        faults.append(s)
    if faults:
        out["faults"] = faults
    return out
