"""chi_plan — homotopy-aware path planning from Python.

The k cheapest paths in distinct homotopy classes around obstacles (the χ invariant of
Bhattacharya, Likhachev and Kumar), computed by the chi Rust library.

    >>> import chi_plan
    >>> classes = chi_plan.plan("examples/scenes/linked_tori.json", k=3)   # doctest: +SKIP
    >>> classes[0].cost, classes[0].class_key, classes[0].path.shape       # doctest: +SKIP
    (23.295..., array([1, 1]), (15, 3))

Scenes are the JSON format of `chi-plan plan` (README.md of the repository): a dict, a JSON
string, or a path to a file. Errors raise :class:`ChiError` with the command line's message.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import ChiError

__all__ = ["ChiError", "OccupancyMap", "PathClass", "Plan", "Planner", "plan", "chi", "read_map"]

Scene = Union[Dict[str, Any], str, "os.PathLike[str]"]


def _scene_base(scene: Scene) -> Optional[str]:
    """The folder a scene file's relative map path resolves against (None: the working
    directory)."""
    if isinstance(scene, os.PathLike) or (
        isinstance(scene, str) and not scene.lstrip().startswith("{")
    ):
        return os.path.dirname(os.path.abspath(os.fspath(scene)))
    return None


def _scene_json(scene: Scene) -> str:
    """A scene as JSON text: a dict, JSON text, or a path to a file."""
    if isinstance(scene, dict):
        return json.dumps(scene)
    if isinstance(scene, os.PathLike):
        with open(scene, encoding="utf-8") as f:
            return f.read()
    if isinstance(scene, str):
        if scene.lstrip().startswith("{"):
            return scene
        with open(scene, encoding="utf-8") as f:
            return f.read()
    raise TypeError(f"a scene is a dict, a JSON string or a path, not {type(scene).__name__}")


@dataclass(frozen=True)
class PathClass:
    """One homotopy class: its cheapest path found."""

    cost: float
    """Path cost (sum of edge weights)."""
    chi: np.ndarray
    """χ of the path, one float per singularity component."""
    class_key: np.ndarray
    """The integer class key (int64), one entry per component."""
    path: np.ndarray
    """The path's points, an (n, D) float array (space-time scenes: the last column is t)."""
    lattice_cost: Optional[float] = None
    """Smoothed plans only: the cost of the lattice path the search found (``cost`` is then
    the smoothed length)."""
    lattice_rank: Optional[int] = None
    """Smoothed plans only: the class's place (from 0) in the search's lattice-cost order."""


class Plan(list):
    """The classes of one query, cheapest first (a list of :class:`PathClass`), with the
    search statistics in :attr:`stats` (``stop``, ``reason``, ``expansions``, …)."""

    def __init__(self, classes: List[PathClass], stats: Dict[str, Any]) -> None:
        super().__init__(classes)
        self.stats = stats

    @property
    def classes(self) -> List[PathClass]:
        """The classes as a plain list."""
        return list(self)


def _query(**options: Any) -> Optional[str]:
    q: Dict[str, Any] = {}
    for name, value in options.items():
        if value is None:
            continue
        if name == "same_class_as":
            value = np.asarray(value, dtype=float).tolist()
        elif name in ("target",):
            value = [int(x) for x in value]
        elif name in ("forbidden", "allowed"):
            value = [[int(x) for x in key] for key in value]
        q[name] = value
    return json.dumps(q) if q else None


def _plan_from_json(text: str) -> Plan:
    out = json.loads(text)
    classes = [
        PathClass(
            cost=float(c["cost"]),
            chi=np.asarray(c["chi"], dtype=float),
            class_key=np.asarray(c["class"], dtype=np.int64),
            path=np.asarray(c["path"], dtype=float),
            lattice_cost=c.get("lattice_cost"),
            lattice_rank=c.get("lattice_rank"),
        )
        for c in out["classes"]
    ]
    return Plan(classes=classes, stats=out["stats"])


