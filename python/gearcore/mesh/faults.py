# Tooth faults for the loaded tooth contact: a root crack (the energy method's reduced section of the
# cracked tooth) and a spall (lost contact length over part of the flank). Each changes the
# compliances of the pairs its tooth forms; loaded_contact.py applies them.
"""Root crack and spall of one tooth (docs/mesh_stiffness.md, section 16)."""

import math

import numpy as np

from .._internal.validate import choice as _choice
from .._internal.validate import integer as _integer
from .._internal.validate import real as _real

__all__ = ["Fault", "RootCrack", "Spall", "crack_geometry", "cracked_tooth_compliance"]

_PROFILE_POINTS = 4001
_GAUSS = np.polynomial.legendre.leggauss(96)


class Fault:
    """Base of the tooth faults: the gear ("pinion" or "gear") and the tooth (0-based, in meshing
    order: tooth c enters at the start of mesh cycle c)."""

    def __init__(self, gear, tooth):
        self.gear = _choice("gear", gear, ("pinion", "gear"))
        self.tooth = _integer("tooth", tooth, minimum=0)

    def _gear_of(self, pair):
        return pair.pinion if self.gear == "pinion" else pair.gear

    def check(self, pair):
        """ValueError (naming the parameter) if the fault does not fit the pair's gear.

        Returns
        -------
        None

        Examples
        --------
        >>> import gearcore
        >>> RootCrack("pinion", 0, 2e-3).check(gearcore.paper_pair())
        """
        g = self._gear_of(pair)
        if self.tooth >= g.teeth:
            raise ValueError(f"tooth: {self.tooth} is not a tooth of the {self.gear} ({g.teeth} teeth, 0-based)")

    def _where(self, valid, tooth, pair):
        return valid & (np.mod(tooth, self._gear_of(pair).teeth) == self.tooth)


def _profile(gear):
    """The right flank (x >= 0) of the tooth frame, root point to tip: y increasing, x(y)."""
    from .. import _core
    p = _core.gear_tooth_profile(gear.spec(), _PROFILE_POINTS)
    x = np.concatenate([p["fillet_x"], p["involute_x"][1:]])
    y = np.concatenate([p["fillet_y"], p["involute_y"][1:]])
    return x, y


def crack_geometry(gear, depth, angle_deg=75.0):
    """Where a root crack of ``depth`` (m) at ``angle_deg`` to the tooth centreline lies.

    The crack starts on the loaded flank's fillet at the 30 degree tangent (the critical section
    of ISO 6336-3, where the root stress peaks) and runs into the tooth and towards the root,
    direction (-sin v, -cos v) in the tooth frame (x across, y along the centreline outwards).

    Returns
    -------
    dict
        ``start`` (x, y) and ``tip`` (x, y) in m in the tooth frame, ``h_q`` the tip's distance from
        the centreline (m), ``y_top`` (m) where the flank's half thickness falls to h_q, ``y_root``.

    Examples
    --------
    >>> import gearcore
    >>> c = crack_geometry(gearcore.paper_pair().pinion, 3e-3)
    >>> bool(0 < c["h_q"] < c["start"][0])
    True
    """
    q = _real("depth", depth, positive=True)
    a = math.radians(_real("angle_deg", angle_deg, positive=True, maximum=90.0))
    x, y = _profile(gear)
    # Angle of the flank's tangent to the centreline along the fillet (root: ~90 deg, form: ~0).
    n_f = _PROFILE_POINTS
    t = np.degrees(np.arctan2(np.gradient(x[:n_f]), np.gradient(y[:n_f])))
    i = int(np.argmin(np.abs(np.abs(t) - 30.0)))
    sx, sy = float(x[i]), float(y[i])
    hq, ty = sx - q * math.sin(a), sy - q * math.cos(a)
    if hq <= 0.0:
        raise ValueError(f"depth: a crack of {q:g} m at {math.degrees(a):g} deg crosses the tooth centreline "
                         f"(at most {sx / math.sin(a):.4g} m)")
    if ty <= y[0]:
        raise ValueError(f"depth: a crack of {q:g} m at {math.degrees(a):g} deg reaches below the root circle, "
                         "into the gear body (use a larger angle_deg or a smaller depth)")
    # The flank thins towards the tip: y_top is where its half thickness x(y) falls to h_q.
    below = np.nonzero((y > sy) & (x <= hq))[0]
    if below.size:
        j = int(below[0])
        y_top = float(np.interp(hq, [x[j], x[j - 1]], [y[j], y[j - 1]]))
    else:
        y_top = float(y[-1])
    return {"start": (sx, sy), "tip": (float(hq), float(ty)), "h_q": float(hq), "y_top": y_top,
            "y_root": float(y[0])}


