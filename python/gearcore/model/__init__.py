# Stage 3 of the data flow (cpp/model): the drive as a dynamical model. GearSystem (SI) reduces to
# the nondimensional Model at a pinion speed; units.py maps results back to SI.
"""The model: :class:`Model` (nondimensional), :class:`GearSystem` and :class:`Adhesion` (SI), the
SI views of results (:mod:`~gearcore.model.units`) and the parameters' labels."""

from .drivetrain import Drivetrain, Modes
from .labels import axis_label, parameter_units
from .model import PARAMETERS, Model
from .system import Adhesion, GearSystem
from .train_model import TrainModel
from .units import SIResponse, static_state

__all__ = ["Adhesion", "Drivetrain", "GearSystem", "Modes", "Model", "PARAMETERS", "SIResponse", "axis_label", "parameter_units",
           "static_state", "TrainModel"]
