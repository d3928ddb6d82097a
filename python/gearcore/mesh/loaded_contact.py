# Loaded tooth contact of a spur pair: at every mesh position the transmitted load is shared between
# the tooth pairs that can touch, from their energy-method compliances and their initial separations
# (extended-contact gaps, profile modifications, pitch and profile errors, faults), so that the load
# is carried and no pair pulls. The static transmission error, load shares and mesh stiffness follow.
"""Loaded tooth contact and static transmission error (docs/mesh_stiffness.md, section 13)."""

import math

import numpy as np

from .._internal.validate import choice as _choice
from .._internal.validate import integer as _integer
from .._internal.validate import real as _real
from ..geometry.gear import GearPair
from .modifications import Relief, relief_depth
from .pitch_errors import ToothErrors
from .contact_result import LoadedContact

__all__ = ["loaded_contact", "LoadedContact"]

_TERMS = ("bending", "shear", "axial", "foundation")


def _reliefs(name, value):
    items = tuple(value or ())
    for r in items:
        if not isinstance(r, Relief):
            raise ValueError(f"{name} must be a sequence of gearcore.mesh.Relief, got {r!r}")
    return items


def _errors(name, value, gear):
    if value is None:
        return None
    if not isinstance(value, ToothErrors):
        raise ValueError(f"{name} must be a gearcore.mesh.ToothErrors, got {value!r}")
    if value.teeth != gear.teeth:
        raise ValueError(f"{name}: has {value.teeth} teeth, the gear {gear.teeth}")
    return value


def _faults(value, pair):
    items = tuple(value or ())
    if not items:
        return ()
    from .faults import Fault
    for f in items:
        if not isinstance(f, Fault):
            raise ValueError(f"faults must be a sequence of gearcore.mesh faults (RootCrack, Spall), got {f!r}")
        f.check(pair)
    return items


def excitation_cycles(pair, pinion_varies, gear_varies):
    """Mesh cycles after which the mesh repeats: 1 for identical teeth, Z1 (a pinion revolution) when
    the pinion's teeth differ, Z2 when the gear's do, lcm(Z1, Z2) (the hunting period) when both do.

    Returns
    -------
    int
        Number of mesh periods in the excitation period.

    Examples
    --------
    >>> import gearcore
    >>> excitation_cycles(gearcore.paper_pair(), True, True)
    2760
    """
    z1, z2 = pair.pinion.teeth, pair.gear.teeth
    if pinion_varies and gear_varies:
        return z1 * z2 // math.gcd(z1, z2)
    return z1 if pinion_varies else (z2 if gear_varies else 1)


