# Gear drives described in TOML files: the schema (every key documented, SI units), validation on
# load with messages that name the key, and the conversion to Gear, GearPair and GearSystem.
"""Drive configuration files.

A drive file is TOML with the sections below; every key is SI unless its name says otherwise.
Unknown sections and keys are errors. ``gearcore.load_drive(path)`` returns a :class:`Drive`;
``Drive.system`` is the :class:`gearcore.GearSystem` the analyses take. ``gearcore keys``
(or :func:`schema_markdown`) prints the table of keys.
"""

import math
import os
import sys

from ..geometry.gear import Gear, GearPair
from ..mesh.energy_method import mesh_stiffness
from .._internal.memory import check_memory
from .drive_checks import check_bearings, check_integer, check_load, check_ranges, contact_options, drive_key
from .drive_schema import _GEAR, _OPTIONAL_SECTIONS, LOAD_LAW_NOTE, REQ, SCHEMA, schema_markdown, to_toml  # noqa: F401
from ..mesh.waveform import Stiffness
from ..model.system import MOTOR_LAWS, Adhesion, GearSystem

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["Drive", "PlausibilityWarning", "SCHEMA", "check_plausibility", "drive_from_dict", "load_drive",
           "schema_markdown", "to_toml"]


# PlausibilityWarning is defined below every stage (the mesh stage warns with it too).
from .._internal.validate import PlausibilityWarning  # noqa: E402


def _check_type(section, key, kind, value):
    where = f"[{section}] {key}"
    if kind is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{where}: must be true or false, got {value!r}")
        return value
    if kind is str:
        if not isinstance(value, str):
            raise ValueError(f"{where}: must be a string, got {value!r}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{where}: must be a number, got {value!r}")
    if kind is int:
        return check_integer(section, key, value)
    try:
        v = float(value)
    except OverflowError:
        v = math.inf
    if not math.isfinite(v):
        shown = repr(value) if isinstance(value, float) else f"a {len(str(abs(value)))}-digit number"
        raise ValueError(f"{where}: must be finite, got {shown}")
    return v


def _section(data, name):
    if name not in data:
        if name in _OPTIONAL_SECTIONS:
            return None
        raise ValueError(f"missing section [{name}]")
    raw = data[name]
    if not isinstance(raw, dict):
        raise ValueError(f"[{name}] must be a table of keys")
    spec = SCHEMA[name]
    unknown = sorted(set(raw) - set(spec))
    if unknown:
        raise ValueError(f"[{name}] {unknown[0]}: unknown key; allowed: {', '.join(spec)}")
    out = {}
    for key, (kind, default, _doc) in spec.items():
        if key in raw:
            out[key] = _check_type(name, key, kind, raw[key])
        elif default is REQ:
            raise ValueError(f"[{name}] {key}: missing (required: {spec[key][2]})")
        else:
            out[key] = default
    return out


def _wrap(section, fn):
    """Run fn; a ValueError from the library gets the section named in front of it."""
    try:
        return fn()
    except ValueError as e:
        raise ValueError(f"[{section}] {e}") from None


