# Drivetrain files: a gear train written as TOML arrays of tables ([[body]], [[shaft]], [[bearing]],
# [[mesh]]) and read into a gearcore.Drivetrain, every key checked with a message naming the table,
# its number and the key. A mesh gives its stiffness and base radii, or its two gears (the energy
# method then computes the mean mesh stiffness and the base radii).
"""Drivetrain files (TOML): :func:`load_drivetrain`, :func:`drivetrain_from_dict`."""

import math
import os
import sys

from ..geometry.gear import Gear, GearPair
from ..mesh.energy_method import mesh_stiffness
from ..model.adhesion import Adhesion
from ..model.drivetrain import Drivetrain

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["DRIVETRAIN_SCHEMA", "drivetrain_from_dict", "drivetrain_schema_markdown", "is_drivetrain_file", "load_drivetrain"]

_REQ = object()
# table -> key -> (type, default, meaning); "number" is a finite float, "pair" two numbers.
DRIVETRAIN_SCHEMA = {
    "drivetrain": {
        "name": ("str", "drivetrain", "a label for reports"),
    },
    "body": {
        "name": ("str", _REQ, "the body's name, unique"),
        "mass": ("number", 0.0, "mass (kg), needed when it moves in x or y"),
        "inertia": ("number", 0.0, "polar moment of inertia (kg m^2), needed when it turns"),
        "dofs": ("str", "theta", "its coordinates: any of x, y, theta separated by spaces"),
    },
    "shaft": {
        "between": ("names", _REQ, "the two bodies whose rotations it connects"),
        "stiffness": ("number", _REQ, "torsional stiffness (N m/rad)"),
        "damping": ("number", 0.0, "torsional damping (N m s/rad)"),
    },
    "bearing": {
        "body": ("str", _REQ, "the supported body"),
        "on": ("str", None, "the body it sits on (a carrier); none: the ground"),
        "at": ("pair", (0.0, 0.0), "[radius (m), angle (deg)] of the seat on that body"),
        "kx": ("number", 0.0, "stiffness along x (N/m)"),
        "ky": ("number", 0.0, "stiffness along y (N/m)"),
        "ktheta": ("number", 0.0, "torsional stiffness to the ground or the other body (N m/rad)"),
        "cx": ("number", 0.0, "damping along x (N s/m)"),
        "cy": ("number", 0.0, "damping along y (N s/m)"),
        "ctheta": ("number", 0.0, "torsional damping (N m s/rad)"),
    },
    "mesh": {
        "between": ("names", _REQ, "the two bodies in mesh (internal: the inner gear, then the ring)"),
        "stiffness": ("number", None, "mean mesh stiffness (N/m); none: computed from the gears"),
        "base_radii": ("pair", None, "base radii (m) of the two gears; none: from the gears"),
        "gears": ("gears", None, "the two gears as tables of [pinion]-style keys (teeth, module, "
                                 "face_width, bore_radius, ...), for the energy method"),
        "load": ("number", None, "transmitted force for the computed stiffness (N); none: no load"),
        "pressure_angle_deg": ("number", 20.0, "pressure angle of the line of action (deg)"),
        "position_angle_deg": ("number", 0.0, "direction from the first body's centre to the second's "
                                              "(internal: from the ring's to the inner gear's) (deg)"),
        "side": ("int", 1, "+1: the drive flank when the first body drives counter-clockwise, -1 clockwise"),
        "internal": ("bool", False, "an internal (ring) mesh"),
        "damping": ("number", 0.0, "mesh damping along the line of action (N s/m)"),
        "teeth": ("pair", None, "tooth counts of the two gears, for the mesh frequency of Drivetrain.model "
                                "(none: from the gears)"),
        "varying": ("bool", False, "with gears: the energy method's stiffness over the mesh cycle (the "
                                   "nonlinear model's waveform) instead of its mean"),
        "backlash": ("number", None, "half backlash (m); none: permanent contact"),
        "te_amplitude": ("number", 0.0, "transmission-error amplitude (m)"),
        "damping_ratio": ("number", None, "mesh damping ratio zeta (instead of damping)"),
        "phase": ("number", 0.0, "phase of the mesh cycle (rad)"),
    },
    "load": {
        "body": ("str", _REQ, "the body the torque acts on (along the running direction)"),
        "torque": ("number", None, "constant torque (N m; negative brakes)"),
        "power": ("number", None, "motor power (W), with law"),
        "law": ("str", "constant_power", "constant_power, constant_torque or traction"),
        "rated_speed_rpm": ("number", None, "rated speed of the body (rpm): the base speed by default"),
        "base_speed_rpm": ("number", None, "base speed of the constant_torque and traction laws (rpm)"),
        "adhesion": ("table", None, "a wheel's adhesion: keys of gearcore.Adhesion (creep, critical_creep, f_m, k_f: dimensionless; "
                                    "axle_load N, wheel_radius m)"),
        "harmonic_torque": ("number", 0.0, "torque amplitude at the first mesh's frequency (N m)"),
    },
}
_ARRAYS = ("body", "shaft", "bearing", "mesh", "load")


