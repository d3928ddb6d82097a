# The nondimensional model of any gear train (issue 29): n coordinates, the first ones mesh deflections,
# linear coupling matrices, one dead zone and one stiffness waveform per mesh; validated, immutable.
"""The nondimensional train model :class:`TrainModel`.

State ``y = [q0, q0', q1, q1', ...]`` (interleaved), time tau, common excitation period 2 pi / Omega::

    q'' = -A q' - B q - sum_m gain_m F_m + f0 + sum_h (fc_h cos(k_h Omega tau) + fs_h sin(k_h Omega tau))
    F_m = damping_m q_{i_m}' + kbar_m(harmonic_m Omega tau + phase_m) f_m(q_{i_m})
    f_m(w) = w - beta_m (w > beta_m), 0 (|w| <= beta_m), w + beta_m (w < -beta_m); f_m(w) = w without backlash

Each harmonic's amplitudes are kept as three parts scaling with Omega^0, Omega^1 and Omega^2
(fc_h = c0 + Omega c1 + Omega^2 c2, the same for fs_h), so that :meth:`TrainModel.replace` with a new
Omega is exact: a transmission error enters through the stiffness (Omega^0), the damping (Omega^1)
and the inertia (Omega^2) of the train.
"""

import numpy as np

from .. import _core
from .._internal.validate import integer, real
from ..mesh.waveform import Stiffness

__all__ = ["TrainModel"]

_MESH_KEYS = ("coordinate", "stiffness", "damping", "half_backlash", "backlash", "harmonic", "phase", "gain")


