# Manufacturing errors of a gear's teeth: single pitch deviations (given per tooth, or drawn for an
# ISO 1328-1:2013 accuracy grade with a seed) and profile slope deviations. The loaded tooth contact
# turns them into initial separations of the tooth pairs (loaded_contact.py).
"""Pitch and profile slope deviations of the teeth of one gear (docs/mesh_stiffness.md, section 15)."""

import math

import numpy as np

from .._internal.validate import integer as _integer
from .._internal.validate import real as _real
from .._internal.validate import vector as _vector

__all__ = ["ToothErrors", "iso1328_single_pitch_tolerance"]


def iso1328_single_pitch_tolerance(gear, grade):
    """ISO 1328-1:2013 single pitch tolerance f_pT (m) of ``gear`` for accuracy ``grade`` (1-11).

    ISO 1328-1:2013, clause 5.3.2 (tolerance formulae): f_pT = (0.001 d + 0.4 m_n + 5) (sqrt 2)^(A - 5)
    in um with the reference diameter d and the normal module m_n in mm, A the accuracy grade;
    the value is used unrounded.

    Returns
    -------
    float
        f_pT in m.

    Examples
    --------
    >>> import gearcore
    >>> round(iso1328_single_pitch_tolerance(gearcore.paper_pair().pinion, 5) * 1e6, 3)
    8.384
    """
    a = _integer("grade", grade, minimum=1, maximum=11)
    d_mm = 2e3 * gear.pitch_radius
    m_mm = 1e3 * gear.module
    return (0.001 * d_mm + 0.4 * m_mm + 5.0) * math.sqrt(2.0) ** (a - 5) * 1e-6


class ToothErrors:
    """Pitch and profile slope deviations of every tooth of one gear.

    Sign convention: a positive deviation moves a flank away from its mating flank (the pair it
    forms touches later, like removed material), along the line of action.

    Parameters
    ----------
    teeth : int
        Number of teeth of the gear.
    single_pitch : array_like, optional
        Single pitch deviations f_pt (m), one per tooth: entry i is the pitch from tooth i - 1 to
        tooth i (entry 0 from the last tooth to tooth 0). They must close the circle (sum to zero
        within 1e-12 m); the flank of tooth j then sits at P_j = f_pt[1] + ... + f_pt[j] (P_0 = 0).
    profile_slope : float or array_like, optional
        Profile slope deviation f_Halpha (m) of every tooth (or one per tooth): the flank deviates
        linearly over the active profile, + f_Halpha/2 at the tip and - f_Halpha/2 at the form
        circle (positive: material missing towards the tip, like a tip relief).

    Returns
    -------
    ToothErrors

    Examples
    --------
    >>> e = ToothErrors(4, single_pitch=[1e-6, -1e-6, 2e-6, -2e-6])
    >>> [float(round(p * 1e6, 9)) for p in e.position]
    [0.0, -1.0, 1.0, -1.0]
    """

    def __init__(self, teeth, single_pitch=None, profile_slope=0.0):
        self.teeth = _integer("teeth", teeth, minimum=1)
        if single_pitch is None:
            f = np.zeros(self.teeth)
        else:
            f = _vector("single_pitch", single_pitch, length=self.teeth)
            if abs(f.sum()) > 1e-12:
                raise ValueError(f"single_pitch: the deviations must sum to zero around the gear (a closed "
                                 f"circle), got a sum of {f.sum():.3g} m")
        self.single_pitch = f
        if np.ndim(profile_slope) == 0:
            slope = np.full(self.teeth, _real("profile_slope", profile_slope))
        else:
            slope = _vector("profile_slope", profile_slope, length=self.teeth)
        self.profile_slope = slope
        pos = np.concatenate([[0.0], np.cumsum(f[1:])])
        self.position = pos

    @classmethod
    def iso1328(cls, gear, grade, seed, profile_slope=0.0):
        """Single pitch deviations drawn for an ISO 1328-1:2013 accuracy grade.

        Each f_pt is drawn uniformly in [-f_pT, f_pT] (:func:`iso1328_single_pitch_tolerance`) with
        ``numpy.random.default_rng(seed)``, then the mean is removed so that the circle closes.

        Returns
        -------
        ToothErrors

        Examples
        --------
        >>> import gearcore
        >>> g = gearcore.paper_pair().pinion
        >>> e = ToothErrors.iso1328(g, 6, seed=1)
        >>> bool(abs(e.single_pitch).max() < 2 * iso1328_single_pitch_tolerance(g, 6))
        True
        """
        tol = iso1328_single_pitch_tolerance(gear, grade)
        seed = _integer("seed", seed, minimum=0)
        f = np.random.default_rng(seed).uniform(-tol, tol, gear.teeth)
        f -= f.mean()
        # The mean removal leaves a rounding residue; fold it into tooth 0 to close exactly.
        f[0] -= f.sum()
        return cls(gear.teeth, f, profile_slope)

    @property
    def is_uniform(self):
        """True when every tooth is the same (the mesh then repeats every mesh cycle)."""
        return bool(np.all(self.position == 0.0) and np.all(self.profile_slope == self.profile_slope[0]))

    def deviation(self, tooth, roll, form_roll, tip_roll):
        """Separation (m) contributed by teeth ``tooth`` touched at roll lengths ``roll`` (m).

        Returns
        -------
        ndarray
            m: the flank position P_j plus the profile slope term at the roll length.

        Examples
        --------
        >>> e = ToothErrors(2, profile_slope=2e-6)
        >>> float(e.deviation(0, 1.0, 0.0, 1.0) * 1e6)
        1.0
        """
        tooth = np.asarray(tooth) % self.teeth
        u = (np.asarray(roll, dtype=float) - form_roll) / (tip_roll - form_roll) - 0.5
        return self.position[tooth] + self.profile_slope[tooth] * u

    def __repr__(self):
        return (f"ToothErrors(teeth={self.teeth}, max |f_pt| = {abs(self.single_pitch).max():.3g} m, "
                f"max |f_Halpha| = {abs(self.profile_slope).max():.3g} m)")
