# Stages 5-6 of the data flow (cpp/analysis): what is computed from the integrator, one response
# (Lyapunov, Floquet) or a family of them (sweeps, continuation, census, basins, dynamic factor).
"""Analyses of the gear model.

One response: :func:`lyapunov`, :func:`floquet`, :func:`stroboscopic_map`. Over a parameter: the
sweep driver (:mod:`~gearcore.analysis.sweep`), :func:`bifurcation`, :func:`continuation`. Over
initial conditions: :func:`attractors`, :func:`basins`. Over speed: :func:`dynamic_factor` beside
ISO 6336-1. Class rules of the report: :mod:`~gearcore.analysis.classify`.
"""

from .attractor_result import Attractor, AttractorCensus
from .attractors import attractors
from .basins import BasinsResult, basins
from .bifurcation import BifurcationResult, bifurcation
from .continuation import continuation
from .continuation_result import ContinuationResult, SpecialPoint
from .dynamic_factor import DynamicFactorResult, dynamic_factor
from .floquet import FloquetResult, floquet, stroboscopic_map
from .lyapunov import LyapunovResult, lyapunov
from .modes import CampbellResult, ModesResult, campbell, modes
from .runup import RunupResult, runup
from .train_campbell import TrainCampbellResult, train_campbell
from .sweep import REGIMES, STATUS

__all__ = ["CampbellResult", "ModesResult", "RunupResult", "campbell", "modes", "runup", "TrainCampbellResult", "train_campbell", "Attractor", "AttractorCensus", "BasinsResult", "BifurcationResult", "ContinuationResult",
           "DynamicFactorResult", "FloquetResult", "LyapunovResult", "REGIMES", "STATUS", "SpecialPoint",
           "attractors", "basins", "bifurcation", "continuation", "dynamic_factor", "floquet",
           "lyapunov", "stroboscopic_map"]
