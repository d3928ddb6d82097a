# A Drivetrain (SI, bodies and elements) reduced to the nondimensional TrainModel at a speed: the rigid
# rotation taken out, the mesh deflections as coordinates, the loads, the transmission errors and the
# common excitation period of all meshes (issue 29).
"""The reduction of a :class:`gearcore.Drivetrain` to a :class:`gearcore.TrainModel`.

With x the bodies' coordinates, G_m the gradient of mesh m's compression (drivetrain.py) and
q_m = G_m x - e_m(t) its deflection, transmission error e_m included::

    M x'' + C_s x' + K_s x + sum_m G_m^T F_m = F(t),    F_m = c_m q_m' + k_m(t) f(q_m)

(C_s, K_s the shafts and bearings). The rigid-body modes N (null space of the matrices at the mean
mesh stiffness; C N = 0 is required) decouple in coordinates x = N r + Phi z with N^T M Phi = 0 and
G Phi = [I 0]: z holds the mesh compressions, then complement coordinates (body translations
preferred, then rotations, these as arcs r_1 theta at the first mesh's first base radius r_1). With z = Q + E(t), E = (e_1, ..., e_p, 0, ...)::

    Mz Q'' + Cz Q' + Kz Q + [I; 0] F = Phi^T F - Mz E'' - Cz E' - Kz E

(Mz = Phi^T M Phi, ...). Lengths are scaled by the first mesh's half backlash b_1 and time by
wn = sqrt(k_mean,1 / m_e,1), m_e,1 = 1 / sum(r_b^2 / I) over the first mesh's turning bodies. Speeds
come from the rigid rotation: ``rpm`` is the speed of the first mesh's first body; a mesh's frequency
is Z_a |w_a - w_frame| (w_frame the speed of the carrier either body sits on, else 0).
"""

import math
from fractions import Fraction

import numpy as np

from .._internal.validate import choice, real
from ..geometry.gear import GearPair
from ..mesh.energy_method import mesh_stiffness
from ..mesh.waveform import Stiffness
from .adhesion import Adhesion
from .loaded_mesh import loaded_mesh, te_fourier as _te_fourier
from .system import MOTOR_LAWS
from .train_matrices import MatrixTrain, coordinates, nondimensional
from .train_model import TrainModel

__all__ = ["TrainBuilder", "mesh_extras"]


def mesh_extras(t, a, b, stiffness, base_radii, pair, load, backlash, te_amplitude, phase, teeth, cycles=1,
                te_fourier=None):
    """Check add_mesh's nonlinear arguments: (stiffness, base_radii, fields of the mesh record)."""
    waveform = None
    if pair is not None:
        if not isinstance(pair, GearPair):
            raise ValueError(f"pair must be a gearcore.GearPair, got {type(pair).__name__}")
        if stiffness is None:
            load = pair.nominal_load if load is None else real("load", load, minimum=0.0)
            stiffness = mesh_stiffness(pair, load=load).to_stiffness()
        if base_radii is None:
            base_radii = (pair.pinion.base_radius, pair.gear.base_radius)
        if teeth is None:
            teeth = (pair.pinion.teeth, pair.gear.teeth)
    if stiffness is None:
        raise ValueError("stiffness (N/m) is required, or a pair to compute it from")
    if isinstance(stiffness, Stiffness):
        if not stiffness.mean > 0:
            raise ValueError("stiffness must have a positive mean")
        waveform = stiffness
    if base_radii is None:
        raise ValueError("base_radii (m) is required, or a pair to take them from")
    if backlash is not None:
        backlash = real("backlash", backlash, positive=True)
    te = real("te_amplitude", te_amplitude, minimum=0.0)
    ph = real("phase", phase)
    if teeth is not None:
        if not (isinstance(teeth, (tuple, list)) and len(teeth) == 2 and all(
                isinstance(z, int) and not isinstance(z, bool) and z >= 1 for z in teeth)):
            raise ValueError(f"teeth must be two positive integers (Z_a, Z_b), got {teeth!r}")
        teeth = tuple(teeth)
    if isinstance(cycles, bool) or not isinstance(cycles, (int, np.integer)) or not 1 <= cycles <= 10**6:
        raise ValueError(f"cycles must be an integer >= 1 (mesh cycles per waveform period), got {cycles!r}")
    return stiffness, base_radii, dict(waveform=waveform, backlash=backlash, te_amplitude=te, phase=ph,
                                       teeth=teeth, cycles=int(cycles), te_fourier=_te_fourier(te_fourier))


