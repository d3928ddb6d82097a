# The result of a run-up or coast-down (RunupResult: SI arrays, the waterfall, the figure), and the
# checks of a ramp's arguments, shared by the pair's run-up (runup.py) and a train's (train_runup.py).
"""The run-up result :class:`RunupResult` and the checks of a ramp's arguments."""

from dataclasses import dataclass, field

import numpy as np

from .._internal.result import plot_of
from .._internal.validate import integer, real

__all__ = ["MAX_PERIODS", "RunupResult", "ramp_arguments"]

# More mesh periods than this in one run is a unit slip (a duration in ms given as s), not a run-up.
MAX_PERIODS = 20_000_000


def ramp_arguments(rpm_from, rpm_to, duration, samples_per_period, load_steps):
    """The ramp's arguments checked (ValueError naming the one at fault): (rpm_from, rpm_to,
    duration, samples_per_period, load_steps sorted as (time in s, factor) pairs)."""
    rpm_from = real("rpm_from", rpm_from, positive=True)
    rpm_to = real("rpm_to", rpm_to, positive=True)
    duration = real("duration", duration, positive=True)
    spp = integer("samples_per_period", samples_per_period, minimum=1, maximum=10**5)
    steps = []
    for item in load_steps:
        try:
            ts, factor = item
        except (TypeError, ValueError):
            raise ValueError(f"load_steps must be (time in s, factor) pairs, got {item!r}") from None
        steps.append((real("load_steps time", ts, minimum=0.0), real("load_steps factor", factor, minimum=0.0)))
    steps.sort()
    return rpm_from, rpm_to, duration, spp, steps


