# The matrix half of the train reduction (issue 29): the coordinates (mesh deflections, an
# M-orthogonal complement), the nondimensional TrainModel's arguments from M, C, K, the mesh
# gradients and the loads, and a train written in matrix form as the literature writes it.
"""Trains in matrix form: :class:`MatrixTrain` (``Drivetrain.from_matrices``) and the reduction's
linear algebra, shared with :meth:`gearcore.Drivetrain.model`."""

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .._internal.validate import real
from ..mesh.waveform import Stiffness
from .train_model import TrainModel

__all__ = ["MatrixTrain", "coordinates", "nondimensional"]


def coordinates(M, N, G, names):
    """Phi (n x (n - r)) with G Phi = [I 0] and N^T M Phi = 0, and the complement's names: unit
    coordinates chosen greedily, translations not moved by the rigid modes first, rotations last."""
    n, p = M.shape[0], G.shape[0]
    if np.linalg.matrix_rank(G, tol=1e-9 * np.abs(G).max()) < p:
        raise ValueError("meshes: their deflections are dependent (a closed loop of meshes): the "
                         "reduction needs one coordinate per mesh")
    rows = [G, (M @ N).T]
    scale = np.abs(N).max() if N.size else 1.0
    order = sorted(range(n), key=lambda j: (names[j].endswith("theta"),
                                            bool(N.size and np.abs(N[j]).max() > 1e-9 * scale), j))
    chosen = []
    for j in order:
        if p + len(chosen) + N.shape[1] == n:
            break
        e = np.zeros((1, n))
        e[0, j] = 1.0
        S = np.vstack(rows + [e])
        if np.linalg.matrix_rank(S, tol=1e-9 * np.abs(S).max()) == S.shape[0]:
            rows.append(e)
            chosen.append(j)
    S = np.vstack(rows[:1] + rows[2:] + rows[1:2])
    rhs = np.zeros((n, n - N.shape[1]))
    rhs[: n - N.shape[1]] = np.eye(n - N.shape[1])
    return np.linalg.solve(S, rhs), [names[j] for j in chosen]