class Drive:
    """A gear drive read from a configuration: gears, pair, the :class:`GearSystem` and the data.

    Attributes: ``name``, ``pinion`` and ``gear`` (:class:`gearcore.Gear`), ``pair``
    (:class:`gearcore.GearPair`), ``mesh`` (the computed :class:`gearcore.MeshStiffness`, or None
    with the paper's fit), ``system`` (:class:`gearcore.GearSystem`), ``data`` (the validated
    configuration as a dict, defaults filled in).

    Examples
    --------
    >>> import gearcore
    >>> drive = gearcore.presets.paper_drive()
    >>> drive.pinion.teeth, drive.gear.teeth
    (23, 120)
    """

    def __init__(self, name, pinion, gear, pair, mesh, system, data):
        self.name, self.pinion, self.gear, self.pair = name, pinion, gear, pair
        self.mesh, self.system, self.data = mesh, system, data

    def model(self, rpm, **overrides):
        """The nondimensional model at pinion speed ``rpm`` (see :meth:`GearSystem.model`).

        Returns
        -------
        gearcore.Model
            ``self.system.model(rpm, **overrides)``.

        Examples
        --------
        >>> import gearcore
        >>> gearcore.presets.paper_drive().model(1500.0).dof
        3
        """
        return self.system.model(rpm, **overrides)

    @property
    def has_contact_sections(self):
        """True when the drive file gives [mesh_relief], [mesh_errors] or [mesh_fault] entries."""
        return bool(contact_options(self.data, self.pair))

    def loaded_contact(self, points=16, load=None):
        """The loaded tooth contact of the drive's pair with its reliefs, errors and faults
        (:func:`gearcore.mesh.loaded_contact` over the excitation period, ``points`` per mesh cycle,
        ``load`` N along the line of action, default the pair's nominal load).

        Returns
        -------
        gearcore.mesh.LoadedContact

        Examples
        --------
        >>> import gearcore
        >>> gearcore.presets.paper_drive().loaded_contact(points=16).cycles
        1
        """
        from ..mesh.loaded_contact import loaded_contact

        mesh = self.data["mesh"]
        return loaded_contact(self.pair, load, points, extended_contact=mesh["extended_contact"],
                              lambda_pinion=mesh["lambda_pinion"], lambda_gear=mesh["lambda_gear"],
                              **contact_options(self.data, self.pair))

    def dynamics(self, points=16, harmonics=None, load=None):
        """What the analyses take for this drive: the :class:`gearcore.GearSystem` when the file
        has no contact sections, else the one-pair :class:`gearcore.Drivetrain` whose mesh takes its
        stiffness and transmission error from :meth:`loaded_contact` (over one pinion revolution
        where teeth differ; see :meth:`gearcore.Drivetrain.from_system`); every analysis takes
        either (with ``rpm``). The contact is solved at ``load`` (N, default the pair's nominal
        load): the dynamics linearise the contact about it, so give the mean mesh force at the
        speeds of interest (``system.mean_mesh_force(rpm)``) where the motor's law moves it.

        Returns
        -------
        gearcore.GearSystem or gearcore.Drivetrain

        Examples
        --------
        >>> import gearcore
        >>> type(gearcore.presets.paper_drive().dynamics()).__name__
        'GearSystem'
        """
        if not self.has_contact_sections:
            return self.system
        from ..model.drivetrain import Drivetrain

        train = Drivetrain.from_system(self.system, self.loaded_contact(points, load), harmonics)
        train.name = f"{self.name} (loaded contact)"  # what the CLI's summaries and outputs name
        return train

    def to_toml(self):
        return to_toml(self.data)

    def __repr__(self):
        return f"Drive({self.name!r}, {self.pinion.teeth}/{self.gear.teeth} teeth, stiffness={self.data['mesh']['stiffness']})"