class TrainBuilder:
    """The nonlinear half of :class:`gearcore.Drivetrain`: loads, the excitation and :meth:`model`."""

    def _mesh_mass(self, a, b, ra, rb):
        """m_e = 1 / sum(r_b^2 / I) over the mesh's turning bodies (kg)."""
        s = sum(r * r / self._bodies[n].inertia for n, r in ((a, ra), (b, rb)) if "theta" in self._bodies[n].dofs)
        if s == 0.0:    # two translating bodies: the mesh's own mass along its line
            s = sum(1.0 / self._bodies[n].mass for n in (a, b))
        return 1.0 / s

    def add_load(self, body, *, torque=None, power=None, rated_speed_rpm=None, law="constant_power",
                 base_speed_rpm=None, adhesion=None, harmonic_torque=0.0):
        """A torque on ``body`` along the train's running direction (the rotation at which the first
        mesh's first body turns counter-clockwise): ``torque`` (N m, negative brakes), or a motor of
        ``power`` (W) following ``law`` ("constant_power" T = P / w, "constant_torque"
        T = P / w_base, "traction": the lesser of the two; w the body's speed, ``base_speed_rpm``
        its base speed, ``rated_speed_rpm`` the default base speed), or a wheel's ``adhesion`` braking
        with W R mu(s); with none of them, the load that balances the others (steady running, at
        most one). ``harmonic_torque`` (N m) adds T_h cos at the first mesh's frequency.

        Returns
        -------
        None

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.presets.drivetrain("two_stage")
        >>> t.add_load("motor", power=18.5e3, rated_speed_rpm=1480.0)
        >>> t.add_load("machine")
        """
        b = self._body(body, "body")
        if "theta" not in b.dofs:
            raise ValueError(f"body: {body!r} does not turn (dofs lack theta)")
        given = [v is not None for v in (torque, power, adhesion)]
        if sum(given) > 1:
            raise ValueError("give at most one of torque, power and adhesion")
        spec = {"body": body, "kind": "balance", "harmonic": real("harmonic_torque", harmonic_torque)}
        if torque is not None:
            spec.update(kind="torque", torque=real("torque", torque))
        elif power is not None:
            choice("law", law, MOTOR_LAWS)
            base = base_speed_rpm if base_speed_rpm is not None else rated_speed_rpm
            if law != "constant_power" and base is None:
                raise ValueError(f"base_speed_rpm (rpm) is required by law {law!r}")
            spec.update(kind="power", power=real("power", power, minimum=0.0), law=law,
                        base=None if base is None else real("base_speed_rpm", base, positive=True))
        elif adhesion is not None:
            if not isinstance(adhesion, Adhesion):
                raise ValueError("adhesion must be a gearcore.Adhesion")
            spec.update(kind="adhesion", torque=-adhesion.torque())
        elif any(s["kind"] == "balance" for s in self._loads):
            raise ValueError("body: only one load may balance the others (give torque, power or adhesion)")
        self._loads.append(spec)

    @classmethod
    def from_system(cls, system, contact=None, harmonics=None):
        """The one-pair drive ``system`` (a :class:`gearcore.GearSystem`) built with the builder: its
        :meth:`model` gives the equations of ``system.model`` (pinion and gear on bearings along the
        line of action for dof 3, rotations only for dof 1). With ``contact`` (a
        :class:`gearcore.mesh.LoadedContact`) the mesh takes its stiffness and transmission error
        from the loaded tooth contact instead (:func:`loaded_mesh`): the excitation period is then
        the contact's (one pinion revolution where the teeth differ), ``harmonics`` terms of the
        TE's Fourier series over it.

        Returns
        -------
        gearcore.Drivetrain

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_system(gearcore.presets.paper())
        >>> t.dofs
        ['pinion.y', 'pinion.theta', 'gear.y', 'gear.theta']
        """
        s = system
        t = cls("one pair")
        dofs = "y theta" if s.dof == 3 else "theta"
        t.add_body("pinion", mass=s.m1, inertia=s.I1, dofs=dofs)
        t.add_body("gear", mass=s.m2, inertia=s.I2, dofs=dofs)
        if s.dof == 3:
            t.add_bearing("pinion", ky=s.k1, cy=s.c1)
            t.add_bearing("gear", ky=s.k2, cy=s.c2)
        mesh = dict(stiffness=s.mesh_stiffness, te_amplitude=s.te_amplitude)
        if contact is not None:
            mesh = loaded_mesh(contact, harmonics)
            if mesh["teeth"] != (s.Z1, s.Z2):
                raise ValueError(f"contact: its pair has {mesh['teeth']} teeth, the system {(s.Z1, s.Z2)}")
            del mesh["teeth"]
        t.add_mesh("pinion", "gear", base_radii=(s.R1, s.R2), pressure_angle_deg=0.0,
                   backlash=s.backlash, damping_ratio=s.mesh_damping_ratio, teeth=(s.Z1, s.Z2), **mesh)
        # A harmonic mesh force F is the torques F R1 driving the pinion and F R2 braking the gear.
        h = s.harmonic_force
        if s.motor_torque is not None:
            t.add_load("pinion", torque=s.motor_torque, harmonic_torque=h * s.R1)
        else:
            t.add_load("pinion", power=s.motor_power, law=s.law, base_speed_rpm=s.base_speed_rpm,
                       harmonic_torque=h * s.R1)
        if s.load_torque is not None:
            t.add_load("gear", torque=-s.load_torque, harmonic_torque=-h * s.R2)
        elif s.adhesion is not None:
            t.add_load("gear", adhesion=s.adhesion, harmonic_torque=-h * s.R2)
        else:
            t.add_load("gear", harmonic_torque=-h * s.R2)
        return t

    def varied(self, name, value):
        """A copy with one number of a mesh or a load changed: ``name`` is ``"mesh<i>.<field>"``
        (field te_amplitude, backlash or phase; i from 1 in the order added) or ``"load<i>.<field>"``
        (torque, power or harmonic_torque, which that load must have). What a regime map's second
        axis varies.

        Returns
        -------
        gearcore.Drivetrain

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_system(gearcore.presets.paper())
        >>> t.varied("mesh1.te_amplitude", 2e-5)._meshes[0].te_amplitude
        2e-05
        """
        import copy
        import dataclasses
        import re

        hit = re.fullmatch(r"(mesh|load)([1-9][0-9]*)\.(\w+)", name) if isinstance(name, str) else None
        items = {"mesh": self._meshes, "load": self._loads}
        fields = {"mesh": ("te_amplitude", "backlash", "phase"), "load": ("torque", "power", "harmonic_torque")}
        if hit is None or int(hit[2]) > len(items[hit[1]]) or hit[3] not in fields[hit[1]]:
            raise ValueError(f"name must be 'mesh<i>.<{'|'.join(fields['mesh'])}>' or "
                             f"'load<i>.<{'|'.join(fields['load'])}>' of an existing mesh or load, got {name!r}")
        kind, i, field = hit[1], int(hit[2]) - 1, hit[3]
        t = copy.copy(self)
        t._meshes, t._springs, t._shafts, t._frames = list(self._meshes), list(self._springs), list(self._shafts), \
            dict(self._frames)
        t._loads = [dict(ld) for ld in self._loads]
        if kind == "mesh":
            v = real(name, value, positive=field == "backlash") if field != "phase" else real(name, value)
            if field == "te_amplitude" and v < 0:
                raise ValueError(f"{name} must be >= 0, got {v}")
            t._meshes[i] = dataclasses.replace(t._meshes[i], **{field: v})
        else:
            key = "harmonic" if field == "harmonic_torque" else field
            if key not in t._loads[i]:
                raise ValueError(f"{name}: load {i + 1} has no {field}")
            t._loads[i][key] = real(name, value, minimum=0.0 if field == "power" else None)
        return t

    def to_dict(self):
        """The train as plain, JSON-safe data: bodies, elements (name, stiffness, damping), meshes
        (their fields, waveforms as kind and params) and loads; what a regime map records.

        Returns
        -------
        dict

        Examples
        --------
        >>> import gearcore, json
        >>> d = gearcore.Drivetrain.from_system(gearcore.presets.paper()).to_dict()
        >>> sorted(d), len(json.dumps(d)) > 0
        (['bodies', 'elements', 'loads', 'meshes', 'name'], True)
        """
        import dataclasses

        def plain(v):
            if isinstance(v, Stiffness):
                return {"kind": v.kind, **{k: plain(p) for k, p in v.params.items()}}
            if isinstance(v, (np.ndarray, list, tuple)):
                return [plain(x) for x in v]
            return v.item() if isinstance(v, np.generic) else v
        return {"name": self.name,
                "bodies": [plain(dataclasses.asdict(b)) for b in self._bodies.values()],
                "elements": [[e, float(k), float(c)] for e, _, k, c in self._springs],
                "meshes": [{f.name: plain(getattr(m, f.name)) for f in dataclasses.fields(m)} for m in self._meshes],
                "loads": [dict(ld) for ld in self._loads]}

    @classmethod
    def from_matrices(cls, M, C, K, *, meshes, forces=None, labels=None, name="matrix train"):
        """A train written in matrix form (:class:`gearcore.model.train_matrices.MatrixTrain`):
        structural M, C, K (SI, meshes left out) and the meshes by their gradients.

        Returns
        -------
        gearcore.model.train_matrices.MatrixTrain

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_matrices([[1.0, 0], [0, 2.0]], [[0, 0], [0, 0]], [[0, 0], [0, 0]],
        ...     meshes=[dict(gradient=[1.0, 1.0], stiffness=1e8, order=20)])
        >>> t.excitation(600.0)["harmonics"]
        [1]
        """
        return MatrixTrain(M, C, K, meshes=meshes, forces=forces, labels=labels, name=name)

    # -- the reduction -----------------------------------------------------------------------------
    def _rigid(self, M, K):
        d = np.sqrt(np.diag(M))
        lam, V = np.linalg.eigh(0.5 * (K / np.outer(d, d) + (K / np.outer(d, d)).T))
        zero = lam < 1e-9 * max(1.0, abs(lam).max())
        return V[:, zero] / d[:, None]

    def _speeds(self, N, idx):
        """Running speed per unit speed of the first mesh's first body, per turning body."""
        if not self._meshes:
            raise ValueError("the drivetrain has no mesh (add_mesh first)")
        if N.shape[1] > 1:
            raise ValueError(f"the drivetrain has {N.shape[1]} rigid-body modes: model() needs at most one "
                             "(the train's rotation) to relate the speeds of its bodies")
        ref = self._meshes[0].a
        if N.shape[1] == 0:
            return self._gear_speeds(ref, idx)
        if (ref, "theta") not in idx or abs(N[idx[ref, "theta"], 0]) < 1e-12 * np.abs(N).max():
            raise ValueError(f"body {ref!r} (the first mesh's) does not turn in the rigid rotation")
        v = N[:, 0] / N[idx[ref, "theta"], 0]
        return {name: v[idx[name, "theta"]] for name, bd in self._bodies.items() if "theta" in bd.dofs}, v

    def _gear_speeds(self, ref, idx):
        """Speeds from the tooth counts (fixed axes: a train held to the ground has no rigid rotation;
        an external mesh turns the bodies' thetas oppositely, an internal one alike), shafts equal."""
        if self._frames:
            raise ValueError("a train on carriers needs its rigid rotation (a body free to turn) for its speeds")
        w, todo = {ref: 1.0}, [ref]
        while todo:
            a = todo.pop()
            links = [(y, 1.0) for x, y in self._shafts if x == a] + [(x, 1.0) for x, y in self._shafts if y == a]
            for m in self._meshes:
                if m.teeth is None or a not in (m.a, m.b) or "theta" not in self._bodies[m.a].dofs \
                        or "theta" not in self._bodies[m.b].dofs:
                    continue
                r = m.teeth[0] / m.teeth[1] if a == m.a else m.teeth[1] / m.teeth[0]
                links.append((m.b if a == m.a else m.a, r if m.internal else -r))
            for b, r in links:
                if b not in w:
                    w[b] = w[a] * r
                    todo.append(b)
        v = np.zeros(len(idx))
        for name, s in w.items():
            v[idx[name, "theta"]] = s
        return w, v

    def excitation(self, rpm):
        """The meshes' frequencies and their common period at ``rpm`` (the first mesh's first body).

        Returns
        -------
        dict
            ``mesh_frequencies`` (rad/s each), ``harmonics`` (waveform periods per common period:
            mesh cycles where ``cycles`` is 1), ``cycles`` (mesh cycles per waveform period, each mesh),
            ``frequency`` (rad/s, 2 pi / period_s), ``period_s`` (s), ``mesh_periods`` (the period in
            periods of the first mesh).

        Examples
        --------
        >>> import gearcore
        >>> gearcore.presets.drivetrain("two_stage").excitation(1480.0)["harmonics"]
        [79, 19]
        """
        rpm = real("rpm", rpm, positive=True)
        M, _, K = self.matrices()
        idx, _ = self._index()
        w, _ = self._speeds(self._rigid(M, K), idx)
        w_ref = 2.0 * math.pi * rpm / 60.0
        freqs = []
        for i, m in enumerate(self._meshes):
            if m.teeth is None:
                raise ValueError(f"teeth: mesh {i} ({m.a}-{m.b}) needs its tooth counts (teeth= or pair=)")
            frame = self._frames.get(m.a) or self._frames.get(m.b)
            if m.a not in w and m.b not in w:
                raise ValueError(f"teeth: mesh {i} ({m.a}-{m.b}) is not linked to the first mesh by teeth and shafts")
            rel = w[m.a] - (w[frame] if frame in w else 0.0) if m.a in w else None
            if rel is None:
                rel = w[m.b] - (w[frame] if frame in w else 0.0)
                freqs.append(m.teeth[1] * abs(rel) * w_ref)
            else:
                freqs.append(m.teeth[0] * abs(rel) * w_ref)
        if not freqs[0] > 0:
            raise ValueError("the first mesh does not turn relative to its frame")
        # The common period holds a whole number of each mesh's waveform periods (cycles mesh
        # cycles each: a pinion revolution where its teeth differ).
        cycles = [m.cycles for m in self._meshes]
        waves = [f / c for f, c in zip(freqs, cycles)]
        ratios = []
        for i, f in enumerate(waves):
            r = Fraction(f / waves[0]).limit_denominator(100000)
            if r == 0 or abs(float(r) - f / waves[0]) > 1e-9 * f / waves[0]:
                raise ValueError(f"teeth: mesh {i}'s frequency is not a ratio of small integers of the first's "
                                 f"({f / waves[0]!r}): the meshes have no common period")
            ratios.append(r)
        den = math.lcm(*(r.denominator for r in ratios))
        h = [int(r * den) for r in ratios]
        g = math.gcd(*h)
        h = [v // g for v in h]
        base = waves[0] / h[0]
        return {"mesh_frequencies": [float(f) for f in freqs], "harmonics": h, "cycles": cycles,
                "frequency": float(base), "period_s": float(2.0 * math.pi / base), "mesh_periods": h[0] * cycles[0]}

    def _coordinates(self, M, N, G, idx):
        return coordinates(M, N, G, list(self.dofs))

    def model(self, rpm, **overrides):
        """The nondimensional :class:`gearcore.TrainModel` at ``rpm`` (speed of the first mesh's
        first body), module docstring; ``overrides`` replace TrainModel arguments.

        Returns
        -------
        gearcore.TrainModel
            Coordinates: the mesh deflections (units of the first mesh's half backlash), then the
            complement; ``Omega`` the common excitation frequency over wn.

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.presets.drivetrain("two_stage")
        >>> t.add_load("motor", power=18.5e3)
        >>> t.add_load("machine")
        >>> m = t.model(1480.0)
        >>> m.n_meshes, m.labels[:2]
        (2, ['mesh pinion1-gear1', 'mesh pinion2-gear2'])
        """
        rpm = real("rpm", rpm, positive=True)
        M, C, K = self.matrices()
        idx, n = self._index()
        N = self._rigid(M, K)
        if N.size and np.abs(C @ N).max() > 1e-9 * max(np.abs(C).max(), 1e-300) * np.abs(N).max():
            raise ValueError("damping: C N != 0, the damping acts on the rigid-body motion (a shaft or "
                             "bearing damper without its spring, or damping to ground of a free body)")
        ex = self.excitation(rpm)
        speeds, v = self._speeds(N, idx)
        G = self._mesh_gradients(idx, n)
        Ks, Cs = K.copy(), C.copy()
        for m, g in zip(self._meshes, G):
            Ks -= m.stiffness * np.outer(g, g)
            Cs -= m.damping * np.outer(g, g)
        Phi, rest = self._coordinates(M, N, G, idx)
        # Rotations as arcs at the first mesh's first base radius, so that every coordinate is a
        # length in units of b_1 (a shaft's windup is then comparable with the mesh deflections).
        r1 = self._meshes[0].base_radii[0]
        Phi = Phi * np.array([1.0] * G.shape[0] + [1.0 / r1 if s.endswith("theta") else 1.0 for s in rest])
        m1 = self._meshes[0]
        me1 = self._mesh_mass(m1.a, m1.b, *m1.base_radii)
        w_ref = 2.0 * math.pi * rpm / 60.0
        F0, Fh = np.zeros(n), np.zeros(n)
        balance = None
        for ld in self._loads:
            j = idx[ld["body"], "theta"]
            s = math.copysign(1.0, v[j]) if v[j] != 0 else 1.0
            if ld["kind"] == "balance":
                balance = (j, s)
            elif ld["kind"] == "power":
                w = abs(speeds[ld["body"]]) * w_ref
                wb = None if ld["base"] is None else 2.0 * math.pi * ld["base"] / 60.0
                T = ld["power"] / (w if ld["law"] == "constant_power" else wb if ld["law"] == "constant_torque"
                                   else max(w, wb))
                F0[j] += s * T
            else:
                F0[j] += s * ld["torque"]
            Fh[j] += s * ld["harmonic"]
        if balance is not None:    # N^T F = 0: no acceleration of the rigid rotation
            j, s = balance
            F0[j] -= (v @ F0) / v[j]
        labels = [f"mesh {m.a}-{m.b}" for m in self._meshes] + rest
        kw = nondimensional(M, Cs, Ks, Phi, F0, Fh, self._meshes, ex["harmonics"], me1, ex["frequency"], labels,
                            cycles=ex["cycles"])
        kw.update(overrides)
        return TrainModel(**kw)

    def scales(self, rpm=None):
        """Units of the nondimensional quantities of :meth:`model` (as GearSystem.scales).

        Returns
        -------
        dict
            ``time`` 1/wn (s), ``frequency`` wn (rad/s), ``length`` b_1 (m), ``velocity`` b_1 wn
            (m/s), ``force`` b_1 k_mean,1 (N), ``stiffness`` k_mean,1 (N/m), ``mass`` m_e,1 (kg).

        Examples
        --------
        >>> import gearcore
        >>> gearcore.presets.drivetrain("two_stage").scales()["length"]
        1.0
        """
        m1 = self._meshes[0]
        b1 = m1.backlash if m1.backlash is not None else 1.0
        me1 = self._mesh_mass(m1.a, m1.b, *m1.base_radii)
        wn = math.sqrt(m1.stiffness / me1)
        return {"time": 1.0 / wn, "frequency": wn, "length": b1, "velocity": b1 * wn,
                "force": b1 * m1.stiffness, "stiffness": m1.stiffness, "mass": me1}