def nondimensional(M, Cs, Ks, Phi, F0, Fh, meshes, harmonics, me1, frequency, labels, cycles=None):
    """TrainModel arguments of M x'' + Cs x' + Ks x + sum G^T F_m = F0 + Fh cos(h_1 w t) in the
    coordinates x = Phi z (meshes first): lengths in units of the first mesh's half backlash, time
    tau = wn t with wn = sqrt(k_mean,1 / me1); each mesh (stiffness, waveform, damping, backlash,
    te_amplitude, phase, te_fourier) with its TE forcing -E'' - A E' - B E split by powers of Omega.
    ``harmonics``: waveform periods per common period, each mesh; ``cycles``: mesh cycles per
    waveform period (default 1): the sinusoid te_amplitude and Fh run at the mesh frequency."""
    Mz, Cz, Kz = (Phi.T @ X @ Phi for X in (M, Cs, Ks))
    m1 = meshes[0]
    b1 = m1.backlash if m1.backlash is not None else 1.0
    k1 = m1.stiffness
    wn = math.sqrt(k1 / me1)
    Minv = np.linalg.inv(Mz)
    A = Minv @ Cz / wn
    B = Minv @ Kz / wn ** 2
    nz = Phi.shape[1]
    forcing = {}

    def add(order, part, power, vec):
        f = forcing.setdefault(order, {"order": order, "cos": np.zeros((3, nz)), "sin": np.zeros((3, nz))})
        f[part][power] += vec
    cycles = [1] * len(meshes) if cycles is None else cycles

    def excite(i, order, a, phase):
        # E = a cos(order W tau + phase) on coordinate i: -E'' - A E' - B E, split by powers of Omega.
        e = np.zeros(nz)
        e[i] = a
        for part, c in (("cos", math.cos(phase)), ("sin", -math.sin(phase))):
            add(order, part, 2, order * order * c * e)
            add(order, part, 0, -c * (B @ e))
        for part, c in (("cos", math.sin(phase)), ("sin", math.cos(phase))):
            add(order, part, 1, order * c * (A @ e))
    if np.any(Fh):
        add(harmonics[0] * cycles[0], "cos", 0, Minv @ (Phi.T @ Fh) / (b1 * wn ** 2))
    out = []
    for i, (m, k, cyc) in enumerate(zip(meshes, harmonics, cycles)):
        if m.te_amplitude:
            excite(i, k * cyc, m.te_amplitude / b1, cyc * m.phase)
        fourier = getattr(m, "te_fourier", None)
        if fourier is not None:
            # sum_h c_h cos(h x) + s_h sin(h x) = sum_h r_h cos(h x - atan2(s_h, c_h)), x the
            # waveform's phase k W tau + phase.
            for h, (ch, sh) in enumerate(zip(*fourier), start=1):
                if ch or sh:
                    excite(i, h * k, math.hypot(ch, sh) / b1, h * m.phase - math.atan2(sh, ch))
        wave = m.waveform.scaled(1.0 / k1) if m.waveform is not None else Stiffness.constant(m.stiffness / k1)
        out.append(dict(coordinate=i, stiffness=wave, damping=m.damping * wn / k1,
                        half_backlash=(m.backlash or b1) / b1, backlash=m.backlash is not None,
                        harmonic=k, phase=m.phase, gain=Minv[:, i] * me1))
    for f in forcing.values():
        scale = max(np.abs(f["cos"]).max(), np.abs(f["sin"]).max())
        f["cos"], f["sin"] = _clean(f["cos"], scale), _clean(f["sin"], scale)
    for d in out:
        d["gain"] = _clean(d["gain"], np.abs(d["gain"]).max())
    f0 = Minv @ (Phi.T @ F0) / (b1 * wn ** 2)
    return dict(A=_clean(A, np.abs(A).max()), B=_clean(B, np.abs(B).max()), f0=_clean(f0, np.abs(f0).max()),
                Omega=frequency / wn, meshes=out, forcing=[forcing[k] for k in sorted(forcing)], labels=labels)


def _clean(x, scale):
    """x with the projections' rounding noise (entries within 64 eps of the largest) made exact zeros:
    the zeros of a coupling pattern are then zeros, and the core evaluates the pair's shape with its
    compact kernel (a sine part of 1e-20 had kept it on the general one)."""
    x = np.array(x, dtype=float)
    x[np.abs(x) <= 64.0 * np.finfo(float).eps * scale] = 0.0
    return x


@dataclass(frozen=True)
class _MatrixMesh:
    gradient: np.ndarray
    stiffness: float
    waveform: object
    damping: float
    backlash: float
    te_amplitude: float
    phase: float
    order: Fraction
    mass: float


def _mesh(i, spec, M):
    w = f"meshes[{i}]"
    if not isinstance(spec, dict) or "gradient" not in spec or "stiffness" not in spec or "order" not in spec:
        raise ValueError(f"{w} must be a dict with gradient, stiffness and order (and optional backlash, "
                         "te_amplitude, damping or damping_ratio, phase, mass)")
    g = np.array(spec["gradient"], dtype=float)
    if g.shape != (M.shape[0],) or not np.all(np.isfinite(g)) or not np.any(g):
        raise ValueError(f"{w}.gradient must be {M.shape[0]} finite reals, not all 0")
    k = spec["stiffness"]
    wave = k if isinstance(k, Stiffness) else None
    k = wave.mean if wave is not None else real(f"{w}.stiffness", k, positive=True)
    mass = spec.get("mass")
    mass = 1.0 / float(g @ np.linalg.solve(M, g)) if mass is None else real(f"{w}.mass", mass, positive=True)
    c = real(f"{w}.damping", spec.get("damping", 0.0), minimum=0.0)
    if spec.get("damping_ratio") is not None:
        c = 2.0 * real(f"{w}.damping_ratio", spec["damping_ratio"], minimum=0.0) * math.sqrt(k * mass)
    b = spec.get("backlash")
    order = Fraction(real(f"{w}.order", spec["order"], positive=True)).limit_denominator(100000)
    return _MatrixMesh(g, k, wave, c, None if b is None else real(f"{w}.backlash", b, positive=True),
                       real(f"{w}.te_amplitude", spec.get("te_amplitude", 0.0), minimum=0.0),
                       real(f"{w}.phase", spec.get("phase", 0.0)), order, mass)


