# A lumped-parameter planar drivetrain built element by element (issue 29's first step): rigid bodies
# with any subset of x, y and rotation, shafts, bearings to ground or to another body, and gear
# meshes (external or internal) whose deflection along the line of action comes from the bodies'
# translations and rotations. Assembled M, C, K and the linear modes at the mean mesh stiffness.
"""Drivetrains of any shape: :class:`Drivetrain` (bodies, shafts, bearings, meshes) and its modes.

All quantities are SI: masses kg, polar inertias kg m^2, lengths m, angles in degrees where a name
says so, stiffnesses N/m (translation, mesh) and N m/rad (torsion), damping N s/m and N m s/rad.

The mesh deflection. A mesh between bodies A and B has a line of action of unit direction

    n = cos(alpha) e_perp + side * sin(alpha) e,

where e = (cos psi, sin psi) points from A's centre to B's (external mesh) or from the ring's centre
to the inner gear's (internal mesh, A the inner gear, B the ring), psi being the mesh's position angle
and alpha its pressure angle, e_perp = z x e. Its compression is

    external:  delta = (d_A - d_B) . n + r_bA theta_A + r_bB theta_B
    internal:  delta = (d_A - d_B) . n + r_bA theta_A - r_bB theta_B

(d the centre's translation, theta the rotation, r_b the base radii): the moment arm of a line about
a centre is the same at every point of the line, and equals the base radius for a line tangent to
the base circle. ``side = +1`` is the drive flank when A drives counter-clockwise (theta > 0), -1
when it drives clockwise. For the planetary stage of Lin & Parker (1999) this gives their
deflections exactly (sun-planet side +1, ring-planet side -1).
"""

import dataclasses
import math

import numpy as np

from .._internal.validate import choice, real
from .gradients import BearingGradient, MeshGradient, ShaftGradient, mesh_gradient
from .train_reduction import TrainBuilder, mesh_extras

__all__ = ["Drivetrain", "Modes"]

_DOFS = ("x", "y", "theta")


@dataclasses.dataclass(frozen=True)
class _Body:
    name: str
    mass: float
    inertia: float
    dofs: tuple


@dataclasses.dataclass(frozen=True)
class _Mesh:
    a: str
    b: str
    stiffness: float
    damping: float
    base_radii: tuple
    pressure_angle_deg: float
    position_angle_deg: float
    side: int
    internal: bool
    waveform: object = None      # the Stiffness (N/m) of the nonlinear model; None: constant
    backlash: float = None       # half backlash (m); None: no dead zone
    te_amplitude: float = 0.0    # m
    phase: float = 0.0           # rad of the mesh's own cycle
    teeth: tuple = None          # (Z_a, Z_b)
    cycles: int = 1              # mesh cycles in one period of the waveform and te_fourier
    te_fourier: tuple = None     # (cos, sin) of the TE (m), harmonics 1..H of that period


