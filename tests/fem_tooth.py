# Finite-element oracle of the tooth compliance: a 2-D elastic model of one tooth (trochoid fillet,
# involute, tip) on its gear body (an annulus clamped at the bore), meshed by gmsh, solved by scikit-fem.
"""Independent finite-element check of the potential-energy tooth compliance.

The energy method (``docs/mesh_stiffness.md`` section 3) models a tooth as a non-uniform
Timoshenko cantilever clamped on the root circle (bending + shear + axial) and adds the body's
deflection by Sainsot et al.'s fitted formula (foundation). Here the same tooth, with the body as
a full annulus from the bore radius to the root circle, is solved as a 2-D continuum: linear
elasticity, plane stress by default (the energy method uses E as printed), quadratic triangles.

What the FE deflection includes, and what it must not:

* The bore is clamped (a rigid shaft), the only support, so the deflection contains the tooth,
  its fillet and the whole body: the counterpart of bending + shear + axial + foundation.
* The Hertzian contact zone is excluded by how the load is applied. A load on the profile has a
  logarithmically singular local (Flamant) field whose size in 2-D depends on the patch and on the
  reference point; the energy method treats it separately (its constant Hertz term). Instead the
  unit force is applied as a body force over a thin band across the whole tooth section at the
  height of the contact point, with its resultant along the contact normal and its line of action
  through the contact point (a uniform part plus a radial part linear across the section: the
  plane-section load of beam theory). The sections below the band carry exactly the force and
  moment of the contact load, the tooth above it is unloaded, and nothing is singular. The
  compliance is the work-conjugate displacement, f.u / |F|^2, i.e. the band's load-weighted mean
  displacement along the line of action.
* The 2-D model has unit thickness; the compliance of a face width L is the 2-D one divided by L.

The tooth shape comes from ``mesh_reference.RefGear`` (pure Python), not from the compiled core.
Units: SI (m, N, Pa, rad).
"""

import math
import signal

import numpy as np

import mesh_reference as mr

__all__ = ["ToothFEM", "cantilever_compliance", "contact_betas"]


def _lame(E, nu, plane):
    mu = E / (2.0 * (1.0 + nu))
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    if plane == "stress":
        lam = 2.0 * lam * mu / (lam + 2.0 * mu)
    elif plane != "strain":
        raise ValueError("plane: 'stress' or 'strain'")
    return lam, mu


def contact_betas(pair, gear_index, count):
    """Load angles beta (rad) of ``count`` contacts evenly spread over the path of contact of
    ``pair`` (a :class:`gearcore.GearPair`) on the pinion (``gear_index`` 0) or the gear (1)."""
    g = pair.pinion if gear_index == 0 else pair.gear
    rg = mr.RefGear.from_gear(g)
    s = np.linspace(pair.path_start, pair.path_end, count)
    roll = s if gear_index == 0 else pair.line_of_action_length - s
    return roll / rg.rb - rg.theta_b


