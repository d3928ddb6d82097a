# The one place that knows the kinds of drive an analysis accepts: a nondimensional model (the pair's
# Model, a TrainModel) or a physical drive (GearSystem, Drivetrain) at a speed, and where in the state
# the (first) mesh deflection sits.
"""Kinds of drive: :func:`resolve`, :func:`mesh_index`, :func:`speed_parameter`."""

from .._internal.validate import real
from .drivetrain import Drivetrain
from .model import Model
from .system import GearSystem
from .train_matrices import MatrixTrain
from .train_model import TrainModel

__all__ = ["MODELS", "SYSTEMS", "mesh_index", "resolve", "speed_parameter"]

MODELS = (Model, TrainModel)        # nondimensional: their speed is Omega
SYSTEMS = (GearSystem, Drivetrain, MatrixTrain)  # physical: their speed is rpm


def resolve(obj, rpm=None, name="model"):
    """The nondimensional model of ``obj``: a Model or TrainModel as it is (``rpm`` None), a
    GearSystem or Drivetrain at ``rpm`` (required). ValueError naming ``name`` or rpm otherwise.

    Returns
    -------
    gearcore.Model or gearcore.TrainModel

    Examples
    --------
    >>> import gearcore
    >>> resolve(gearcore.presets.paper(), 1500.0).dof
    3
    """
    if isinstance(obj, SYSTEMS):
        if rpm is None:
            raise ValueError(f"rpm (speed, rpm) is required with a {type(obj).__name__}")
        return obj.model(real("rpm", rpm, positive=True))
    if not isinstance(obj, MODELS):
        raise ValueError(f"{name} must be a gearcore.Model, TrainModel, GearSystem or Drivetrain, "
                         f"got {type(obj).__name__}")
    if rpm is not None:
        raise ValueError(f"rpm is for a GearSystem or Drivetrain; a {type(obj).__name__} has its speed in "
                         "Omega (use model.replace(Omega=...))")
    return obj


def speed_parameter(obj):
    """"rpm" for a physical drive, "Omega" for a nondimensional model.

    Returns
    -------
    str

    Examples
    --------
    >>> import gearcore
    >>> speed_parameter(gearcore.Model(dof=1))
    'Omega'
    """
    return "rpm" if isinstance(obj, SYSTEMS) else "Omega"


def mesh_index(model):
    """Index in the state of the first mesh's deflection (its velocity follows): ``dim - 2`` for
    the pair's Model (w3), ``2 i_0`` for a TrainModel.

    Returns
    -------
    int

    Examples
    --------
    >>> import gearcore
    >>> mesh_index(gearcore.Model(dof=3))
    4
    """
    if isinstance(model, TrainModel):
        return 2 * model.meshes[0]["coordinate"]
    return model.dim - 2
