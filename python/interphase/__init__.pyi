from os import PathLike
from typing import Any, Mapping, Optional, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError): ...
class InstabilityError(RuntimeError): ...

class Orientations(TypedDict):
    theta_C: float
    theta_R: float
    theta_V: float
    theta_A: float
    zeta: float

def orient(phi: float, psi: float, beta: float) -> Orientations: ...

Snapshot = Union[str, PathLike[str], Mapping[str, npt.ArrayLike]]
Spacing = Union[None, float, str, Sequence[float], Sequence[str]]

class StrainField(TypedDict):
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    owner: npt.NDArray[np.int64]
    ux: npt.NDArray[np.float64]
    uy: npt.NDArray[np.float64]
    exx: npt.NDArray[np.float64]
    eyy: npt.NDArray[np.float64]
    exy: npt.NDArray[np.float64]
    gamma_max: npt.NDArray[np.float64]
    e_vol: npt.NDArray[np.float64]
    inside: npt.NDArray[np.bool_]
    measure: str
    method: str

def strain(ref: Snapshot, cur: Snapshot, spacing: Spacing = None, measure: str = "green",
           method: str = "nearest") -> StrainField: ...

Path = Union[str, PathLike[str]]

def run(scene: Path, out: Path, overrides: Optional[Mapping[str, Any]] = None, threads: int = 1,
        figures: bool = False) -> dict[str, Any]: ...
def bands(run_dir: Path, plots: bool = False) -> dict[str, Any]: ...