class Planner:
    """A planner for one scene: lattice, skeletons and class keys built once, then reused by
    every query (edge keys and the heuristic are cached between queries). Use one planner
    from one thread at a time; distinct planners may run in parallel."""

    def __init__(self, scene: Scene) -> None:
        self._p = _native._Planner(_scene_json(scene), _scene_base(scene))
        self._points_given = True

    @classmethod
    def from_occupancy(
        cls,
        grid: Any,
        resolution: float = 1.0,
        origin: Optional[Sequence[float]] = None,
        *,
        unknown: str = "blocked",
        occupied_threshold: int = 65,
        robot_radius: float = 0.0,
        connectivity: str = "full",
        min_hole: float = 0.0,
    ) -> "Planner":
        """A planner on an occupancy grid held as a numpy array: 2-D indexed [row, column],
        3-D indexed [z, y, x], element [j, i] the cell whose centre is origin + ((i + ½)·r,
        (j + ½)·r) — row 0 at the origin, as nav_msgs and :func:`read_map` have it. dtype
        bool: True is occupied; signed integers: the ROS convention (−1 unknown, 0–100,
        occupied iff ≥ `occupied_threshold`); unsigned: occupied iff ≥ `occupied_threshold`.
        `unknown` is ``"blocked"`` or ``"free"``; holes smaller than `min_hole` (area or
        volume, world units) carry no class key. Give `start` and `goal` to :meth:`plan`.

        >>> import numpy as np
        >>> grid = np.zeros((5, 7), dtype=bool)
        >>> grid[2, 3] = True                       # one blocked cell, centre (3.5, 2.5)
        >>> p = Planner.from_occupancy(grid)
        >>> below, above = p.plan((0.5, 2.5), (6.5, 2.5), k=2)   # around it on either side
        >>> round(below.cost, 4), round(above.cost, 4)
        (6.8284, 6.8284)
        """
        a = np.asarray(grid)
        if a.ndim not in (2, 3) or 0 in a.shape:
            raise ChiError(f"grid: give a 2-D [row, column] or 3-D [z, y, x] array, not shape {a.shape}")
        if unknown not in ("blocked", "free"):
            raise ChiError(f"unknown: \"blocked\" or \"free\", not {unknown!r}")
        t = int(occupied_threshold)
        if a.dtype == np.bool_:
            # False/True are the bytes 0/1, the free/occupied codes: a view, no conversion.
            codes = a.view(np.uint8)
        elif np.issubdtype(a.dtype, np.signedinteger):
            codes = np.where(a < 0, 2, np.where(a >= t, 1, 0)).astype(np.uint8)
        elif np.issubdtype(a.dtype, np.unsignedinteger):
            codes = (a >= t).astype(np.uint8)
        else:
            raise ChiError(f"grid: dtype {a.dtype} is not bool or an integer type (ROS values)")
        dims = [int(n) for n in reversed(a.shape)]
        o = [0.0] * a.ndim if origin is None else [float(x) for x in origin]
        centre = [o[k] + dims[k] * float(resolution) / 2 for k in range(len(o))] if len(o) == a.ndim else o
        scene = {"start": centre, "goal": centre, "robot_radius": float(robot_radius),
                 "grid": {"connectivity": connectivity},
                 "skeleton": {"method": "auto", "min_size": float(min_hole)}}
        self = cls.__new__(cls)
        self._p = _native._Planner.from_grid(
            json.dumps(scene), dims, o, float(resolution),
            # The codes cross to the planner once (abi3 before Python 3.11 has no buffer
            # protocol); the planner builds its own structures from them.
            np.ascontiguousarray(codes).tobytes(), unknown == "blocked")
        self._points_given = False
        return self

    @classmethod
    def from_map(
        cls,
        path: Union[str, "os.PathLike[str]"],
        *,
        unknown: str = "blocked",
        robot_radius: float = 0.0,
        connectivity: str = "full",
        min_hole: float = 0.0,
    ) -> "Planner":
        """A planner on a map file (the formats :func:`read_map` reads: ``.map``, ``.3dmap``,
        ``.yaml`` with its image, ``.bt``), one lattice cell per map cell. Give `start` and
        `goal` to :meth:`plan`."""
        m = read_map(path)
        centre = [float(o + n * m.resolution / 2) for o, n in zip(m.origin, reversed(m.cells.shape))]
        scene = {"map": {"file": os.path.abspath(os.fspath(path)), "unknown": unknown},
                 "start": centre, "goal": centre, "robot_radius": float(robot_radius),
                 "grid": {"connectivity": connectivity},
                 "skeleton": {"method": "auto", "min_size": float(min_hole)}}
        self = cls(scene)
        self._points_given = False
        return self

    @property
    def dim(self) -> int:
        """Coordinates of a path point (space, plus t in space-time scenes)."""
        return self._p.dim

    def plan(
        self,
        start: Optional[Sequence[float]] = None,
        goal: Optional[Sequence[float]] = None,
        *,
        k: Optional[int] = None,
        epsilon: Optional[float] = None,
        max_cost: Optional[float] = None,
        max_expansions: Optional[int] = None,
        max_states: Optional[int] = None,
        max_bytes: Optional[int] = None,
        max_seconds: Optional[float] = None,
        heuristic: Optional[str] = None,
        target: Optional[Sequence[int]] = None,
        forbidden: Optional[Sequence[Sequence[int]]] = None,
        allowed: Optional[Sequence[Sequence[int]]] = None,
        max_abs_chi: Optional[Sequence[float]] = None,
        same_class_as: Optional[Any] = None,
        verify: Optional[bool] = None,
        smooth: Optional[bool] = None,
        smooth_rounds: Optional[int] = None,
    ) -> Plan:
        """The k cheapest classes from `start` to `goal` (default: the scene's). Options
        override the scene's query (README.md, "Query"): `heuristic` is ``"exact"``,
        ``"euclidean"`` or ``"zero"``; `max_abs_chi` bounds |χ| per component;
        `same_class_as` (an (n, D) array, e.g. the rest of the path being followed, starting
        at the robot's pose) keeps the class of that path; `verify` checks χ of every
        returned path, integrated afresh, against its class key; `smooth` shortens each path
        within its class (``cost`` becomes the smoothed length, ``lattice_cost`` the lattice
        path's; classes re-sorted), with `smooth_rounds` rounds of relaxation after the
        shortcuts. The GIL is released while the planner runs.

        >>> p = Planner({"workspace": {"min": [0, 0], "max": [11, 11]}, "grid": {"cells": [11, 11]},
        ...              "obstacles": [{"type": "ball", "center": [5.5, 5.5], "radius": 1.2}],
        ...              "start": [1.5, 5.5], "goal": [9.5, 5.5]})
        >>> above, below = p.plan(k=2, verify=True)   # the two sides of the disc, mirror images
        >>> round(above.cost, 4) == round(below.cost, 4), abs(int(above.class_key[0] - below.class_key[0]))
        (True, 1)
        """
        q = _query(
            k=k,
            epsilon=epsilon,
            max_cost=max_cost,
            max_expansions=max_expansions,
            max_states=max_states,
            max_bytes=max_bytes,
            max_seconds=max_seconds,
            heuristic=heuristic,
            target=target,
            forbidden=forbidden,
            allowed=allowed,
            max_abs_chi=None if max_abs_chi is None else [float(x) for x in max_abs_chi],
            same_class_as=same_class_as,
            verify=verify,
            smooth=smooth,
            smooth_rounds=smooth_rounds,
        )
        if not self._points_given and (start is None or goal is None):
            raise ChiError("start, goal: a planner made from a map or grid needs both")
        s = None if start is None else [float(x) for x in start]
        g = None if goal is None else [float(x) for x in goal]
        return _plan_from_json(self._p.plan(s, g, q))

    def set_obstacle_pose(
        self,
        index: int,
        translation: Sequence[float],
        rotation: Optional[Sequence[float]] = None,
    ) -> None:
        """Moves obstacle `index` relative to its pose in the scene: rotated by the
        axis-angle vector `rotation` (radians; 2-D: its z entry) about its centre, then
        translated. The next query plans around the moved obstacle."""
        r = [0.0, 0.0, 0.0] if rotation is None else [float(x) for x in rotation]
        if len(r) != 3:
            raise ChiError("rotation: give an axis-angle vector of 3 numbers")
        self._p.set_obstacle_pose(int(index), [float(x) for x in translation], r)