def _value(where, kind, v):
    if kind == "str":
        if not isinstance(v, str):
            raise ValueError(f"{where}: must be a string, got {v!r}")
        return v
    if kind == "bool":
        if not isinstance(v, bool):
            raise ValueError(f"{where}: must be true or false, got {v!r}")
        return v
    if kind == "int":
        if isinstance(v, bool) or not isinstance(v, int):
            raise ValueError(f"{where}: must be an integer, got {v!r}")
        return v
    if kind == "number":
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{where}: must be a finite number, got {v!r}")
        return float(v)
    if kind == "names":
        if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, str) for x in v)):
            raise ValueError(f"{where}: must be two body names, got {v!r}")
        return tuple(v)
    if kind == "pair":
        if not (isinstance(v, list) and len(v) == 2):
            raise ValueError(f"{where}: must be two numbers, got {v!r}")
        return tuple(_value(where, "number", x) for x in v)
    if kind == "table":
        if not isinstance(v, dict):
            raise ValueError(f"{where}: must be a table, got {v!r}")
        return dict(v)
    if kind == "gears":
        if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, dict) for x in v)):
            raise ValueError(f"{where}: must be two tables of gear keys, got {v!r}")
        return tuple(v)
    raise AssertionError(kind)  # pragma: no cover


def _table(name, number, raw):
    where = f"[[{name}]] {number}" if number else f"[{name}]"
    if not isinstance(raw, dict):
        raise ValueError(f"{where}: must be a table of keys")
    spec = DRIVETRAIN_SCHEMA[name]
    unknown = sorted(set(raw) - set(spec))
    if unknown:
        raise ValueError(f"{where} {unknown[0]}: unknown key; allowed: {', '.join(spec)}")
    out = {}
    for key, (kind, default, doc) in spec.items():
        if key in raw:
            out[key] = _value(f"{where} {key}", kind, raw[key])
        elif default is _REQ:
            raise ValueError(f"{where} {key}: missing (required: {doc})")
        else:
            out[key] = default
    return where, out


def _gear(where, spec):
    try:
        return Gear(**spec)
    except TypeError as e:
        raise ValueError(f"{where}: {e}") from None


def drivetrain_from_dict(data):
    """A :class:`gearcore.Drivetrain` from the parsed TOML of a drivetrain file.

    Raises
    ------
    ValueError
        Naming the table, its number (1-based) and the key for any bad or missing entry.
    """
    if not isinstance(data, dict):
        raise ValueError("a drivetrain file must be a TOML document of tables")
    unknown = sorted(set(data) - set(DRIVETRAIN_SCHEMA))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown table; allowed: [drivetrain], "
                         + ", ".join(f"[[{a}]]" for a in _ARRAYS))
    _, head = _table("drivetrain", 0, data.get("drivetrain", {}))
    t = Drivetrain(head["name"])
    for name in _ARRAYS:
        rows = data.get(name, [])
        if not isinstance(rows, list):
            raise ValueError(f"{name}: must be an array of tables, written [[{name}]]")
        if name == "body" and not rows:
            raise ValueError("[[body]]: a drivetrain needs at least one body")
        for i, raw in enumerate(rows, 1):
            where, r = _table(name, i, raw)
            try:
                _add(t, name, where, r)
            except ValueError as e:
                raise ValueError(f"{where}: {e}") from None
    return t


def _add(t, name, where, r):
    if name == "body":
        t.add_body(r["name"], mass=r["mass"], inertia=r["inertia"], dofs=r["dofs"])
    elif name == "shaft":
        t.add_shaft(*r["between"], stiffness=r["stiffness"], damping=r["damping"])
    elif name == "bearing":
        t.add_bearing(r["body"], kx=r["kx"], ky=r["ky"], ktheta=r["ktheta"], cx=r["cx"], cy=r["cy"],
                      ctheta=r["ctheta"], on=r["on"], at=r["at"])
    elif name == "load":
        adhesion = None
        if r["adhesion"] is not None:
            try:
                adhesion = Adhesion(**r["adhesion"])
            except TypeError as e:
                raise ValueError(f"adhesion: {e}") from None
        t.add_load(r["body"], torque=r["torque"], power=r["power"], rated_speed_rpm=r["rated_speed_rpm"],
                   law=r["law"], base_speed_rpm=r["base_speed_rpm"], adhesion=adhesion,
                   harmonic_torque=r["harmonic_torque"])
    else:
        k, radii = r["stiffness"], r["base_radii"]
        if r["gears"] is not None:
            if r["internal"]:
                raise ValueError("gears: the energy method here is for external spur pairs; give "
                                 "stiffness and base_radii for an internal mesh")
            pair = GearPair(_gear("gears 1", r["gears"][0]), _gear("gears 2", r["gears"][1]),
                            nominal_load=r["load"] or 0.0)
            if k is None:
                computed = mesh_stiffness(pair, load=r["load"] or 0.0)
                k = computed.to_stiffness() if r["varying"] else computed.mean
            if radii is None:
                radii = (pair.pinion.base_radius, pair.gear.base_radius)
            teeth = (pair.pinion.teeth, pair.gear.teeth)
        else:
            teeth = None
        if r["teeth"] is not None:
            if not all(float(z).is_integer() and z >= 1 for z in r["teeth"]):
                raise ValueError(f"teeth: must be two positive integers, got {list(r['teeth'])}")
            teeth = tuple(int(z) for z in r["teeth"])
        if k is None or radii is None:
            raise ValueError("give stiffness and base_radii, or the two gears")
        t.add_mesh(*r["between"], stiffness=k, base_radii=radii, pressure_angle_deg=r["pressure_angle_deg"],
                   position_angle_deg=r["position_angle_deg"], side=r["side"], internal=r["internal"],
                   damping=r["damping"], teeth=teeth, backlash=r["backlash"], te_amplitude=r["te_amplitude"],
                   damping_ratio=r["damping_ratio"], phase=r["phase"])


