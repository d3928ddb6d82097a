# Stage 2 of the data flow (cpp/mesh, cpp/model/stiffness): the mesh stiffness of a pair by the
# potential energy method and by ISO 6336-1, the waveforms k(phase) the model takes, and the loaded
# tooth contact of modified, erroneous or damaged teeth (static transmission error).
"""Mesh stiffness: :func:`mesh_stiffness` (energy method), :func:`iso6336_stiffness`, and the
waveforms :class:`Stiffness` (constant, rectangular, Fourier, table, Chebyshev, the paper's fit);
loaded tooth contact: :func:`loaded_contact`, :class:`Relief`, :class:`ToothErrors`,

:func:`harris_map`, :class:`RootCrack`, :class:`Spall`."""

from .energy_method import MeshStiffness, mesh_stiffness
from .iso6336 import IsoStiffness, iso6336_stiffness
from .waveform import Stiffness, paper_fit
from .modifications import Relief
from .pitch_errors import ToothErrors, iso1328_single_pitch_tolerance
from .contact_result import LoadedContact
from .loaded_contact import loaded_contact
from .harris import HarrisMap, harris_map
from .faults import RootCrack, Spall
from .condition import condition_indicators, fm4, kurtosis, rms

__all__ = ["MeshStiffness", "mesh_stiffness", "IsoStiffness", "iso6336_stiffness", "Stiffness", "paper_fit",
           "Relief", "ToothErrors", "iso1328_single_pitch_tolerance", "LoadedContact", "loaded_contact",
           "HarrisMap", "harris_map", "RootCrack", "Spall",
           "condition_indicators", "fm4", "kurtosis", "rms"]