FREE = 0
"""A free cell in :attr:`OccupancyMap.cells`."""
OCCUPIED = 1
"""An occupied cell."""
UNKNOWN = 2
"""A cell the map does not know."""


@dataclass(frozen=True)
class OccupancyMap:
    """A map file read by chi (the same reader a scene's ``"map"`` block uses)."""

    cells: np.ndarray
    """uint8 codes (FREE, OCCUPIED, UNKNOWN) indexed [y, x] in 2-D, [z, y, x] in 3-D: cell
    (x, y[, z]) covers origin + (x, y[, z])·resolution up to one resolution more."""
    origin: np.ndarray
    """The lower corner of cell 0, in world coordinates."""
    resolution: float
    """The cell edge."""


def read_map(path: Union[str, "os.PathLike[str]"]) -> OccupancyMap:
    """Reads a map file: MovingAI ``.map``, Warframe ``.3dmap``, ROS map_server ``.yaml``
    (with its PGM or PNG), OctoMap ``.bt``. Bad files raise :class:`ChiError` naming the
    file and line."""
    dims, origin, resolution, data = _native.read_map(os.fspath(path))
    cells = np.frombuffer(data, dtype=np.uint8).reshape(tuple(reversed(dims)))
    return OccupancyMap(cells=cells, origin=np.asarray(origin, dtype=float), resolution=resolution)