# The unit of each number of DRIVETRAIN_SCHEMA, for `gearcore keys` ("-": dimensionless).
_UNITS = {("body", "mass"): "kg", ("body", "inertia"): "kg m^2", ("shaft", "stiffness"): "N m/rad",
          ("shaft", "damping"): "N m s/rad", ("bearing", "at"): "m, deg", ("bearing", "kx"): "N/m",
          ("bearing", "ky"): "N/m", ("bearing", "ktheta"): "N m/rad", ("bearing", "cx"): "N s/m",
          ("bearing", "cy"): "N s/m", ("bearing", "ctheta"): "N m s/rad", ("mesh", "stiffness"): "N/m",
          ("mesh", "base_radii"): "m", ("mesh", "load"): "N", ("mesh", "pressure_angle_deg"): "deg",
          ("mesh", "position_angle_deg"): "deg", ("mesh", "side"): "-", ("mesh", "damping"): "N s/m",
          ("mesh", "teeth"): "-", ("mesh", "backlash"): "m", ("mesh", "te_amplitude"): "m",
          ("mesh", "damping_ratio"): "-", ("mesh", "phase"): "rad", ("load", "torque"): "N m",
          ("load", "power"): "W", ("load", "rated_speed_rpm"): "rpm", ("load", "base_speed_rpm"): "rpm",
          ("load", "harmonic_torque"): "N m"}


def drivetrain_schema_markdown():
    """The table of every key of a drivetrain file: table, key, type, default, unit, meaning.

    Returns
    -------
    str
        A Markdown table, one row per key of :data:`DRIVETRAIN_SCHEMA`.

    Examples
    --------
    >>> text = drivetrain_schema_markdown()
    >>> "| [[shaft]] | stiffness | number | required | N m/rad |" in text
    True
    """
    rows = ["| table | key | type | default | unit | meaning |", "|---|---|---|---|---|---|"]
    for name, spec in DRIVETRAIN_SCHEMA.items():
        table = f"[{name}]" if name == "drivetrain" else f"[[{name}]]"
        for key, (kind, default, doc) in spec.items():
            d = "required" if default is _REQ else "(none)" if default is None else repr(default).lower() \
                if isinstance(default, bool) else f'"{default}"' if isinstance(default, str) else str(list(default)) \
                if isinstance(default, tuple) else f"{default:g}"
            rows.append(f"| {table} | {key} | {kind} | {d} | {_UNITS.get((name, key), '')} | {doc} |")
    return "\n".join(rows) + "\n"


def is_drivetrain_file(data):
    """Whether parsed TOML describes a drivetrain (it has ``[[body]]`` tables) rather than a
    one-pair drive file."""
    return isinstance(data, dict) and "body" in data


def load_drivetrain(path):
    """Read a drivetrain file (TOML with ``[[body]]``, ``[[shaft]]``, ``[[bearing]]``, ``[[mesh]]``).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    gearcore.Drivetrain

    Raises
    ------
    FileNotFoundError
        No such file.
    ValueError
        Not TOML, or a bad entry (the message names the table, its number and the key).

    Examples
    --------
    >>> import gearcore
    >>> t = gearcore.load_drivetrain(gearcore.presets.drivetrain_file("planetary"))
    >>> round(float(t.modes().frequencies[5]), 1)
    1475.7
    """
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path must be a file path, got {type(path).__name__}")
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except FileNotFoundError:
        raise FileNotFoundError(f"{os.fspath(path)}: no such drivetrain file") from None
    except IsADirectoryError:
        raise ValueError(f"{os.fspath(path)}: is a folder, not a drivetrain file") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{os.fspath(path)}: not valid TOML: {e}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"{os.fspath(path)}: cannot be read: {e}") from None
    return drivetrain_from_dict(data)