def cracked_tooth_compliance(gear, beta, depth, angle_deg=75.0, width=None):
    """Bending, shear and axial compliances (m/N) of a tooth with a root crack, loaded at the
    involute points ``beta`` (rad): the energy method's cantilever with the reduced section.

    Between the crack tip's height and the height where the flank's half thickness falls to the
    tip's distance h_q from the centreline, the material outside x = h_q (behind the crack) carries
    no load: the section runs from -x(y) to h_q, its centroid shifted by (h_q - x)/2 towards the
    unloaded side (which the moment arm takes into account). The change of each integral against
    the intact section is added to the core's intact compliances (the same fillet and involute).

    Returns
    -------
    dict of ndarray
        ``bending``, ``shear``, ``axial``, ``foundation`` (m/N; the foundation is unchanged).

    Examples
    --------
    >>> import gearcore
    >>> g = gearcore.paper_pair().pinion
    >>> c = cracked_tooth_compliance(g, [0.3], 4e-3)
    >>> bool(c["bending"][0] > 0)
    True
    """
    from .. import _core
    b = np.atleast_1d(np.asarray(beta, dtype=float))
    L = gear.face_width if width is None else _real("width", width, positive=True)
    out = _core.tooth_compliance(gear.spec(), np.ascontiguousarray(b), L)
    out = {k: np.array(v) for k, v in out.items()}
    geo = crack_geometry(gear, depth, angle_deg)
    x, y = _profile(gear)
    E, nu = gear.youngs_modulus, gear.poisson_ratio
    G = E / (2 * (1 + nu))
    rb, tb = gear.base_radius, gear.half_base_angle
    hq, y0 = geo["h_q"], geo["tip"][1]
    for n, bi in enumerate(b):
        xb = rb * ((bi + tb) * math.cos(bi) - math.sin(bi))
        yb = rb * ((bi + tb) * math.sin(bi) + math.cos(bi))
        y1 = min(geo["y_top"], yb)
        if y1 <= y0:
            continue
        node, wt = _GAUSS
        yy = 0.5 * (y1 - y0) * node + 0.5 * (y1 + y0)
        ww = 0.5 * (y1 - y0) * wt
        xx = np.interp(yy, y, x)
        cb, sb = math.cos(bi), math.sin(bi)
        terms = {}
        for name, right in (("intact", xx), ("cracked", np.minimum(xx, hq))):
            h = xx + right
            xc = 0.5 * (right - xx)
            arm = cb * (yb - yy) - (xb - xc) * sb
            inertia, area = h ** 3 * L / 12.0, h * L
            terms[name] = (np.sum(ww * arm ** 2 / (E * inertia)), np.sum(ww * 1.2 * cb * cb / (G * area)),
                           np.sum(ww * sb * sb / (E * area)))
        for k, name in enumerate(("bending", "shear", "axial")):
            out[name][n] += terms["cracked"][k] - terms["intact"][k]
    return out


