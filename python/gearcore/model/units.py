# SI views of nondimensional results: the scales of a GearSystem (time 1/wn, length b, force
# b k_mean) applied to a response (gearcore.simulate_system records the system on its result).
"""Physical units for results of a :class:`gearcore.GearSystem`: :class:`SIResponse` and the
static state (see docs/units.md)."""

import numpy as np

__all__ = ["SIResponse", "static_state"]


def static_state(model):
    """Static equilibrium of ``model`` under its mean load, at rest (nondimensional state).

    Parameters
    ----------
    model : gearcore.Model

    Returns
    -------
    ndarray (2*dof,)
        w3 = 1 + Pm / mean(kbar) (Pm / mean(kbar) without backlash) and, for dof=3, the bearing
        deflections w1 = -(me/m1) Pm / k11, w2 = (me/m2) Pm / k22 (0 where a support has no
        stiffness); all velocities 0. With constant stiffness and no excitation (Ea = Pa = 0)
        this is an exact equilibrium of the equations of docs/model.md.

    Examples
    --------
    >>> import gearcore
    >>> static_state(gearcore.Model(dof=1, Pm=0.2)).tolist()
    [1.2, 0.0]
    """
    if hasattr(model, "static_state"):   # a TrainModel
        return model.static_state()
    kmean = model.stiffness.mean
    w3 = model.Pm / kmean + (1.0 if model.backlash else 0.0)
    if model.dof == 1:
        return np.array([w3, 0.0])
    w1 = -model.mass_ratio1 * model.Pm / model.k11 if model.k11 > 0 else 0.0
    w2 = model.mass_ratio2 * model.Pm / model.k22 if model.k22 > 0 else 0.0
    return np.array([w1, 0.0, w2, 0.0, w3, 0.0])


class SIResponse:
    """SI view of a :class:`gearcore.SimulationResult` of a GearSystem at one speed.

    Computed from the nondimensional arrays and :attr:`gearcore.GearSystem.scales`; nothing is
    integrated again. Obtain it as ``gearcore.simulate(system, rpm=...).si`` (or ``gearcore.simulate_system(system, rpm).si``).

    Attributes
    ----------
    t : ndarray (N,)
        Time (s): tau / wn.
    q : ndarray (N,)
        Mesh deflection, the dynamic transmission error q = R1 th1 - R2 th2 + y1 - y2 - e(t) (m):
        b w3. ``q_um`` the same in micrometres.
    q_dot : ndarray (N,)
        dq/dt (m/s): b wn w3'.
    mesh_force : ndarray (N,)
        Mesh force F = k(t) g(q) + c_m q' (N): b k_mean times the nondimensional force.
    static_mesh_force : float
        Fm = me (R1 T1/I1 + R2 T2/I2) (N), the mesh force of static equilibrium (T1/R1 in steady
        running).
    y1, y2 : ndarray (N,) or None
        Bearing displacements of pinion and gear along the line of action (m), b w1, b w2
        (None for dof=1).
    bearing_force1, bearing_force2 : ndarray (N,) or None
        Support forces k1 y1 + c1 y1', k2 y2 + c2 y2' (N) (None for dof=1: rigid supports, which
        carry the mesh force itself).
    mesh_frequency : float
        w_mesh (rad/s); ``mesh_period`` 2 pi / w_mesh (s).
    scales : dict
        The scales used (:attr:`gearcore.GearSystem.scales`).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.presets.paper(), rpm=1200.0, transient=20, periods=4)
    >>> si = r.si
    >>> bool(abs(si.q_um[0] - r.y[0, 4] * r.system.backlash * 1e6) < 1e-9)
    True
    """

    def __init__(self, result, system, rpm):
        sc = system.scales
        self.scales = sc
        self.rpm = float(rpm)
        b, wn = sc["length"], sc["frequency"]
        dim = result.y.shape[1]
        self.t = result.t * sc["time"]
        self.q = result.y[:, dim - 2] * b
        self.q_um = self.q * 1e6
        self.q_dot = result.y[:, dim - 1] * sc["velocity"]
        self.mesh_force = result.force * sc["force"]
        self.static_mesh_force = system.mean_mesh_force(rpm)
        self.mesh_frequency = system.mesh_frequency(rpm)
        self.mesh_period = 2.0 * np.pi / self.mesh_frequency
        if dim == 6:
            self.y1, self.y2 = result.y[:, 0] * b, result.y[:, 2] * b
            self.bearing_force1 = system.k1 * self.y1 + system.c1 * result.y[:, 1] * b * wn
            self.bearing_force2 = system.k2 * self.y2 + system.c2 * result.y[:, 3] * b * wn
        else:
            self.y1 = self.y2 = self.bearing_force1 = self.bearing_force2 = None

    def __repr__(self):
        return (f"SIResponse(rpm={self.rpm:g}, {self.t.size} samples over {self.t[-1] - self.t[0]:.4g} s, "
                f"mesh force {self.mesh_force.min():.4g}..{self.mesh_force.max():.4g} N "
                f"(static {self.static_mesh_force:.4g} N), q {self.q_um.min():.4g}..{self.q_um.max():.4g} um)")
