# gearcore: nonlinear dynamics of geared drives (mesh stiffness, backlash, bifurcation, Lyapunov
# and Floquet analysis). This module is the public API; the compiled core is gearcore._core.
"""gearcore: nonlinear dynamics of spur-gear drives.

Quick start::

    import gearcore
    model = gearcore.Model(Omega=1.4, Pm=0.1, Ea=0.1, c33=0.05, dof=1,
                           stiffness=gearcore.Stiffness.rectangular(1.7315, 1.25, 0.8))
    r = gearcore.simulate(model, transient=300, periods=100)
    r.poincare          # stroboscopic samples at mesh phase 0
"""

from . import _core
from ._core import SolverError
# The stages in the order of the data flow (docs/architecture.md): geometry -> mesh -> model ->
# integrate -> analysis (and regime maps) -> io, plotting -> report, cli.
from .geometry import Gear, GearPair, paper_pair
from .mesh import IsoStiffness, MeshStiffness, Stiffness, iso6336_stiffness, mesh_stiffness
from .model import PARAMETERS, Adhesion, Drivetrain, GearSystem, Model, TrainModel
from .integrate import METHODS, IntegratorOptions, SimulationResult, simulate, simulate_system
from .analysis import (REGIMES, Attractor, AttractorCensus, BasinsResult, BifurcationResult,
                       ContinuationResult, DynamicFactorResult, FloquetResult, LyapunovResult,
                       SpecialPoint, attractors, basins, bifurcation, continuation, dynamic_factor,
                       floquet, lyapunov, stroboscopic_map)
from .analysis import CampbellResult, ModesResult, RunupResult, campbell, modes, runup
from .regime_map import RegimeMap, regime_map, stream_bifurcation, verify_store
# io registers every result's to_xarray() and repr, plotting the results' .plot() (see
# gearcore._internal.result): importing them here is what gives each result those methods.
from . import io  # noqa: F401
from . import config, plotting, presets  # noqa: F401  (submodules users reach as gearcore.X)
from .config import load_drive
from .io.drivetrain_file import load_drivetrain
from .plotting import plot_basins
from .io.results import load

__version__ = _core.__version__

__all__ = [
    "CampbellResult",
    "ModesResult",
    "RunupResult",
    "campbell",
    "modes",
    "runup",
    "REGIMES",
    "Adhesion",
    "Attractor",
    "AttractorCensus",
    "BasinsResult",
    "attractors",
    "basins",
    "plot_basins",
    "BifurcationResult",
    "DynamicFactorResult",
    "Drivetrain",
    "ContinuationResult",
    "FloquetResult",
    "LyapunovResult",
    "Gear",
    "GearPair",
    "GearSystem",
    "IntegratorOptions",
    "IsoStiffness",
    "METHODS",
    "MeshStiffness",
    "Model",
    "TrainModel",
    "PARAMETERS",
    "RegimeMap",
    "SimulationResult",
    "SolverError",
    "SpecialPoint",
    "Stiffness",
    "bifurcation",
    "floquet",
    "config",
    "dynamic_factor",
    "continuation",
    "iso6336_stiffness",
    "load",
    "load_drive",
    "load_drivetrain",
    "lyapunov",
    "mesh_stiffness",
    "paper_pair",
    "plotting",
    "presets",
    "regime_map",
    "simulate",
    "simulate_system",
    "stream_bifurcation",
    "verify_store",
    "stroboscopic_map",
    "__version__",
]
