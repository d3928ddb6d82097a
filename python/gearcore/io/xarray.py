# Labelled results: every gearcore result as an xarray.Dataset (named dimensions, `units` and
# `long_name` on coordinates and variables, status as strings), and the short repr of each result.
"""xarray views of gearcore results and their one-paragraph summaries.

xarray is imported only when a conversion is asked for, so gearcore imports without it. Every
result class has ``to_xarray()`` and a short ``repr``, which delegate here. Units follow the CF
conventions' spelling: ``"1"`` for a nondimensional quantity (lengths in units of the half backlash
b, times in units of 1/wn, forces in units of b k_mean; docs/units.md), SI otherwise.
"""

import sys

import numpy as np

from .._internal.result import register_views
from ..analysis.sweep import STATUS
from ..model.labels import parameter_units
# The helpers every converter shares, under the names this module's converters use.
from .xarray_common import NONDIM as _NONDIM
from .xarray_common import json_text as _json
from .xarray_common import param_coord as _param_coord
from .xarray_common import state_coord as _state_coord
from .xarray_common import var as _var
from .xarray_common import xr as _xr
# The other results' converters and reprs, here so that ResultMixin finds every one in this module.
from .xarray_analyses import (basins_to_xarray, census_to_xarray, continuation_to_xarray,  # noqa: F401
                              mesh_stiffness_to_xarray, summary_of_analysis)
from .results import save as save_result  # noqa: F401  (the results' .save)

__all__ = ["simulation_to_xarray", "bifurcation_to_xarray", "regime_map_to_xarray",
           "dynamic_factor_to_xarray", "lyapunov_to_xarray", "floquet_to_xarray",
           "open_regime_map", "summary", "parameter_units"]

# The status names of the core (gearcore.analysis.sweep.STATUS: ok, diverged, failed), as a tuple.
_STATUS = tuple(str(s) for s in STATUS)


def _strings(a):
    return np.asarray(a, dtype=object).astype(str)


def _contact_var(dims, contact):
    return (dims, np.asarray(contact, dtype=np.int8),
            {"units": _NONDIM, "long_name": "contact branch", "flag_values": [-1, 0, 1],
             "flag_meanings": "back_flank separated drive_flank"})