def loaded_contact(pair, load=None, points=360, *, pinion_relief=(), gear_relief=(), pinion_errors=None,
                   gear_errors=None, faults=(), extended_contact=True, lambda_pinion=1.0, lambda_gear=1.0,
                   hertz="constant", pair_stiffness=None, cycles=None):
    """Loaded tooth contact analysis of ``pair`` over its excitation period.

    At each position the pairs that can touch (those in the path of contact and, with
    ``extended_contact``, those outside it whose tip corner gap is finite) carry loads F_i with
    delta = g_i + (C F)_i + h(F_i) for every loaded pair, F_i >= 0 and no unloaded pair penetrated,
    sum F_i = load. g_i is the initial separation (extended-contact gap + reliefs + errors), C the
    energy method's compliances (the pair terms on the diagonal, the coupled foundations of eq. 21
    off it), h the Hertz term. The solution is unique (a strictly convex programme); it is found
    by enumerating the active sets of the few pairs, the first that satisfies all conditions.

    Parameters
    ----------
    pair : GearPair
    load : float, optional
        Force along the line of action (N), > 0; default ``pair.nominal_load``.
    points : int
        Positions per mesh cycle (>= 8).
    pinion_relief, gear_relief : sequence of Relief
        Profile modifications of each gear.
    pinion_errors, gear_errors : ToothErrors, optional
        Pitch and profile slope deviations of each gear.
    faults : sequence of RootCrack or Spall
        Tooth faults (gearcore.mesh.faults).
    extended_contact : bool
        Let pairs outside the theoretical path touch when the deflection closes their gap.
    lambda_pinion, lambda_gear : float
        Foundation coupling of double contact, eq. (21), in [0.5, 1].
    hertz : {"constant", "nonlinear"}
        The constant line-contact compliance of eq. (12), or the load-dependent law of Ma et al.,
        delta_h = 1.275 F^0.9 / (E^0.9 L^0.8) (E = 2 E1 E2 / (E1 + E2)).
    pair_stiffness : float, optional
        An idealised pair (N/m): every pair has this constant compliance 1/k (no Hertz, no
        foundation coupling); for closed-form checks.
    cycles : int, optional
        Mesh cycles to analyse; default the excitation period (:func:`excitation_cycles`).

    Returns
    -------
    LoadedContact

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import loaded_contact
    >>> r = loaded_contact(gearcore.paper_pair(), points=60)
    >>> bool(r.te.min() > 0)
    True
    """
    if not isinstance(pair, GearPair):
        raise ValueError("pair must be a gearcore GearPair")
    load = pair.nominal_load if load is None else _real("load", load, positive=True)
    if not load > 0.0:
        raise ValueError(f"load must be positive, got {load}")
    points = _integer("points", points, minimum=8, maximum=100000)
    lam1 = _real("lambda_pinion", lambda_pinion, minimum=0.5, maximum=1.0)
    lam2 = _real("lambda_gear", lambda_gear, minimum=0.5, maximum=1.0)
    hertz = _choice("hertz", hertz, ("constant", "nonlinear"))
    if not isinstance(extended_contact, (bool, np.bool_)):
        raise ValueError(f"extended_contact must be True or False, got {extended_contact!r}")
    k_pair = None if pair_stiffness is None else _real("pair_stiffness", pair_stiffness, positive=True)
    rel1 = _reliefs("pinion_relief", pinion_relief)
    rel2 = _reliefs("gear_relief", gear_relief)
    for r in rel1:
        r.start_roll(pair.pinion)
    for r in rel2:
        r.start_roll(pair.gear)
    err1 = _errors("pinion_errors", pinion_errors, pair.pinion)
    err2 = _errors("gear_errors", gear_errors, pair.gear)
    flt = _faults(faults, pair)
    if k_pair is not None and flt:
        raise ValueError("pair_stiffness: the idealised pair takes no faults (they change the energy method's terms)")
    varies1 = (err1 is not None and not err1.is_uniform) or any(f.gear == "pinion" for f in flt)
    varies2 = (err2 is not None and not err2.is_uniform) or any(f.gear == "gear" for f in flt)
    n_cyc = excitation_cycles(pair, varies1, varies2) if cycles is None else _integer("cycles", cycles, minimum=1)
    total = n_cyc * points
    if total > 2_000_000:
        raise ValueError(f"points: {points} positions x {n_cyc} mesh cycles = {total} exceed 2e6; use fewer points")

    from .. import _core
    spec1, spec2, cd = pair.pinion.spec(), pair.gear.spec(), pair._centre_arg()
    geo = _core.gear_pair_geometry(spec1, spec2, cd)
    sA, sE, pb, L = geo["path_start"], geo["path_end"], geo["base_pitch"], geo["line_of_action_length"]
    g1, g2 = geo["pinion"], geo["gear"]
    width = min(spec1["face_width"], spec2["face_width"])
    slots = int(math.ceil(geo["contact_ratio"] - 1e-12)) + 2

    t = np.arange(total) / points
    cyc = np.floor(t).astype(np.int64)
    s = t - cyc
    q = sA + (s[:, None] + np.arange(slots)[None, :] - 1.0) * pb          # (N, S)
    q = np.where(np.abs(q - sA) <= 1e-12 * pb, sA, q)
    q = np.where(np.abs(q - sE) <= 1e-12 * pb, sE, q)
    inside = (q >= sA) & (q < sE)
    roll1 = np.where(inside, q, np.nan)
    roll2 = np.where(inside, L - q, np.nan)
    gap = np.where(inside, 0.0, np.inf)
    if extended_contact:
        out = ~inside
        ext = _core.extended_contact_gaps(spec1, spec2, np.ascontiguousarray(q[out]), cd)
        before = q[out] < sA
        ga = np.where(before, ext["approach_gap"], ext["recess_gap"])
        ok = np.isfinite(ga)
        gap[out] = np.where(ok, np.maximum(ga, 0.0), np.inf)
        roll1[out] = np.where(before, ext["pinion_roll"], g1["tip_roll"])
        roll2[out] = np.where(before, g2["tip_roll"], ext["gear_roll"])
    valid = np.isfinite(gap)
    # Meshing index of each pair: slot 1 at cycle c is the pair that entered at its start (tooth c
    # of each gear in meshing order); a pair moves one slot up per cycle, so slot k holds c - k + 1.
    tooth = cyc[:, None] - np.arange(slots)[None, :] + 1

    # Compliances of every candidate pair (m/N).
    comp = {}
    for name, spec, gg, roll in (("pinion", spec1, g1, roll1), ("gear", spec2, g2, roll2)):
        beta = np.where(valid, roll, gg["tip_roll"]) / gg["base_radius"] - gg["half_angle_base"]
        c = _core.tooth_compliance(spec, np.ascontiguousarray(beta.ravel()), width)
        for term in _TERMS:
            comp[f"{term}_{name}"] = np.where(valid, c[term].reshape(beta.shape), 0.0)
    e_r = 2.0 * spec1["youngs_modulus"] * spec2["youngs_modulus"] / (spec1["youngs_modulus"] + spec2["youngs_modulus"])
    c_h = 4.0 / (math.pi * width) * ((1 - spec1["poisson_ratio"] ** 2) / spec1["youngs_modulus"]
                                     + (1 - spec2["poisson_ratio"] ** 2) / spec2["youngs_modulus"]) / 2.0
    comp["hertz"] = np.where(valid, c_h if hertz == "constant" else 0.0, 0.0)
    hertz_a = 1.275 / (e_r ** 0.9 * width ** 0.8) if hertz == "nonlinear" else 0.0
    hertz_a = np.where(valid, hertz_a, 0.0)
    for f in flt:
        # A fault changes the compliances of the pairs its tooth forms (and their Hertz law).
        hertz_a = f.apply(comp, hertz_a, valid, tooth, roll1, roll2, pair)

    # Initial separations (m).
    sep = np.where(valid, gap, np.inf)
    if rel1:
        sep = sep + np.where(valid, relief_depth(rel1, pair.pinion, np.where(valid, roll1, 0.0)), 0.0)
    if rel2:
        sep = sep + np.where(valid, relief_depth(rel2, pair.gear, np.where(valid, roll2, 0.0)), 0.0)
    for err, gg, roll in ((err1, g1, roll1), (err2, g2, roll2)):
        if err is not None:
            dev = err.deviation(tooth, np.where(valid, roll, 0.0), gg["form_roll"], gg["tip_roll"])
            sep = sep + np.where(valid, dev, 0.0)

    if k_pair is not None:
        diag = np.where(valid, 1.0 / k_pair, 0.0)
        kap1 = kap2 = 0.0
        hertz_a = np.zeros_like(diag)
    else:
        diag = sum(comp[k] for k in comp)
        kap1, kap2 = 1.0 / lam1 - 1.0, 1.0 / lam2 - 1.0
    cf1, cf2 = np.sqrt(comp["foundation_pinion"]), np.sqrt(comp["foundation_gear"])
    C = kap1 * cf1[:, :, None] * cf1[:, None, :] + kap2 * cf2[:, :, None] * cf2[:, None, :]
    idx = np.arange(slots)
    C[:, idx, idx] = diag

    F, delta, tangent = _share(C, sep, valid, hertz_a, load)
    return LoadedContact(pair, load, n_cyc, points, q, F, delta, tangent, sep, valid,
                         comp, {"extended_contact": bool(extended_contact), "lambda_pinion": lam1,
                                "lambda_gear": lam2, "hertz": hertz, "pair_stiffness": k_pair})


