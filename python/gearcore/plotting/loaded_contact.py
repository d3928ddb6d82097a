# Figures of the loaded tooth contact: static transmission error, load share per pair and mesh
# stiffness over the excitation period, and the Harris map (peak-to-peak TE over load).
"""Plots of :class:`gearcore.mesh.LoadedContact` and :class:`gearcore.mesh.HarrisMap` results."""

import numpy as np

from .._internal.docstrings import figure_doc

__all__ = ["plot_loaded_contact", "plot_harris_map"]


@figure_doc(">>> import gearcore",
            ">>> from gearcore.mesh import loaded_contact",
            ">>> fig = plot_loaded_contact(loaded_contact(gearcore.paper_pair(), points=60))")
def plot_loaded_contact(result, title=None):
    """Three panels over the excitation period (in mesh cycles): static TE (um), load share of each
    pair slot, and mesh stiffness (10^9 N/m, tangent and secant).

    Parameters
    ----------
    result : LoadedContact
    title : str, optional

    """
    import matplotlib.pyplot as plt

    x = np.arange(result.te.size) / result.points
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    ax[0].plot(x, result.te_um, lw=1.0)
    ax[0].set_ylabel("static TE (um)")
    for k in range(result.load_share.shape[1]):
        share = result.load_share[:, k]
        if np.any(share > 0):
            ax[1].plot(x, share, lw=1.0, label=f"slot {k}")
    ax[1].set_ylabel("load share")
    ax[1].set_ylim(-0.05, 1.05)
    ax[2].plot(x, result.stiffness / 1e9, lw=1.0, label="tangent dW/d(TE)")
    ax[2].plot(x, result.secant / 1e9, lw=1.0, ls="--", label="secant W/TE")
    ax[2].set_ylabel("mesh stiffness (1e9 N/m)")
    ax[2].set_xlabel("mesh cycles")
    ax[2].legend(loc="best", fontsize=8)
    ax[0].set_title(title or f"Loaded contact at {result.load / 1e3:.4g} kN: TE p-p "
                    f"{result.peak_to_peak * 1e6:.3g} um, loaded contact ratio {result.contact_ratio:.3f}")
    fig.tight_layout()
    return fig


@figure_doc(">>> import gearcore",
            ">>> from gearcore.mesh import harris_map",
            ">>> fig = plot_harris_map(harris_map(gearcore.paper_pair(), [30e3, 60e3], points=40))")
def plot_harris_map(result, title=None):
    """Peak-to-peak static TE (um) over the load (kN), the design load marked.

    Parameters
    ----------
    result : HarrisMap
    title : str, optional

    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(result.load / 1e3, result.peak_to_peak * 1e6, "o-", ms=3)
    ax.axvline(result.design_load / 1e3, color="k", ls=":", lw=1.0,
               label=f"design load {result.design_load / 1e3:.4g} kN")
    ax.set_xlabel("load along the line of action (kN)")
    ax.set_ylabel("peak-to-peak static TE (um)")
    ax.set_title(title or "Harris map")
    ax.legend(loc="best")
    fig.tight_layout()
    return fig
