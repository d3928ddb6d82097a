# Profile modifications of a spur gear (linear and parabolic tip and root relief): the material
# removed from the involute, measured along the line of action, as a function of the roll length
# touched. The loaded tooth contact (loaded_contact.py) adds it to the initial separation of a pair.
"""Tip and root relief of a gear profile (docs/mesh_stiffness.md, section 14)."""

import math

import numpy as np

from .._internal.validate import choice as _choice
from .._internal.validate import real as _real

__all__ = ["Relief"]


class Relief:
    """A tip or root relief of one gear's involute.

    The relief removes ``amount`` (m, normal to the profile, hence along the line of action) at the
    tip (tip relief) or at the start of the active profile, the form circle (root relief), and
    nothing beyond its start; in between it grows linearly or as a parabola in the roll length.

    Parameters
    ----------
    kind : {"tip", "root"}
    amount : float
        Depth of the relief at the tip (tip) or at the form circle (root), m (>= 0).
    start_roll_angle : float, optional
        Where the relief starts, as the roll angle of the involute (rad): roll length = rb * angle.
    start_diameter : float, optional
        Where it starts, as a diameter (m). Exactly one of the two starts must be given.
    shape : {"linear", "parabolic"}
        Growth from the start: (u)^1 or (u)^2, u the fraction of the relief length covered.

    Returns
    -------
    Relief
        Call :meth:`at_roll` with the gear to get the depth at roll lengths.

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import Relief
    >>> pair = gearcore.paper_pair()
    >>> r = Relief("tip", 20e-6, start_diameter=2 * 0.096)
    >>> float(r.at_roll(pair.pinion, [0.0]) [0])
    0.0
    """

    def __init__(self, kind, amount, *, start_roll_angle=None, start_diameter=None, shape="linear"):
        self.kind = _choice("kind", kind, ("tip", "root"))
        self.amount = _real("amount", amount, minimum=0.0)
        self.shape = _choice("shape", shape, ("linear", "parabolic"))
        if (start_roll_angle is None) == (start_diameter is None):
            raise ValueError("start_roll_angle, start_diameter: give exactly one of them")
        self.start_roll_angle = None if start_roll_angle is None else _real(
            "start_roll_angle", start_roll_angle, minimum=0.0)
        self.start_diameter = None if start_diameter is None else _real(
            "start_diameter", start_diameter, positive=True)

    def start_roll(self, gear):
        """Roll length (m) where the relief starts on ``gear``.

        Returns
        -------
        float
            m along the involute's string from the base circle.

        Examples
        --------
        >>> import gearcore
        >>> from gearcore.mesh import Relief
        >>> g = gearcore.paper_pair().pinion
        >>> round(Relief("tip", 1e-5, start_roll_angle=0.5).start_roll(g) / g.base_radius, 12)
        0.5
        """
        rb = gear.base_radius
        if self.start_roll_angle is not None:
            w = rb * self.start_roll_angle
        else:
            r = 0.5 * self.start_diameter
            if r < rb:
                raise ValueError(f"start_diameter: {self.start_diameter:g} m lies inside the base circle "
                                 f"(diameter {2 * rb:g} m)")
            w = math.sqrt(r * r - rb * rb)
        lo, hi = _form_roll(gear), _tip_roll(gear)
        if not lo < w < hi:
            raise ValueError(f"start_{'roll_angle' if self.start_roll_angle is not None else 'diameter'}: "
                             f"the relief must start on the active profile, between roll lengths "
                             f"{lo:.6g} and {hi:.6g} m (got {w:.6g} m)")
        return w

    def at_roll(self, gear, roll):
        """Depth of the relief (m) at the roll lengths ``roll`` (m) of ``gear``.

        Returns
        -------
        ndarray
            m, >= 0; 0 outside the relieved part of the profile.

        Examples
        --------
        >>> import gearcore
        >>> from gearcore.mesh import Relief
        >>> g = gearcore.paper_pair().pinion
        >>> r = Relief("tip", 1e-5, start_roll_angle=0.5)
        >>> float(r.at_roll(g, [g.base_radius * 0.5])[0])
        0.0
        """
        w = np.asarray(roll, dtype=float)
        ws = self.start_roll(gear)
        if self.kind == "tip":
            u = (w - ws) / (_tip_roll(gear) - ws)
        else:
            u = (ws - w) / (ws - _form_roll(gear))
        u = np.clip(u, 0.0, None)
        return self.amount * (u if self.shape == "linear" else u * u)

    def __repr__(self):
        start = (f"start_roll_angle={self.start_roll_angle:g}" if self.start_roll_angle is not None
                 else f"start_diameter={self.start_diameter:g}")
        return f"Relief({self.kind!r}, {self.amount:g}, {start}, shape={self.shape!r})"


def _tip_roll(gear):
    return math.sqrt(gear.tip_radius ** 2 - gear.base_radius ** 2)


def _form_roll(gear):
    return math.sqrt(max(gear.form_radius ** 2 - gear.base_radius ** 2, 0.0))


def relief_depth(reliefs, gear, roll):
    """Summed depth (m) of the reliefs of one gear at the roll lengths ``roll`` (m).

    Returns
    -------
    ndarray
        m, the same shape as ``roll``.

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh.modifications import relief_depth
    >>> float(relief_depth([], gearcore.paper_pair().pinion, [0.02])[0])
    0.0
    """
    out = np.zeros(np.shape(roll))
    for r in reliefs:
        out = out + r.at_roll(gear, roll)
    return out
