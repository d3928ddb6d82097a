# Natural modes and the Campbell diagram of a GearSystem: the undamped eigenproblem of its SI mass and
# stiffness matrices, linearised in drive-flank contact, at the mean mesh stiffness or at one phase.
"""Modes and Campbell diagram of a gear drive (SI units throughout).

Coordinates: the bearing displacements y1, y2 (m) along the line of action and the rotations th1,
th2 (rad) of pinion and gear (dof=3), or th1, th2 alone (dof=1). In drive-flank contact the mesh
deflection is d = y1 - y2 + R1 th1 - R2 th2 (docs/model.md), so with g = dd/dx::

    M = diag(m1, m2, I1, I2),   K = diag(k1, k2, 0, 0) + k_m g g^T      (dof=3)
    M = diag(I1, I2),           K = k_m g g^T                            (dof=1)

and the modes solve K phi = w^2 M phi. The rigid rotation of the pair (d = 0, no bearing load) has
w = 0 and is dropped, as are bearing modes with zero stiffness. k_m is the mean mesh stiffness or
its value at a mesh phase. The damping (bearings, mesh) is not in the eigenproblem: the frequencies
are the undamped ones, which the nondimensional :func:`gearcore.analysis.dynamic_factor.resonance_omegas`
also gives (times wn).
"""

from dataclasses import dataclass, field

import numpy as np

from .._internal.result import plot_of
from .._internal.validate import integer, real, speeds
from ..model.drivetrain import Drivetrain
from ..model.system import GearSystem

__all__ = ["CampbellResult", "ModesResult", "campbell", "modes"]

_COORDS = {3: ("y1", "y2", "theta1", "theta2"), 1: ("theta1", "theta2")}
_COORD_UNITS = {"y1": "m", "y2": "m", "theta1": "rad", "theta2": "rad"}
_PARTS = {3: ("pinion bearing", "gear bearing", "mesh"), 1: ("mesh",)}


def _system(system_or_drive):
    # A Drive (gearcore.io) carries its GearSystem as .system; taking it by attribute keeps this
    # stage from importing the io stage.
    s = getattr(system_or_drive, "system", system_or_drive)
    if not isinstance(s, GearSystem):
        raise ValueError("system must be a gearcore.GearSystem or a drive (gearcore.load_drive), "
                         f"got {type(system_or_drive).__name__}")
    return s


def matrices(system, phase=None):
    """The SI mass and stiffness matrices of ``system`` linearised in drive-flank contact.

    Parameters
    ----------
    system : gearcore.GearSystem
    phase : float, optional
        Mesh phase (rad) at which the mesh stiffness is taken; None: its mean.

    Returns
    -------
    M, K : ndarray
        Mass (kg, kg m^2) and stiffness (N/m, N, N m) matrices on the coordinates of
        :data:`_COORDS`: (y1, y2, theta1, theta2) for dof=3, (theta1, theta2) for dof=1.

    Examples
    --------
    >>> import gearcore
    >>> M, K = matrices(gearcore.presets.paper())
    >>> M.shape, bool(abs(K - K.T).max() == 0.0)
    ((4, 4), True)
    """
    s = _system(system)
    km = s.mean_mesh_stiffness if phase is None else s.mesh_stiffness(real("phase", phase))
    if s.dof == 1:
        M = np.diag([s.I1, s.I2])
        g = np.array([s.R1, -s.R2])
        K = km * np.outer(g, g)
    else:
        M = np.diag([s.m1, s.m2, s.I1, s.I2])
        g = np.array([1.0, -1.0, s.R1, -s.R2])
        K = np.diag([s.k1, s.k2, 0.0, 0.0]) + km * np.outer(g, g)
    return M, K


def _energy_parts(system, shapes, km):
    """Share of each element (bearings, mesh) in the strain energy of each mode."""
    if system.dof == 1:
        return np.ones((shapes.shape[0], 1))
    y1, y2, t1, t2 = shapes.T
    d = y1 - y2 + system.R1 * t1 - system.R2 * t2
    e = np.stack([system.k1 * y1 ** 2, system.k2 * y2 ** 2, km * d ** 2], axis=1)
    return e / e.sum(axis=1, keepdims=True)


