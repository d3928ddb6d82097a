# The pieces every xarray converter shares (the lazy xarray import, a variable with its units, the
# state and parameter coordinates, settings as JSON), for xarray.py and xarray_analyses.py alike.
"""Shared helpers of the xarray converters."""

import json

import numpy as np

from ..model.labels import parameter_units

__all__ = ["NONDIM", "json_text", "param_coord", "state_coord", "state_names", "var", "xr"]

NONDIM = "1"


def xr():
    try:
        import xarray
    except ImportError:  # pragma: no cover - xarray is installed by scripts/setup.sh
        raise ImportError("to_xarray needs xarray: pip install xarray") from None
    return xarray


def state_names(dim, model=None):
    # A train names its own coordinates; the pair's model has w1, w2, w3; anything else y0, y1, ...
    labels = getattr(model, "state_labels", None)
    if labels is not None and len(labels) == dim:
        return list(labels)
    if dim in (2, 6):
        return ["w3", "w3'"] if dim == 2 else ["w1", "w1'", "w2", "w2'", "w3", "w3'"]
    return [f"y{i}" for i in range(dim)]


def var(dims, data, units, long_name, **attrs):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name, **attrs})


def state_coord(dim, model=None):
    return ("state", np.array(state_names(dim, model)),
            {"units": NONDIM, "long_name": "state component: w = displacement / b, ' = d/dtau"})


def param_coord(name, values):
    units, long_name = parameter_units(name)
    return (name, np.asarray(values, dtype=float), {"units": units, "long_name": long_name})


def json_text(v):
    return json.dumps(v, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))