def _share(C, g, valid, hertz_a, W):
    """Load shares by enumeration of the active sets (at most 2^slots, batched over positions)."""
    N, S = g.shape
    F = np.full((N, S), np.nan)
    delta = np.full(N, np.nan)
    tangent = np.full(N, np.nan)
    todo = np.ones(N, dtype=bool)
    masks = sorted(range(1, 1 << S), key=lambda m: (bin(m).count("1"), m))
    gfin = np.where(valid, g, 0.0)
    scale = np.nanmax(np.where(valid, C[:, np.arange(S), np.arange(S)], np.nan)) * W
    nonlinear = bool(np.any(hertz_a > 0.0))
    for m in masks:
        act = np.array([(m >> i) & 1 for i in range(S)], dtype=bool)
        rows = np.nonzero(todo & np.all(valid[:, act], axis=1))[0]
        if rows.size == 0:
            continue
        Ca = C[rows][:, act][:, :, act]
        ga = gfin[rows][:, act]
        Fa, d, tan = _solve(Ca, ga, hertz_a[rows][:, act] if nonlinear else None, W)
        full = np.zeros((rows.size, S))
        full[:, act] = Fa
        cf = np.einsum("nij,nj->ni", C[rows], full)
        slack = gfin[rows] + cf - d[:, None]
        ok = np.all(np.isfinite(Fa), axis=1) & np.all(Fa >= -1e-11 * W, axis=1)
        tol = 1e-11 * (np.abs(d) + scale)
        inactive = valid[rows] & ~act[None, :]
        ok &= np.all(np.where(inactive, slack >= -tol[:, None], True), axis=1)
        hit = rows[ok]
        F[hit] = np.where(valid[hit], np.maximum(full[ok], 0.0), 0.0)
        delta[hit] = d[ok]
        tangent[hit] = tan[ok]
        todo[hit] = False
        if not todo.any():
            break
    if todo.any():
        raise ValueError("load: the load sharing between the tooth pairs has no solution at "
                         f"{int(todo.sum())} positions (separations larger than any deflection?)")
    return F, delta, tangent


