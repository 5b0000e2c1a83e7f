"""chi's map readers against independent ones: OctoMap's own (octomap-python, from PyPI)
reading the same .bt, and a ROS map_server map decoded by Python with map_server's
thresholds. The shipped maps are in ../shared/maps (nobody here made them)."""

import os

import numpy as np
import pytest

import chi_plan

MAPS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", "shared", "maps")


def test_octomap_voxels_match_octomaps_own_reader():
    octomap = pytest.importorskip("octomap")
    path = os.path.join(MAPS, "octomap", "geb079.bt")
    ours = chi_plan.read_map(path)
    tree = octomap.OcTree(0.1)
    assert tree.readBinary(path.encode())
    res = tree.getResolution()
    lo = np.asarray(tree.getMetricMin())
    assert ours.resolution == pytest.approx(res, abs=1e-15)
    assert np.allclose(ours.origin, lo, atol=1e-9)
    # OctoMap's leaves, each expanded into its voxels, over the same grid ([z, y, x]).
    want = np.full(ours.cells.shape, chi_plan.UNKNOWN, dtype=np.uint8)
    key_lo = np.rint(lo / res).astype(np.int64)
    for leaf in tree.begin_leafs():
        size = leaf.getSize()
        n = int(round(size / res))
        x, y, z = np.rint((np.asarray(leaf.getCoordinate()) - size / 2) / res).astype(np.int64) - key_lo
        want[z : z + n, y : y + n, x : x + n] = (
            chi_plan.OCCUPIED if tree.isNodeOccupied(leaf) else chi_plan.FREE
        )
    assert ours.cells.shape == want.shape
    differ = np.count_nonzero(ours.cells != want)
    assert differ == 0, f"{differ} voxels differ"
    assert np.count_nonzero(want == chi_plan.OCCUPIED) > 100_000


def _read_pgm(path):
    """A binary PGM (P5) read here: (height, width) uint8 array."""
    with open(path, "rb") as f:
        data = f.read()
    fields, i = [], 0
    while len(fields) < 4:
        if data[i : i + 1] == b"#":
            i = data.index(b"\n", i)
        elif data[i : i + 1].isspace():
            i += 1
        else:
            j = i
            while not data[j : j + 1].isspace():
                j += 1
            fields.append(data[i:j].decode())
            i = j
    assert fields[0] == "P5" and fields[3] == "255"
    w, h = int(fields[1]), int(fields[2])
    return np.frombuffer(data[i + 1 : i + 1 + w * h], dtype=np.uint8).reshape(h, w)


def test_ros_map_matches_map_servers_thresholds():
    ours = chi_plan.read_map(os.path.join(MAPS, "ros", "turtlebot3_world.yaml"))
    pixels = _read_pgm(os.path.join(MAPS, "ros", "turtlebot3_world.pgm"))
    p = (255.0 - pixels) / 255.0  # negate: 0
    want = np.where(p > 0.65, chi_plan.OCCUPIED, np.where(p < 0.196, chi_plan.FREE, chi_plan.UNKNOWN))
    # The image's top row is the largest y: row 0 of the grid is the image's last row.
    assert np.array_equal(ours.cells, want[::-1])
    assert ours.resolution == pytest.approx(0.05)
    assert np.allclose(ours.origin, [-10.0, -10.0])


def test_bad_map_files_name_the_file():
    with pytest.raises(chi_plan.ChiError, match="nothing.bt"):
        chi_plan.read_map("nothing.bt")
    with pytest.raises(chi_plan.ChiError, match="unknown map type"):
        chi_plan.read_map(__file__)