def plan(scene: Scene, k: Optional[int] = None, **options: Any) -> Plan:
    """The k cheapest homotopy classes of a scene (a dict, JSON text or a path). Options as
    :meth:`Planner.plan` (start, goal, epsilon, max_cost, …)."""
    return Planner(scene).plan(k=k, **options)


def chi(
    singularities: Sequence[Any], chains: Sequence[Any], *, with_error: bool = False
) -> Union[np.ndarray, "tuple[np.ndarray, np.ndarray]"]:
    """χ of polylines: an array of shape (len(chains), len(singularities)); with
    `with_error`, also the bound on each value's error (same shape).

    Each singularity is a closed polyline (an (n, D) array; the last point joins the first)
    or, in D = 2, a single point (shape (D,)); each chain is an open polyline (an (n, D)
    array). D is 2 … 6. A closed chain's χ is an integer (a winding or linking number).
    A quadrature that does not converge raises :class:`ChiError`.

    >>> w = chi([[0.0, 0.0]], [[[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]])
    >>> round(float(w[0, 0]), 12)   # half way around the origin, counter-clockwise
    0.5
    """
    sings = []
    for s in singularities:
        a = np.asarray(s, dtype=float)
        sings.append(
            {"points": [a.tolist()]} if a.ndim == 1 else {"polyline": a.tolist(), "closed": True}
        )
    chs = [{"polyline": np.asarray(c, dtype=float).tolist()} for c in chains]
    out = json.loads(_native.chi_json(json.dumps({"singularities": sings, "chains": chs})))
    values = np.asarray(out["chi"], dtype=float).reshape(len(chs), len(sings))
    if with_error:
        return values, np.asarray(out["error"], dtype=float).reshape(len(chs), len(sings))
    return values
