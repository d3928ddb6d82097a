# Condition indicators of a gear signal (static or dynamic transmission error, acceleration): RMS,
# kurtosis and FM4 (Stewart 1977), the statistics fault-diagnosis studies compare between a healthy
# and a damaged pair.
"""Condition indicators: :func:`rms`, :func:`kurtosis`, :func:`fm4`, :func:`condition_indicators`."""

import numpy as np

from .._internal.validate import integer as _integer
from .._internal.validate import vector as _vector

__all__ = ["rms", "kurtosis", "fm4", "difference_signal", "condition_indicators"]


def _signal(x):
    a = _vector("signal", x, min_length=4)
    return a


def rms(signal):
    """Root mean square of ``signal`` (its units), mean included.

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> round(rms(np.sin(2 * np.pi * np.arange(64) / 64)), 12)
    0.707106781187
    """
    x = _signal(signal)
    return float(np.sqrt(np.mean(x * x)))


def kurtosis(signal):
    """Normalised fourth moment N sum (x - mean)^4 / (sum (x - mean)^2)^2 (3 for Gaussian noise,
    1.5 for a sinusoid); nan for a constant signal.

    Returns
    -------
    float
        Dimensionless.

    Examples
    --------
    >>> import numpy as np
    >>> round(kurtosis(np.sin(2 * np.pi * np.arange(64) / 64)), 12)
    1.5
    """
    x = _signal(signal)
    d = x - x.mean()
    m2 = np.mean(d * d)
    if not m2 > 1e-300 or m2 <= (1e-14 * np.max(np.abs(x))) ** 2:
        return float("nan")
    return float(np.mean(d ** 4) / m2 ** 2)


def difference_signal(signal, mesh_order, revolutions=1, sidebands=1):
    """``signal`` less its regular meshing components: the Fourier lines at the multiples of the mesh
    order (teeth per revolution) and their first ``sidebands`` shaft-order sidebands, and the mean.

    The signal is sampled uniformly over a whole number ``revolutions`` of the shaft (e.g. a
    synchronous average), so shaft order k is the FFT bin k * revolutions.

    Returns
    -------
    ndarray
        The difference signal (units of ``signal``).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(256) / 256
    >>> d = difference_signal(np.cos(2 * np.pi * 10 * t) + 0.1 * np.cos(2 * np.pi * 3 * t), 10)
    >>> round(float(np.abs(d).max()), 12)
    0.1
    """
    x = _signal(signal)
    z = _integer("mesh_order", mesh_order, minimum=1)
    rev = _integer("revolutions", revolutions, minimum=1)
    sb = _integer("sidebands", sidebands, minimum=0)
    spec = np.fft.rfft(x)
    orders = np.arange(spec.size) / rev
    regular = np.zeros(spec.size, dtype=bool)
    regular[0] = True
    for m in range(z, int(orders[-1]) + sb + z + 1, z):
        for s in range(-sb, sb + 1):
            regular |= np.isclose(orders, m + s)
    spec[regular] = 0.0
    return np.fft.irfft(spec, n=x.size)


def fm4(signal, mesh_order, revolutions=1, sidebands=1):
    """FM4 (Stewart 1977): the kurtosis of the :func:`difference_signal`. About 3 for a healthy
    pair's irregular part (noise-like), larger when one tooth's defect stands out.

    Returns
    -------
    float
        Dimensionless; nan when nothing is left but the regular components.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(512) / 512
    >>> x = np.cos(2 * np.pi * 20 * t) + 0.01 * np.random.default_rng(0).normal(size=512)
    >>> bool(2.5 < fm4(x, 20) < 3.5)
    True
    """
    return kurtosis(difference_signal(signal, mesh_order, revolutions, sidebands))


def condition_indicators(signal, mesh_order, revolutions=1, sidebands=1):
    """RMS, kurtosis and FM4 of ``signal`` (see the functions of the same names).

    Returns
    -------
    dict
        ``rms`` (units of the signal), ``kurtosis``, ``fm4``.

    Examples
    --------
    >>> import numpy as np
    >>> sorted(condition_indicators(np.sin(np.arange(100.0)), 5))
    ['fm4', 'kurtosis', 'rms']
    """
    return {"rms": rms(signal), "kurtosis": kurtosis(signal),
            "fm4": fm4(signal, mesh_order, revolutions, sidebands)}
