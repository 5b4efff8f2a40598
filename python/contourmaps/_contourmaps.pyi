"""Type stubs of the native module. The public API is the `contourmaps` package, which checks
arrays and keywords and passes C-contiguous float64 / int64 arrays here."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]
_F64 = npt.NDArray[np.float64]
_I32 = npt.NDArray[np.int32]
_I64 = npt.NDArray[np.int64]
_Labels = Optional[Tuple[_F64, List[str]]]
_Landmarks = Optional[List[Tuple[str, float, float]]]

class Error(ValueError): ...

class _AlignArgs(TypedDict):
    points: int
    smoothing: float
    features: str
    step_penalty: float
    reflections: bool
    refine: str
    anchors: List[str]

class _ImproveArgs(TypedDict):
    method: str
    max_iter: int
    threshold: float
    noise_tolerance: float
    noise_resolution: float
    stall_tolerance: float
    lp_solver: str
    lp_generate: bool
    noise_floor: Optional[float]

class _Alignment(TypedDict):
    map_ab: _I32
    map_ba: _I32
    cost: float
    points_a: _F64
    points_b: _F64
    reflected: bool
    features: str
    elastic_cost: Optional[float]

def _defaults() -> Dict[str, Any]: ...
def read(path: _Path, invert: bool) -> _F64: ...
def read_annotations(
    path: _Path, outline: Optional[_F64]
) -> Union[Tuple[str, _F64, List[str]], Tuple[str, List[str], _F64]]: ...
def read_tps(path: _Path) -> List[Dict[str, Any]]: ...
def write_tps(
    specimens: List[
        Tuple[Optional[str], Optional[str], Optional[float], Optional[str], _F64, List[_F64]]
    ],
    path: _Path,
) -> None: ...
def resample(outline: _F64, points: int) -> _F64: ...
def curvature(points: _F64, smoothing: float) -> _F64: ...
def align(a: _F64, b: _F64, options: _AlignArgs, threads: Optional[int]) -> _Alignment: ...
def align_pairs(
    points: _F64, pairs: _I64, options: _AlignArgs, threads: Optional[int]
) -> Tuple[_I32, _I32, _F64]: ...
def choose_front_end(
    points: _F64,
    candidates: Sequence[Tuple[str, _I64]],
    pairs: _I64,
    smoothing: float,
    step_penalty: float,
) -> Tuple[str, List[Tuple[str, float]], float]: ...
def improve(
    points: _F64,
    maps: _I64,
    costs: Optional[_F64],
    names: List[str],
    labels: List[_Labels],
    landmarks: List[_Landmarks],
    options: _ImproveArgs,
    morphometrics: Tuple[Optional[str], int],
    threads: Optional[int],
) -> RunOutput: ...
def evaluate(
    points: _F64,
    maps: _I64,
    names: List[str],
    labels: List[_Labels],
    landmarks: List[_Landmarks],
) -> Tuple[_F64, _F64]: ...

class Collection:
    def __new__(
        cls,
        outlines: List[_F64],
        names: List[str],
        labels: List[_Labels],
        landmarks: List[_Landmarks],
    ) -> Collection: ...
    @staticmethod
    def from_folder(path: _Path, recursive: bool, skip_bad: bool, invert: bool) -> Collection: ...
    @property
    def names(self) -> List[str]: ...
    @property
    def outlines(self) -> List[_F64]: ...
    @property
    def classes(self) -> List[Optional[str]]: ...
    @property
    def labels(self) -> List[_Labels]: ...
    @property
    def landmarks(self) -> List[_Landmarks]: ...
    @property
    def folder(self) -> Optional[str]: ...
    @property
    def skipped(self) -> List[Tuple[str, str]]: ...
    def __len__(self) -> int: ...
    def resampled(self, points: int) -> _F64: ...
    def neighbor_pairs(self, k: Optional[int], points: int) -> _I64: ...
    def run(
        self,
        align: _AlignArgs,
        neighbors: Optional[int],
        improve: _ImproveArgs,
        morphometrics: Tuple[Optional[str], int],
        threads: Optional[int],
    ) -> RunOutput: ...

class RunOutput:
    @property
    def names(self) -> List[str]: ...
    @property
    def points(self) -> _F64: ...
    @property
    def initial(self) -> _I32: ...
    @property
    def final_maps(self) -> _I32: ...
    @property
    def front_end(self) -> Optional[str]: ...
    def pairs(self) -> List[Tuple[str, Union[List[str], _F64]]]: ...
    def iterations(self) -> Tuple[List[str], List[List[str]]]: ...
    def summary(self) -> str: ...
    def morphometrics(self) -> Dict[str, Any]: ...
    def write(
        self,
        out: _Path,
        render: bool,
        transfer: int,
        pairs: List[Tuple[str, str]],
        export_lp: bool,
    ) -> None: ...