@dataclass(frozen=True, repr=False)
class ModesResult:
    """Natural modes of a gear drive (see :func:`modes`).

    Attributes
    ----------
    frequencies : ndarray
        Undamped natural frequencies (Hz), ascending, shape (n_modes,).
    shapes : ndarray
        Mode shapes, shape (n_modes, n_coordinates), mass-normalised (phi^T M phi = 1), each with
        its largest component positive.
    coordinates : tuple of str
        ``("y1", "y2", "theta1", "theta2")`` (m, m, rad, rad) or ``("theta1", "theta2")``.
    energy : ndarray
        Share of the strain energy of each mode in each element of ``parts``, rows summing to 1.
    parts : tuple of str
        ``("pinion bearing", "gear bearing", "mesh")`` or ``("mesh",)``.
    mesh_stiffness : float
        The mesh stiffness used (N/m).
    phase : float or None
        Mesh phase (rad) it was taken at; None: the mean.
    mass, stiffness : ndarray
        The SI matrices M and K of the eigenproblem.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.modes(gearcore.presets.paper())
    >>> r.shapes.shape, r.coordinates[0]
    ((3, 4), 'y1')
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    coordinates: tuple
    energy: np.ndarray
    parts: tuple
    mesh_stiffness: float
    phase: float = None
    mass: np.ndarray = field(default=None)
    stiffness: np.ndarray = field(default=None)

    @property
    def omegas(self):
        """Natural angular frequencies (rad/s).

        Examples
        --------
        >>> import gearcore
        >>> r = gearcore.modes(gearcore.presets.paper())
        >>> bool(abs(r.omegas[0] - 2 * 3.141592653589793 * r.frequencies[0]) < 1e-9)
        True
        """
        return 2.0 * np.pi * self.frequencies

    @property
    def moves(self):
        """For each mode, the element holding most of its strain energy (one of ``parts``).

        Examples
        --------
        >>> import gearcore, dataclasses
        >>> gearcore.modes(dataclasses.replace(gearcore.presets.paper(), dof=1)).moves
        ('mesh',)
        """
        return tuple(self.parts[int(i)] for i in np.argmax(self.energy, axis=1))

    def table(self):
        """One row per mode: (number, frequency in Hz, element moved, its share of the strain energy).

        Returns
        -------
        list of tuple

        Examples
        --------
        >>> import gearcore
        >>> gearcore.modes(gearcore.presets.paper()).table()[0][0]
        1
        """
        return [(i + 1, float(f), self.moves[i], float(self.energy[i].max()))
                for i, f in enumerate(self.frequencies)]

    def to_xarray(self):
        """The modes as an ``xarray.Dataset``: ``frequency`` (mode), ``shape`` (mode, coordinate),
        ``energy`` (mode, part), SI units in the attributes.

        Returns
        -------
        xarray.Dataset

        Examples
        --------
        >>> import gearcore
        >>> gearcore.modes(gearcore.presets.paper()).to_xarray()["shape"].dims
        ('mode', 'coordinate')
        """
        import xarray as xr
        n = len(self.frequencies)
        ds = xr.Dataset(
            {"frequency": ("mode", self.frequencies, {"units": "Hz", "long_name": "undamped natural frequency"}),
             "shape": (("mode", "coordinate"), self.shapes,
                       {"long_name": "mass-normalised mode shape", "units": "per sqrt(kg) (m or rad)"}),
             "energy": (("mode", "part"), self.energy, {"long_name": "share of the strain energy"})},
            coords={"mode": np.arange(1, n + 1), "coordinate": list(self.coordinates), "part": list(self.parts)})
        ds.attrs.update(mesh_stiffness=self.mesh_stiffness, mesh_stiffness_units="N/m",
                        phase="mean" if self.phase is None else self.phase)
        return ds

    def plot(self, ax=None):
        """The strain-energy shares as bars, one group per mode (:func:`gearcore.plotting.plot_modes`).

        Returns
        -------
        matplotlib.figure.Figure

        Examples
        --------
        >>> import gearcore, matplotlib
        >>> matplotlib.use("Agg")
        >>> len(gearcore.modes(gearcore.presets.paper()).plot().axes)
        1
        """
        return plot_of(self)(self, ax=ax)

    def __repr__(self):
        fs = ", ".join(f"{f:.4g}" for f in self.frequencies)
        at = "mean" if self.phase is None else f"phase {self.phase:.4g} rad"
        return f"ModesResult({len(self.frequencies)} modes: {fs} Hz, k_mesh {self.mesh_stiffness:.4g} N/m ({at}))"


def modes(system, phase=None):
    """Natural frequencies and mode shapes of a drive, linearised in drive-flank contact.

    Parameters
    ----------
    system : gearcore.GearSystem or drive
        The drive (a :func:`gearcore.load_drive` result is taken through its ``.system``).
    phase : float, optional
        Mesh phase (rad) at which to take the mesh stiffness (the modes of the frozen mesh at that
        instant); None (default): the mean mesh stiffness.

    Returns
    -------
    ModesResult
        Frequencies in Hz, mass-normalised shapes on (y1, y2, theta1, theta2) or (theta1, theta2),
        the strain-energy share of bearings and mesh of each mode. The rigid rotation (0 Hz) is left
        out. For dof=1 the one mode is the mesh mode, f = sqrt(k_m / me) / (2 pi).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.modes(gearcore.presets.paper())
    >>> len(r.frequencies), r.moves[0] in r.parts
    (3, True)
    """
    s = _system(system)
    M, K = matrices(s, phase)
    inv_sqrt = 1.0 / np.sqrt(np.diag(M))
    lam, v = np.linalg.eigh(K * np.outer(inv_sqrt, inv_sqrt))
    shapes = (v * inv_sqrt[:, None]).T
    # The rigid rotation (and any unsupported bearing) sits at lam ~ 0 to rounding, relative to
    # the largest eigenvalue.
    keep = lam > 1e-9 * lam.max()
    lam, shapes = lam[keep], shapes[keep]
    signs = np.sign(shapes[np.arange(len(shapes)), np.argmax(np.abs(shapes), axis=1)])
    shapes = shapes * signs[:, None]
    km = s.mean_mesh_stiffness if phase is None else s.mesh_stiffness(phase)
    return ModesResult(frequencies=np.sqrt(lam) / (2.0 * np.pi), shapes=shapes, coordinates=_COORDS[s.dof],
                       energy=_energy_parts(s, shapes, km), parts=_PARTS[s.dof], mesh_stiffness=float(km),
                       phase=None if phase is None else float(phase), mass=M, stiffness=K)


@dataclass(frozen=True, repr=False)
class CampbellResult:
    """A Campbell diagram: natural frequencies against the mesh orders over speed (see :func:`campbell`).

    Attributes
    ----------
    rpm : ndarray
        Pinion speeds (rpm), shape (n_rpm,).
    orders : ndarray
        Mesh orders (multiples of the mesh frequency), shape (n_orders,).
    teeth : int
        Z1, the pinion's teeth: order n excites at n Z1 rpm / 60 Hz.
    frequencies : ndarray
        Natural frequencies (Hz), shape (n_modes,) (they do not depend on speed in this model).
    excitation : ndarray
        Excitation frequency n Z1 rpm / 60 (Hz), shape (n_orders, n_rpm).
    crossings : ndarray
        Speed (rpm) where order i meets mode j, shape (n_orders, n_modes); NaN outside the range.
    modes : ModesResult
        The modes the diagram was drawn from.

    Examples
    --------
    >>> import gearcore
    >>> c = gearcore.campbell(gearcore.presets.paper(), [500.0, 3000.0], orders=[1, 2])
    >>> c.excitation.shape, c.crossings.shape
    ((2, 2), (2, 3))
    """

    rpm: np.ndarray
    orders: np.ndarray
    teeth: int
    frequencies: np.ndarray
    excitation: np.ndarray
    crossings: np.ndarray
    modes: ModesResult = None

    def table(self):
        """Crossings inside the speed range, sorted by speed: (order, mode number, rpm, Hz).

        Returns
        -------
        list of tuple

        Examples
        --------
        >>> import gearcore
        >>> c = gearcore.campbell(gearcore.presets.paper(), [100.0, 5000.0])
        >>> all(100.0 <= row[2] <= 5000.0 for row in c.table())
        True
        """
        rows = [(int(self.orders[i]), j + 1, float(self.crossings[i, j]), float(self.frequencies[j]))
                for i in range(len(self.orders)) for j in range(len(self.frequencies))
                if np.isfinite(self.crossings[i, j])]
        return sorted(rows, key=lambda r: r[2])

    def to_xarray(self):
        """The diagram as an ``xarray.Dataset``: ``excitation`` (order, rpm), ``natural_frequency``
        (mode), ``crossing_rpm`` (order, mode).

        Returns
        -------
        xarray.Dataset

        Examples
        --------
        >>> import gearcore
        >>> gearcore.campbell(gearcore.presets.paper(), [500.0, 3000.0]).to_xarray()["crossing_rpm"].dims
        ('order', 'mode')
        """
        import xarray as xr
        return xr.Dataset(
            {"excitation": (("order", "rpm"), self.excitation, {"units": "Hz", "long_name": "mesh order frequency"}),
             "natural_frequency": ("mode", self.frequencies, {"units": "Hz"}),
             "crossing_rpm": (("order", "mode"), self.crossings, {"units": "rpm", "long_name": "resonance speed"})},
            coords={"rpm": ("rpm", self.rpm, {"units": "rpm"}), "order": self.orders,
                    "mode": np.arange(1, len(self.frequencies) + 1)},
            attrs={"teeth": self.teeth})

    def plot(self, ax=None):
        """The Campbell diagram (:func:`gearcore.plotting.plot_campbell`).

        Returns
        -------
        matplotlib.figure.Figure

        Examples
        --------
        >>> import gearcore, matplotlib
        >>> matplotlib.use("Agg")
        >>> len(gearcore.campbell(gearcore.presets.paper(), [500.0, 3000.0]).plot().axes)
        1
        """
        return plot_of(self)(self, ax=ax)

    def __repr__(self):
        return (f"CampbellResult({len(self.rpm)} speeds {self.rpm.min():.5g}-{self.rpm.max():.5g} rpm, "
                f"orders {', '.join(str(int(o)) for o in self.orders)}, {len(self.frequencies)} modes, "
                f"{len(self.table())} crossings)")


def campbell(system, rpm, orders=(1, 2, 3), phase=None):
    """Campbell diagram: the mesh orders' frequencies over speed against the natural frequencies.

    Parameters
    ----------
    system : gearcore.GearSystem, drive or gearcore.Drivetrain
        A Drivetrain (a train of any number of meshes) gives a
        :class:`~gearcore.analysis.train_campbell.TrainCampbellResult` (:func:`train_campbell`: every
        mesh's orders, the speed that of its first mesh's first body).
    rpm : array_like
        Pinion speeds (rpm), positive; the range spanned is where crossings are looked for.
    orders : sequence of int
        Mesh orders n (default 1, 2, 3): excitation at n times the mesh frequency, n Z1 rpm / 60 Hz.
    phase : float, optional
        As in :func:`modes`.

    Returns
    -------
    CampbellResult
        Crossing speeds rpm_ij = 60 f_j / (n_i Z1), NaN where outside [min(rpm), max(rpm)].

    Examples
    --------
    >>> import gearcore
    >>> system = gearcore.presets.paper()
    >>> c = gearcore.campbell(system, [200.0, 6000.0], orders=[1])
    >>> f = gearcore.modes(system).frequencies
    >>> bool(abs(c.crossings[0, 0] * 23 / 60 - f[0]) < 1e-9 * f[0])
    True
    """
    if isinstance(system, Drivetrain):
        from .train_campbell import train_campbell

        if phase is not None:
            raise ValueError("phase: a Drivetrain's modes are at the mean mesh stiffnesses (give phase=None)")
        return train_campbell(system, rpm, orders)
    s = _system(system)
    rpm = np.sort(speeds("rpm", rpm))
    orders = np.asarray([integer("orders", o) for o in np.atleast_1d(orders)], dtype=int)
    if orders.size == 0 or (orders < 1).any():
        raise ValueError(f"orders must be positive integers, got {orders.tolist()}")
    m = modes(s, phase)
    exc = orders[:, None] * s.Z1 * rpm[None, :] / 60.0
    cross = 60.0 * m.frequencies[None, :] / (orders[:, None] * s.Z1)
    lo, hi = rpm.min(), rpm.max()
    cross = np.where((cross >= lo * (1 - 1e-12)) & (cross <= hi * (1 + 1e-12)), cross, np.nan)
    return CampbellResult(rpm=rpm, orders=orders, teeth=s.Z1, frequencies=m.frequencies, excitation=exc,
                          crossings=cross, modes=m)