def _matrix(name, value, n):
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an {n} x {n} matrix of reals") from None
    if a.shape != (n, n):
        raise ValueError(f"{name} must be an {n} x {n} matrix, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    a.setflags(write=False)
    return a


def _vec(name, value, n):
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a list of {n} reals") from None
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be {n} finite reals, got shape {a.shape}")
    a.setflags(write=False)
    return a


def _mesh(i, spec, n):
    name = f"meshes[{i}]"
    if not isinstance(spec, dict):
        raise ValueError(f"{name} must be a dict with keys {', '.join(_MESH_KEYS)}")
    unknown = set(spec) - set(_MESH_KEYS)
    if unknown:
        raise ValueError(f"{name}: unknown key(s) {', '.join(sorted(unknown))}")
    if "coordinate" not in spec or "gain" not in spec:
        raise ValueError(f"{name} needs a coordinate and a gain")
    m = {"coordinate": integer(f"{name}.coordinate", spec["coordinate"], minimum=0, maximum=n - 1)}
    k = spec.get("stiffness", Stiffness.constant(1.0))
    if not isinstance(k, Stiffness):
        raise ValueError(f"{name}.stiffness must be a gearcore.Stiffness, got {type(k).__name__}")
    m["stiffness"] = k
    m["damping"] = real(f"{name}.damping", spec.get("damping", 0.0), minimum=0.0)
    bl = spec.get("backlash", True)
    if not isinstance(bl, (bool, np.bool_)):
        raise ValueError(f"{name}.backlash must be True or False, got {bl!r}")
    m["backlash"] = bool(bl)
    m["half_backlash"] = real(f"{name}.half_backlash", spec.get("half_backlash", 1.0), positive=True)
    m["harmonic"] = integer(f"{name}.harmonic", spec.get("harmonic", 1), minimum=1, maximum=10**6)
    m["phase"] = real(f"{name}.phase", spec.get("phase", 0.0))
    m["gain"] = _vec(f"{name}.gain", spec["gain"], n)
    return m


def _harmonic(i, spec, n):
    name = f"forcing[{i}]"
    if not isinstance(spec, dict) or "order" not in spec:
        raise ValueError(f"{name} must be a dict with an order and cos/sin parts")
    unknown = set(spec) - {"order", "cos", "sin"}
    if unknown:
        raise ValueError(f"{name}: unknown key(s) {', '.join(sorted(unknown))}")
    h = {"order": integer(f"{name}.order", spec["order"], minimum=1, maximum=10**6)}
    for part in ("cos", "sin"):
        v = spec.get(part, np.zeros((3, n)))
        try:
            a = np.array(v, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name}.{part} must be 3 rows (Omega^0, ^1, ^2) of {n} reals") from None
        if a.shape == (n,):
            a = np.vstack([a, np.zeros(n), np.zeros(n)])
        if a.shape != (3, n) or not np.all(np.isfinite(a)):
            raise ValueError(f"{name}.{part} must be 3 rows (Omega^0, ^1, ^2) of {n} finite reals, "
                             f"got shape {a.shape}")
        a.setflags(write=False)
        h[part] = a
    return h


class TrainModel:
    """The nondimensional model of a gear train (module docstring).

    ``TrainModel(*, A, B, meshes, Omega=1.0, f0=None, forcing=(), labels=None)``

    Parameters
    ----------
    A, B : array_like (n, n)
        Damping and stiffness matrices of the coordinates, the meshes' own left out (per unit tau).
    meshes : list of dict
        One per mesh: ``coordinate`` (its deflection's index i_m), ``stiffness`` (a
        :class:`gearcore.Stiffness`, nondimensional), ``damping``, ``half_backlash`` (beta_m),
        ``backlash`` (bool), ``harmonic`` (cycles of the stiffness per period, integer >= 1),
        ``phase`` (rad), ``gain`` (n reals: how the mesh force enters each equation).
    Omega : float
        Excitation frequency: the period is 2 pi / Omega (nondimensional time).
    f0 : array_like (n,), optional
        Constant forcing (default 0).
    forcing : list of dict
        Harmonics ``{"order": k, "cos": (3, n), "sin": (3, n)}``: rows the parts scaling with
        Omega^0, Omega^1, Omega^2 (a single row of n is the Omega^0 part).
    labels : list of str, optional
        Names of the coordinates (default ``q0, q1, ...``).

    Examples
    --------
    A one-mesh train is the torsional paper model:

    >>> import gearcore
    >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], f0=[0.1], Omega=1.2,
    ...                         meshes=[dict(coordinate=0, damping=0.05, gain=[1.0])])
    >>> m.dim, m.n_meshes, round(m.period, 6)
    (2, 1, 5.235988)
    """

    __slots__ = ("_n", "_A", "_B", "_f0", "_meshes", "_forcing", "_Omega", "_labels", "_core_cache")

    def __init__(self, *, A, B, meshes, Omega=1.0, f0=None, forcing=(), labels=None):
        try:
            n = len(A)
        except TypeError:
            raise ValueError("A must be an n x n matrix") from None
        if n < 1:
            raise ValueError("A must have at least one row (one coordinate)")
        self._n = n
        self._A = _matrix("A", A, n)
        self._B = _matrix("B", B, n)
        self._f0 = _vec("f0", np.zeros(n) if f0 is None else f0, n)
        if not isinstance(meshes, (list, tuple)) or not meshes:
            raise ValueError("meshes must be a non-empty list of dicts")
        self._meshes = tuple(_mesh(i, s, n) for i, s in enumerate(meshes))
        coords = [m["coordinate"] for m in self._meshes]
        if len(set(coords)) != len(coords):
            raise ValueError(f"meshes: two meshes share a coordinate ({coords})")
        if not isinstance(forcing, (list, tuple)):
            raise ValueError("forcing must be a list of dicts")
        self._forcing = tuple(_harmonic(i, s, n) for i, s in enumerate(forcing))
        self._Omega = real("Omega", Omega, positive=True)
        if labels is None:
            labels = [f"q{i}" for i in range(n)]
        if not isinstance(labels, (list, tuple)) or len(labels) != n or not all(isinstance(s, str) for s in labels):
            raise ValueError(f"labels must be {n} strings")
        if len(set(labels)) != n:
            raise ValueError("labels must be distinct")
        self._labels = tuple(labels)
        self._core_cache = None

    # -- read-only views -------------------------------------------------------------------------
    n = property(lambda self: self._n, doc="Number of coordinates (the state has 2 n entries).")
    A = property(lambda self: self._A, doc="Damping matrix of the coordinates (n x n, read-only).")
    B = property(lambda self: self._B, doc="Stiffness matrix of the coordinates (n x n, read-only).")
    f0 = property(lambda self: self._f0, doc="Constant forcing (n, read-only).")
    Omega = property(lambda self: self._Omega, doc="Excitation frequency; the period is 2 pi / Omega.")
    labels = property(lambda self: list(self._labels), doc="Names of the coordinates.")

    @property
    def meshes(self):
        """The meshes, as a list of dicts (copies; see the class docstring)."""
        return [dict(m) for m in self._meshes]

    @property
    def forcing(self):
        """The harmonics, as a list of dicts with their Omega^0, ^1, ^2 parts."""
        return [dict(h) for h in self._forcing]

    @property
    def n_meshes(self):
        """Number of meshes."""
        return len(self._meshes)

    @property
    def dim(self):
        """Length of the state vector, 2 n."""
        return 2 * self._n

    @property
    def period(self):
        """The common excitation period 2 pi / Omega (nondimensional time)."""
        return 2.0 * np.pi / self._Omega

    @property
    def state_labels(self):
        """Names of the state's entries: each coordinate and its derivative (``name'``)."""
        return [s for q in self._labels for s in (q, q + "'")]

    @property
    def jacobian_trace(self):
        """The constant trace of the Jacobian, -trace(A) - sum_m gain_m[i_m] damping_m: the sum of
        the Lyapunov exponents."""
        return float(-np.trace(self._A) - sum(m["gain"][m["coordinate"]] * m["damping"] for m in self._meshes))

    def harmonics(self):
        """The forcing at this Omega: ``[(k, fc, fs), ...]`` with fc, fs of length n.

        Returns
        -------
        list of (int, ndarray, ndarray)

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], Omega=2.0, meshes=[dict(coordinate=0, gain=[1.0])],
        ...                         forcing=[dict(order=1, cos=[[0.0], [0.0], [0.5]])])
        >>> float(m.harmonics()[0][1][0])      # 0.5 Omega^2
        2.0
        """
        w = np.array([1.0, self._Omega, self._Omega ** 2])
        return [(h["order"], w @ h["cos"], w @ h["sin"]) for h in self._forcing]

    def linear_matrices(self):
        """(A_eff, B_eff): the damping and stiffness of the train with every mesh in permanent
        contact at its mean stiffness, q'' = -A_eff q' - B_eff q + forcing.

        Returns
        -------
        (ndarray, ndarray)
            n x n each.

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], meshes=[dict(coordinate=0, damping=0.1, gain=[1.0])])
        >>> [float(M[0, 0]) for M in m.linear_matrices()]
        [0.1, 1.0]
        """
        A, B = np.array(self._A), np.array(self._B)
        for m in self._meshes:
            A[:, m["coordinate"]] += m["gain"] * m["damping"]
            B[:, m["coordinate"]] += m["gain"] * m["stiffness"].mean
        return A, B

    # -- the compiled model ----------------------------------------------------------------------
    @property
    def _core(self):
        if self._core_cache is None:
            if not hasattr(_core, "TrainParams"):
                raise RuntimeError("this build of gearcore's core has no general train model "
                                   "(_core.TrainParams): rebuild the core")
            p = _core.TrainParams()
            p.n = self._n
            p.A = self._A.ravel().tolist()
            p.B = self._B.ravel().tolist()
            p.f0 = self._f0.tolist()
            hs = []
            for k, fc, fs in self.harmonics():
                h = _core.TrainHarmonic()
                h.order, h.cos, h.sin = int(k), fc.tolist(), fs.tolist()
                hs.append(h)
            p.forcing = hs
            ms = []
            for m in self._meshes:
                c = _core.TrainMesh()
                c.coordinate, c.damping = m["coordinate"], m["damping"]
                c.half_backlash, c.backlash = m["half_backlash"], m["backlash"]
                c.harmonic, c.phase, c.gain = m["harmonic"], m["phase"], m["gain"].tolist()
                ms.append(c)
            p.meshes = ms
            p.Omega = self._Omega
            object.__setattr__(self, "_core_cache", _core.Model(p, [m["stiffness"]._core for m in self._meshes]))
        return self._core_cache

    def rhs_at(self, tau, y):
        """dy/dtau at time ``tau`` and state ``y``, each mesh's contact branch decided from the state.

        Returns
        -------
        ndarray
            dy/dtau, shape (2 n,).

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], meshes=[dict(coordinate=0, gain=[1.0])])
        >>> m.rhs_at(0.0, [1.5, 0.0]).shape
        (2,)
        """
        y = np.asarray(y, dtype=float)
        if y.shape != (self.dim,):
            raise ValueError(f"y must have {self.dim} entries, got shape {y.shape}")
        return np.asarray(self._core.rhs_at(float(tau), y.tolist()))

    def rhs(self, tau, y, mode=None):
        """:meth:`rhs_at` (the branches always come from the state; ``mode`` must be None), for the
        code written for :class:`gearcore.Model`.

        Returns
        -------
        ndarray

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], meshes=[dict(coordinate=0, gain=[1.0])])
        >>> m.rhs(0.0, [1.5, 0.0]).shape
        (2,)
        """
        if mode is not None:
            raise ValueError("mode: a TrainModel decides each mesh's contact branch from the state")
        return self.rhs_at(tau, y)

    def static_state(self):
        """The rest state with every mesh in contact at its mean stiffness and the constant forcing
        only: B_eff q = f0 + sum_m s_m gain_m kmean_m beta_m (beta_m 0 without backlash; s_m the sign
        of the mesh's deflection under the load without backlash: its loaded flank), velocities 0.

        Returns
        -------
        ndarray (2 n,)

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], f0=[0.2], meshes=[dict(coordinate=0, gain=[1.0])])
        >>> m.static_state().tolist()
        [1.2, 0.0]
        """
        _, B = self.linear_matrices()
        # Each mesh in contact on the flank its mean load presses: the sign of its deflection without
        # backlash (a reversed stage of a train runs on the back flank, q < -beta).
        q = np.linalg.solve(B, self._f0)
        rhs = np.array(self._f0)
        for m in self._meshes:
            if m["backlash"]:
                side = -1.0 if q[m["coordinate"]] < 0 else 1.0
                rhs += side * m["gain"] * m["stiffness"].mean * m["half_backlash"]
        y = np.zeros(self.dim)
        y[0::2] = np.linalg.solve(B, rhs)
        return y

    # -- copies, comparison, serialisation -------------------------------------------------------
    def _kwargs(self):
        return dict(A=self._A, B=self._B, f0=self._f0, Omega=self._Omega, labels=list(self._labels),
                    meshes=[dict(m) for m in self._meshes], forcing=[dict(h) for h in self._forcing])

    def replace(self, **changes):
        """A copy with some arguments changed, e.g. ``model.replace(Omega=1.2)`` (exact: the forcing's
        Omega^1 and Omega^2 parts follow).

        Returns
        -------
        gearcore.TrainModel

        Examples
        --------
        >>> import gearcore
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], meshes=[dict(coordinate=0, gain=[1.0])])
        >>> m.replace(Omega=1.5).Omega
        1.5
        """
        kw = self._kwargs()
        unknown = set(changes) - set(kw)
        if unknown:
            raise ValueError(f"unknown TrainModel parameter(s): {', '.join(sorted(unknown))}; "
                             f"known: {', '.join(kw)}")
        kw.update(changes)
        return TrainModel(**kw)

    def to_dict(self):
        """Every argument as plain, JSON-safe data (stiffnesses as their kind and params).

        Returns
        -------
        dict

        Examples
        --------
        >>> import gearcore, json
        >>> m = gearcore.TrainModel(A=[[0.0]], B=[[0.0]], meshes=[dict(coordinate=0, gain=[1.0])])
        >>> json.loads(json.dumps(m.to_dict()))["meshes"][0]["stiffness"]["kind"]
        'constant'
        """
        def plain(v):
            if isinstance(v, Stiffness):
                return {"kind": v.kind, **{k: plain(p) for k, p in v.params.items()}}
            if isinstance(v, (np.ndarray, list, tuple)):
                return np.asarray(v, dtype=float).tolist()
            if isinstance(v, (np.floating, np.integer)):
                return v.item()
            return v
        kw = self._kwargs()
        return {"n": self._n, "A": plain(kw["A"]), "B": plain(kw["B"]), "f0": plain(kw["f0"]),
                "Omega": self._Omega, "labels": list(self._labels),
                "meshes": [{k: plain(v) for k, v in m.items()} for m in kw["meshes"]],
                "forcing": [{k: plain(v) for k, v in h.items()} for h in kw["forcing"]]}

    def __reduce__(self):
        return (_rebuild, (self._kwargs(),))

    def __eq__(self, other):
        if not isinstance(other, TrainModel):
            return NotImplemented
        if (self._n, self._Omega, self._labels, len(self._meshes), len(self._forcing)) != \
                (other._n, other._Omega, other._labels, len(other._meshes), len(other._forcing)):
            return False
        if not all(np.array_equal(a, b) for a, b in ((self._A, other._A), (self._B, other._B),
                                                      (self._f0, other._f0))):
            return False
        for a, b in zip(self._meshes + self._forcing, other._meshes + other._forcing):
            if a.keys() != b.keys() or not all(
                    np.array_equal(a[k], b[k]) if isinstance(a[k], np.ndarray) else a[k] == b[k] for k in a):
                return False
        return True

    __hash__ = None

    def __setattr__(self, name, value):
        if hasattr(self, "_core_cache"):
            raise AttributeError("TrainModel is immutable: use replace()")
        object.__setattr__(self, name, value)

    def __repr__(self):
        return (f"TrainModel({self._n} coordinates, {len(self._meshes)} meshes, Omega={self._Omega:.6g}, "
                f"labels={list(self._labels)})")


def _rebuild(kw):
    return TrainModel(**kw)