def simulation_to_xarray(result):
    """A :class:`gearcore.SimulationResult` as an ``xarray.Dataset``.

    Parameters
    ----------
    result : gearcore.SimulationResult

    Returns
    -------
    xarray.Dataset
        Dimensions ``time`` (the uniform samples), ``sample`` (the Poincare samples, one per
        recorded mesh period) and ``state``. Coordinates ``time`` (tau, nondimensional) and
        ``state`` (names). Variables ``y`` (time, state), ``force``, ``contact`` (flag codes with
        ``flag_meanings``), ``poincare`` (sample, state), ``y_final`` (state). For a result of
        :func:`gearcore.simulate_system` also the SI coordinate ``time_s`` (s) and the variables
        ``q`` (m), ``mesh_force`` (N) and, for dof=3, ``bearing_force1``/``bearing_force2`` (N).
        Attributes: ``status`` ("ok" or "diverged"), ``message``, ``model``, ``settings`` and
        ``stats`` (JSON).

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), transient=10, periods=4,
    ...                       method="dop853")
    >>> ds = r.to_xarray()
    >>> ds["y"].dims, ds["time"].attrs["units"]
    (('time', 'state'), '1')
    """
    xr = _xr()
    dim = result.y.shape[1]
    coords = {
        "time": ("time", result.t, {"units": _NONDIM, "long_name": "nondimensional time tau = wn t"}),
        "state": _state_coord(dim, getattr(result, "model", None)),
    }
    data = {
        "y": _var(("time", "state"), result.y, _NONDIM, "state (displacements / b, velocities / (b wn))"),
        # A train has one force and one contact branch per mesh.
        "force": _var(("time",) + (("mesh",) if np.ndim(result.force) == 2 else ()), result.force, _NONDIM,
                      "mesh force / (b k_mean)"),
        "contact": _contact_var(("time",) + (("mesh",) if np.ndim(result.contact) == 2 else ()), result.contact),
        "poincare": _var(("sample", "state"), result.poincare, _NONDIM,
                         "state at mesh phase 0 of each recorded period"),
        "y_final": _var(("state",), result.y_final, _NONDIM, "state at the end of the run"),
    }
    attrs = {"title": "gearcore simulation", "status": _STATUS[int(result.status)],
             "message": result.message, "model": _json(result.model.to_dict()),
             "settings": _json(result.settings), "stats": _json(result.stats)}
    if result.system is not None:
        si = result.si
        coords["time_s"] = ("time", si.t, {"units": "s", "long_name": "time"})
        data["q"] = _var(("time",), si.q, "m", "mesh deflection (dynamic transmission error)")
        data["mesh_force"] = _var(("time",), si.mesh_force, "N", "mesh force")
        if si.bearing_force1 is not None:
            data["bearing_force1"] = _var(("time",), si.bearing_force1, "N", "pinion bearing force")
            data["bearing_force2"] = _var(("time",), si.bearing_force2, "N", "gear bearing force")
        attrs.update(rpm=result.rpm, static_mesh_force=si.static_mesh_force,
                     scales=_json(si.scales))
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _sweep_vars(r, dims, skip=()):
    """Per-point variables shared by bifurcation sweeps and regime maps, on ``dims``."""
    out = {
        "period": _var(dims, r.period, _NONDIM, "attractor period in mesh periods (0 not periodic, "
                       "-1 failed or diverged)"),
        "regime": _var(dims, r.regime, _NONDIM, "contact regime", flag_values=[-1, 0, 1, 2],
                       flag_meanings="failed_or_diverged no_separation single_sided double_sided"),
        "status": _var(dims, _strings(r.status), "", "point status: ok, diverged or failed"),
        "reason": _var(dims, _strings(r.reason), "", "why a point is not ok"),
        "impacts": _var(dims, r.impacts, _NONDIM, "contact-branch changes over the recorded periods"),
        "size": _var(dims, r.size, _NONDIM, "attractor size (largest range of a state component)"),
        "period_distance": _var(dims, r.period_distance, _NONDIM,
                                "largest distance of samples `period` apart / size"),
    }
    if r.lyapunov is not None:
        out["lyapunov"] = _var(dims, r.lyapunov, _NONDIM, "largest Lyapunov exponent per unit tau")
        out["lyapunov_error"] = _var(dims, r.lyapunov_error, _NONDIM, "convergence estimate of lyapunov")
    if r.floquet_max is not None:
        out["floquet_max"] = _var(dims, r.floquet_max, _NONDIM, "largest Floquet multiplier modulus")
        out["floquet_converged"] = _var(dims, r.floquet_converged, "", "Newton shooting converged")
        if r.floquet_seed is not None:
            out["floquet_seed"] = _var(dims, r.floquet_seed, "",
                                       "index of the point whose orbit seeded this one's (-1: none)")
        out["floquet_bifurcation"] = _var(dims, _strings(r.floquet_bifurcation), "",
                                          "kind of the Floquet instability")
    for k in skip:
        out.pop(k, None)
    return out


