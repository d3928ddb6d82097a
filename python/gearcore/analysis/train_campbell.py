# The Campbell diagram of a gear train (gearcore.Drivetrain): its natural frequencies at the mean mesh
# stiffnesses against each mesh's orders over speed, and the speeds where an order line meets a mode.
"""Campbell diagram of a :class:`gearcore.Drivetrain`: :func:`train_campbell`, :class:`TrainCampbellResult`.

The speed is the running speed (rpm) of the first mesh's first body, as for ``Drivetrain.model``.
Each mesh's frequency is proportional to it (``Drivetrain.excitation``: Z_a |w_a - w_carrier|), so
mesh i's order n is the line f = n s_i rpm with s_i (Hz per rpm) from the tooth counts, and it meets
mode j (f_j Hz, independent of speed: linear modes at the mean mesh stiffness) at
rpm = f_j / (n s_i). A one-pair diagram (:class:`~gearcore.analysis.modes.CampbellResult`) is the
case of one mesh with s = Z1 / 60.
"""

from dataclasses import dataclass

import numpy as np

from .._internal.result import plot_of
from .._internal.validate import integer, speeds

__all__ = ["TrainCampbellResult", "train_campbell"]


@dataclass(frozen=True, repr=False)
class TrainCampbellResult:
    """A Campbell diagram of a gear train (see :func:`train_campbell`).

    Attributes
    ----------
    rpm : ndarray
        Speeds (rpm) of the first mesh's first body, shape (n_rpm,).
    meshes : tuple of str
        The meshes, ``"a-b"`` (their bodies), in the order they were added.
    orders : ndarray
        Mesh orders (multiples of each mesh's frequency), shape (n_orders,).
    slopes : ndarray
        Each mesh's frequency per unit speed (Hz per rpm), shape (n_meshes,).
    frequencies : ndarray
        Elastic natural frequencies (Hz), ascending, shape (n_modes,); rigid-body modes left out.
    excitation : ndarray
        Frequency of order n of mesh i, n s_i rpm (Hz), shape (n_meshes, n_orders, n_rpm).
    crossings : ndarray
        Speed (rpm) where order n of mesh i meets mode j, shape (n_meshes, n_orders, n_modes); NaN
        outside [min(rpm), max(rpm)].
    modes : gearcore.model.drivetrain.Modes
        The modes the diagram was drawn from (all of them, rigid-body modes included).

    Examples
    --------
    >>> import gearcore
    >>> c = gearcore.campbell(gearcore.presets.drivetrain("two_stage"), [200.0, 3000.0], orders=[1, 2])
    >>> c.meshes, c.excitation.shape[:2]
    (('pinion1-gear1', 'pinion2-gear2'), (2, 2))
    """

    rpm: np.ndarray
    meshes: tuple
    orders: np.ndarray
    slopes: np.ndarray
    frequencies: np.ndarray
    excitation: np.ndarray
    crossings: np.ndarray
    modes: object = None

    def table(self):
        """Crossings inside the speed range, sorted by speed: (mesh, order, mode number, rpm, Hz).

        Returns
        -------
        list of tuple

        Examples
        --------
        >>> import gearcore
        >>> c = gearcore.campbell(gearcore.presets.drivetrain("locomotive"), [100.0, 4000.0])
        >>> all(100.0 <= row[3] <= 4000.0 for row in c.table())
        True
        """
        rows = [(self.meshes[i], int(self.orders[k]), j + 1, float(self.crossings[i, k, j]), float(self.frequencies[j]))
                for i in range(len(self.meshes)) for k in range(len(self.orders))
                for j in range(len(self.frequencies)) if np.isfinite(self.crossings[i, k, j])]
        return sorted(rows, key=lambda r: r[3])

    def to_xarray(self):
        """The diagram as an ``xarray.Dataset``: ``excitation`` (mesh, order, rpm),
        ``natural_frequency`` (mode), ``crossing_rpm`` (mesh, order, mode), ``slope`` (mesh).

        Returns
        -------
        xarray.Dataset

        Examples
        --------
        >>> import gearcore
        >>> c = gearcore.campbell(gearcore.presets.drivetrain("locomotive"), [500.0, 3000.0])
        >>> c.to_xarray()["crossing_rpm"].dims
        ('mesh', 'order', 'mode')
        """
        import xarray as xr
        return xr.Dataset(
            {"excitation": (("mesh", "order", "rpm"), self.excitation,
                            {"units": "Hz", "long_name": "mesh order frequency"}),
             "natural_frequency": ("mode", self.frequencies, {"units": "Hz"}),
             "crossing_rpm": (("mesh", "order", "mode"), self.crossings,
                              {"units": "rpm", "long_name": "resonance speed"}),
             "slope": ("mesh", self.slopes, {"units": "Hz/rpm", "long_name": "mesh frequency per unit speed"})},
            coords={"rpm": ("rpm", self.rpm, {"units": "rpm"}), "mesh": list(self.meshes), "order": self.orders,
                    "mode": np.arange(1, len(self.frequencies) + 1)})

    def plot(self, ax=None):
        """The Campbell diagram (:func:`gearcore.plotting.plot_train_campbell`).

        Returns
        -------
        matplotlib.figure.Figure

        Examples
        --------
        >>> import gearcore, matplotlib
        >>> matplotlib.use("Agg")
        >>> c = gearcore.campbell(gearcore.presets.drivetrain("locomotive"), [500.0, 3000.0])
        >>> len(c.plot().axes)
        1
        """
        return plot_of(self)(self, ax=ax)

    def __repr__(self):
        return (f"TrainCampbellResult({len(self.rpm)} speeds {self.rpm.min():.5g}-{self.rpm.max():.5g} rpm, "
                f"{len(self.meshes)} meshes, orders {', '.join(str(int(o)) for o in self.orders)}, "
                f"{len(self.frequencies)} modes, {len(self.table())} crossings)")


