# The keys a drive file may hold (SCHEMA: type, default, meaning of each, SI units) and the two
# texts made from it: a drive's data written back as TOML, and the table `gearcore keys` prints.
"""The drive-file schema, :func:`to_toml` and :func:`schema_markdown`."""

__all__ = ["LOAD_LAW_NOTE", "REQ", "SCHEMA", "schema_markdown", "to_toml"]

REQ = object()  # marks a required key

_GEAR = {
    "teeth": (int, REQ, "number of teeth Z (at least the undercut limit)"),
    "module": (float, REQ, "module m (m)"),
    "face_width": (float, REQ, "face width (m)"),
    "bore_radius": (float, REQ, "bore radius of the gear body (m), below the root radius"),
    "pressure_angle_deg": (float, 20.0, "pressure angle of the generating rack (degrees)"),
    "addendum_coefficient": (float, 1.0, "ha*"),
    "clearance_coefficient": (float, 0.25, "c*"),
    "profile_shift": (float, 0.0, "profile shift coefficient x"),
    "youngs_modulus": (float, 209e9, "Young's modulus E (Pa)"),
    "poisson_ratio": (float, 0.3, "Poisson's ratio, in (0, 0.5)"),
    "density": (float, 7850.0, "density (kg/m^3), for the body mass and inertia"),
    "extra_mass": (float, 0.0, "mass translating with the gear besides its body, e.g. rotor or wheelset (kg)"),
    "extra_inertia": (float, 0.0, "polar inertia turning with the gear besides its body (kg m^2)"),
    "mass_factor": (float, 1.0, "body mass / the solid disc's, in (0, 1]: below 1 for a webbed blank"),
    "inertia_factor": (float, 1.0, "body polar inertia / the solid disc's, in (0, 1]: below 1 for a webbed blank"),
}

_RELIEF = {}
for _g in ("pinion", "gear"):
    for _k, _where in (("tip", "at the tip"), ("root", "at the form circle")):
        _RELIEF[f"{_g}_{_k}"] = (float, 0.0, f"{_g} {_k} relief: depth {_where} (m); 0: none")
        _RELIEF[f"{_g}_{_k}_start_diameter"] = (float, None, f"where the {_g} {_k} relief starts, as a diameter (m)")
        _RELIEF[f"{_g}_{_k}_start_roll_deg"] = (float, None, f"or as a roll angle of the involute (degrees)")
        _RELIEF[f"{_g}_{_k}_shape"] = (str, "linear", f"{_g} {_k} relief shape: linear or parabolic")

