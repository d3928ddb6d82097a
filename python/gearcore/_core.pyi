# Typed stub of gearcore's compiled extension (bindings/*.cpp). Internal API: users call the
# gearcore package. tests/test_core_stub.py checks that every name here exists in the module and
# that the module has no public name missing here.
from typing import Any, Callable, Optional, Sequence, overload

import numpy as np
import numpy.typing as npt

__version__: str
sundials_version: str

ArrayLike = npt.ArrayLike
Progress = Optional[Callable[[int, int], None]]

class SolverError(RuntimeError):
    flag: int

class IntegratorOptions:
    method: str
    rtol: float
    atol: float
    max_steps: int
    max_step: float
    bound: float
    propagator_intervals: int
    propagator_degree: int
    propagator_fallback: bool
    def __init__(self) -> None: ...
    def validate(self) -> None: ...

class SimulationOptions:
    transient: int
    periods: int
    samples_per_period: int
    y0: list[float]
    integrator: IntegratorOptions
    def __init__(self) -> None: ...

class LyapunovOptions:
    transient: int
    periods: int
    renormalize: int
    nexp: int
    blocks: int
    y0: list[float]
    integrator: IntegratorOptions
    def __init__(self) -> None: ...

class FloquetOptions:
    n: int
    y0: list[float]
    transient: int
    tol: float
    max_iter: int
    imag_tol: float
    integrator: IntegratorOptions
    def __init__(self) -> None: ...

class SweepOptions:
    transient: int
    samples: int
    max_period: int
    period_tol: float
    range_samples: int
    y0: list[float]
    continuation: bool
    order: list[int]
    threads: int
    lyapunov: bool
    lyapunov_periods: int
    lyapunov_renormalize: int
    floquet: bool
    floquet_options: FloquetOptions
    integrator: IntegratorOptions
    def __init__(self) -> None: ...

class Stiffness:
    @staticmethod
    def constant(value: float) -> Stiffness: ...
    @staticmethod
    def rectangular(contact_ratio: float, high: float, low: float) -> Stiffness: ...
    @staticmethod
    def fourier(mean: float, cos: ArrayLike, sin: ArrayLike) -> Stiffness: ...
    @staticmethod
    def table(phase: ArrayLike, values: ArrayLike) -> Stiffness: ...
    @staticmethod
    def chebyshev(breaks: ArrayLike, coefficients: ArrayLike, columns: int) -> Stiffness: ...
    @staticmethod
    def paper_fit(scale: float = 1.0) -> Stiffness: ...
    @staticmethod
    def paper_fit_mean() -> float: ...
    def __call__(self, phase: ArrayLike) -> np.ndarray: ...
    def scaled(self, factor: float) -> Stiffness: ...
    kind: str
    jumps: list[float]
    mean: float
    min: float
    max: float
    contact_ratio: float
    high: float
    low: float
    fourier_mean: float
    fourier_cos: list[float]
    fourier_sin: list[float]
    scale: float
    table_phase: list[float]
    table_values: list[float]
    chebyshev_breaks: list[float]
    chebyshev_coefficients: list[float]
    chebyshev_columns: int

class ModelParams:
    c11: float
    c22: float
    c33: float
    k11: float
    k22: float
    mass_ratio1: float
    mass_ratio2: float
    Pm: float
    Pa: float
    Ea: float
    Omega: float
    dof: int
    backlash: bool
    def __init__(self) -> None: ...

class TrainMesh:
    coordinate: int
    damping: float
    half_backlash: float
    backlash: bool
    harmonic: int
    phase: float
    gain: list[float]
    def __init__(self) -> None: ...

class TrainHarmonic:
    order: int
    cos: list[float]
    sin: list[float]
    def __init__(self) -> None: ...

class TrainParams:
    n: int
    A: list[float]
    B: list[float]
    f0: list[float]
    forcing: list[TrainHarmonic]
    meshes: list[TrainMesh]
    Omega: float
    def __init__(self) -> None: ...

class Model:
    @overload
    def __init__(self, params: ModelParams, stiffness: Stiffness) -> None: ...
    @overload
    def __init__(self, params: TrainParams, stiffness: Sequence[Stiffness]) -> None: ...
    is_train: bool
    n_meshes: int
    n_pieces: int
    def rhs_at(self, tau: float, y: ArrayLike) -> np.ndarray: ...
    dim: int
    period: float
    jacobian_trace: float
    def rhs(self, tau: float, y: ArrayLike, mode: int, kbar: float) -> np.ndarray: ...
    def jacobian(self, mode: int, kbar: float) -> np.ndarray: ...

def default_initial_state(model: Model) -> list[float]: ...
def simulate(model: Model, options: SimulationOptions) -> dict[str, Any]: ...
def runup(model: Model, Omega: Sequence[float], Pm: Sequence[float], samples_per_period: int,
          y0: Sequence[float], integrator: IntegratorOptions) -> dict[str, Any]: ...
def lyapunov(model: Model, options: LyapunovOptions) -> dict[str, Any]: ...
def floquet(model: Model, options: FloquetOptions) -> dict[str, Any]: ...
def stroboscopic_map(model: Model, x: ArrayLike, n: int,
                     integrator: IntegratorOptions) -> tuple[np.ndarray, np.ndarray]: ...
def sweep(models: Sequence[Model], options: SweepOptions,
          progress: Progress = None) -> dict[str, Any]: ...

def gear_geometry(gear: dict[str, Any]) -> dict[str, Any]: ...
def gear_pair_geometry(pinion: dict[str, Any], gear: dict[str, Any],
                       centre_distance: float = 0.0) -> dict[str, Any]: ...
def gear_tooth_profile(gear: dict[str, Any], points: int = 100) -> dict[str, Any]: ...
def tooth_compliance(gear: dict[str, Any], beta: ArrayLike, width: float) -> dict[str, Any]: ...
def sainsot_coefficients(h_f: float, theta_f: float) -> tuple[float, ...]: ...
def extended_contact_gaps(pinion: dict[str, Any], gear: dict[str, Any], q: ArrayLike,
                          centre_distance: float = 0.0) -> dict[str, Any]: ...
def mesh_stiffness(pinion: dict[str, Any], gear: dict[str, Any], phase: ArrayLike,
                   load: float = 0.0, **kwargs: Any) -> dict[str, Any]: ...
def iso6336_stiffness(pinion: dict[str, Any], gear: dict[str, Any], load: float = 0.0,
                      **kwargs: Any) -> dict[str, Any]: ...