def _solve(Ca, ga, ha, W):
    """delta = g + C F (+ a F^0.9), sum F = W on one active set, batched: loads, delta, dW/ddelta."""
    M, k, _ = Ca.shape
    ones = np.ones((M, k, 1))
    try:
        y = np.linalg.solve(Ca, ones)[..., 0]
        z = np.linalg.solve(Ca, ga[..., None])[..., 0]
    except np.linalg.LinAlgError:  # pragma: no cover - C is positive definite
        return np.full((M, k), np.nan), np.full(M, np.nan), np.full(M, np.nan)
    sy = y.sum(axis=1)
    d = (W + z.sum(axis=1)) / sy
    F = d[:, None] * y - z
    if ha is None:
        return F, d, sy
    # Hertz nonlinear in the load: Newton on the bordered system from the constant-Hertz start.
    floor = 1e-12 * W
    F = np.maximum(F, floor)
    d = d + np.mean(ha * F ** 0.9, axis=1)
    for _ in range(60):
        Fp = np.maximum(F, floor)
        r = np.einsum("nij,nj->ni", Ca, Fp) + ha * Fp ** 0.9 + ga - d[:, None]
        J = Ca + np.einsum("ni,ij->nij", 0.9 * ha * Fp ** -0.1, np.eye(k))
        Jinv1 = np.linalg.solve(J, ones)[..., 0]
        Jr = np.linalg.solve(J, r[..., None])[..., 0]
        # Solve J dF - dd 1 = -r, sum dF = W - sum F.
        dd = (W - Fp.sum(axis=1) + Jr.sum(axis=1)) / Jinv1.sum(axis=1)
        dF = dd[:, None] * Jinv1 - Jr
        F = Fp + dF
        d = d + dd
        if np.all(np.abs(dF) <= 1e-13 * W + 1e-15 * np.abs(F)):
            break
    bad = np.any(F < floor * 0.5, axis=1) & (k > 0)
    Fp = np.maximum(F, floor)
    r = np.einsum("nij,nj->ni", Ca, Fp) + ha * Fp ** 0.9 + ga - d[:, None]
    J = Ca + np.einsum("ni,ij->nij", 0.9 * ha * Fp ** -0.1, np.eye(k))
    tan = np.linalg.solve(J, ones)[..., 0].sum(axis=1)
    conv = np.max(np.abs(r), axis=1) <= 1e-9 * np.abs(d)
    F = np.where((conv & ~bad)[:, None], F, np.nan)
    return F, d, tan
