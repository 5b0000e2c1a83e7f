"""chi_plan from Python: against the command line, topological facts, and bad input."""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import chi_plan

ROOT = Path(__file__).resolve().parents[3]
SCENES = ROOT / "examples" / "scenes"
CLI = os.environ.get("CHI_PLAN_BIN", str(ROOT / "target" / "release" / "chi-plan"))


def cli(*args, stdin=None):
    if not Path(CLI).exists():
        pytest.fail(f"set CHI_PLAN_BIN to the chi-plan binary (not found at {CLI})")
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True)


def test_plan_matches_the_command_line():
    path = SCENES / "linked_tori.json"
    out = json.loads(cli("plan", str(path)).stdout)
    plan = chi_plan.plan(path)
    assert len(plan) == len(out["classes"]) == 10
    for mine, theirs in zip(plan, out["classes"]):
        assert mine.cost == theirs["cost"]
        assert mine.class_key.dtype == np.int64
        assert mine.class_key.tolist() == theirs["class"]
        np.testing.assert_array_equal(mine.chi, theirs["chi"])
        np.testing.assert_array_equal(mine.path, np.asarray(theirs["path"]))
        assert mine.path.shape[1] == 3
    assert plan.stats["stop"] == "found_k"


def test_scene_as_dict_string_or_path_and_classes_differ_by_integers():
    path = SCENES / "discs_2d.json"
    text = path.read_text()
    a, b, c = (chi_plan.plan(x, k=4) for x in (json.loads(text), text, str(path)))
    assert [p.cost for p in a] == [p.cost for p in b] == [p.cost for p in c]
    costs = [p.cost for p in a]
    assert costs == sorted(costs)
    keys = {tuple(p.class_key) for p in a}
    assert len(keys) == 4
    for p in a:
        d = p.chi - a[0].chi
        np.testing.assert_allclose(d, np.round(d), atol=1e-9)
        np.testing.assert_allclose(d, p.class_key - a[0].class_key, atol=1e-9)


def test_space_time_paths_have_time():
    plan = chi_plan.plan(SCENES / "rotating_loop_4d.json")
    assert len(plan) == 3
    for p in plan:
        assert p.path.shape == (20, 4)
        np.testing.assert_array_equal(p.path[:, 3], np.arange(20.0))


def test_chi_gives_linking_and_winding_numbers():
    t = np.linspace(0, 2 * math.pi, 64, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t), 0 * t], axis=1)
    s = np.linspace(0, 2 * math.pi, 65)
    through = np.stack([1 + np.cos(s), 0 * s, np.sin(s)], axis=1)
    twice = np.concatenate([through, through[1:]])
    away = through + [10.0, 0.0, 0.0]
    x = chi_plan.chi([ring], [through, twice, away])
    assert x.shape == (3, 1)
    np.testing.assert_allclose(np.abs(x[:, 0]), [1.0, 2.0, 0.0], atol=1e-9)
    # 2-D: a point singularity and a loop winding around it once.
    loop = np.stack([np.cos(s), np.sin(s)], axis=1)
    np.testing.assert_allclose(chi_plan.chi([[0.0, 0.0]], [loop]), [[1.0]], atol=1e-12)


def test_replanning_keeps_the_class_when_asked():
    scene = {
        "workspace": {"min": [0, 0], "max": [10, 10]},
        "grid": {"cells": [20, 20]},
        "obstacles": [{"type": "ball", "center": [5.25, 5.25], "radius": 1.5}],
        "start": [1, 5],
        "goal": [9, 5],
    }
    planner = chi_plan.Planner(scene)
    first = planner.plan(k=2)
    assert first[0].cost == pytest.approx(first[1].cost)
    follow = first[0]
    # The disc moves towards the side being followed: plain replanning flips sides.
    below = follow.path[:, 1].min() < 5.0
    planner.set_obstacle_pose(0, [0.0, -1.5 if below else 1.5])
    plain = planner.plan(k=1)[0]
    kept = planner.plan(k=1, same_class_as=follow.path)[0]
    assert plain.class_key.tolist() != follow.class_key.tolist()
    assert kept.class_key.tolist() == follow.class_key.tolist()
    assert kept.cost > plain.cost


