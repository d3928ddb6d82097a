# The grid of a regime map: each point's model built as the 1-D sweep builds it, the chunk layout
# (blocks of whole x rows) and the snake order the Floquet continuation visits a chunk in.
"""Grid models, chunk layout and visiting order of a regime map."""

import numpy as np

from ..model.model import PARAMETERS, Model
from ..analysis.sweep import model_builder as _model_builder
from ..model.drivetrain import Drivetrain
from ..model.system import GearSystem


def _system_with(system, name, value):
    """``system`` with the GearSystem-level parameter ``name`` ("K" or a numeric field) set."""
    if name == "K":
        return system.with_support_ratio(value)
    current = getattr(system, name)
    # Integer fields (Z1, Z2, dof) take an integral float back as an int, as the 1-D sweep does.
    if isinstance(current, int) and not isinstance(current, bool) and float(value).is_integer():
        value = int(value)
    return system.replace(**{name: value})


def _check_axis(label, base, name, rpm):
    """The 1-D sweep's own check of a parameter name (and of rpm), its message prefixed with the
    axis."""
    try:
        _model_builder(base, name, rpm)
    except ValueError as e:
        raise ValueError(f"{label} = {name!r}: {e}") from None


def _row_builder(base, x_name, y_name, rpm):
    """A function y value -> (x value -> Model) building grid points exactly as
    :func:`gearcore.analysis.bifurcation` builds the points of a sweep over x at that y.

    Both names (and ``rpm``) are validated first by the 1-D sweep's own builder; a bad value
    raises ValueError when its row or point is built."""
    if isinstance(base, Model):
        _check_axis("x", base, x_name, rpm)
        _check_axis("y", base, y_name, rpm)
        return lambda yv: _model_builder(base.replace(**{y_name: yv}), x_name, None)
    if isinstance(base, Drivetrain):
        # A train: x its speed, y a number of one of its meshes or loads (Drivetrain.varied).
        if x_name != "rpm" or rpm is not None:
            raise ValueError(f"x = {x_name!r}: a Drivetrain's map has x = 'rpm' (and no rpm argument)")
        base.varied(y_name, 0.0 if y_name.endswith("phase") else 1.0)    # checks the name
        return lambda yv: (lambda xv, t=base.varied(y_name, yv): t.model(xv))
    if not isinstance(base, GearSystem):
        raise ValueError("model_or_system must be a gearcore.Model, GearSystem or Drivetrain, got "
                         f"{type(base).__name__}")
    if "rpm" in (x_name, y_name):
        if rpm is not None:
            raise ValueError("rpm must not be given when an axis is 'rpm'")
        # Any speed will do: this checks the other axis's name only.
        _check_axis("x", base, x_name, None if x_name == "rpm" else 1.0)
        _check_axis("y", base, y_name, None if y_name == "rpm" else 1.0)
    else:
        _check_axis("x", base, x_name, rpm)
        _check_axis("y", base, y_name, rpm)
    if y_name == "rpm":
        return lambda yv: _model_builder(base, x_name, yv)
    if y_name in PARAMETERS:
        # A model coefficient is an override of GearSystem.model: set it on each x point's model.
        bx = _model_builder(base, x_name, rpm)
        return lambda yv: (lambda xv: bx(xv).replace(**{y_name: yv}))
    return lambda yv: _model_builder(_system_with(base, y_name, yv), x_name, rpm)



def _snake_order(xs, ys, index):
    """Visiting order of a chunk's points for the Floquet continuation: rows by ascending y,
    alternately by ascending and descending x, so every step goes to a grid neighbour (a chunk of
    one row is visited exactly as bifurcation(start="fresh") visits its values)."""
    ax = np.argsort(xs, kind="stable")
    order = []
    for r, j in enumerate(np.argsort(ys, kind="stable")):
        for i in (ax if r % 2 == 0 else ax[::-1]):
            k = index[j, i]
            if k >= 0:
                order.append(int(k))
    return order



class _Blocks:
    """The chunk layout: blocks of (cy, cx) points, numbered row-major."""

    def __init__(self, ny, nx, chunk_size):
        self.ny, self.nx = ny, nx
        self.cx = min(nx, chunk_size)
        self.cy = max(1, min(ny, chunk_size // self.cx))
        self.ncy = -(-ny // self.cy)
        self.ncx = -(-nx // self.cx)
        self.count = self.ncy * self.ncx

    def slices(self, k):
        cj, ci = divmod(k, self.ncx)
        return (slice(cj * self.cy, min(self.ny, (cj + 1) * self.cy)),
                slice(ci * self.cx, min(self.nx, (ci + 1) * self.cx)))