@dataclass(frozen=True, repr=False)
class RunupResult:
    """A run-up or coast-down in SI units (see :func:`runup`).

    Attributes
    ----------
    t : ndarray
        Sample times (s) from the start of the ramp, ``samples_per_period`` per mesh period.
    rpm : ndarray
        The pinion speed (rpm) held over each sample's mesh period.
    te : ndarray
        Dynamic transmission error, the mesh deflection w3 b (m).
    force : ndarray
        Dynamic mesh force (N), c_m d' + k(phase) f(d).
    contact : ndarray
        Contact branch of each sample: +1 drive flank, 0 separated, -1 back flank.
    period_start : ndarray
        Start time (s) of each mesh period; ``period_rpm`` its speed (rpm).
    period_rpm : ndarray
    samples_per_period : int
    teeth : int or float
        Z1 (for the mesh orders): the mesh frequency is ``teeth * rpm / 60`` Hz (a train's first mesh:
        Z_a times its body's speed relative to its frame per unit ``rpm``).
    natural_frequencies : ndarray
        The drive's natural frequencies (Hz), for the Campbell lines over the waterfall.
    status : int
        0 finished, 1 diverged (the arrays end where it did).
    message : str
    settings : dict
    y : ndarray
        The nondimensional state at each sample (the model's coordinates: the pair's
        (w1, w1', w2, w2', w3, w3') or (w3, w3'), a train's ``model.state_labels``).
    mesh_periods : int
        Mesh periods of the (first) mesh in one period over which the speed is held: 1 for the pair,
        the common period of a train (:func:`gearcore.analysis.train_runup.train_runup`).
    deflections : ndarray or None
        A train's mesh deflections (m), one column per mesh (``meshes``); None for the pair, whose
        one deflection is ``te``.
    meshes : list of str or None
        A train's mesh labels; None for the pair.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.runup(gearcore.presets.paper(), 1000.0, 1100.0, 0.05, samples_per_period=8)
    >>> r.te.shape == r.t.shape == r.force.shape
    True
    """

    t: np.ndarray
    rpm: np.ndarray
    te: np.ndarray
    force: np.ndarray
    contact: np.ndarray
    period_start: np.ndarray
    period_rpm: np.ndarray
    samples_per_period: int
    teeth: int
    natural_frequencies: np.ndarray
    status: int = 0
    message: str = ""
    y: np.ndarray = field(default=None)
    settings: dict = field(default_factory=dict)
    mesh_periods: int = 1
    deflections: np.ndarray = field(default=None)
    meshes: list = field(default=None)

    @property
    def success(self):
        """Whether the run reached its end without diverging.

        Examples
        --------
        >>> import gearcore
        >>> gearcore.runup(gearcore.presets.paper(), 1000.0, 1000.0, 0.01).success
        True
        """
        return self.status == 0

    def waterfall(self, block=32):
        """Order spectrum of the dynamic TE over speed.

        Consecutive blocks of ``block`` mesh periods are Fourier-analysed in the mesh phase (each period
        holds the same number of samples, uniform in phase, so the spectrum is in mesh orders
        directly: order resolution 1/block, highest order samples_per_period/2).

        Parameters
        ----------
        block : int
            Mesh periods per spectrum (>= 2).

        Returns
        -------
        rpm : ndarray
            Mean speed of each block (rpm), shape (n_blocks,).
        orders : ndarray
            Mesh orders, shape (n_orders,).
        amplitude : ndarray
            One-sided amplitude of the TE (m), shape (n_blocks, n_orders); the mean (order 0) is left out.

        Examples
        --------
        >>> import gearcore
        >>> r = gearcore.runup(gearcore.presets.paper(), 1000.0, 1100.0, 0.2, samples_per_period=8)
        >>> rpm, orders, amp = r.waterfall(block=8)
        >>> amp.shape == (rpm.size, orders.size)
        True
        """
        block = integer("block", block, minimum=2)
        spp = self.samples_per_period
        nper = len(self.t) // spp
        nb = nper // block
        if nb < 1:
            raise ValueError(f"block = {block} is longer than the run ({nper} mesh periods)")
        x = self.te[: nb * block * spp].reshape(nb, block * spp)
        x = x - x.mean(axis=1, keepdims=True)
        amp = np.abs(np.fft.rfft(x, axis=1)) * 2.0 / (block * spp)
        orders = np.arange(amp.shape[1]) / block
        rpm = self.period_rpm[: nb * block].reshape(nb, block).mean(axis=1)
        return rpm, orders[1:], amp[:, 1:]

    def to_xarray(self):
        """The run as an ``xarray.Dataset`` on the dimension ``time`` (s): ``rpm``, ``te`` (m),
        ``force`` (N), ``contact``.

        Returns
        -------
        xarray.Dataset

        Examples
        --------
        >>> import gearcore
        >>> r = gearcore.runup(gearcore.presets.paper(), 1000.0, 1100.0, 0.05, samples_per_period=8)
        >>> r.to_xarray()["te"].attrs["units"]
        'm'
        """
        import xarray as xr
        return xr.Dataset(
            {"rpm": ("time", self.rpm, {"units": "rpm", "long_name": "pinion speed"}),
             "te": ("time", self.te, {"units": "m", "long_name": "dynamic transmission error"}),
             "force": ("time", self.force, {"units": "N", "long_name": "dynamic mesh force"}),
             "contact": ("time", self.contact, {"long_name": "contact branch (+1 drive, 0 separated, -1 back)"})},
            coords={"time": ("time", self.t, {"units": "s"})},
            attrs={"teeth": self.teeth, "samples_per_period": self.samples_per_period, "status": self.status})

    def plot(self, ax=None, block=32):
        """TE and mesh force over time beside the waterfall (:func:`gearcore.plotting.plot_runup`).

        Returns
        -------
        matplotlib.figure.Figure

        Examples
        --------
        >>> import gearcore, matplotlib
        >>> matplotlib.use("Agg")
        >>> r = gearcore.runup(gearcore.presets.paper(), 1000.0, 1200.0, 0.2, samples_per_period=8)
        >>> len(r.plot(block=8).axes) >= 3
        True
        """
        return plot_of(self)(self, ax=ax, block=block)

    def __repr__(self):
        r0, r1 = (self.period_rpm[0], self.period_rpm[-1]) if len(self.period_rpm) else (float("nan"),) * 2
        dur = self.t[-1] if len(self.t) else 0.0
        return (f"RunupResult({r0:.5g} -> {r1:.5g} rpm, {len(self.period_rpm)} mesh periods, {dur:.4g} s, "
                f"max TE {np.max(np.abs(self.te)) * 1e6 if len(self.te) else 0.0:.4g} um, {self.message})")