class RootCrack(Fault):
    """A root crack on one tooth (see :func:`cracked_tooth_compliance`).

    Parameters
    ----------
    gear : {"pinion", "gear"}
    tooth : int
        0-based, in meshing order.
    depth : float
        Crack length (m) from its start on the fillet.
    angle_deg : float
        Angle between the crack and the tooth centreline (degrees, (0, 90]).

    Returns
    -------
    RootCrack

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import RootCrack, loaded_contact
    >>> r = loaded_contact(gearcore.paper_pair(), points=16, faults=[RootCrack("pinion", 0, 4e-3)])
    >>> r.cycles
    23
    """

    def __init__(self, gear, tooth, depth, angle_deg=75.0):
        super().__init__(gear, tooth)
        self.depth = _real("depth", depth, positive=True)
        self.angle_deg = _real("angle_deg", angle_deg, positive=True, maximum=90.0)

    def check(self, pair):
        super().check(pair)
        crack_geometry(self._gear_of(pair), self.depth, self.angle_deg)

    def apply(self, comp, hertz_a, valid, tooth, roll1, roll2, pair):
        g = self._gear_of(pair)
        hit = self._where(valid, tooth, pair)
        if hit.any():
            roll = (roll1 if self.gear == "pinion" else roll2)[hit]
            width = min(pair.pinion.face_width, pair.gear.face_width)
            c = cracked_tooth_compliance(g, roll / g.base_radius - g.half_base_angle, self.depth,
                                         self.angle_deg, width)
            for term in ("bending", "shear", "axial"):
                comp[f"{term}_{self.gear}"][hit] = c[term]
        return hertz_a

    def __repr__(self):
        return f"RootCrack({self.gear!r}, tooth={self.tooth}, depth={self.depth:g} m, angle={self.angle_deg:g} deg)"


class Spall(Fault):
    """A spall (or pit) on one tooth's flank: over its extent along the profile the contact loses
    ``width`` of its length across the face.

    The compliances that scale as 1/(contact length) (Hertz, bending, shear, axial) grow by
    L / (L - width) where the contact lies on the spall; the body's foundation is unchanged. The
    spall is taken deeper than the contact approach, so it never carries load.

    Parameters
    ----------
    gear : {"pinion", "gear"}
    tooth : int
    position : float
        Roll length (m) of the spall's centre on the flank (distance along the involute's string).
    length : float
        Extent along the profile (roll length, m).
    width : float
        Contact length lost across the face (m), below the contact width.

    Returns
    -------
    Spall

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import Spall
    >>> Spall("pinion", 3, 0.03, 0.004, 0.05).check(gearcore.paper_pair())
    """

    def __init__(self, gear, tooth, position, length, width):
        super().__init__(gear, tooth)
        self.position = _real("position", position, positive=True)
        self.length = _real("length", length, positive=True)
        self.width = _real("width", width, positive=True)

    def check(self, pair):
        super().check(pair)
        L = min(pair.pinion.face_width, pair.gear.face_width)
        if self.width >= L:
            raise ValueError(f"width: the spall ({self.width:g} m) must be narrower than the contact width ({L:g} m)")

    def factor(self, pair):
        """L / (L - width): the growth of the length-scaled compliances on the spall.

        Returns
        -------
        float

        Examples
        --------
        >>> import gearcore
        >>> Spall("pinion", 0, 0.03, 0.004, 0.07).factor(gearcore.paper_pair())
        2.0
        """
        L = min(pair.pinion.face_width, pair.gear.face_width)
        return L / (L - self.width)

    def apply(self, comp, hertz_a, valid, tooth, roll1, roll2, pair):
        roll = roll1 if self.gear == "pinion" else roll2
        hit = self._where(valid, tooth, pair) & (np.abs(np.where(valid, roll, np.inf) - self.position)
                                                 <= 0.5 * self.length)
        f = self.factor(pair)
        comp["hertz"] = np.where(hit, comp["hertz"] * f, comp["hertz"])
        for side in ("pinion", "gear"):
            for term in ("bending", "shear", "axial"):
                key = f"{term}_{side}"
                comp[key] = np.where(hit, comp[key] * f, comp[key])
        # The nonlinear Hertz law's L^0.8.
        return np.where(hit, hertz_a * f ** 0.8, hertz_a)

    def __repr__(self):
        return (f"Spall({self.gear!r}, tooth={self.tooth}, position={self.position:g} m, "
                f"length={self.length:g} m, width={self.width:g} m)")