@dataclasses.dataclass(frozen=True, repr=False)
class Modes:
    """Natural frequencies and mode shapes of a :class:`Drivetrain` (undamped, meshes at their
    stiffness given to :meth:`Drivetrain.add_mesh`).

    Examples
    --------
    >>> import gearcore
    >>> modes = gearcore.presets.drivetrain("planetary").modes()
    >>> modes.frequencies.size, sorted(modes.kinetic)[:2]
    (18, ['carrier', 'planet1'])

    Attributes
    ----------
    frequencies : ndarray (n,)
        Natural frequencies (Hz), ascending; rigid-body modes are 0.
    shapes : ndarray (n, n)
        Mass-normalised mode shapes as columns (``shapes.T @ M @ shapes`` is the identity), in the
        order of ``dofs``.
    dofs : list of str
        The coordinates, ``"body.x"``, ``"body.y"``, ``"body.theta"`` (m, m, rad).
    kinetic : dict
        Share of each body in each mode's kinetic energy: body name -> ndarray (n,), summing to 1.
    strain : dict
        Share of each element (``"mesh a-b"``, ``"shaft a-b"``, ``"bearing body"``) in each mode's
        strain energy: element name -> ndarray (n,), summing to 1 for the elastic modes.
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    dofs: list
    kinetic: dict
    strain: dict

    def __repr__(self):
        f = self.frequencies
        head = ", ".join(f"{v:.1f}" for v in f[:6])
        return f"Modes({f.size} modes: {head}{', ...' if f.size > 6 else ''} Hz)"

    def dominant(self, k):
        """(body, element) carrying the largest kinetic and strain energy in mode ``k``.

        Returns
        -------
        (str, str)
            The body's name and the element's (``"mesh sun-planet1"``, ``"bearing ring theta"``, ...).

        Examples
        --------
        >>> import gearcore
        >>> gearcore.presets.drivetrain("planetary").modes().dominant(17)[1].startswith("mesh")
        True
        """
        body = max(self.kinetic, key=lambda b: self.kinetic[b][k])
        elem = max(self.strain, key=lambda e: self.strain[e][k]) if self.strain else None
        return body, elem


class Drivetrain(TrainBuilder):
    """A planar lumped-parameter gear train, built element by element.

    Examples
    --------
    A single spur pair on elastic bearings, both gears free to turn (one rigid-body mode):

    >>> import gearcore
    >>> t = gearcore.Drivetrain("pair")
    >>> t.add_body("pinion", mass=10.0, inertia=0.02, dofs="y theta")
    >>> t.add_body("gear", mass=40.0, inertia=0.5, dofs="y theta")
    >>> t.add_bearing("pinion", ky=1e9)
    >>> t.add_bearing("gear", ky=1e9)
    >>> t.add_mesh("pinion", "gear", stiffness=5e8, base_radii=(0.05, 0.15), pressure_angle_deg=0.0)
    >>> modes = t.modes()
    >>> modes.frequencies.size, round(float(modes.frequencies[0]), 6)
    (4, 0.0)
    """

    def __init__(self, name="drivetrain"):
        if not isinstance(name, str):
            raise ValueError(f"name must be a str, got {type(name).__name__}")
        self.name = name
        self._bodies = {}
        self._springs = []   # (element name, gradient builder, stiffness, damping)
        self._meshes = []
        self._loads = []
        self._shafts = []    # (a, b): equal running speeds where no rigid-body mode gives them
        self._frames = {}    # body -> the body its bearing sits on (a planet's carrier)

    # -- building ---------------------------------------------------------------------------

    def add_body(self, name, *, mass=0.0, inertia=0.0, dofs="theta"):
        """Add a rigid body named ``name`` with ``mass`` (kg) and polar ``inertia`` (kg m^2), moving in
        ``dofs``: any of "x", "y", "theta" separated by spaces (default rotation only). A body
        moving in x or y needs a mass, one turning needs an inertia.

        Returns
        -------
        None

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain()
        >>> t.add_body("carrier", mass=5.43, inertia=0.019, dofs="x y theta")
        >>> t.dofs
        ['carrier.x', 'carrier.y', 'carrier.theta']
        """
        if not isinstance(name, str) or not name or "." in name:
            raise ValueError(f"name must be a non-empty str without '.', got {name!r}")
        if name in self._bodies:
            raise ValueError(f"name: a body {name!r} exists already")
        parts = tuple(dofs.split()) if isinstance(dofs, str) else tuple(dofs)
        for d in parts:
            choice("dofs", d, _DOFS)
        if not parts or len(set(parts)) != len(parts):
            raise ValueError(f"dofs must name each of x, y, theta at most once, got {dofs!r}")
        mass = real("mass", mass, minimum=0.0)
        inertia = real("inertia", inertia, minimum=0.0)
        if ("x" in parts or "y" in parts) and not mass > 0:
            raise ValueError(f"mass of {name!r} must be positive: it moves in x or y")
        if "theta" in parts and not inertia > 0:
            raise ValueError(f"inertia of {name!r} must be positive: it turns")
        self._bodies[name] = _Body(name, mass, inertia, tuple(d for d in _DOFS if d in parts))

    def _body(self, name, what):
        if name not in self._bodies:
            raise ValueError(f"{what}: no body named {name!r} (add_body first)")
        return self._bodies[name]

    def add_shaft(self, a, b, *, stiffness, damping=0.0):
        """A torsional shaft or coupling between the rotations of bodies ``a`` and ``b``
        (``stiffness`` N m/rad, ``damping`` N m s/rad).

        Returns
        -------
        None

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain()
        >>> t.add_body("motor", inertia=2.0)
        >>> t.add_body("load", inertia=6.0)
        >>> t.add_shaft("motor", "load", stiffness=3e5)
        >>> round(float(t.modes().frequencies[1]), 2)     # sqrt(k (1/I1 + 1/I2)) / 2 pi
        71.18
        """
        for n, w in ((a, "a"), (b, "b")):
            if "theta" not in self._body(n, w).dofs:
                raise ValueError(f"{w}: body {n!r} does not turn (dofs lack theta)")
        k = real("stiffness", stiffness, positive=True)
        c = real("damping", damping, minimum=0.0)
        self._shafts.append((a, b))
        self._springs.append((f"shaft {a}-{b}", ShaftGradient(a, b), k, c))

    def add_bearing(self, body, *, kx=0.0, ky=0.0, ktheta=0.0, cx=0.0, cy=0.0, ctheta=0.0, on=None,
                    at=(0.0, 0.0)):
        """Support ``body`` on the ground (``on=None``) or on another body: springs along x and y
        (``kx``, ``ky`` N/m, ``cx``, ``cy`` N s/m) and in rotation (``ktheta`` N m/rad). With ``on``,
        the bearing sits on that body at ``at = (radius m, angle deg)`` from its centre (a planet pin
        on a carrier), so the carrier's rotation moves the pin by radius x rotation.

        Returns
        -------
        None

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain()
        >>> t.add_body("gear", mass=40.0, inertia=0.5, dofs="x y theta")
        >>> t.add_bearing("gear", kx=1e9, ky=1e9)
        >>> t.matrices()[2].diagonal().tolist()
        [1000000000.0, 1000000000.0, 0.0]
        """
        self._body(body, "body")
        if on is not None:
            self._body(on, "on")
            if on == body:
                raise ValueError("on must be another body")
            self._frames[body] = on
        r, ang = (real("at", v) for v in at) if isinstance(at, (tuple, list)) and len(at) == 2 else (None, None)
        if r is None:
            raise ValueError(f"at must be (radius, angle_deg), got {at!r}")
        phi = math.radians(ang)
        name = f"bearing {body}" + (f" on {on}" if on else "")
        for axis, k, c in (("x", kx, cx), ("y", ky, cy), ("theta", ktheta, ctheta)):
            k = real(f"k{axis}", k, minimum=0.0)
            c = real(f"c{axis}", c, minimum=0.0)
            if k == 0.0 and c == 0.0:
                continue

            self._springs.append((f"{name} {axis}", BearingGradient(body, axis, on, r, phi), k, c))

    def add_mesh(self, a, b, *, stiffness=None, base_radii=None, pressure_angle_deg=20.0, position_angle_deg=0.0,
                 side=1, internal=False, damping=0.0, pair=None, load=None, backlash=None, te_amplitude=0.0,
                 damping_ratio=None, phase=0.0, teeth=None, cycles=1, te_fourier=None):
        """A gear mesh between bodies ``a`` and ``b`` (``internal``: ``a`` the inner gear, ``b`` the
        ring) with its ``stiffness`` (N/m: a number, or a :class:`gearcore.Stiffness` waveform whose
        mean the modes use) and ``damping`` (N s/m) along the line of action,
        ``base_radii = (r_ba, r_bb)`` (m), the pressure angle and the position angle (deg) of the
        module docstring, and ``side`` (+1: the drive flank when ``a`` drives counter-clockwise).
        For :meth:`model`: ``pair`` (a :class:`gearcore.GearPair`: the stiffness by the energy method
        at ``load`` N, base radii and teeth from it), half ``backlash`` (m; None: permanent contact),
        ``te_amplitude`` (m), ``damping_ratio`` (c = 2 zeta sqrt(k_mean m_e), instead of ``damping``),
        ``phase`` (rad of the waveform period below: the mesh cycle where ``cycles`` is 1) and
        ``teeth = (Z_a, Z_b)``. ``cycles`` (mesh cycles in one
        period of the stiffness waveform: Z_a for a waveform over a pinion revolution, whose teeth
        differ) and ``te_fourier = (cos, sin)``: the transmission error as a Fourier series over that
        period, e(t) = sum_h cos[h-1] cos(h w t) + sin[h-1] sin(h w t) (m, w the mesh frequency
        over ``cycles``), added to the ``te_amplitude`` sinusoid (at the mesh frequency).

        Returns
        -------
        None

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain()
        >>> t.add_body("pinion", inertia=0.02)
        >>> t.add_body("gear", inertia=0.5)
        >>> t.add_mesh("pinion", "gear", stiffness=5e8, base_radii=(0.05, 0.15))
        >>> K = t.matrices()[2]
        >>> float(K[0, 1]) == 5e8 * 0.05 * 0.15
        True
        """
        for n, w in ((a, "a"), (b, "b")):
            self._body(n, w)
        if a == b:
            raise ValueError("b must be another body than a")
        stiffness, base_radii, extras = mesh_extras(self, a, b, stiffness, base_radii, pair, load, backlash,
                                                    te_amplitude, phase, teeth, cycles, te_fourier)
        k = extras["waveform"].mean if extras["waveform"] is not None else real("stiffness", stiffness, positive=True)
        c = real("damping", damping, minimum=0.0)
        if not (isinstance(base_radii, (tuple, list)) and len(base_radii) == 2):
            raise ValueError(f"base_radii must be (r_b of a, r_b of b) in m, got {base_radii!r}")
        ra, rb = (real("base_radii", v, positive=True) for v in base_radii)
        alpha = real("pressure_angle_deg", pressure_angle_deg, minimum=0.0, maximum=60.0)
        psi = real("position_angle_deg", position_angle_deg)
        if side not in (1, -1):
            raise ValueError(f"side must be +1 or -1, got {side!r}")
        if damping_ratio is not None:
            zeta = real("damping_ratio", damping_ratio, minimum=0.0)
            c = 2.0 * zeta * math.sqrt(k * self._mesh_mass(a, b, ra, rb))
        m = _Mesh(a, b, k, c, (ra, rb), alpha, psi, int(side), bool(internal), **extras)
        self._meshes.append(m)
        name = f"mesh {a}-{b}"
        self._springs.append((name, MeshGradient(m), k, c))

    @classmethod
    def planetary(cls, planets, *, sun, ring, carrier, planet, k_sun_planet, k_ring_planet,
                  bearing, pressure_angle_deg, ring_torsion=0.0, sun_torsion=0.0, carrier_torsion=0.0,
                  name="planetary stage"):
        """A planetary stage with ``planets`` equally spaced planets on carrier pins: each of
        ``sun``, ``ring``, ``carrier``, ``planet`` a dict with ``mass`` (kg), ``inertia`` (kg m^2)
        and ``radius`` (m: the base radius of a gear, the pin radius of the carrier); every central
        member moves in x, y and rotation, supported on ``bearing`` (N/m, both axes) and on the given
        torsional stiffnesses (N m/rad); the planet pins are bearings of ``bearing`` N/m. The sun
        drives counter-clockwise: sun-planet meshes on side +1, ring-planet meshes on side -1.

        Returns
        -------
        Drivetrain

        Examples
        --------
        >>> import gearcore
        >>> body = dict(mass=1.0, inertia=1e-3, radius=0.03)
        >>> t = gearcore.Drivetrain.planetary(4, sun=body, ring=dict(body, radius=0.09), carrier=dict(body, radius=0.06),
        ...                                   planet=body, k_sun_planet=5e8, k_ring_planet=5e8, bearing=1e8,
        ...                                   pressure_angle_deg=20.0)
        >>> len(t.dofs)
        21
        """
        planets = int(planets)
        if planets < 1:
            raise ValueError(f"planets must be at least 1, got {planets}")
        t = cls(name)
        for key, spec, kt in (("sun", sun, sun_torsion), ("ring", ring, ring_torsion),
                              ("carrier", carrier, carrier_torsion)):
            t.add_body(key, mass=spec["mass"], inertia=spec["inertia"], dofs="x y theta")
            t.add_bearing(key, kx=bearing, ky=bearing, ktheta=kt)
        for i in range(planets):
            p = f"planet{i + 1}"
            psi = 360.0 * i / planets
            t.add_body(p, mass=planet["mass"], inertia=planet["inertia"], dofs="x y theta")
            t.add_bearing(p, kx=bearing, ky=bearing, on="carrier", at=(carrier["radius"], psi))
            t.add_mesh("sun", p, stiffness=k_sun_planet, base_radii=(sun["radius"], planet["radius"]),
                       pressure_angle_deg=pressure_angle_deg, position_angle_deg=psi, side=1)
            t.add_mesh(p, "ring", stiffness=k_ring_planet, base_radii=(planet["radius"], ring["radius"]),
                       pressure_angle_deg=pressure_angle_deg, position_angle_deg=psi, side=-1,
                       internal=True)
        return t

    # -- assembly ---------------------------------------------------------------------------

    @property
    def dofs(self):
        """The coordinates in matrix order: ``"body.x"``, ``"body.y"``, ``"body.theta"``."""
        return [f"{b.name}.{d}" for b in self._bodies.values() for d in b.dofs]

    def _index(self):
        idx, k = {}, 0
        for b in self._bodies.values():
            for d in b.dofs:
                idx[b.name, d] = k
                k += 1
        return idx, k

    def matrices(self):
        """(M, C, K): the mass, damping and stiffness matrices (SI) of the train with every mesh at its
        mean stiffness, in the order of :attr:`dofs`.

        Returns
        -------
        (ndarray, ndarray, ndarray)
            M (kg, kg m^2), C (N s/m, N m s/rad), K (N/m, N, N m/rad), each n x n.

        Examples
        --------
        >>> import gearcore
        >>> M, C, K = gearcore.presets.drivetrain("two_stage").matrices()
        >>> M.shape == K.shape == (10, 10)
        True
        """
        if not self._bodies:
            raise ValueError("the drivetrain has no body (add_body first)")
        idx, n = self._index()
        M = np.zeros((n, n))
        for b in self._bodies.values():
            for d in b.dofs:
                M[idx[b.name, d], idx[b.name, d]] = b.inertia if d == "theta" else b.mass
        C = np.zeros((n, n))
        K = np.zeros((n, n))
        for _, grad, k, c in self._springs:
            g = _dense(grad(idx), n)
            K += k * np.outer(g, g)
            C += c * np.outer(g, g)
        return M, C, K

    def modes(self):
        """Natural frequencies (Hz) and mode shapes at the mean mesh stiffness.

        Returns
        -------
        Modes
            Frequencies ascending (rigid-body modes 0), mass-normalised shapes, and each body's share
            of the kinetic and each element's share of the strain energy per mode.

        Examples
        --------
        >>> import gearcore
        >>> f = gearcore.presets.drivetrain("planetary").modes().frequencies
        >>> [round(float(v), 1) for v in f[1:3]]
        [743.2, 743.2]
        """
        M, _, K = self.matrices()
        d = np.sqrt(np.diag(M))
        A = K / np.outer(d, d)                     # symmetric: M^-1/2 K M^-1/2
        lam, V = np.linalg.eigh(0.5 * (A + A.T))
        lam = np.where(lam < 1e-9 * max(1.0, abs(lam).max()), 0.0, lam)
        shapes = V / d[:, None]
        freqs = np.sqrt(lam) / (2.0 * math.pi)
        idx, n = self._index()
        kin = {}
        for b in self._bodies.values():
            rows = [idx[b.name, q] for q in b.dofs]
            kin[b.name] = np.sum(np.diag(M)[rows, None] * shapes[rows] ** 2, axis=0)
        strain = {}
        for name, grad, k, _ in self._springs:
            g = _dense(grad(idx), n)
            strain[name] = strain.get(name, 0.0) + k * (g @ shapes) ** 2
        total = sum(strain.values()) if strain else np.zeros(n)
        with np.errstate(invalid="ignore", divide="ignore"):
            strain = {e: np.where(total > 0, v / np.where(total > 0, total, 1.0), 0.0) for e, v in strain.items()}
        return Modes(freqs, shapes, self.dofs, kin, strain)

    def _mesh_gradients(self, idx, n):
        return np.array([_dense(mesh_gradient(m, idx), n) for m in self._meshes])

    def __repr__(self):
        return (f"Drivetrain({self.name!r}: {len(self._bodies)} bodies, {len(self._meshes)} meshes, "
                f"{len(self.dofs)} coordinates)")


def _dense(g, n):
    v = np.zeros(n)
    for i, c in g.items():
        v[i] += c
    return v