def train_campbell(train, rpm, orders=(1, 2, 3)):
    """Campbell diagram of a gear train: each mesh's orders over speed against the natural frequencies.

    Parameters
    ----------
    train : gearcore.Drivetrain
        Its meshes need their tooth counts (``teeth=`` or ``pair=``; a file's ``gears`` or ``teeth``).
    rpm : array_like
        Speeds (rpm) of the first mesh's first body, positive; the range spanned is where crossings are
        looked for.
    orders : sequence of int
        Mesh orders n (default 1, 2, 3).

    Returns
    -------
    TrainCampbellResult
        Crossing speeds rpm_ikj = f_j / (n_k s_i), NaN outside [min(rpm), max(rpm)]; the modes at the
        mean mesh stiffnesses (``Drivetrain.modes``).

    Examples
    --------
    >>> import gearcore
    >>> t = gearcore.presets.drivetrain("locomotive")
    >>> c = gearcore.campbell(t, [100.0, 5000.0], orders=[1])
    >>> f = c.frequencies[0]                        # the pinion's 23 teeth: 23 rpm / 60 Hz
    >>> bool(abs(c.crossings[0, 0, 0] - 60.0 * f / 23.0) < 1e-9 * c.crossings[0, 0, 0])
    True
    """
    rpm = np.sort(speeds("rpm", rpm))
    orders = np.asarray([integer("orders", o) for o in np.atleast_1d(orders)], dtype=int)
    if orders.size == 0 or (orders < 1).any():
        raise ValueError(f"orders must be positive integers, got {orders.tolist()}")
    # The mesh frequencies are linear in speed: their values at 1 rpm are the slopes (rad/s -> Hz).
    slopes = np.asarray(train.excitation(1.0)["mesh_frequencies"]) / (2.0 * np.pi)
    modes = train.modes()
    f = modes.frequencies[modes.frequencies > 0.0]
    lines = slopes[:, None] * orders[None, :]                       # Hz per rpm, (mesh, order)
    exc = lines[:, :, None] * rpm[None, None, :]
    cross = f[None, None, :] / lines[:, :, None]
    lo, hi = rpm.min(), rpm.max()
    cross = np.where((cross >= lo * (1 - 1e-12)) & (cross <= hi * (1 + 1e-12)), cross, np.nan)
    names = tuple(f"{m.a}-{m.b}" for m in train._meshes)
    return TrainCampbellResult(rpm=rpm, meshes=names, orders=orders, slopes=slopes, frequencies=f, excitation=exc,
                               crossings=cross, modes=modes)
