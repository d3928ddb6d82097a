# The figures stage: matplotlib figures of every result. Each function returns the figure (or draws
# into the axes it is given) and never calls plt.show(); matplotlib is imported on call.
"""Figures of gearcore results (``gearcore.plotting``).

Responses (:mod:`~gearcore.plotting.response`): phase portrait, Poincare map, time history,
amplitude spectrum; sweeps: bifurcation diagram, Lyapunov exponents, largest Floquet multiplier,
multipliers on the unit circle (the paper's Figs. 6-20); a continued branch
(:func:`plot_continuation`), mesh stiffness (:func:`plot_mesh_stiffness`), basins of attraction
(:func:`plot_basins`), the dynamic factor (:func:`plot_dynamic_factor`).
"""

from .._internal.docstrings import append_sections, examples, figure_doc  # noqa: F401 (as before)
from .._internal.result import register_plot
from ..model.labels import axis_label  # noqa: F401 (importable from here as before)
from .basins import plot_basins
from .continuation import plot_continuation
from .dynamic_factor import plot_dynamic_factor
from .mesh import plot_mesh_stiffness
from .modes import plot_campbell, plot_modes, plot_runup, plot_train_campbell
from .response import (amplitude_spectrum, plot_bifurcation, plot_floquet_max, plot_lyapunov,
                       plot_multipliers, plot_phase_portrait, plot_poincare, plot_response,
                       plot_spectrum, plot_time_history)
from .results import plot_census, plot_lyapunov_convergence, plot_response_si

__all__ = ["amplitude_spectrum", "plot_basins", "plot_bifurcation", "plot_campbell", "plot_census",
           "plot_continuation", "plot_dynamic_factor", "plot_floquet_max", "plot_lyapunov",
           "plot_lyapunov_convergence", "plot_mesh_stiffness", "plot_modes", "plot_multipliers",
           "plot_phase_portrait", "plot_poincare", "plot_response", "plot_response_si", "plot_runup",
           "plot_spectrum", "plot_time_history", "plot_train_campbell"]

# The results whose .plot() draws one of these figures (gearcore._internal.result.plot_of).
register_plot("DynamicFactorResult", plot_dynamic_factor)
register_plot("ModesResult", plot_modes)
register_plot("CampbellResult", plot_campbell)
register_plot("TrainCampbellResult", plot_train_campbell)
register_plot("RunupResult", plot_runup)
for _name, _fn in (("SimulationResult", plot_response), ("BifurcationResult", plot_bifurcation),
                   ("LyapunovResult", plot_lyapunov_convergence), ("FloquetResult", plot_multipliers),
                   ("ContinuationResult", plot_continuation), ("BasinsResult", plot_basins),
                   ("AttractorCensus", plot_census), ("MeshStiffness", plot_mesh_stiffness)):
    register_plot(_name, _fn)
