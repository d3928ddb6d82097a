# What every result class shares: the conversion to xarray and the one-line repr, both delegated to
# xarray_io (imported on use: xarray is an optional dependency and the repr needs none of it).
"""Base of the result dataclasses: ``to_xarray()`` and the short ``repr``."""

__all__ = ["ResultMixin"]


class ResultMixin:
    """Gives a result dataclass ``to_xarray()`` (the converter of :mod:`gearcore.xarray_io` that
    ``_XARRAY`` names) and a one-line ``repr`` (:func:`gearcore.xarray_io.summary`).

    Declare the dataclass with ``repr=False``, or its generated ``__repr__`` hides this one.

    Examples
    --------
    >>> import gearcore
    >>> r = gearcore.simulate(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), transient=10, periods=4)
    >>> repr(r).startswith("SimulationResult(")
    True
    """

    __slots__ = ()
    _XARRAY = None  # the name of the converter in gearcore.xarray_io

    def to_xarray(self):
        """The result as an ``xarray.Dataset``, by the matching converter of :mod:`gearcore.xarray_io`
        (``simulation_to_xarray``, ``bifurcation_to_xarray``, ``regime_map_to_xarray``,
        ``lyapunov_to_xarray``, ``floquet_to_xarray``, ``dynamic_factor_to_xarray``).

        Returns
        -------
        xarray.Dataset
            Named dimensions, ``units`` and ``long_name`` attributes (see the converter).

        Examples
        --------
        >>> import gearcore
        >>> r = gearcore.simulate(gearcore.Model(dof=1, Pm=0.1, Ea=0.1), transient=10, periods=4)
        >>> r.to_xarray()["poincare"].dims
        ('sample', 'state')
        """
        from . import xarray_io

        return getattr(xarray_io, self._XARRAY)(self)

    def __repr__(self):
        from .xarray_io import summary

        return summary(self)