def test_a_scene_files_relative_map_resolves_against_its_folder(tmp_path):
    scene = tmp_path / "scene.json"
    (tmp_path / "tiny.map").write_text("type octile\nheight 3\nwidth 5\nmap\n.....\n..@..\n.....\n")
    scene.write_text('{"map": {"file": "tiny.map"}, "start": [0.5, 1.5], "goal": [4.5, 1.5], "query": {"k": 2}}')
    plan = chi_plan.Planner(str(scene)).plan()
    # Above or below the one blocked cell: two classes of equal cost 2 + 2·√2.
    assert len(plan) == 2
    assert plan[0].cost == pytest.approx(2 + 2 * 2**0.5)
    assert plan[1].cost == pytest.approx(plan[0].cost)


def test_from_occupancy_plans_as_the_map_file_does():
    # The ROS map read into numpy, handed back as a bool array (row 0 at the origin), as
    # int8 ROS values and as uint8 values: the same classes as planning on the .yaml itself.
    path = os.path.join(MAPS, "ros", "turtlebot3_world.yaml")
    m = chi_plan.read_map(path)
    start, goal = (-2.0, -0.5), (2.0, 0.5)
    want = chi_plan.Planner.from_map(path).plan(start, goal, k=4)
    assert len(want) == 4
    ros = np.where(m.cells == chi_plan.UNKNOWN, -1, np.where(m.cells == chi_plan.OCCUPIED, 100, 0)).astype(np.int8)
    grids = [
        (m.cells == chi_plan.OCCUPIED) | (m.cells == chi_plan.UNKNOWN),
        ros,
        np.where(ros < 0, 100, ros).astype(np.uint8),
    ]
    for grid in grids:
        got = chi_plan.Planner.from_occupancy(grid, m.resolution, m.origin).plan(start, goal, k=4)
        assert [c.cost for c in got] == pytest.approx([c.cost for c in want])
        for a, b in zip(got, want):
            assert np.array_equal(a.class_key, b.class_key)
            assert np.allclose(a.path, b.path)


def test_from_occupancy_in_3d_and_bad_grids():
    grid = np.zeros((4, 6, 8), dtype=bool)  # [z, y, x]
    grid[:, 3, 4] = True  # a pillar through every layer at x = 4, y = 3
    p = chi_plan.Planner.from_occupancy(grid, 0.5, (1.0, 2.0, 3.0))
    plan = p.plan((1.25, 3.75, 4.0), (4.75, 3.75, 4.0), k=2)
    assert len(plan) == 2 and plan[0].path.shape[1] == 3
    # The path points are cell centres of the given origin and resolution.
    assert np.allclose((plan[0].path - (1.25, 2.25, 3.25)) / 0.5 % 1.0, 0.0)
    with pytest.raises(chi_plan.ChiError, match="start, goal"):
        p.plan()
    with pytest.raises(chi_plan.ChiError, match="2-D"):
        chi_plan.Planner.from_occupancy(np.zeros(5, dtype=bool))
    with pytest.raises(chi_plan.ChiError, match="resolution"):
        chi_plan.Planner.from_occupancy(np.zeros((3, 3), dtype=bool), 0.0)
    with pytest.raises(chi_plan.ChiError, match="dtype"):
        chi_plan.Planner.from_occupancy(np.zeros((3, 3)))
    with pytest.raises(chi_plan.ChiError, match="map cell"):
        blocked = np.ones((3, 3), dtype=bool)
        chi_plan.Planner.from_occupancy(blocked).plan((0.5, 0.5), (2.5, 2.5))


def test_min_hole_drops_small_holes_from_python():
    path = os.path.join(MAPS, "movingai", "random512-10-1.map")
    m = chi_plan.read_map(path)
    plain = chi_plan.Planner.from_map(path).plan((10.5, 20.5), (500.5, 480.5), k=1)
    coarse = chi_plan.Planner.from_occupancy(m.cells == chi_plan.OCCUPIED, min_hole=5).plan(
        (10.5, 20.5), (500.5, 480.5), k=1
    )
    assert len(plain.stats["components"]) == 16694
    assert len(coarse.stats["components"]) == 430
    assert coarse.stats["dropped"][0]["reason"] == "min_size"
    assert coarse[0].cost == pytest.approx(plain[0].cost)