def bifurcation_to_xarray(result):
    """A :class:`gearcore.BifurcationResult` as an ``xarray.Dataset``.

    Parameters
    ----------
    result : gearcore.BifurcationResult

    Returns
    -------
    xarray.Dataset
        Dimension named after the swept parameter (e.g. ``rpm``, ``Omega``), with that coordinate
        and its units; ``sample`` (Poincare samples) and ``state``. Variables ``poincare``
        (param, sample, state), ``period``, ``regime``, ``status`` (strings), ``reason``,
        ``impacts``, ``size``, ``period_distance``, ``y_final`` and, when computed, ``lyapunov``,
        ``lyapunov_error``, ``lyapunov_refined``, ``lyapunov_refined_error``, ``floquet_*``.
        Attribute ``settings`` (JSON).

    Examples
    --------
    >>> import gearcore, numpy as np
    >>> m = gearcore.Model(dof=1, Pm=0.1, Ea=0.1)
    >>> b = gearcore.bifurcation(m, "Omega", np.array([0.8, 1.2]), transient=20, samples=32)
    >>> b.to_xarray()["status"].dims
    ('Omega',)
    """
    xr = _xr()
    p = result.param
    dim = result.poincare.shape[2]
    data = _sweep_vars(result, (p,))
    data["poincare"] = _var((p, "sample", "state"), result.poincare, _NONDIM,
                            "states at mesh phase 0 of the recorded periods")
    data["y_final"] = _var((p, "state"), result.y_final, _NONDIM, "state at the end of each point")
    if result.lyapunov_refined is not None:  # what the classes use (gearcore.analysis.classify)
        data["lyapunov_refined"] = _var((p,), result.lyapunov_refined, _NONDIM, "lyapunov, re-run where undecided")
        data["lyapunov_refined_error"] = _var((p,), result.lyapunov_refined_error, _NONDIM,
                                              "convergence estimate of lyapunov_refined")
    if result.floquet_orbit is not None:
        data["floquet_orbit"] = _var((p, "state"), result.floquet_orbit, _NONDIM,
                                     "periodic orbit at phase 0")
        mult = np.asarray(result.floquet_multipliers)
        data["floquet_multipliers_real"] = _var((p, "multiplier"), mult.real, _NONDIM,
                                                "Floquet multipliers, real part")
        data["floquet_multipliers_imag"] = _var((p, "multiplier"), mult.imag, _NONDIM,
                                                "Floquet multipliers, imaginary part")
    coords = {p: _param_coord(p, result.values),
              "state": _state_coord(dim, result.models[0] if getattr(result, "models", None) else None)}
    return xr.Dataset(data, coords=coords, attrs={"title": f"gearcore bifurcation sweep over {p}",
                                                  "param": p, "settings": _json(result.settings)})


def regime_map_to_xarray(result):
    """A :class:`gearcore.RegimeMap` as an ``xarray.Dataset``, named as its Zarr store.

    Parameters
    ----------
    result : gearcore.RegimeMap

    Returns
    -------
    xarray.Dataset
        Dimensions ``(y_name, x_name)`` with those coordinates and their units; the variables of
        the store (``period``, ``regime``, ``status`` as strings, ``reason``, ``impacts``,
        ``size``, ``period_distance``, ``done``, the Lyapunov and Floquet arrays when computed,
        ``poincare`` (y, x, sample, state) when held in memory). Attribute ``settings`` (JSON).

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.Model(dof=1, Pm=0.1, Ea=0.1)
    >>> rm = gearcore.regime_map(m, ("Omega", [0.8, 1.2]), ("Ea", [0.05, 0.1]), transient=20,
    ...                          samples=32, progress=False)
    >>> rm.to_xarray()["status"].dims
    ('Ea', 'Omega')
    """
    xr = _xr()
    dims = (result.y_name, result.x_name)
    data = _sweep_vars(result, dims)
    data["done"] = _var(dims, result.done, "", "point computed")
    if isinstance(result.poincare, np.ndarray):
        dim = result.poincare.shape[-1]
        data["poincare"] = _var(dims + ("sample", "state"), result.poincare, _NONDIM,
                                "states at mesh phase 0 of the recorded periods")
    coords = {result.x_name: _param_coord(result.x_name, result.x),
              result.y_name: _param_coord(result.y_name, result.y)}
    if "poincare" in data:
        coords["state"] = _state_coord(dim)
    return xr.Dataset(data, coords=coords, attrs={
        "title": f"gearcore regime map over {result.x_name} x {result.y_name}",
        "x": result.x_name, "y": result.y_name, "settings": _json(result.settings)})