def check_plausibility(sec):
    """Check validated sections for likely unit slips, before any computation.

    Parameters
    ----------
    sec : dict
        The validated sections (as :func:`drive_from_dict` holds them), SI units.

    Raises
    ------
    ValueError
        Values no real spur-gear drive has, with the likely slip named (a module of 4 m is 4 mm
        given without the conversion; a half backlash larger than the module).

    Warns
    -----
    PlausibilityWarning
        Values possible but unusual (face width far from 2-60 modules, soft or very stiff
        bearings, a large backlash).
    """
    import warnings

    def warn(text):
        warnings.warn(text + " (silence: [drive] plausibility = false)", PlausibilityWarning, stacklevel=4)

    mm = "lengths are in metres: did you give millimetres?"
    for name in ("pinion", "gear"):
        g = sec[name]
        m, b, rb = g["module"], g["face_width"], g["bore_radius"]
        if m > 0.1:
            raise ValueError(f"[{name}] module: {m:g} m is beyond any spur gear (0.5-50 mm usual); {mm} "
                             f"({m:g} mm is {m / 1000:g})")
        if 0 < m < 2e-4:
            warn(f"[{name}] module: {m:g} m is below 0.2 mm")
        if b > 2.0:
            raise ValueError(f"[{name}] face_width: {b:g} m; {mm} ({b:g} mm is {b / 1000:g})")
        if rb > 5.0:
            raise ValueError(f"[{name}] bore_radius: {rb:g} m; {mm} ({rb:g} mm is {rb / 1000:g})")
        if m > 0 and not 1.0 <= b / m <= 100.0:
            warn(f"[{name}] face_width: {b:g} m is {b / m:.3g} modules (2-60 usual); module and face width "
                 "in the same unit?")
        if g["extra_mass"] > 1e5:
            warn(f"[{name}] extra_mass: {g['extra_mass']:g} kg; masses are in kg: did you give grams?")
    m = max(sec["pinion"]["module"], sec["gear"]["module"])
    bl = sec["mesh"]["backlash"]
    if bl >= m:
        raise ValueError(f"[mesh] backlash: a half backlash of {bl:g} m is at least the module {m:g} m; it is "
                         f"a length in metres (usual: 0.01-0.1 modules, here {0.01 * m:.3g}-{0.1 * m:.3g} m)")
    if bl > 0.2 * m:
        warn(f"[mesh] backlash: {bl:g} m is {bl / m:.2g} modules (0.01-0.1 usual)")
    for key in ("k1", "k2"):
        k = sec["supports"][key]
        if k > 1e14:
            raise ValueError(f"[supports] {key}: {k:g} N/m is stiffer than any bearing (1e7-1e11 usual); "
                             "N/m expected (N/um would be 1e6 times smaller)")
        if 0 < k < 1e5:
            warn(f"[supports] {key}: {k:g} N/m is very soft for a bearing (1e7-1e11 usual); N/m expected")


