# The result of the loaded tooth contact analysis (loaded_contact.py): static transmission error,
# load shares, mesh stiffness and loaded contact ratio over the excitation period, and what the
# dynamics takes from it (a Stiffness table and the TE as a Fourier series).
"""LoadedContact: static transmission error and load sharing of a spur pair under load."""

import numpy as np

from .._internal.validate import integer as _integer

__all__ = ["LoadedContact"]


class LoadedContact:
    """Loaded tooth contact over the excitation period (see :func:`gearcore.mesh.loaded_contact`).

    The excitation period is ``cycles`` mesh cycles (1 for identical teeth, Z1 for one pinion
    revolution, lcm(Z1, Z2) for the hunting period); ``phase`` runs over it in [0, 2 pi).

    Attributes
    ----------
    phase : ndarray
        Phase of the excitation period (rad), ``points`` per mesh cycle.
    mesh_phase : ndarray
        Phase within the mesh cycle (rad), the convention of :func:`gearcore.mesh_stiffness`.
    te : ndarray
        Static transmission error (m): the mesh deflection along the line of action, i.e. the lag
        of the gear behind its rigid conjugate position times rb2, at the pinion base circle.
    load : float
        Force along the line of action (N).
    pair_load : ndarray, (points, slots)
        Load of each pair slot (N); ``load_share`` = pair_load / load.
    stiffness : ndarray
        Effective mesh stiffness dW/d(te) (N/m), the tangent stiffness about the loaded state.
    secant : ndarray
        load / te (N/m): with no separation this is the energy method's mesh stiffness.
    n_contact : ndarray of int
        Loaded pairs at each position.
    separation : ndarray, (points, slots)
        Initial separation of each candidate pair (m, inf where it cannot touch).
    compliance : dict of ndarray, (points, slots)
        The per-pair compliance terms (m/N).

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import loaded_contact
    >>> r = loaded_contact(gearcore.paper_pair(), points=60)
    >>> bool(r.contact_ratio > r.pair.contact_ratio)
    True
    """

    def __init__(self, pair, load, cycles, points, position, pair_load, te, tangent, separation, valid,
                 compliance, options):
        self.pair, self.load, self.cycles, self.points = pair, float(load), int(cycles), int(points)
        n = cycles * points
        self.phase = 2.0 * np.pi * np.arange(n) / n
        self.mesh_phase = 2.0 * np.pi * ((np.arange(n) / points) % 1.0)
        self.position = position
        self.pair_load = pair_load
        self.te = te
        self.stiffness = tangent
        self.secant = load / te
        self.n_contact = np.sum(pair_load > 0.0, axis=1)
        self.separation = np.where(valid, separation, np.inf)
        self.compliance = compliance
        self.options = dict(options)

    @property
    def load_share(self):
        """F_i / W of each pair slot (the slots of :class:`gearcore.MeshStiffness`)."""
        return self.pair_load / self.load

    @property
    def te_um(self):
        """Static transmission error in um."""
        return self.te * 1e6

    @property
    def peak_to_peak(self):
        """Peak-to-peak static transmission error (m)."""
        return float(self.te.max() - self.te.min())

    @property
    def contact_ratio(self):
        """Contact ratio under load: the mean number of loaded pairs over the period."""
        return float(self.n_contact.mean())

    def te_fourier(self, harmonics):
        """The static TE as a Fourier series over the excitation period:
        te(phase) = mean + sum_h cos[h-1] cos(h phase) + sin[h-1] sin(h phase), from the uniform
        samples (the trigonometric interpolant's coefficients, h = 1..harmonics < points/2).

        Returns
        -------
        mean : float
            m.
        cos, sin : ndarray
            Amplitudes (m) of harmonics h = 1..harmonics of the excitation period.

        Examples
        --------
        >>> import gearcore
        >>> from gearcore.mesh import loaded_contact
        >>> mean, c, s = loaded_contact(gearcore.paper_pair(), points=60).te_fourier(5)
        >>> c.shape
        (5,)
        """
        n = self.te.size
        h = _integer("harmonics", harmonics, minimum=1)
        if h >= n / 2:
            raise ValueError(f"harmonics: {h} must stay below half the {n} positions computed")
        spec = np.fft.rfft(self.te) / n
        return float(spec[0].real), 2.0 * spec[1:h + 1].real, -2.0 * spec[1:h + 1].imag

    def to_stiffness(self, secant=False):
        """The mesh stiffness over the excitation period as a :class:`gearcore.Stiffness` table (N/m).

        Returns
        -------
        gearcore.Stiffness
            Kind ``table``: the tangent stiffness (or ``secant``) at the computed positions.

        Examples
        --------
        >>> import gearcore
        >>> from gearcore.mesh import loaded_contact
        >>> k = loaded_contact(gearcore.paper_pair(), points=60).to_stiffness()
        >>> bool(k.mean > 1e9)
        True
        """
        from .waveform import Stiffness
        return Stiffness.table(self.phase, self.secant if secant else self.stiffness)

    def to_dynamics(self, harmonics):
        """What the dynamics takes from this analysis: the mesh stiffness and the static TE.

        Returns
        -------
        dict
            ``stiffness``: a :class:`gearcore.Stiffness` table over the excitation period (N/m, the
            tangent stiffness); ``te_mean`` (m); ``te_cos``, ``te_sin``: the TE's Fourier amplitudes
            (m) of harmonics h = 1..harmonics of the excitation period (te_fourier);
            ``cycles``: mesh cycles in the excitation period (its harmonic ``cycles`` is the
            mesh frequency); ``load`` (N).

        Examples
        --------
        >>> import gearcore
        >>> from gearcore.mesh import loaded_contact
        >>> d = loaded_contact(gearcore.paper_pair(), points=60).to_dynamics(8)
        >>> d["te_cos"].shape, d["cycles"]
        ((8,), 1)
        """
        mean, c, s = self.te_fourier(harmonics)
        return {"stiffness": self.to_stiffness(), "te_mean": mean, "te_cos": c, "te_sin": s,
                "cycles": self.cycles, "load": self.load}

    def __repr__(self):
        return (f"LoadedContact({self.pair!r}, load={self.load:g} N, cycles={self.cycles}, "
                f"te p-p={self.peak_to_peak * 1e6:.3g} um)")