def open_regime_map(store):
    """Open a regime-map Zarr store with xarray, ``status`` decoded to its strings.

    Parameters
    ----------
    store : str or os.PathLike
        A store written by ``gearcore.regime_map(..., store=...)``.

    Returns
    -------
    xarray.Dataset
        ``xarray.open_zarr(store)``, ``status`` as the strings of the in-memory map (stores
        written since status is stored as strings read so as they are; older ones hold flag
        codes, 0 ok, 1 diverged, 2 failed with their ``flag_meanings``, decoded here).

    Examples
    --------
    >>> import gearcore, tempfile, os
    >>> m = gearcore.Model(dof=1, Pm=0.1, Ea=0.1)
    >>> store = os.path.join(tempfile.mkdtemp(), "map.zarr")
    >>> rm = gearcore.regime_map(m, ("Omega", [0.8, 1.2]), ("Ea", [0.05, 0.1]), transient=20,
    ...                          samples=32, progress=False, store=store)
    >>> open_regime_map(store)["status"].values.tolist() == rm.status.tolist()
    True
    """
    xr = _xr()
    from ..regime_map.integrity import check_readable

    check_readable(store)
    ds = xr.open_zarr(store)
    st = ds["status"]
    if st.dtype.kind in "iu":
        meanings = st.attrs.get("flag_meanings", " ".join(_STATUS)).split()
        codes = np.asarray(st.values)
        decoded = np.asarray(meanings, dtype=object)[codes].astype(str)
        attrs = {k: v for k, v in st.attrs.items() if k not in ("flag_values", "flag_meanings")}
        ds["status"] = (st.dims, decoded, attrs)
    return ds


def dynamic_factor_to_xarray(result):
    """A :class:`gearcore.DynamicFactorResult` as an ``xarray.Dataset``.

    Parameters
    ----------
    result : gearcore.DynamicFactorResult

    Returns
    -------
    xarray.Dataset
        Dimension ``rpm`` (min^-1) with the coordinate ``Omega`` beside it; variables ``kv``,
        ``kv_iso``, ``static_force`` and ``max_force`` (N), ``dte_rms`` and ``dte_ptp`` (um),
        ``bearing_force1`` and ``bearing_force2`` (N), ``separation_fraction`` and
        ``back_contact_fraction``, ``impact_velocity`` (m/s), ``impacts``, ``status`` (strings),
        ``reason``; attributes ``resonance_rpm``, ``iso_assumptions`` and ``settings``.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.dynamic_factor(gearcore.presets.paper_drive(), [1500.0, 2000.0], transient=50,
    ...                             periods=10)
    >>> ds = r.to_xarray()
    >>> ds["max_force"].attrs["units"], ds["kv"].dims
    ('N', ('rpm',))
    """
    xr = _xr()
    d = ("rpm",)
    data = {
        "kv": _var(d, result.kv, _NONDIM, "dynamic factor: max dynamic mesh force / static mesh force"),
        "kv_iso": _var(d, result.kv_iso, _NONDIM, "dynamic factor of ISO 6336-1 method B"),
        "static_force": _var(d, result.static_force, "N", "static mesh force"),
        "max_force": _var(d, result.max_force, "N", "largest dynamic mesh force"),
        "dte_rms": _var(d, result.dte_rms, "um", "rms of the dynamic transmission error about its mean"),
        "dte_ptp": _var(d, result.dte_ptp, "um", "peak-to-peak dynamic transmission error"),
        "bearing_force1": _var(d, result.bearing_force1, "N", "largest pinion bearing force"),
        "bearing_force2": _var(d, result.bearing_force2, "N", "largest gear bearing force"),
        "separation_fraction": _var(d, result.separation_fraction, _NONDIM,
                                    "fraction of the time with the teeth out of contact"),
        "back_contact_fraction": _var(d, result.back_contact_fraction, _NONDIM,
                                      "fraction of the time in back-flank contact"),
        "impact_velocity": _var(d, result.impact_velocity, "m s-1",
                                "largest relative velocity at re-contact (0: no impact)"),
        "impacts": _var(d, result.impacts, _NONDIM, "contact-branch changes over the recorded periods"),
        "status": _var(d, _strings(result.status), "", "speed status: ok, growing, diverged or failed"),
        "reason": _var(d, _strings(result.reason), "", "why a point is not ok"),
    }
    coords = {"rpm": ("rpm", result.rpm, {"units": "min-1", "long_name": "pinion speed"}),
              "Omega": ("rpm", result.Omega, {"units": _NONDIM, "long_name": "mesh frequency / wn"})}
    return xr.Dataset(data, coords=coords, attrs={
        "title": "gearcore dynamic factor", "resonance_rpm": np.asarray(result.resonance_rpm).tolist(),
        "iso_resonance_rpm": float(result.iso_resonance_rpm),
        "iso_assumptions": result.iso.get("assumptions", "") if result.iso else "",
        "settings": _json(result.settings)})


