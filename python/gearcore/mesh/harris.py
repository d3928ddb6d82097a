# The Harris map of a spur pair: the peak-to-peak static transmission error over the transmitted
# load for given profile modifications, and the design load where it is least (the load the reliefs
# are matched to). Each load is one loaded tooth contact analysis (loaded_contact.py).
"""Harris map: peak-to-peak static TE against load (docs/mesh_stiffness.md, section 14)."""

import numpy as np

from .._internal.validate import vector as _vector
from .loaded_contact import loaded_contact

__all__ = ["HarrisMap", "harris_map"]


class HarrisMap:
    """Peak-to-peak static TE over load (see :func:`harris_map`).

    Attributes
    ----------
    load : ndarray
        Forces along the line of action (N).
    peak_to_peak : ndarray
        Peak-to-peak static TE at each load (m).
    mean_te : ndarray
        Mean static TE at each load (m).
    design_load : float
        The load (N) of the least peak-to-peak TE: the grid minimum refined by the parabola
        through it and its neighbours (the grid point itself at the ends).

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import harris_map
    >>> m = harris_map(gearcore.paper_pair(), [30e3, 60e3, 90e3], points=40)
    >>> m.peak_to_peak.shape
    (3,)
    """

    def __init__(self, load, peak_to_peak, mean_te, options):
        self.load, self.peak_to_peak, self.mean_te = load, peak_to_peak, mean_te
        self.options = dict(options)
        i = int(np.argmin(peak_to_peak))
        self.design_load = float(load[i])
        if 0 < i < load.size - 1:
            x, y = load[i - 1:i + 2], peak_to_peak[i - 1:i + 2]
            a, b, _ = np.polyfit(x, y, 2)
            if a > 0 and x[0] <= -b / (2 * a) <= x[2]:
                self.design_load = float(-b / (2 * a))

    def table(self):
        """Columns of the map for CSV/NPZ output.

        Returns
        -------
        dict of ndarray
            ``load_N``, ``te_peak_to_peak_um``, ``te_mean_um``.

        Examples
        --------
        >>> import gearcore
        >>> from gearcore.mesh import harris_map
        >>> sorted(harris_map(gearcore.paper_pair(), [60e3], points=40).table())
        ['load_N', 'te_mean_um', 'te_peak_to_peak_um']
        """
        return {"load_N": self.load, "te_peak_to_peak_um": self.peak_to_peak * 1e6,
                "te_mean_um": self.mean_te * 1e6}

    def __repr__(self):
        return f"HarrisMap({self.load.size} loads, design load {self.design_load:.4g} N)"


def harris_map(pair, loads, points=180, **options):
    """Peak-to-peak static TE of ``pair`` at each of ``loads`` (N), with the reliefs, errors and
    options of :func:`gearcore.mesh.loaded_contact` given as keywords.

    Returns
    -------
    HarrisMap

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import Relief, harris_map
    >>> pair = gearcore.paper_pair()
    >>> m = harris_map(pair, [20e3, 60e3], points=40, pinion_relief=[Relief("tip", 2e-5, start_roll_angle=0.4)])
    >>> bool(m.design_load in (20e3, 60e3))
    True
    """
    w = _vector("loads", loads, min_length=1)
    if np.any(w <= 0):
        raise ValueError("loads must all be positive (N)")
    w = np.sort(w)
    pp, mean = np.empty(w.size), np.empty(w.size)
    for i, load in enumerate(w):
        r = loaded_contact(pair, load, points, **options)
        pp[i], mean[i] = r.peak_to_peak, r.te.mean()
    return HarrisMap(w, pp, mean, options)