SCHEMA = {
    "drive": {
        "name": (str, "gear drive", "a label for reports"),
        "dof": (int, 3, "3: lateral-torsional model, 1: torsional only"),
        "plausibility": (bool, True, "check the data for likely unit slips (module or lengths in mm, "
                         "backlash against the module, stiffnesses, masses): errors for the impossible, "
                         "PlausibilityWarning for the unusual; false skips the checks"),
    },
    "pinion": _GEAR,
    "gear": _GEAR,
    "supports": {
        "k1": (float, REQ, "pinion bearing stiffness along the line of action (N/m)"),
        "k2": (float, REQ, "gear bearing stiffness (N/m)"),
        "c1": (float, REQ, "pinion bearing damping (N s/m)"),
        "c2": (float, REQ, "gear bearing damping (N s/m)"),
    },
    "mesh": {
        "stiffness": (str, "computed", "'computed' (potential energy method) or 'paper_fit' (the paper's eq. 24)"),
        "load": (float, None, "transmitted force for the computed stiffness (N); default: rated motor torque / base radius"),
        "points": (int, 720, "mesh positions per period for the computed stiffness"),
        "waveform": (str, "chebyshev", "how the computed stiffness enters the model: 'chebyshev' (piecewise "
                     "Chebyshev series between the contact changes), 'table' (linear interpolation of the "
                     "points) or 'fourier' (needs harmonics > 0)"),
        "harmonics": (int, 0, "n > 0: the n-harmonic Fourier series of the computed stiffness "
                      "(implies waveform = 'fourier')"),
        "extended_contact": (bool, True, "let pairs outside the path of contact touch under load"),
        "lambda_pinion": (float, 1.0, "double-contact fillet-foundation correction, pinion, in [0.5, 1]"),
        "lambda_gear": (float, 1.0, "double-contact fillet-foundation correction, gear, in [0.5, 1]"),
        "damping_ratio": (float, 0.025, "mesh damping ratio zeta (c33 = 2 zeta)"),
        "backlash": (float, REQ, "half of the total backlash, b (m)"),
        "te_amplitude": (float, 0.0, "amplitude of the static transmission error (m)"),
        "harmonic_force": (float, 0.0, "amplitude of an extra harmonic mesh force (N)"),
    },
    # Loaded tooth contact (`gearcore ste`, `gearcore harris`): profile modifications, errors and
    # faults of the teeth (docs/mesh_stiffness.md, sections 13-16). The dynamics do not use them yet.
    "mesh_relief": _RELIEF,
    "mesh_errors": {
        "pinion_grade": (int, None, "ISO 1328-1:2013 accuracy grade (1-11) for the pinion's single pitch deviations, "
                         "drawn with the seed"),
        "gear_grade": (int, None, "the same for the gear"),
        "seed": (int, 0, "seed of the drawn pitch deviations"),
        "pinion_profile_slope": (float, 0.0, "profile slope deviation f_Halpha of every pinion tooth (m, + = "
                                 "material missing towards the tip)"),
        "gear_profile_slope": (float, 0.0, "the same for the gear (m)"),
    },
    "mesh_fault": {
        "crack_depth": (float, 0.0, "root crack length from the fillet's 30 deg point (m); 0: no crack"),
        "crack_angle_deg": (float, 75.0, "angle of the crack to the tooth centreline (degrees, (0, 90])"),
        "crack_gear": (str, "pinion", "gear with the cracked tooth: pinion or gear"),
        "crack_tooth": (int, 0, "cracked tooth, 0-based in meshing order"),
        "spall_width": (float, 0.0, "contact length lost across the face on the spall (m); 0: no spall"),
        "spall_position": (float, None, "roll length of the spall's centre on the flank (m)"),
        "spall_length": (float, None, "extent of the spall along the profile, as roll length (m)"),
        "spall_gear": (str, "pinion", "gear with the spalled tooth: pinion or gear"),
        "spall_tooth": (int, 0, "spalled tooth, 0-based in meshing order"),
    },
    "motor": {
        "power": (float, None, "rated motor power (W); give power or torque"),
        "torque": (float, None, "motor torque on the pinion (N m)"),
        "rated_speed_rpm": (float, 1500.0, "pinion speed at which the rated torque sets the mesh load (rpm)"),
        "law": (str, "constant_power", "load law of a power: constant_power (T1 = P / w at every speed), "
                "constant_torque (T1 = P / w_base) or traction (P / w_base up to the base speed, P / w above)"),
        "base_speed_rpm": (float, None, "base speed of the constant_torque and traction laws (rpm); "
                           "default: rated_speed_rpm"),
    },
    "load": {
        "torque": (float, None, "load torque on the gear (N m); default: steady running, T1 R2 / R1"),
    },
    "adhesion": {
        "creep": (float, 0.01, "operating creep s"),
        "critical_creep": (float, 0.01, "creep at the adhesion peak, s_c"),
        "f_m": (float, 0.3, "peak adhesion coefficient"),
        "k_f": (float, -5.0, "slope of the adhesion curve past the peak"),
        "axle_load": (float, 25e3 * 9.80665, "axle load W (N)"),
        "wheel_radius": (float, 0.625, "wheel radius (m)"),
    },
}
_OPTIONAL_SECTIONS = {"drive", "motor", "load", "adhesion", "mesh_relief", "mesh_errors", "mesh_fault"}


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(v)


def to_toml(data):
    """A configuration dict written as TOML (keys with value None are left out).

    Returns
    -------
    str
        TOML text.

    Examples
    --------
    >>> print(to_toml({"mesh": {"backlash": 1e-4, "harmonics": None}}).strip())
    [mesh]
    backlash = 0.0001
    """
    lines = []
    for name in SCHEMA:
        if name not in data or data[name] is None:
            continue
        lines.append(f"[{name}]")
        for key, value in data[name].items():
            if value is not None:
                lines.append(f"{key} = {_toml_value(value)}")
        lines.append("")
    return "\n".join(lines)


def schema_markdown():
    """The table of every section and key: type, default, meaning.

    Returns
    -------
    str
        A Markdown table.

    Examples
    --------
    >>> schema_markdown().startswith("|")
    True
    """
    rows = ["| section | key | type | default | meaning |", "|---|---|---|---|---|"]
    for name, spec in SCHEMA.items():
        for key, (kind, default, doc) in spec.items():
            d = "required" if default is REQ else ("(none)" if default is None else _toml_value(default))
            rows.append(f"| [{name}] | {key} | {kind.__name__} | {d} | {doc} |")
    return "\n".join(rows) + "\n\n" + LOAD_LAW_NOTE


# What `gearcore keys` says under the table: the load law and the load the stiffness is computed at.
LOAD_LAW_NOTE = (
    "Load law: [motor] power with law = \"constant_power\" (the default) means the same power at every "
    "pinion speed, so the torque T1 = P / w rises as the speed falls (6x the rated torque at a sixth of "
    "rated_speed_rpm); law = \"constant_torque\" holds T1 = P / w_base, law = \"traction\" holds it up to "
    "base_speed_rpm and the power above. A [motor] torque is constant at every speed. The mesh stiffness "
    "([mesh] stiffness = \"computed\") is computed once, at the rated load ([mesh] load, default the "
    "torque at rated_speed_rpm over the pinion's base radius), and kept at every speed and load.")