class MatrixTrain:
    """A train written as matrices, ``M x'' + C x' + K x + sum_m g_m F_m = F``: M, C, K (n x n, SI,
    the meshes left out), the meshes as dicts with ``gradient`` (d compression / dx, n reals),
    ``stiffness`` (N/m, a number or a :class:`gearcore.Stiffness`), ``order`` (mesh cycles per
    revolution of the reference shaft, whose speed ``rpm`` is), and optional ``backlash`` (half, m),
    ``te_amplitude`` (m), ``damping`` (N s/m) or ``damping_ratio`` (with ``mass``, the mesh's
    equivalent mass, default 1 / (g M^-1 g)), ``phase`` (rad); ``forces`` the constant generalized
    forces F (n). Built by :meth:`gearcore.Drivetrain.from_matrices`; every analysis takes it.

    Examples
    --------
    >>> import gearcore
    >>> t = gearcore.Drivetrain.from_matrices([[2e-3, 0], [0, 8e-3]], [[0, 0], [0, 0]], [[0, 0], [0, 0]],
    ...     meshes=[dict(gradient=[0.02, 0.04], stiffness=4e8, order=20, backlash=3e-5, damping_ratio=0.05)],
    ...     forces=[30.0, 60.0])
    >>> t.model(1500.0).n
    1
    """

    def __init__(self, M, C, K, *, meshes, forces=None, labels=None, name="matrix train"):
        self.name = name
        M, C, K = (np.array(X, dtype=float) for X in (M, C, K))
        n = M.shape[0] if M.ndim == 2 else 0
        for w, X in (("M", M), ("C", C), ("K", K)):
            if X.shape != (n, n) or n == 0 or not np.all(np.isfinite(X)) or not np.allclose(X, X.T):
                raise ValueError(f"{w} must be a finite symmetric n x n matrix, all three the same n")
        if np.any(np.linalg.eigvalsh(M) <= 0):
            raise ValueError("M must be positive definite")
        if not isinstance(meshes, (list, tuple)) or not meshes:
            raise ValueError("meshes must be a non-empty list of dicts")
        self._M, self._C, self._K = M, C, K
        self._meshes = [_mesh(i, s, M) for i, s in enumerate(meshes)]
        self._F = np.zeros(n) if forces is None else np.array(forces, dtype=float)
        if self._F.shape != (n,) or not np.all(np.isfinite(self._F)):
            raise ValueError(f"forces must be {n} finite reals")
        self.dofs = list(labels) if labels is not None else [f"q{i}" for i in range(n)]
        if len(self.dofs) != n:
            raise ValueError(f"labels must be {n} names")

    def matrices(self):
        """(M, C, K) with every mesh at its mean stiffness and its damping (SI).

        Returns
        -------
        (ndarray, ndarray, ndarray)

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_matrices([[1.0]], [[0.0]], [[1.0]], meshes=[dict(gradient=[1.0], stiffness=3.0, order=1)])
        >>> float(t.matrices()[2][0, 0])
        4.0
        """
        C, K = self._C.copy(), self._K.copy()
        for m in self._meshes:
            C += m.damping * np.outer(m.gradient, m.gradient)
            K += m.stiffness * np.outer(m.gradient, m.gradient)
        return self._M.copy(), C, K

    def excitation(self, rpm):
        """Mesh frequencies, harmonics and the common period at ``rpm`` (as Drivetrain.excitation).

        Returns
        -------
        dict

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_matrices([[1.0, 0], [0, 1.0]], [[0, 0], [0, 0]], [[0, 0], [0, 0]],
        ...     meshes=[dict(gradient=[1.0, 0], stiffness=1.0, order=23), dict(gradient=[0, 1.0], stiffness=1.0, order=11.5)])
        >>> t.excitation(60.0)["harmonics"]
        [2, 1]
        """
        w = 2.0 * math.pi * real("rpm", rpm, positive=True) / 60.0
        ratios = [m.order / self._meshes[0].order for m in self._meshes]
        den = math.lcm(*(r.denominator for r in ratios))
        h = [int(r * den) for r in ratios]
        g = math.gcd(*h)
        h = [v // g for v in h]
        freqs = [float(m.order) * w for m in self._meshes]
        base = freqs[0] / h[0]
        return {"mesh_frequencies": freqs, "harmonics": h, "frequency": base, "period_s": 2.0 * math.pi / base,
                "mesh_periods": h[0]}

    def scales(self):
        """Units of the nondimensional quantities (as Drivetrain.scales).

        Returns
        -------
        dict

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_matrices([[1.0]], [[0.0]], [[0.0]], meshes=[dict(gradient=[1.0], stiffness=4.0, order=1)])
        >>> t.scales()["frequency"]
        2.0
        """
        m1 = self._meshes[0]
        b1 = m1.backlash if m1.backlash is not None else 1.0
        wn = math.sqrt(m1.stiffness / m1.mass)
        return {"time": 1.0 / wn, "frequency": wn, "length": b1, "velocity": b1 * wn, "force": b1 * m1.stiffness,
                "stiffness": m1.stiffness, "mass": m1.mass}

    def model(self, rpm, **overrides):
        """The nondimensional :class:`gearcore.TrainModel` at ``rpm`` (the reduction of
        :meth:`gearcore.Drivetrain.model`; the forces F constant, rigid-body acceleration removed).

        Returns
        -------
        gearcore.TrainModel

        Examples
        --------
        >>> import gearcore
        >>> t = gearcore.Drivetrain.from_matrices([[1.0, 0], [0, 2.0]], [[0, 0], [0, 0]], [[0, 0], [0, 0]],
        ...     meshes=[dict(gradient=[1.0, 1.0], stiffness=1e8, order=20)])
        >>> t.model(1000.0).labels
        ['mesh 1']
        """
        ex = self.excitation(rpm)
        M, C, K = self.matrices()
        lam, V = np.linalg.eigh(_sym(M, K))
        N = np.linalg.solve(np.linalg.cholesky(M).T, V[:, lam < 1e-9 * max(1.0, abs(lam).max())])
        if N.size and np.abs(C @ N).max() > 1e-9 * max(np.abs(C).max(), 1e-300) * np.abs(N).max():
            raise ValueError("C: the damping acts on the rigid-body motion (C N != 0)")
        G = np.array([m.gradient for m in self._meshes])
        Phi, rest = coordinates(M, N, G, self.dofs)
        labels = [f"mesh {i + 1}" for i in range(len(self._meshes))] + rest
        kw = nondimensional(M, self._C, self._K, Phi, self._F, np.zeros_like(self._F), self._meshes,
                            ex["harmonics"], self._meshes[0].mass, ex["frequency"], labels)
        kw.update(overrides)
        return TrainModel(**kw)

    def __repr__(self):
        return f"MatrixTrain({self.name!r}: {len(self.dofs)} coordinates, {len(self._meshes)} meshes)"


def _sym(M, K):
    """L^-1 K L^-T (L the Cholesky factor of M): symmetric, its null space that of K."""
    L = np.linalg.cholesky(M)
    X = np.linalg.solve(L, np.linalg.solve(L, K).T)
    return 0.5 * (X + X.T)