def lyapunov_to_xarray(result):
    """A :class:`gearcore.LyapunovResult` as an ``xarray.Dataset``.

    Parameters
    ----------
    result : gearcore.LyapunovResult

    Returns
    -------
    xarray.Dataset
        Dimension ``exponent`` (the spectrum, largest first) with ``exponents`` and ``error``
        (per unit tau), ``running`` (running_time, exponent); attributes ``sum``, ``trace``.

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.Model(dof=1, Omega=1.4, Pm=0.1, Ea=0.1, c33=0.1)
    >>> gearcore.lyapunov(m, transient=20, periods=50).to_xarray()["exponents"].dims
    ('exponent',)
    """
    xr = _xr()
    ex = np.asarray(result.exponents)
    data = {"exponents": _var(("exponent",), ex, _NONDIM, "Lyapunov exponents per unit tau"),
            "error": _var(("exponent",), result.error, _NONDIM, "convergence estimate of the exponents")}
    coords = {"exponent": ("exponent", np.arange(ex.size), {"units": _NONDIM, "long_name": "index, largest first"})}
    running = np.asarray(result.running)
    if running.ndim == 2 and running.shape[0] == np.asarray(result.running_time).size:
        data["running"] = _var(("running_time", "exponent"), running, _NONDIM, "running exponent estimates")
        coords["running_time"] = ("running_time", np.asarray(result.running_time),
                                  {"units": _NONDIM, "long_name": "nondimensional time tau"})
    return xr.Dataset(data, coords=coords, attrs={"title": "gearcore Lyapunov spectrum",
                                                  "sum": float(result.sum), "trace": float(result.trace),
                                                  "settings": _json(result.settings)})


def floquet_to_xarray(result):
    """A :class:`gearcore.FloquetResult` as an ``xarray.Dataset``.

    Parameters
    ----------
    result : gearcore.FloquetResult

    Returns
    -------
    xarray.Dataset
        ``orbit`` (state), ``multipliers_real``/``multipliers_imag`` (multiplier), ``monodromy``
        (state, state_in); attributes ``max_modulus``, ``stable``, ``bifurcation``, ``converged``.

    Examples
    --------
    >>> import gearcore
    >>> m = gearcore.Model(dof=1, Omega=1.4, Pm=0.1, Ea=0.1, c33=0.1)
    >>> gearcore.floquet(m).to_xarray()["orbit"].dims
    ('state',)
    """
    xr = _xr()
    dim = np.asarray(result.orbit).size
    mult = np.asarray(result.multipliers)
    data = {"orbit": _var(("state",), result.orbit, _NONDIM, "periodic orbit at mesh phase 0"),
            "multipliers_real": _var(("multiplier",), mult.real, _NONDIM, "Floquet multipliers, real part"),
            "multipliers_imag": _var(("multiplier",), mult.imag, _NONDIM, "Floquet multipliers, imaginary part"),
            "monodromy": _var(("state", "state_in"), result.monodromy, _NONDIM, "monodromy matrix")}
    return xr.Dataset(data, coords={"state": _state_coord(dim, getattr(result, "model", None))}, attrs={
        "title": "gearcore Floquet analysis", "max_modulus": float(result.max_modulus),
        "stable": int(bool(result.stable)), "bifurcation": result.bifurcation,
        "converged": int(bool(result.converged)), "n": int(result.n), "settings": _json(result.settings)})


