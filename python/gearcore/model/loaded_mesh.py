# The loaded tooth contact as a mesh of the dynamics (issue 30): the stiffness table and the
# displacement excitation (the TE's geometric part as a Fourier series over the excitation period)
# that Drivetrain.add_mesh takes from a gearcore.mesh.LoadedContact, and that series' check.
"""A mesh of the dynamics from the loaded tooth contact: :func:`loaded_mesh`."""

import numpy as np

from .._internal.validate import real

__all__ = ["loaded_mesh", "te_fourier"]


def te_fourier(value):
    """A transmission error's Fourier series (cos, sin), validated, as add_mesh's ``te_fourier`` takes it.

    Parameters
    ----------
    value : (array_like, array_like) or None
        Amplitudes (m) of harmonics h = 1..H of the waveform period, cos and sin, the same length.

    Returns
    -------
    (ndarray, ndarray) or None
        Read-only float arrays; None stays None.

    Examples
    --------
    >>> from gearcore.model.loaded_mesh import te_fourier
    >>> c, s = te_fourier(([1e-6, 0.0], [0.0, 2e-7]))
    >>> c.size, float(s[1])
    (2, 2e-07)
    """
    if value is None:
        return None
    try:
        c, s = (np.array(v, dtype=float).reshape(-1) for v in value)
    except (TypeError, ValueError):
        raise ValueError("te_fourier must be (cos, sin): two equal-length lists of amplitudes (m)") from None
    if c.shape != s.shape or c.size == 0 or not (np.all(np.isfinite(c)) and np.all(np.isfinite(s))):
        raise ValueError(f"te_fourier must be (cos, sin) of the same length >= 1, finite (m), got "
                         f"{c.size} and {s.size}")
    c.setflags(write=False)
    s.setflags(write=False)
    return c, s


def loaded_mesh(contact, harmonics=None):
    """The mesh arguments of :meth:`gearcore.Drivetrain.add_mesh` from a loaded tooth contact.

    The contact force about the loaded static state is, to first order,
    F = W + k_t(t) (delta - te(t)) (W the load, te the static TE, k_t the tangent stiffness), which is
    the model's F = k_t(t) (delta - e(t)) with the displacement excitation e = te - W / k_t: the
    geometric part of the TE (reliefs, pitch and profile errors, where the loaded pairs separate),
    0 for perfect linear teeth, whose whole static TE is the stiffness variation's W / k_t. Under the
    load W the quasi-static deflection is then te(t) exactly.

    Parameters
    ----------
    contact : gearcore.mesh.LoadedContact
        Over its excitation period of ``contact.cycles`` mesh cycles.
    harmonics : int, optional
        Terms of e's Fourier series over that period (default the fewer of 8 per mesh cycle and
        what the positions resolve).

    Returns
    -------
    dict
        ``stiffness`` (the tangent stiffness table, N/m), ``cycles``, ``te_fourier`` ((cos, sin), m),
        ``te_amplitude`` (0.0) and ``teeth``.

    Examples
    --------
    >>> import gearcore
    >>> from gearcore.mesh import loaded_contact
    >>> from gearcore.model.loaded_mesh import loaded_mesh
    >>> m = loaded_mesh(loaded_contact(gearcore.paper_pair(), points=60))
    >>> m["cycles"], m["te_fourier"][0].size
    (1, 8)
    """
    from ..mesh.contact_result import LoadedContact

    if not isinstance(contact, LoadedContact):
        raise ValueError(f"contact must be a gearcore.mesh.LoadedContact, got {type(contact).__name__}")
    n = contact.te.size
    if harmonics is None:
        harmonics = min(8 * contact.cycles, (n - 1) // 2)
    h = int(real("harmonics", harmonics, minimum=1))
    if h != harmonics or h >= n / 2:
        raise ValueError(f"harmonics: must be an integer in [1, {(n - 1) // 2}], got {harmonics!r}")
    e = contact.te - contact.load / contact.stiffness
    spec = np.fft.rfft(e)[1:h + 1] / n
    # Lines at the FFT's roundoff (the orders that are not mesh harmonics, for identical teeth) would
    # each cost the integrator a forcing term: drop them.
    spec[np.abs(spec) <= 1e-12 * max(np.abs(spec).max(), np.abs(e).max())] = 0.0
    return {"stiffness": contact.to_stiffness(), "cycles": contact.cycles,
            "te_fourier": (2.0 * spec.real, -2.0 * spec.imag), "te_amplitude": 0.0,
            "teeth": (contact.pair.pinion.teeth, contact.pair.gear.teeth)}
