# Figures of the modes, the Campbell diagram and run-ups: mode shapes as bars, the mesh orders against
# the natural frequencies, a run's TE and force over time beside its waterfall (matplotlib on call).
"""Plots of :class:`~gearcore.analysis.modes.ModesResult`, :class:`~gearcore.analysis.modes.CampbellResult`
and :class:`~gearcore.analysis.runup.RunupResult`."""

import numpy as np

__all__ = ["plot_campbell", "plot_modes", "plot_runup", "plot_train_campbell"]


def _axes(ax, figsize):
    import matplotlib.pyplot as plt
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize, layout="constrained")
    else:
        fig = ax.figure
    return fig, ax


def plot_modes(result, ax=None):
    """Strain-energy share of bearings and mesh in each mode, labelled with its frequency (Hz).

    Parameters
    ----------
    result : ModesResult
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore, matplotlib
    >>> matplotlib.use("Agg")
    >>> fig = plot_modes(gearcore.modes(gearcore.presets.paper()))
    >>> fig.axes[0].get_ylabel()
    'share of strain energy'
    """
    fig, ax = _axes(ax, (7.0, 3.8))
    n = len(result.frequencies)
    x = np.arange(n)
    width = 0.8 / len(result.parts)
    for i, part in enumerate(result.parts):
        ax.bar(x + (i - (len(result.parts) - 1) / 2) * width, result.energy[:, i], width, label=part)
    ax.set_xticks(x, [f"mode {i + 1}\n{f:.4g} Hz" for i, f in enumerate(result.frequencies)])
    ax.set_ylabel("share of strain energy")
    ax.set_ylim(0.0, 1.05)
    ax.legend(fontsize="small")
    return fig


def plot_campbell(result, ax=None):
    """Campbell diagram: the mesh orders' frequencies over speed, the natural frequencies, crossings.

    Parameters
    ----------
    result : CampbellResult
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore, matplotlib
    >>> matplotlib.use("Agg")
    >>> fig = plot_campbell(gearcore.campbell(gearcore.presets.paper(), [200.0, 4000.0]))
    >>> fig.axes[0].get_xlabel()
    'pinion speed (rpm)'
    """
    fig, ax = _axes(ax, (7.0, 4.5))
    rpm = np.array([result.rpm.min(), result.rpm.max()])
    for o in result.orders:
        ax.plot(rpm, o * result.teeth * rpm / 60.0, lw=1.0, label=f"mesh order {int(o)}")
    for j, f in enumerate(result.frequencies):
        ax.axhline(f, color="0.4", ls="--", lw=0.8)
        ax.annotate(f"mode {j + 1}: {f:.4g} Hz", (rpm[0], f), fontsize="x-small", va="bottom")
    for order, mode, r, f in result.table():
        ax.plot(r, f, "o", color="C3", ms=5)
    ax.set_xlabel("pinion speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    top = max(result.frequencies.max() * 1.15 if len(result.frequencies) else 0.0,
              result.orders.min() * result.teeth * rpm[1] / 60.0)
    ax.set_ylim(0.0, top)
    ax.set_xlim(*rpm)
    ax.legend(fontsize="small", loc="lower right")
    return fig


def plot_train_campbell(result, ax=None):
    """Campbell diagram of a gear train: each mesh's order lines over speed, the natural frequencies
    as horizontal lines, the crossings as dots.

    Parameters
    ----------
    result : TrainCampbellResult
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore, matplotlib
    >>> matplotlib.use("Agg")
    >>> c = gearcore.campbell(gearcore.presets.drivetrain("two_stage"), [200.0, 3000.0])
    >>> plot_train_campbell(c).axes[0].get_xlabel()
    'speed of pinion1 (rpm)'
    """
    fig, ax = _axes(ax, (7.5, 4.8))
    rpm = np.array([result.rpm.min(), result.rpm.max()])
    styles = ("-", "--", ":", "-.")
    for i, mesh in enumerate(result.meshes):
        for k, o in enumerate(result.orders):
            ax.plot(rpm, o * result.slopes[i] * rpm, lw=1.0, color=f"C{i}", ls=styles[k % len(styles)],
                    label=f"{mesh} order {int(o)}")
    for j, f in enumerate(result.frequencies):
        ax.axhline(f, color="0.6", ls="--", lw=0.6)
        ax.annotate(f"mode {j + 1}: {f:.4g} Hz", (rpm[0], f), fontsize="x-small", va="bottom")
    for _mesh, _order, _mode, r, f in result.table():
        ax.plot(r, f, "o", color="C3", ms=4)
    ax.set_xlabel(f"speed of {result.meshes[0].split('-')[0]} (rpm)")
    ax.set_ylabel("frequency (Hz)")
    lowest = float(result.orders.min() * result.slopes.min() * rpm[1])
    top = max(float(result.frequencies.max()) * 1.1 if len(result.frequencies) else 0.0, lowest)
    ax.set_ylim(0.0, top)
    ax.set_xlim(*rpm)
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def plot_runup(result, ax=None, block=32):
    """A run-up: dynamic TE and mesh force over time, and the waterfall (TE order spectrum over
    speed, in Hz) with the mesh orders and the natural frequencies over it.

    Parameters
    ----------
    result : RunupResult
    ax : matplotlib Axes, optional
        Axes for the waterfall only (default: a new figure with three panels).
    block : int
        Mesh periods per spectrum (:meth:`RunupResult.waterfall`).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore, matplotlib
    >>> matplotlib.use("Agg")
    >>> r = gearcore.runup(gearcore.presets.paper(), 1000.0, 1200.0, 0.3, samples_per_period=8)
    >>> len(plot_runup(r, block=8).axes) >= 3
    True
    """
    import matplotlib.pyplot as plt
    if ax is None:
        fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(7.5, 9.0), layout="constrained",
                                         height_ratios=(1, 1, 2))
        a1.plot(result.t, result.te * 1e6, lw=0.4)
        a1.set_ylabel("dynamic TE (um)")
        a2.plot(result.t, result.force * 1e-3, lw=0.4, color="C1")
        a2.set_ylabel("mesh force (kN)")
        a2.set_xlabel("time (s)")
        for a in (a1, a2):
            tw = a.twiny()
            tw.set_xlim(a.get_xlim())
            ticks = np.linspace(result.t[0], result.t[-1], 5)
            tw.set_xticks(ticks, [f"{r:.0f}" for r in np.interp(ticks, result.t, result.rpm)], fontsize="x-small")
        a1.set_title("pinion speed (rpm)", fontsize="small")
    else:
        fig, a3 = ax.figure, ax
    rpm, orders, amp = result.waterfall(block)
    Z = result.teeth
    if rpm.size >= 2:
        R, O = np.meshgrid(rpm, orders, indexing="ij")
        mesh = a3.pcolormesh(R, O * Z * R / 60.0, amp * 1e6, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=a3, label="TE amplitude (um)")
    r = np.array([rpm.min(), rpm.max()])
    top = orders.max() * Z * r.max() / 60.0
    for o in range(1, int(orders.max()) + 1):
        a3.plot(r, o * Z * r / 60.0, color="w", lw=0.7, ls=":")
    for f in result.natural_frequencies:
        if f < top:
            a3.axhline(f, color="C3", lw=0.8, ls="--")
    a3.set_ylim(0.0, top)
    a3.set_xlabel("pinion speed (rpm)")
    a3.set_ylabel("frequency (Hz)")
    return fig
