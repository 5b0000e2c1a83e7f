"""Type stubs for chi_plan."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy as np

Scene = Union[Dict[str, Any], str, os.PathLike[str]]

class ChiError(ValueError):
    """Bad input: the message is the chi-plan command line's (`path: what is wrong`)."""

class PathClass:
    cost: float
    chi: np.ndarray
    class_key: np.ndarray
    path: np.ndarray

class Plan(List[PathClass]):
    stats: Dict[str, Any]
    @property
    def classes(self) -> List[PathClass]: ...

class Planner:
    def __init__(self, scene: Scene) -> None: ...
    @classmethod
    def from_occupancy(
        cls,
        grid: Any,
        resolution: float = ...,
        origin: Optional[Sequence[float]] = ...,
        *,
        unknown: str = ...,
        occupied_threshold: int = ...,
        robot_radius: float = ...,
        connectivity: str = ...,
        min_hole: float = ...,
    ) -> "Planner": ...
    @classmethod
    def from_map(
        cls,
        path: Union[str, os.PathLike[str]],
        *,
        unknown: str = ...,
        robot_radius: float = ...,
        connectivity: str = ...,
        min_hole: float = ...,
    ) -> "Planner": ...
    @property
    def dim(self) -> int: ...
    def plan(
        self,
        start: Optional[Sequence[float]] = ...,
        goal: Optional[Sequence[float]] = ...,
        *,
        k: Optional[int] = ...,
        epsilon: Optional[float] = ...,
        max_cost: Optional[float] = ...,
        max_expansions: Optional[int] = ...,
        max_states: Optional[int] = ...,
        max_bytes: Optional[int] = ...,
        max_seconds: Optional[float] = ...,
        heuristic: Optional[str] = ...,
        target: Optional[Sequence[int]] = ...,
        forbidden: Optional[Sequence[Sequence[int]]] = ...,
        allowed: Optional[Sequence[Sequence[int]]] = ...,
        max_abs_chi: Optional[Sequence[float]] = ...,
        same_class_as: Optional[Any] = ...,
        verify: Optional[bool] = ...,
    ) -> Plan: ...
    def set_obstacle_pose(
        self,
        index: int,
        translation: Sequence[float],
        rotation: Optional[Sequence[float]] = ...,
    ) -> None: ...

def plan(scene: Scene, k: Optional[int] = ..., **options: Any) -> Plan: ...
@overload
def chi(singularities: Sequence[Any], chains: Sequence[Any]) -> np.ndarray: ...
@overload
def chi(
    singularities: Sequence[Any], chains: Sequence[Any], *, with_error: bool
) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]: ...

FREE: int
OCCUPIED: int
UNKNOWN: int

class OccupancyMap:
    cells: np.ndarray
    origin: np.ndarray
    resolution: float

def read_map(path: Union[str, os.PathLike[str]]) -> OccupancyMap: ...