# ---------------------------------------------------------------------------------------------
# Short reprs
# ---------------------------------------------------------------------------------------------

def _counts(status):
    s = _strings(status).ravel()
    return ", ".join(f"{n} {k}" for k in _STATUS + ("growing",) if (n := int(np.sum(s == k))))


def _span(a):
    a = np.asarray(a, dtype=float)
    return f"{a.min():.4g}..{a.max():.4g}" if a.size else "empty"


def summary(result):
    """A short, one-line summary of any gearcore result (its ``repr``): kind, size, ranges, status.

    Parameters
    ----------
    result : SimulationResult, BifurcationResult, RegimeMap, LyapunovResult, FloquetResult or
        DynamicFactorResult

    Returns
    -------
    str
        ``Kind(...)`` on one line, no numbers beyond the ranges.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.Model(dof=1, Pm=0.1), transient=5, periods=2, method="dop853")
    >>> summary(r).startswith("SimulationResult(")
    True
    """
    name = type(result).__name__
    if name == "SimulationResult":
        si = f", rpm={result.rpm:g}" if result.rpm is not None else ""
        return (f"SimulationResult({_STATUS[int(result.status)]}, dof={result.y.shape[1] // 2}, "
                f"Omega={result.model.Omega:.4g}{si}, {result.t.size} samples, "
                f"{result.poincare.shape[0]} periods, w3 {_span(result.w3)}, "
                f"{result.stats.get('impacts', 0)} contact changes)")
    if name == "BifurcationResult":
        return (f"BifurcationResult({result.param} {_span(result.values)}, {result.values.size} points, "
                f"{result.poincare.shape[1]} samples each; {_counts(result.status)}; "
                f"periods {sorted(set(np.asarray(result.period).tolist()))[:8]})")
    if name == "RegimeMap":
        return (f"RegimeMap({result.x_name} {_span(result.x)} x {result.y_name} {_span(result.y)}, "
                f"shape {result.shape}; {_counts(result.status)}"
                f"{'; store ' + str(result.store) if result.store else ''})")
    if name == "LyapunovResult":
        ex = ", ".join(f"{v:.4g}" for v in np.asarray(result.exponents))
        return f"LyapunovResult(exponents [{ex}] per unit tau, sum {result.sum:.4g}, trace {result.trace:.4g})"
    if name == "FloquetResult":
        return (f"FloquetResult(period-{result.n}, converged={result.converged}, max |mu| "
                f"{result.max_modulus:.4g}, {result.bifurcation}, residual {result.residual:.2g})")
    if name == "DynamicFactorResult":
        ok = _strings(result.status) == "ok"
        kv = np.asarray(result.kv)
        peak = ""
        if ok.any():
            i = int(np.nanargmax(np.where(ok, kv, -np.inf)))
            peak = f", peak Kv {kv[i]:.4g} at {result.rpm[i]:g} rpm"
        return (f"DynamicFactorResult(rpm {_span(result.rpm)}, {result.rpm.size} speeds{peak}, "
                f"Kv_iso {_span(result.kv_iso)}; {_counts(result.status)})")
    other = summary_of_analysis(result)
    return other if other is not None else object.__repr__(result)


# Every result's to_xarray() and repr come from this module (see gearcore._internal.result).
register_views(sys.modules[__name__])
