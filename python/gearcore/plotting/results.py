# The figures of the results that had none (issue 27, item 12): a Lyapunov run's convergence and an
# attractor census's Poincare sets; plotting/__init__.py registers them as the results' .plot().
"""Figures of a :class:`gearcore.LyapunovResult` and a :class:`gearcore.AttractorCensus`."""

import numpy as np

from .response import _axes, _labels

__all__ = ["plot_census", "plot_lyapunov_convergence", "plot_response_si"]


def plot_lyapunov_convergence(result, ax=None):
    """The running Lyapunov exponents of a :class:`gearcore.LyapunovResult` over the averaging
    time, each with its final value +- its convergence error as a band.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.lyapunov(gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05), transient=20, periods=40)
    >>> len(plot_lyapunov_convergence(r).axes)
    1
    """
    fig, ax = _axes(ax)
    run = np.asarray(result.running)
    for i in range(run.shape[1]):
        line, = ax.plot(result.running_time, run[:, i], lw=0.9, label=f"$\\lambda_{i + 1}$")
        lam, err = result.exponents[i], result.error[i]
        ax.axhspan(lam - err, lam + err, color=line.get_color(), alpha=0.15, lw=0)
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.legend(fontsize=8)
    _labels(ax, r"averaging time $\tau$", r"exponent (1/$\tau$)", "Lyapunov exponents, running averages")
    return fig


def plot_census(result, coord="w3", ax=None):
    """The Poincare points of each attractor of a :class:`gearcore.AttractorCensus` in the
    (coord, coord') plane, labelled with its period, fraction of the starts and exponent.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore
    >>> c = gearcore.attractors(gearcore.Model(dof=1, Pm=0.1, Ea=0.1, c33=0.05), starts=4, transient=30,
    ...                         samples=32, lyapunov_periods=30)
    >>> len(plot_census(c).axes)
    1
    """
    from ..model.kinds import mesh_index
    from ..model.train_model import TrainModel

    fig, ax = _axes(ax)
    dim = result.starts.shape[1]
    if isinstance(result.model, TrainModel):
        # A train's w3 is its first mesh's deflection (units of that mesh's half backlash).
        if coord != "w3":
            raise ValueError(f"coord must be 'w3' (the first mesh) for a train's census, got {coord!r}")
        i = mesh_index(result.model)
    else:
        i = (["w3", "w3'"] if dim == 2 else ["w1", "w1'", "w2", "w2'", "w3", "w3'"]).index(coord)
    for k, a in enumerate(result.attractors):
        p = np.asarray(a.poincare)
        kind = f"P{a.period}" if a.period else "not periodic"
        ax.plot(p[:, i], p[:, i + 1], ".", ms=3,
                label=f"[{k}] {kind}, {a.fraction:.0%} of starts, $\\lambda$ {a.lyapunov:+.2e}")
    if result.attractors:
        ax.legend(fontsize=7)
    _labels(ax, f"${coord[0]}_{coord[1]}$ (units of b)", f"$\\dot {coord[0]}_{coord[1]}$ (units of $b\\,\\omega_n$)",
            "Coexisting attractors at mesh phase 0")
    return fig


def plot_response_si(result, periods=20, max_harmonic=None):
    """The response of a GearSystem in SI units (its :attr:`~gearcore.SimulationResult.si` view):
    dynamic transmission error q (um) over time (ms), mesh force (N) over time, the Poincare map
    (q in um, dq/dt in mm/s) and the spectrum of q over frequency (Hz) with the mesh frequency
    marked.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.presets.paper(), rpm=1200.0, transient=20, periods=8)
    >>> len(plot_response_si(r).axes)
    4
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    from ..model.modal import harmonics_for

    si = result.si
    spp = result.settings["samples_per_period"]
    k = min(si.t.size, periods * spp)
    fig, axs = plt.subplots(2, 2, figsize=(10.0, 7.5), constrained_layout=True)
    t_ms = (si.t[-k:] - si.t[-k]) * 1e3
    axs[0, 0].plot(t_ms, si.q_um[-k:], lw=0.8)
    _labels(axs[0, 0], "time (ms)", "dynamic transmission error q (um)", "(a) Transmission error")
    axs[0, 1].plot(t_ms, si.mesh_force[-k:] / 1e3, lw=0.8, color="tab:green")
    axs[0, 1].axhline(si.static_mesh_force / 1e3, color="0.5", lw=0.6, ls="--")
    _labels(axs[0, 1], "time (ms)", "mesh force (kN)", "(b) Mesh force (dashed: static)")
    dim = result.y.shape[1]
    sc = si.scales
    pq = result.poincare[:, dim - 2] * sc["length"] * 1e6
    pv = result.poincare[:, dim - 1] * sc["velocity"] * 1e3
    axs[1, 0].plot(pq, pv, ".", ms=4, color="tab:red")
    axs[1, 0].ticklabel_format(useOffset=False)
    axs[1, 0].xaxis.set_major_locator(MaxNLocator(nbins=4))
    _labels(axs[1, 0], "q (um)", "dq/dt (mm/s)", "(c) Poincaré map")
    x = si.q_um - si.q_um.mean()
    w = np.hanning(x.size)
    amp = 2.0 * np.abs(np.fft.rfft(x * w)) / w.sum()
    f_mesh = si.mesh_frequency / (2.0 * np.pi)
    freq = np.fft.rfftfreq(x.size, d=si.mesh_period / spp)
    top = (max_harmonic if max_harmonic is not None else harmonics_for(result.model)) * f_mesh
    keep = freq <= top
    axs[1, 1].plot(freq[keep], amp[keep], lw=0.8)
    axs[1, 1].axvline(f_mesh, color="0.5", lw=0.6, ls="--")
    _labels(axs[1, 1], "frequency (Hz)", "amplitude of q (um)", f"(d) Spectrum (dashed: mesh frequency {f_mesh:.0f} Hz)")
    fig.suptitle(f"{si.rpm:g} rpm, SI units")
    return fig
