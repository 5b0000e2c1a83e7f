"""Many planning problems on one scene or map: on this machine's cores, or on a Ray cluster.

    >>> import chi_plan.batch
    >>> scene = {"workspace": {"min": [0, 0], "max": [11, 11]}, "grid": {"cells": [11, 11]},
    ...          "obstacles": [{"type": "ball", "center": [5.5, 5.5], "radius": 1.2}],
    ...          "start": [1.5, 5.5], "goal": [9.5, 5.5]}
    >>> plans = chi_plan.batch.plan_many(scene, [((1.5, 5.5), (9.5, 5.5)), ((1.5, 1.5), (9.5, 9.5))], k=2)
    >>> [len(p) for p in plans]
    [2, 2]

Each worker builds the planner once and reuses it for its share of the problems; results come
back in input order and equal planning the problems one by one (`tests/test_batch.py`).
"""

from __future__ import annotations

import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, List, Optional, Sequence, Tuple

from . import ChiError, Plan, Planner, Scene, _scene_base, _scene_json

MAP_EXTENSIONS = (".map", ".3dmap", ".yaml", ".yml", ".bt")

Problem = Tuple[Sequence[float], Sequence[float]]


def _is_map(source: Any) -> bool:
    return isinstance(source, (str, os.PathLike)) and os.fspath(source).lower().endswith(MAP_EXTENSIONS)


class _Source:
    """What a worker needs to build its planner: picklable (scene text and folder, or a map
    path and its options)."""

    def __init__(self, source: Any, map_options: Dict[str, Any]) -> None:
        if _is_map(source):
            self.map: Optional[str] = os.path.abspath(os.fspath(source))
            self.scene: Optional[str] = None
            self.base: Optional[str] = None
        else:
            self.map = None
            self.scene = _scene_json(source)
            self.base = _scene_base(source)
        self.map_options = map_options

    def planner(self) -> Planner:
        if self.map is not None:
            return Planner.from_map(self.map, **self.map_options)
        p = Planner.__new__(Planner)
        from . import _native

        p._p = _native._Planner(self.scene, self.base)
        p._points_given = True
        return p


def _solve(planner: Planner, problem: Problem, k: int, query: Dict[str, Any]) -> Plan:
    """One problem; its wall time (seconds) joins the plan's stats as ``seconds``."""
    start, goal = problem
    began = time.perf_counter()
    plan = planner.plan(start, goal, k=k, **query)
    plan.stats["seconds"] = time.perf_counter() - began
    return plan


def plan_many(
    scene_or_map: Any,
    problems: Sequence[Problem],
    *,
    k: int = 1,
    engine: str = "local",
    workers: Optional[int] = None,
    unknown: str = "blocked",
    robot_radius: float = 0.0,
    **query: Any,
) -> List[Plan]:
    """Plans every (start, goal) of `problems` on one scene (a dict, JSON text or a scene
    file) or map file (``.map``, ``.3dmap``, ``.yaml``, ``.bt``; `unknown` and
    `robot_radius` apply to it), k classes each, with the query options of
    :meth:`chi_plan.Planner.plan`. Returns the plans in input order.

    `engine="local"` runs `workers` threads (default: the CPU count) here, each with its own
    planner (the GIL is released while planning). `engine="ray"` runs `workers` Ray actors
    (default: the cluster's CPUs), each building the planner once: on the cluster
    ``ray.init(address=…)`` connected to, else on a local one it starts. Ray is optional
    (``pip install 'chi-plan[ray]'``); the workers need chi_plan installed too.
    """
    problems = [(list(map(float, s)), list(map(float, g))) for s, g in problems]
    source = _Source(scene_or_map, {"unknown": unknown, "robot_radius": robot_radius})
    if engine == "local":
        return _local(source, problems, k, workers, query)
    if engine == "ray":
        return _ray(source, problems, k, workers, query)
    raise ChiError(f"engine: \"local\" or \"ray\", not {engine!r}")


def _local(source: _Source, problems, k, workers, query) -> List[Plan]:
    n = max(1, min(workers or os.cpu_count() or 1, len(problems) or 1))
    local = threading.local()

    def run(problem):
        if not hasattr(local, "planner"):
            local.planner = source.planner()
        return _solve(local.planner, problem, k, query)

    # Build once up front so that a bad scene raises here, not inside a worker.
    first = source.planner()
    if n == 1:
        return [_solve(first, p, k, query) for p in problems]
    with ThreadPoolExecutor(max_workers=n) as pool:
        return list(pool.map(run, problems))


def _ray(source: _Source, problems, k, workers, query) -> List[Plan]:
    try:
        import ray
    except ImportError as e:
        raise ChiError(
            "engine=\"ray\" needs Ray: pip install 'chi-plan[ray]' (or pip install ray)"
        ) from e
    if not ray.is_initialized():
        ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    source.planner()  # a bad scene raises here, with the CLI's message
    n = max(1, min(workers or int(ray.cluster_resources().get("CPU", 1)), len(problems) or 1))

    @ray.remote
    class Worker:
        def __init__(self, source: _Source) -> None:
            self.planner = source.planner()

        def solve(self, indices: List[int], chunk: List[Problem]):
            return indices, [_solve(self.planner, p, k, query) for p in chunk]

    actors = [Worker.remote(source) for _ in range(n)]
    shares = [list(range(i, len(problems), n)) for i in range(n)]
    futures = [a.solve.remote(s, [problems[j] for j in s]) for a, s in zip(actors, shares)]
    out: List[Optional[Plan]] = [None] * len(problems)
    try:
        done = ray.get(futures)
    except ray.exceptions.RayTaskError as e:
        # A problem's bad input: the CLI's message, as ChiError, like the local engine.
        raise ChiError(str(getattr(e, "cause", e))) from None
    finally:
        for a in actors:
            ray.kill(a)
    for indices, plans in done:
        for j, p in zip(indices, plans):
            out[j] = p
    return out  # type: ignore[return-value]