def drive_from_dict(data):
    """Validate a configuration (the parsed TOML as nested dicts) and build the :class:`Drive`.

    Returns
    -------
    gearcore.config.Drive
        The validated gears, pair, mesh stiffness and :class:`gearcore.GearSystem`.

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.config import tomllib
    >>> data = tomllib.loads(gearcore.presets.paper_file().read_text())
    >>> drive_from_dict(data).gear.teeth
    120
    """
    if not isinstance(data, dict):
        raise ValueError("a drive configuration must be a table of sections")
    unknown = sorted(set(data) - set(SCHEMA))
    if unknown:
        raise ValueError(f"[{unknown[0]}]: unknown section; allowed: {', '.join(SCHEMA)}")
    sec = {name: _section(data, name) for name in SCHEMA}
    drive = sec["drive"] or {k: v[1] for k, v in SCHEMA["drive"].items()}
    sec["drive"] = drive

    if drive["plausibility"]:
        check_plausibility(sec)
    check_ranges(sec, {k: SCHEMA["mesh"][k][1] for k in data["mesh"]}, _warn if drive["plausibility"] else None)

    def make_gear(name):
        g = dict(sec[name])
        extra_m, extra_i = g.pop("extra_mass"), g.pop("extra_inertia")
        if extra_m < 0 or extra_i < 0:
            raise ValueError(f"[{name}] extra_mass and extra_inertia must be non-negative")
        for key in ("mass_factor", "inertia_factor"):
            if not 0.0 < g[key] <= 1.0:
                raise ValueError(f"[{name}] {key}: must be in (0, 1], got {g[key]!r}")
        fm, fi = g.pop("mass_factor"), g.pop("inertia_factor")
        teeth, module = g.pop("teeth"), g.pop("module")
        gear = _wrap(name, lambda: Gear(teeth, module, **g))
        # The body enters the dynamics through its mass and inertia only: a webbed blank scales
        # the solid disc's values (its tooth stiffness is the rim's, unchanged).
        return gear, (fm - 1.0) * gear.mass + extra_m, (fi - 1.0) * gear.polar_inertia + extra_i

    pinion, m1x, i1x = make_gear("pinion")
    gear, m2x, i2x = make_gear("gear")

    motor = sec["motor"]
    if motor is None or (motor["power"] is None) == (motor["torque"] is None):
        raise ValueError("[motor] give exactly one of power (W) and torque (N m)")
    for key, unit in (("power", "W"), ("torque", "N m")):
        if motor[key] is not None and not motor[key] > 0:
            raise ValueError(f"[motor] {key}: must be positive ({unit}), got {motor[key]!r}")
    if motor["rated_speed_rpm"] <= 0:
        raise ValueError("[motor] rated_speed_rpm: must be positive")
    if motor["law"] not in MOTOR_LAWS:
        raise ValueError(f"[motor] law: must be one of {', '.join(MOTOR_LAWS)}, got {motor['law']!r}")
    if motor["torque"] is not None and motor["law"] != "constant_power" and motor["law"] != "constant_torque":
        raise ValueError(f"[motor] law: {motor['law']!r} needs a power; a torque is constant at every speed")
    base_rpm = motor["base_speed_rpm"] if motor["base_speed_rpm"] is not None else motor["rated_speed_rpm"]
    if not base_rpm > 0:
        raise ValueError("[motor] base_speed_rpm: must be positive")
    rated_w = 2.0 * math.pi * motor["rated_speed_rpm"] / 60.0
    if rated_w * pinion.base_radius > 500.0:
        raise ValueError(f"[motor] rated_speed_rpm: {motor['rated_speed_rpm']:g} rpm is a pitch-line speed of "
                         f"about {rated_w * pinion.base_radius:.3g} m/s, beyond any gear (below 40 m/s usual)")
    base_w = 2.0 * math.pi * base_rpm / 60.0
    # The torque at the rated speed under the law: the load the mesh stiffness is computed at.
    if motor["torque"] is not None:
        rated_torque = motor["torque"]
    elif motor["law"] == "constant_power":
        rated_torque = motor["power"] / rated_w
    elif motor["law"] == "constant_torque":
        rated_torque = motor["power"] / base_w
    else:
        rated_torque = motor["power"] / max(rated_w, base_w)

    mesh = sec["mesh"]
    load = mesh["load"] if mesh["load"] is not None else rated_torque / pinion.base_radius
    check_load("[mesh] load" if mesh["load"] is not None else f"[motor] {'power' if motor['power'] else 'torque'}"
               " (the rated mesh force)", load, min(pinion.face_width, gear.face_width),
               _warn if drive["plausibility"] else None)
    pair = _wrap("mesh", lambda: GearPair(pinion, gear, nominal_load=load))
    # The loaded-contact sections are checked here, before any computation (they are used by
    # `gearcore ste` and `gearcore harris`).
    contact_options(sec, pair)
    computed = None
    if mesh["stiffness"] == "computed":
        # Some 20 doubles per mesh position in the computation and its result.
        check_memory(f"[mesh] points = {mesh['points']}", 20.0 * 8 * mesh["points"])
        if mesh["harmonics"] < 0:
            raise ValueError("[mesh] harmonics: must be >= 0")
        computed = _wrap("mesh", lambda: mesh_stiffness(
            pair, load=load, points=mesh["points"], extended_contact=mesh["extended_contact"],
            lambda_pinion=mesh["lambda_pinion"], lambda_gear=mesh["lambda_gear"]))
        waveform = mesh["waveform"]
        if waveform not in ("chebyshev", "table", "fourier"):
            raise ValueError(f"[mesh] waveform: must be 'chebyshev', 'table' or 'fourier', got {waveform!r}")
        if mesh["harmonics"] and waveform == "table":
            raise ValueError("[mesh] harmonics: a Fourier series needs waveform = 'fourier' (or no waveform key)")
        if waveform == "fourier" and not mesh["harmonics"]:
            raise ValueError("[mesh] harmonics: waveform = 'fourier' needs harmonics > 0")
        if mesh["harmonics"]:
            k = computed.to_fourier(mesh["harmonics"])
        elif waveform == "table":
            k = computed.to_stiffness()
        else:
            try:
                k = computed.to_chebyshev()
            except ValueError as e:
                raise ValueError("[mesh] waveform: the computed stiffness has no Chebyshev fit "
                                 f"({str(e).removeprefix('max_degree: ')})") from None
    elif mesh["stiffness"] == "paper_fit":
        k = Stiffness.paper_fit(normalized=False)
    else:
        raise ValueError(f"[mesh] stiffness: must be 'computed' or 'paper_fit', got {mesh['stiffness']!r}")

    sup = sec["supports"]
    adhesion = None
    if sec["adhesion"] is not None:
        adhesion = _wrap("adhesion", lambda: Adhesion(**sec["adhesion"]))
    load_torque = sec["load"]["torque"] if sec["load"] is not None else None
    if load_torque is not None and adhesion is not None:
        raise ValueError("[load] torque: give a load torque or an [adhesion] section, not both")
    system = _system(lambda: GearSystem(
        m1=pinion.mass + m1x, m2=gear.mass + m2x, I1=pinion.polar_inertia + i1x,
        I2=gear.polar_inertia + i2x, R1=pinion.base_radius, R2=gear.base_radius,
        Z1=pinion.teeth, Z2=gear.teeth, k1=sup["k1"], k2=sup["k2"], c1=sup["c1"], c2=sup["c2"],
        backlash=mesh["backlash"], te_amplitude=mesh["te_amplitude"], mesh_stiffness=k,
        mesh_damping_ratio=mesh["damping_ratio"], motor_torque=motor["torque"],
        motor_power=motor["power"], load_torque=load_torque, adhesion=adhesion,
        harmonic_force=mesh["harmonic_force"], dof=drive["dof"],
        motor_law=None if motor["torque"] is not None else motor["law"],
        base_speed_rpm=None if motor["torque"] is not None or motor["law"] == "constant_power" else base_rpm,
        pair=pair))
    check_bearings(system, _warn if drive["plausibility"] else None)
    clean = {name: dict(v) for name, v in sec.items() if v is not None}
    return Drive(drive["name"], pinion, gear, pair, computed, system, clean)


