"""chi_plan.batch.plan_many: 20 problems of a shipped MovingAI scenario file, on threads and
on a local Ray cluster of 2 CPUs, equal to planning them one by one and to the published
optima."""

import doctest
import os
import sys

import numpy as np
import pytest

import chi_plan
import chi_plan.batch

MAPS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", "shared", "maps", "movingai")


def spread(n=20):
    """Every 10th problem of arena.map.scen, n of them: ((start, goal), published optimum)."""
    all_ = []
    with open(os.path.join(MAPS, "arena.map.scen"), encoding="utf-8") as f:
        next(f)
        for i, line in enumerate(f):
            if i % 10 == 0:
                w = line.split("\t")
                s, g = (float(w[4]) + 0.5, float(w[5]) + 0.5), (float(w[6]) + 0.5, float(w[7]) + 0.5)
                all_.append(((s, g), float(w[8])))
    return all_[:n]


def same(a, b):
    assert len(a) == len(b)
    for p, q in zip(a, b):
        assert [c.cost for c in p] == [c.cost for c in q]
        for x, y in zip(p, q):
            assert np.array_equal(x.class_key, y.class_key)
            assert np.array_equal(x.path, y.path)


@pytest.mark.parametrize("engine", ["local", "ray"])
def test_plan_many_equals_planning_one_by_one_and_the_published_optima(engine):
    if engine == "ray":
        ray = pytest.importorskip("ray")
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        cases = spread(20)
        path = os.path.join(MAPS, "arena.map")
        got = chi_plan.batch.plan_many(path, [p for p, _ in cases], k=2, engine=engine, workers=2)
        planner = chi_plan.Planner.from_map(path)
        serial = [planner.plan(s, g, k=2) for (s, g), _ in cases]
        same(got, serial)
        for plan, (_, optimal) in zip(got, cases):
            assert plan[0].cost == pytest.approx(optimal, rel=1e-5)
            assert plan.stats["seconds"] >= 0
    finally:
        if engine == "ray":
            ray.shutdown()


def test_plan_many_errors():
    scene = {"workspace": {"min": [0, 0], "max": [4, 4]}, "grid": {"cells": [4, 4]},
             "obstacles": [], "start": [0.5, 0.5], "goal": [3.5, 3.5]}
    with pytest.raises(chi_plan.ChiError, match="engine"):
        chi_plan.batch.plan_many(scene, [], engine="spark")
    with pytest.raises(chi_plan.ChiError, match="outside the workspace"):
        chi_plan.batch.plan_many(scene, [((0.5, 0.5), (9.0, 9.0))])


def test_ray_missing_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    scene = {"workspace": {"min": [0, 0], "max": [4, 4]}, "grid": {"cells": [4, 4]},
             "obstacles": [], "start": [0.5, 0.5], "goal": [3.5, 3.5]}
    with pytest.raises(chi_plan.ChiError, match="pip install"):
        chi_plan.batch.plan_many(scene, [((0.5, 0.5), (3.5, 3.5))], engine="ray")


def test_batch_doctest():
    result = doctest.testmod(chi_plan.batch)
    assert result.failed == 0 and result.attempted > 0


def test_the_ray_scenario_example_matches_the_published_optima(tmp_path):
    pytest.importorskip("ray")
    import subprocess

    root = os.path.join(os.path.dirname(__file__), "..", "..", "..")
    out = tmp_path / "arena.csv"
    run = subprocess.run(
        [sys.executable, os.path.join(root, "examples", "python", "scenarios_on_ray.py"),
         os.path.join(MAPS, "arena.map.scen"), "--limit", "20", "--out", str(out)],
        capture_output=True, text=True, timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert "20 problems, 20 equal to the published optimum" in run.stdout
    rows = out.read_text().splitlines()
    assert rows[0] == "line,cost,optimal,rel_diff,seconds" and len(rows) == 21