def test_bad_input_raises_chi_error_with_the_cli_message():
    bad = '{"workspace": {"min": [0, 0], "max": [4, 4]}, "grid": {"cells": [4, 4]}, "start": [0.5, 0.5], "goal": [9, 9]}'
    with pytest.raises(chi_plan.ChiError) as e:
        chi_plan.plan(bad)
    res = cli("plan", "-", stdin=bad)
    assert res.returncode == 1
    assert res.stderr.strip() == f"chi-plan: {e.value}"
    with pytest.raises(chi_plan.ChiError, match="EOF"):
        chi_plan.Planner('{"workspace": ')
    planner = chi_plan.Planner(SCENES / "discs_2d.json")
    with pytest.raises(chi_plan.ChiError, match="start"):
        planner.plan(start=[float("nan"), 1.0])
    with pytest.raises(chi_plan.ChiError, match="query.k: must be at least 1"):
        planner.plan(k=0)
    with pytest.raises(chi_plan.ChiError, match="obstacle 9 of 5"):
        planner.set_obstacle_pose(9, [0.0, 0.0])
    with pytest.raises(TypeError):
        chi_plan.plan(42)
    with pytest.raises(chi_plan.ChiError):
        chi_plan.chi([[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]], [[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]])


# Nine discs on a 300² lattice: k = 60 takes a few hundred milliseconds of native work.
NINE_DISCS = {
    "workspace": {"min": [0, 0], "max": [100, 100]},
    "grid": {"cells": [300, 300]},
    "obstacles": [
        {"type": "ball", "center": [25 + 25 * (i % 3), 25 + 25 * (i // 3)], "radius": 5} for i in range(9)
    ],
    "start": [1, 1],
    "goal": [99, 99],
}


def test_planners_on_many_threads_agree_with_one_thread():
    # One planner per thread, each planning three times; results equal the sequential ones.
    # The planners really run at once: plan() releases the GIL.
    import threading

    scenes = [SCENES / "discs_2d.json", SCENES / "linked_tori.json", SCENES / "crossing_discs_2d_time.json"] * 2
    scenes += [NINE_DISCS, NINE_DISCS]

    def run(scene):
        p = chi_plan.Planner(scene)
        return [[(c.cost, c.class_key.tolist()) for c in p.plan(k=60)] for _ in range(3)]

    alone = [run(s) for s in scenes]
    together = [None] * len(scenes)

    def worker(i):
        together[i] = run(scenes[i])

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(len(scenes))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == alone


def test_planning_releases_the_gil():
    """While one thread is inside Planner.plan, another runs Python code. (With the GIL held
    for the whole native call, as before, the ticker got no turn until plan returned.)"""
    import threading
    import time

    planner = chi_plan.Planner(NINE_DISCS)
    ticks, done = [], threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    plan = planner.plan(k=60)
    t1 = time.perf_counter()
    done.set()
    t.join()
    assert len(plan) == 60
    inside = [x for x in ticks if t0 < x < t1]
    # The ticker wakes every millisecond or so; require it to have run through the call.
    assert len(inside) >= 0.2 * (t1 - t0) / 0.001, (len(inside), t1 - t0)


def test_every_query_option_reaches_the_planner():
    """The options Planner.plan takes are the scene's query options: each changes the answer
    or is checked (heuristic, max_states, max_abs_chi and verify were missing; the native side
    dropped verify)."""
    scene = SCENES / "discs_2d.json"
    planner = chi_plan.Planner(scene)
    base = planner.plan(k=4)
    assert [c.cost for c in planner.plan(k=4, heuristic="zero")] == pytest.approx([c.cost for c in base], rel=1e-12)
    with pytest.raises(chi_plan.ChiError, match="query.heuristic: unknown variant `manhattan`"):
        planner.plan(k=4, heuristic="manhattan")
    capped = planner.plan(k=4, max_states=50)
    assert capped.stats["stop"] == "memory_cap" and capped.stats["states"] <= 50
    # The cheapest classes pass half-way around some disc (|χ| = 0.5); a bound of 0.45
    # excludes them.
    assert any(abs(x) > 0.45 for c in planner.plan(k=6) for x in c.chi)
    tame = planner.plan(k=6, max_abs_chi=[0.45] * len(base[0].chi))
    assert all(abs(x) <= 0.45 for c in tame for x in c.chi)
    with pytest.raises(chi_plan.ChiError, match="query.max_abs_chi: has 1 entries"):
        planner.plan(k=1, max_abs_chi=[1.0])
    assert [c.cost for c in planner.plan(k=4, verify=True)] == [c.cost for c in base]


def test_limits_return_the_classes_found_so_far():
    planner = chi_plan.Planner(SCENES / "linked_tori.json")
    plan = planner.plan(k=1000, max_bytes=2_000_000)
    assert plan.stats["stop"] == "memory_cap"
    assert plan.stats["bytes"] <= 2_000_000
    assert 0 < len(plan) < 1000
    plan = planner.plan(k=1000, max_seconds=0.0)
    assert plan.stats["stop"] == "time_limit"


def test_docstring_examples_run():
    """The examples in chi_plan's docstrings run and print what they show."""
    import doctest

    result = doctest.testmod(chi_plan)
    assert result.attempted > 0 and result.failed == 0, result