class ToothFEM:
    """FE model of one tooth on its body, assembled and factorised once for many load positions.

    Parameters
    ----------
    gear : gearcore.Gear
        The gear (its face width, bore radius, E and nu are used).
    h_tooth : float
        Element size (m) on and near the tooth.
    h_body : float
        Element size (m) far from the tooth.
    plane : {"stress", "strain"}
        Plane stress (default) or plane strain.
    profile_points : int
        Points per fillet and per involute on each flank (spline interpolated).
    body : bool
        True (default): the tooth on the annulus, clamped at the bore. False: the tooth alone,
        clamped on the chord between its two root points (y = y_D), the energy method's cantilever;
        the difference of the two is the body's (foundation) deflection as Sainsot et al. define it.
    crack : (depth, angle_deg), optional
        A root crack in the loaded (right) flank's fillet, as a slit: from the fillet point where
        the flank's tangent makes 30 degrees with the centreline, ``depth`` (m) along the direction
        (-sin v, -cos v), v = angle_deg from the centreline. The slit is a thin wedge whose mouth
        spans the two fillet samples beside the start (about depth/40 wide) and whose faces meet
        at the crack tip; the mesh is refined to ``h_tooth``/8 along it.
    """

    def __init__(self, gear, h_tooth, h_body, plane="stress", profile_points=60, body=True, crack=None):
        import gmsh
        from skfem import MeshTri

        self.g = mr.RefGear.from_gear(gear)
        g = self.g
        self.width = gear.face_width
        self.plane = plane

        # Right flank in the tooth frame (x across, y along the centreline), root point to tip.
        gam = np.linspace(math.pi / 2.0, g.alpha, profile_points)
        fil = np.array([g.fillet_real(t) for t in gam])
        tau_tip = g.beta_at_radius(g.ra)
        tau = np.linspace(g.tau_c, tau_tip, profile_points)
        inv = np.array([g.involute_real(t) for t in tau])
        slit = None
        if crack is not None:
            slit = self._crack_slit(crack, profile_points)

        # gmsh's interruptible mode sets SIGINT to SIG_DFL and (4.15) never restores it: a later
        # Ctrl-C would kill the process instead of raising KeyboardInterrupt. Keep Python's handler.
        sigint = signal.getsignal(signal.SIGINT)
        gmsh.initialize(interruptible=False)
        try:
            gmsh.option.setNumber("General.Terminal", 0)
            gmsh.option.setNumber("General.NumThreads", 1)
            gmsh.model.add("tooth")
            geo = gmsh.model.geo
            centre = geo.addPoint(0.0, 0.0, 0.0)

            def polar(r, phi):   # phi from the +y axis towards +x
                return geo.addPoint(r * math.sin(phi), r * math.cos(phi), 0.0)

            def pts_of(arr, sign):
                return [geo.addPoint(sign * x, y, 0.0) for x, y in arr]

            crack_curves = []
            if slit is None:
                right_f = pts_of(fil, 1.0)
                c_fr = [geo.addSpline(right_f)]
                form = right_f[-1]
            else:
                lo, tip_xy, hi = slit
                below = pts_of(lo, 1.0)
                above = pts_of(hi, 1.0)
                right_f = below   # right_f[0] is the root point
                ct = geo.addPoint(tip_xy[0], tip_xy[1], 0.0)
                crack_curves = [geo.addLine(below[-1], ct), geo.addLine(ct, above[0])]
                c_fr = [geo.addSpline(below)] + crack_curves + [geo.addSpline(above)]
                form = above[-1]
            right_i = [form] + pts_of(inv[1:], 1.0)
            left_f = pts_of(fil, -1.0)
            left_i = [left_f[-1]] + pts_of(inv[1:], -1.0)
            c_ir = geo.addSpline(right_i)
            c_tip = geo.addCircleArc(right_i[-1], centre, left_i[-1])
            c_il = geo.addSpline(left_i[::-1])
            c_fl = geo.addSpline(left_f[::-1])
            tooth_curves = c_fr + [c_ir, c_tip, c_il, c_fl]
            if body:
                # Root circle the long way round, left root point to right one, in arcs < pi.
                tf = g.theta_f
                phis = np.linspace(2.0 * math.pi - tf, tf, 5)
                root_pts = [left_f[0]] + [polar(g.rf, p) for p in phis[1:-1]] + [right_f[0]]
                root = [geo.addCircleArc(root_pts[i], centre, root_pts[i + 1]) for i in range(4)]
                outer = geo.addCurveLoop(tooth_curves + root)
                bore_pts = [polar(g.r_int, p) for p in np.linspace(0.0, 2.0 * math.pi, 5)[:-1]]
                bore = [geo.addCircleArc(bore_pts[i], centre, bore_pts[(i + 1) % 4]) for i in range(4)]
                geo.addPlaneSurface([outer, geo.addCurveLoop(bore)])
            else:
                chord = geo.addLine(left_f[0], right_f[0])
                geo.addPlaneSurface([geo.addCurveLoop(tooth_curves + [chord])])
            geo.synchronize()

            # Fine on the tooth, growing with the distance from it; the body's deformation under the
            # tooth spans a few tooth heights, hence the slow growth.
            fd = gmsh.model.mesh.field
            dist = fd.add("Distance")
            fd.setNumbers(dist, "CurvesList", tooth_curves)
            fd.setNumber(dist, "Sampling", 400)
            thr = fd.add("Threshold")
            fd.setNumber(thr, "InField", dist)
            fd.setNumber(thr, "SizeMin", h_tooth)
            fd.setNumber(thr, "SizeMax", h_body)
            fd.setNumber(thr, "DistMin", 0.5 * g.m)
            fd.setNumber(thr, "DistMax", 0.5 * g.m + 10.0 * h_body)
            background = thr
            if crack_curves:
                # The crack tip's singular field needs small elements along the slit.
                dc = fd.add("Distance")
                fd.setNumbers(dc, "CurvesList", crack_curves)
                fd.setNumber(dc, "Sampling", 400)
                tc = fd.add("Threshold")
                fd.setNumber(tc, "InField", dc)
                fd.setNumber(tc, "SizeMin", h_tooth / 8.0)
                fd.setNumber(tc, "SizeMax", h_body)
                fd.setNumber(tc, "DistMin", 0.25 * h_tooth)
                fd.setNumber(tc, "DistMax", 4.0 * h_tooth)
                background = fd.add("Min")
                fd.setNumbers(background, "FieldsList", [thr, tc])
            fd.setAsBackgroundMesh(background)
            for opt in ("Mesh.MeshSizeExtendFromBoundary", "Mesh.MeshSizeFromPoints",
                        "Mesh.MeshSizeFromCurvature"):
                gmsh.option.setNumber(opt, 0)
            gmsh.model.mesh.generate(2)
            tags, coords, _ = gmsh.model.mesh.getNodes()
            _, tri_nodes = gmsh.model.mesh.getElementsByType(2)
        finally:
            gmsh.finalize()
            signal.signal(signal.SIGINT, sigint)

        index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
        index[tags.astype(np.int64)] = np.arange(tags.size)
        p = coords.reshape(-1, 3)[:, :2].T.copy()
        t = index[tri_nodes.astype(np.int64)].reshape(-1, 3).T.copy()
        used = np.unique(t)   # drop the centre point and any node not in a triangle
        remap = np.full(p.shape[1], -1, dtype=np.int64)
        remap[used] = np.arange(used.size)
        y_root = g.fillet_real(math.pi / 2.0)[1]
        if body:
            clamp = lambda x: np.hypot(x[0], x[1]) < g.r_int * (1.0 + 1e-9)  # noqa: E731
        else:
            clamp = lambda x: np.abs(x[1] - y_root) < 1e-9 * g.m  # noqa: E731
        # Only the tooth carries the band load: the body (radius < r_f) never lies in the band.
        self.solver = _PlaneFEM(MeshTri(p[:, used], remap[t]), g.E, g.nu, plane, clamp,
                                lambda x, y: np.hypot(x, y) > g.rf)
        self.n_dofs = self.solver.n_dofs
        self.n_elements = self.solver.n_elements

    def _crack_slit(self, crack, profile_points):
        """(fillet points root -> mouth, crack tip (x, y), fillet points mouth -> form circle) of the
        slit, from the reference fillet (independent of the package's crack model)."""
        g = self.g
        depth, angle = float(crack[0]), math.radians(float(crack[1]))
        gam = np.linspace(math.pi / 2.0, g.alpha, 40 * profile_points)
        fil = np.array([g.fillet_real(t) for t in gam])
        slope = np.degrees(np.arctan2(np.gradient(fil[:, 0]), np.gradient(fil[:, 1])))
        i = int(np.argmin(np.abs(np.abs(slope) - 30.0)))
        start = fil[i]
        tip = start + depth * np.array([-math.sin(angle), -math.cos(angle)])
        # The mouth: the fillet samples about depth/80 either side of the start.
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(fil, axis=0).T))])
        half = depth / 80.0
        i_lo = int(np.searchsorted(arc, arc[i] - half))
        i_hi = int(np.searchsorted(arc, arc[i] + half))
        step = max(1, (40 * profile_points) // profile_points)
        n = fil.shape[0]
        lo = fil[sorted(set(range(0, i_lo, step)) | {i_lo})]
        hi = fil[sorted(set(range(i_hi, n, step)) | {n - 1})]
        if tip[0] <= 0.0 or tip[1] <= fil[0, 1]:
            raise ValueError("crack: the slit leaves the tooth")
        return lo, tip, hi

    def compliance_2d(self, beta, band=None):
        """Compliance (m^2/N, per unit thickness) along the contact normal for a unit force with
        its line of action through the involute point ``beta``, applied as a plane-section band
        load of thickness ``band`` (m, default 0.1 module) centred at the contact height."""
        g = self.g
        band = 0.1 * g.m if band is None else float(band)
        qx, qy = g.involute_real(beta)
        return self.solver.band_compliance(qx, qy, beta, band)

    def compliance(self, betas, band=None):
        """Compliances (m/N) of the face width for the load angles ``betas`` (rad)."""
        return np.array([self.compliance_2d(b, band) for b in np.atleast_1d(betas)]) / self.width


class _PlaneFEM:
    """Plane linear elasticity on a triangle mesh with quadratic elements, clamped where
    ``clamp(x)`` holds on the boundary, factorised once; band loads as described in the module."""

    def __init__(self, mesh, E, nu, plane, clamp, loadable):
        import scipy.sparse.linalg as spla
        from skfem import Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector, condense
        from skfem.helpers import ddot, sym_grad, trace

        lam, mu = _lame(E, nu, plane)
        self.mesh = mesh
        self.basis = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
        self._scalar = Basis(mesh, ElementTriP1(), intorder=4)   # same quadrature points
        self._loadable = loadable

        @BilinearForm
        def elasticity(u, v, w):
            eps_u, eps_v = sym_grad(u), sym_grad(v)
            return 2.0 * mu * ddot(eps_u, eps_v) + lam * trace(eps_u) * trace(eps_v)

        K = elasticity.assemble(self.basis)
        facets = mesh.facets_satisfying(clamp, boundaries_only=True)
        if facets.size == 0:
            raise RuntimeError("fem_tooth: no clamped boundary found")
        fixed = self.basis.get_dofs(facets).all()
        Kc, _, _, self._free = condense(K, np.zeros(K.shape[0]), D=fixed)
        self._lu = spla.splu(Kc.tocsc())
        self.n_dofs = K.shape[0]
        self.n_elements = mesh.t.shape[1]

    def band_compliance(self, qx, qy, beta, band):
        """f.u (m^2/N per unit thickness) for a unit force -(cos beta, sin beta) whose line of
        action passes through (qx, qy), spread over the band |y - qy| <= band/2 of the loadable
        region as a uniform part plus a y part linear in x (a plane-section load)."""
        from skfem import Functional, LinearForm

        nx, ny = -math.cos(beta), -math.sin(beta)

        def ind(w):
            x, y = w.x
            return ((np.abs(y - qy) <= 0.5 * band) & self._loadable(x, y)).astype(float)

        m = {}
        for name, f in (("A0", lambda x, y: 1.0 + 0 * x), ("A1", lambda x, y: x),
                        ("A2", lambda x, y: x * x), ("B1", lambda x, y: y)):
            m[name] = Functional(lambda w, f=f: ind(w) * f(*w.x)).assemble(self._scalar)
        # The discrete moments are those of the quadrature, so the assembled load has exactly the
        # resultant n and zero moment about Q: a_x A0 = n_x; a_y A0 + c A1 = n_y;
        # a_y (A1 - qx A0) + c (A2 - qx A1) - a_x (B1 - qy A0) = 0.
        ax = nx / m["A0"]
        mat = np.array([[m["A0"], m["A1"]], [m["A1"] - qx * m["A0"], m["A2"] - qx * m["A1"]]])
        rhs = np.array([ny, ax * (m["B1"] - qy * m["A0"])])
        ay, c = np.linalg.solve(mat, rhs)

        @LinearForm
        def load(v, w):
            k = ind(w)
            return k * ax * v[0] + k * (ay + c * w.x[0]) * v[1]

        f = load.assemble(self.basis)
        u = np.zeros(self.n_dofs)
        u[self._free] = self._lu.solve(f[self._free])
        return float(f @ u)


def cantilever_compliance(length, height, load_height, beta, E, nu, h, plane="stress", band=None,
                          load_x=None):
    """FE compliance (m^2/N, unit thickness) of a rectangular cantilever x in [-height/2, height/2],
    y in [0, length], clamped at y = 0, under the band load of a unit force at angle ``beta``
    through the point (``load_x``, load_height), default the surface point x = height/2.
    Structured mesh of size about ``h``."""
    from skfem import MeshTri

    nx_, ny_ = max(2, round(height / h)), max(2, round(length / h))
    mesh = MeshTri.init_tensor(np.linspace(-height / 2, height / 2, nx_ + 1),
                               np.linspace(0.0, length, ny_ + 1))
    fem = _PlaneFEM(mesh, E, nu, plane, lambda x: np.abs(x[1]) < 1e-12 * length,
                    lambda x, y: np.ones_like(x, dtype=bool))
    band = 2.0 * h if band is None else band
    return fem.band_compliance(height / 2 if load_x is None else load_x, load_height, beta, band)