def _warn(text):
    import warnings

    warnings.warn(text + " (silence: [drive] plausibility = false)", PlausibilityWarning, stacklevel=4)


def _system(fn):
    """Run fn; a ValueError of GearSystem gets its fields said as the drive file's keys."""
    try:
        return fn()
    except ValueError as e:
        raise ValueError(drive_key(str(e))) from None


class DriveFileNotFoundError(FileNotFoundError, ValueError):
    """No drive file at the path: a FileNotFoundError (and a ValueError, as the other bad input)."""


def load_drive(path):
    """Read and validate a TOML drive file; returns a :class:`Drive`.

    Returns
    -------
    gearcore.config.Drive

    Raises
    ------
    FileNotFoundError
        No file at ``path`` (:class:`DriveFileNotFoundError`, also a ValueError).
    ValueError
        Not TOML, unreadable, or a value out of range (the message names ``[section] key``).

    Examples
    --------
    >>> import gearcore
    >>> gearcore.load_drive(gearcore.presets.paper_file()).pinion.teeth
    23
    """
    # An int would be taken by open() as a file descriptor.
    if isinstance(path, bool) or not isinstance(path, (str, bytes, os.PathLike)):
        raise ValueError(f"path must be a drive file's path (str or os.PathLike), got {path!r}")
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except UnicodeDecodeError as e:
        raise ValueError(f"{os.fsdecode(path)}: not UTF-8 text (byte {e.start}); save the drive file as UTF-8") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not valid TOML: {e}") from None
    except FileNotFoundError:
        raise DriveFileNotFoundError(f"{path}: cannot be read: no such drive file") from None
    except OSError as e:
        raise ValueError(f"{path}: cannot be read: {e.strerror}") from None
    return drive_from_dict(data)
