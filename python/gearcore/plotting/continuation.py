# Figure of a continued branch: w3 extremes (or amplitude, or a state at phase 0) against the
# parameter, stable parts solid, unstable dashed, special points marked, sweeps overlaid.
"""``plot_continuation``: the frequency-response curve of a continued branch."""

import numpy as np

from .._internal.validate import choice

__all__ = ["plot_continuation"]

_COORDS = ("extremes", "amplitude", "w3_max", "w3_min", "w3", "w3'")
_MARKERS = {"fold": ("o", "tab:red"), "period-doubling": ("s", "tab:purple"),
            "neimark-sacker": ("D", "tab:green"), "grazing": ("v", "tab:orange")}
_SHORT = {"fold": "LP", "period-doubling": "PD", "neimark-sacker": "NS", "grazing": "G"}


def _curve(result, coord):
    """The y arrays of the branch for ``coord`` (one or two curves)."""
    if coord == "extremes":
        return [result.w3_max, result.w3_min]
    if coord == "amplitude":
        return [result.amplitude]
    if coord in ("w3_max", "w3_min"):
        return [getattr(result, coord)]
    i = _w3_index(result, result.states.shape[1]) + (coord == "w3'")
    return [result.states[:, i]]


def _w3_index(result, dim):
    """Where w3 sits in a branch state: recorded by the continuation (a train's first mesh
    deflection), else the pair's last coordinate pair."""
    return int(result.settings.get("mesh_index", dim - 2))


def _special_y(result, s, coord):
    i = s.index
    # Interpolate between the neighbouring branch points by parameter (state of the point itself
    # for the phase-0 coordinates).
    if coord in ("w3", "w3'"):
        return [s.state[_w3_index(result, s.state.size) + (coord == "w3'")]]
    ys = []
    for y in _curve(result, coord):
        a, b = result.values[i - 1], result.values[i]
        f = 0.0 if b == a else (s.value - a) / (b - a)
        ys.append(y[i - 1] + f * (y[i] - y[i - 1]))
    return ys


def plot_continuation(result, coord="extremes", ax=None, sweeps=(), label=True):
    """Plot a :class:`gearcore.ContinuationResult` against its parameter.

    ``plot_continuation(result, coord="extremes", ax=None, sweeps=(), label=True) -> Figure``

    Parameters
    ----------
    result : ContinuationResult
    coord : {"extremes", "amplitude", "w3_max", "w3_min", "w3", "w3'"}
        "extremes": max and min of w3 over the orbit (units of b); "amplitude": half their
        difference; "w3", "w3'": the orbit's state at mesh phase 0.
    ax : matplotlib Axes, optional
        Draw into these axes (default: a new figure).
    sweeps : sequence of BifurcationResult
        Sweeps of the same parameter drawn underneath as their Poincare points, e.g. an "up" and
        a "down" sweep, each in its own colour, labelled with its ``settings["start"]``. They are
        samples at mesh phase 0, so they lie on the branch only for coord "w3" or "w3'" (drawn
        in the matching coordinate); with the other coords they show where the sweeps jump.
    label : bool
        Write the short name (LP, PD, NS, G) next to each special point.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        Unknown ``coord``, or ``result`` is not a ContinuationResult.

    Examples
    --------
    >>> import gearcore
    >>> branch = gearcore.continuation(gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05), "Omega", 0.6, 0.7,
    ...                                max_steps=20)
    >>> fig = plot_continuation(branch)
    """
    from ..analysis.continuation import ContinuationResult

    if not isinstance(result, ContinuationResult):
        raise ValueError("result must be a gearcore.ContinuationResult, got "
                         f"{type(result).__name__}")
    choice("coord", coord, _COORDS)
    if coord in ("extremes", "amplitude", "w3_max", "w3_min") and not np.any(
            np.isfinite(result.w3_max)):
        raise ValueError(f"coord {coord!r} needs the w3 extremes: continue with extrema=True")
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 4.5), constrained_layout=True)
    else:
        fig = ax.figure
    colors = ("tab:gray", "tab:cyan", "tab:olive", "tab:pink")
    for k, sw in enumerate(sweeps):
        c = "w3'" if coord == "w3'" else "w3"
        x, y = sw.points(c)
        ax.plot(x, y, ".", ms=2.0, color=colors[k % len(colors)], ls="none", zorder=1,
                label=f"sweep ({sw.settings.get('start', '')})")
    x = result.values
    stable = result.stable
    for y in _curve(result, coord):
        # Split the branch where stability changes; each run is drawn with its neighbour's end
        # point so that the curve has no gaps.
        start = 0
        for i in range(1, x.size + 1):
            if i == x.size or stable[i] != stable[start]:
                seg = slice(start, min(i + 1, x.size))
                ax.plot(x[seg], y[seg], "-" if stable[start] else "--", color="k", lw=1.2,
                        zorder=2)
                start = i
    ax.plot([], [], "-", color="k", label="stable")
    ax.plot([], [], "--", color="k", label="unstable")
    seen = set()
    for s in result.special:
        marker, color = _MARKERS[s.kind]
        for yv in _special_y(result, s, coord):
            ax.plot([s.value], [yv], marker, color=color, ms=6, zorder=3,
                    label=None if s.kind in seen else s.kind)
            seen.add(s.kind)
            if label:
                ax.annotate(_SHORT[s.kind], (s.value, yv), textcoords="offset points",
                            xytext=(4, 4), fontsize=8, color=color)
    ylabels = {"extremes": "max and min of $w_3$ over the orbit (units of b)",
               "amplitude": "amplitude $(\\max w_3 - \\min w_3)/2$ (units of b)",
               "w3_max": "max $w_3$ (units of b)", "w3_min": "min $w_3$ (units of b)",
               "w3": "$w_3$ at mesh phase 0 (units of b)",
               "w3'": "$\\dot w_3$ at mesh phase 0 (units of $b\\,\\omega_n$)"}
    ax.set_xlabel(result.param)
    ax.set_ylabel(ylabels[coord])
    ax.set_title(f"Period-{result.n} branch over {result.param}")
    ax.legend(fontsize=8, loc="best")
    return fig
