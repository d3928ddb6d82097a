# The gradients of a drivetrain's springs (shafts, bearings, meshes): d(deflection)/d(coordinates) as
# {coordinate index: coefficient}, as small classes rather than closures so that a Drivetrain pickles
# (regime maps send it to Dask workers).
"""Deflection gradients of the elements of :class:`gearcore.Drivetrain`."""

import math

import numpy as np

__all__ = ["ShaftGradient", "BearingGradient", "MeshGradient", "mesh_gradient"]


class ShaftGradient:
    """Torsion of a shaft: theta_a - theta_b."""

    def __init__(self, a, b):
        self.a, self.b = a, b

    def __call__(self, idx):
        return {idx[self.a, "theta"]: 1.0, idx[self.b, "theta"]: -1.0}


class BearingGradient:
    """A bearing's spring along ``axis`` on the ground, or on body ``on`` at the pin
    r (cos phi, sin phi) from its centre (the carrier's rotation moves the pin by theta z x r)."""

    def __init__(self, body, axis, on=None, r=0.0, phi=0.0):
        self.body, self.axis, self.on, self.r, self.phi = body, axis, on, r, phi

    def __call__(self, idx):
        g = {}
        body, axis, on = self.body, self.axis, self.on
        if (body, axis) in idx:
            g[idx[body, axis]] = 1.0
        if on is not None:
            if (on, axis) in idx:
                g[idx[on, axis]] = g.get(idx[on, axis], 0.0) - 1.0
            if axis != "theta" and (on, "theta") in idx:
                arm = -self.r * math.sin(self.phi) if axis == "x" else self.r * math.cos(self.phi)
                g[idx[on, "theta"]] = g.get(idx[on, "theta"], 0.0) - arm
        return g


class MeshGradient:
    """A mesh's compression along its line of action (drivetrain module docstring)."""

    def __init__(self, mesh):
        self.mesh = mesh

    def __call__(self, idx):
        return mesh_gradient(self.mesh, idx)


def mesh_gradient(m, idx):
    """d delta / d q of mesh ``m`` as {coordinate index: coefficient} (drivetrain module docstring).

    Returns
    -------
    dict
        {coordinate index: coefficient (m per m, or m per rad for a rotation)}.

    Examples
    --------
    >>> from types import SimpleNamespace as NS
    >>> m = NS(a="p", b="g", position_angle_deg=0.0, pressure_angle_deg=0.0, side=1, base_radii=(0.1, 0.2),
    ...        internal=False)
    >>> mesh_gradient(m, {("p", "theta"): 0, ("g", "theta"): 1})
    {0: 0.1, 1: 0.2}
    """
    psi, alpha = math.radians(m.position_angle_deg), math.radians(m.pressure_angle_deg)
    e = np.array([math.cos(psi), math.sin(psi)])
    ep = np.array([-e[1], e[0]])
    n = math.cos(alpha) * ep + m.side * math.sin(alpha) * e
    g = {}

    def add(body, dof, v):
        if (body, dof) in idx:
            g[idx[body, dof]] = g.get(idx[body, dof], 0.0) + v

    for body, sign in ((m.a, 1.0), (m.b, -1.0)):
        add(body, "x", sign * n[0])
        add(body, "y", sign * n[1])
    ra, rb = m.base_radii
    add(m.a, "theta", ra)
    add(m.b, "theta", -rb if m.internal else rb)
    return g
