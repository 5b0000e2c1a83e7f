"""The ROS 2 node end to end on loopback: launch it, send a goal from a client node, receive
k paths and a summary, and compare with chi_plan.plan on the same scene."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import chi_plan

import rclpy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path as PathMsg
from std_msgs.msg import String

ROOT = Path(__file__).resolve().parents[3]
SCENE = ROOT / "examples" / "scenes" / "discs_2d.json"
K = 3


class Client:
    """A client node: publishes start/goal, collects paths and summaries."""

    def __init__(self, k):
        self.node = rclpy.create_node("chi_plan_test_client")
        self.paths, self.summary = {}, []
        for i in range(k):
            self.node.create_subscription(
                PathMsg, f"chi/class_{i}", lambda m, i=i: self.paths.__setitem__(i, m), 10
            )
        self.node.create_subscription(String, "chi/summary", lambda m: self.summary.append(m.data), 10)
        self.start = self.node.create_publisher(PoseStamped, "start_pose", 10)
        self.goal = self.node.create_publisher(PoseStamped, "goal_pose", 10)

    def spin(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            rclpy.spin_once(self.node, timeout_sec=0.05)

    def request(self, node, s, g, count, timeout=60):
        """Sends start then goal until `count` summaries have arrived."""
        deadline = time.time() + timeout
        while time.time() < deadline and len(self.summary) < count:
            assert node.poll() is None, node.stderr.read()
            for pub, p in ((self.start, s), (self.goal, g)):
                msg = PoseStamped()
                msg.header.frame_id = "map"
                msg.pose.position.x, msg.pose.position.y = p
                pub.publish(msg)
                self.spin(0.05)
            self.spin(0.5)
        assert len(self.summary) >= count, f"no plan from the node within {timeout} s"
        # Let the newest plan's messages all arrive (several goals may have been sent).
        self.spin(1.0)
        return json.loads(self.summary[-1])


def stop(node):
    """Ends the node: SIGTERM, then SIGKILL if rclpy does not exit within 10 s."""
    node.terminate()
    try:
        node.wait(timeout=10)
    except subprocess.TimeoutExpired:
        node.kill()
        node.wait(timeout=10)


def launch(*params):
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    args = [sys.executable, "-m", "chi_plan.ros", "--ros-args"]
    for p in params:
        args += ["-p", p]
    return subprocess.Popen(args, stderr=subprocess.PIPE, text=True)


def test_node_publishes_the_k_cheapest_classes():
    node = launch(f"scene:={SCENE}", f"k:={K}")
    rclpy.init()
    client = Client(K)
    s, g = [2.0, 1.0], [18.0, 19.0]
    try:
        got = client.request(node, s, g, 1)
        expect = chi_plan.plan(SCENE, k=K, start=s, goal=g)
        assert got["costs"] == [c.cost for c in expect]
        assert got["class_keys"] == [c.class_key.tolist() for c in expect]
        for i, c in enumerate(expect):
            poses = client.paths[i].poses
            assert client.paths[i].header.frame_id == "map"
            assert len(poses) == len(c.path)
            assert [poses[0].pose.position.x, poses[0].pose.position.y] == c.path[0].tolist()
            assert [poses[-1].pose.position.x, poses[-1].pose.position.y] == c.path[-1].tolist()
    finally:
        client.node.destroy_node()
        rclpy.shutdown()
        stop(node)


def assert_kept_class(first, second, s2, g2):
    """`second`, planned from s2 to g2 after `first` was published, is in first's class, and a
    plain plan from s2 is not. The reference the node keeps: from s2 to the followed path's
    nearest point, along it, to g2; joined to the new path's ends (the start and goal cell
    centres), so same class ⇔ equal χ around every hole."""
    nearest = min(range(len(first)), key=lambda i: (first[i][0] - s2[0]) ** 2 + (first[i][1] - s2[1]) ** 2)
    reference = [second[0], s2] + first[nearest:] + [g2, second[-1]]
    plain = chi_plan.plan(SCENE, k=1, start=s2, goal=g2)[0].path
    scene = json.loads(SCENE.read_text())
    holes = [o["center"] for o in scene["obstacles"][:4]]
    x = chi_plan.chi(holes, [second, reference, plain])
    assert abs(x[0] - x[1]).max() < 1e-9, x
    # Without the guard the plan would have switched class here.
    assert abs(x[2] - x[1]).max() > 0.5, x


@pytest.mark.parametrize(
    "s2, g2",
    [
        # Cell centres (the lattice's own start and goal points).
        ([10.25, 6.25], [17.75, 18.75]),
        # A robot's pose is never a cell centre: the reference the node builds then starts
        # off the start cell's centre (this case returned an extra lap before the planner
        # joined references to the start and goal cells).
        ([10.41, 6.08], [17.62, 18.93]),
    ],
)
def test_keep_class_replans_in_the_followed_class(s2, g2):
    """With keep_class, a plan from a point further along the followed path stays in its
    class: χ (around the discs' centres) of the new path equals χ of the reference the node
    keeps, closed up by straight joins to the new path's ends."""
    node = launch(f"scene:={SCENE}", "k:=1", "keep_class:=true")
    rclpy.init()
    client = Client(1)
    # A start whose cheapest class is unique (from [2, 1] two classes tie at one cost, and
    # which comes first is a matter of rounding): class [-1, 0, 0, 0], 1.17 below the next.
    s, g = [1.0, 2.0], [18.0, 19.0]
    try:
        client.request(node, s, g, 1)
        first = [[p.pose.position.x, p.pose.position.y] for p in client.paths[0].poses]
        # The robot is now off to one side, where the cheapest plan to the goal would pass
        # the discs differently.
        client.request(node, s2, g2, 2)
        second = [[p.pose.position.x, p.pose.position.y] for p in client.paths[0].poses]
        assert_kept_class(first, second, s2, g2)
    finally:
        client.node.destroy_node()
        rclpy.shutdown()
        stop(node)


def test_pose_stamps_carry_nanoseconds_into_seconds():
    """A time just below a whole second rounds up to it: the stamp is (3, 0), not (2, 0)
    (the node wrote sec = int(t) and nanosec = round(fraction · 1e9) mod 1e9, losing a
    second)."""
    from chi_plan.ros import stamp_of

    assert stamp_of(2.9999999999) == (3, 0)
    assert stamp_of(2.5) == (2, 500_000_000)
    assert stamp_of(0.0) == (0, 0)
    assert stamp_of(1e-10) == (0, 0)


# The node on a live map: the ROS map from shared/maps published as an OccupancyGrid.

import heapq

import numpy as np
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from visualization_msgs.msg import Marker, MarkerArray

ROS_MAP = ROOT.parent / "shared" / "maps" / "ros" / "turtlebot3_world.yaml"


def ros_values():
    """The shipped map as the int8 values map_server publishes, row 0 at the origin."""
    m = chi_plan.read_map(ROS_MAP)
    values = np.where(m.cells == chi_plan.UNKNOWN, -1, np.where(m.cells == chi_plan.OCCUPIED, 100, 0))
    return values.astype(np.int8), m.resolution, m.origin


def grid_msg(values, resolution, origin):
    msg = OccupancyGrid()
    msg.header.frame_id = "odom"
    msg.info.resolution = float(resolution)
    msg.info.height, msg.info.width = values.shape
    msg.info.origin.position.x, msg.info.origin.position.y = float(origin[0]), float(origin[1])
    msg.info.origin.orientation.w = 1.0
    msg.data = values.ravel().tolist()
    return msg


def astar_cost(values, resolution, origin, s, g):
    """k = 1 by a plain A* written here: 8-connected, no corner cutting, cells free iff their
    value is 0..64 (unknown blocked), cost 1 or √2 cells times the resolution."""
    h, w = values.shape
    free = (values >= 0) & (values < 65)
    cell = lambda p: (int((p[1] - origin[1]) // resolution), int((p[0] - origin[0]) // resolution))
    (sj, si), (gj, gi) = cell(s), cell(g)
    octile = lambda j, i: (max(abs(j - gj), abs(i - gi)) + (2**0.5 - 1) * min(abs(j - gj), abs(i - gi)))
    best = {(sj, si): 0.0}
    heap = [(octile(sj, si), 0.0, sj, si)]
    while heap:
        _, d, j, i = heapq.heappop(heap)
        if (j, i) == (gj, gi):
            return d * resolution
        if d > best[(j, i)]:
            continue
        for dj in (-1, 0, 1):
            for di in (-1, 0, 1):
                nj, ni = j + dj, i + di
                if (dj, di) == (0, 0) or not (0 <= nj < h and 0 <= ni < w) or not free[nj, ni]:
                    continue
                if dj and di and not (free[j + dj, i] and free[j, i + di]):
                    continue
                nd = d + (2**0.5 if dj and di else 1.0)
                if nd < best.get((nj, ni), float("inf")):
                    best[(nj, ni)] = nd
                    heapq.heappush(heap, (nd + octile(nj, ni), nd, nj, ni))
    return float("inf")


class MapClient(Client):
    """A client that also publishes the map and RViz's initial pose, and collects markers."""

    def __init__(self, k):
        super().__init__(k)
        qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.map = self.node.create_publisher(OccupancyGrid, "map", qos)
        self.initial = self.node.create_publisher(PoseWithCovarianceStamped, "initialpose", 10)
        self.markers = []
        self.node.create_subscription(MarkerArray, "chi/markers", self.markers.append, 10)

    def send(self, node, s, g, count, timeout=60, ready=lambda summary: True):
        """RViz's way: an initial pose, then a goal, until `count` summaries arrived and the
        latest satisfies `ready` (the node may not have the newest map yet: maps and poses
        travel on different topics)."""
        deadline = time.time() + timeout
        done = lambda: len(self.summary) >= count and ready(json.loads(self.summary[-1]))
        while time.time() < deadline and not done():
            assert node.poll() is None, node.stderr.read()
            start = PoseWithCovarianceStamped()
            start.header.frame_id = "odom"
            start.pose.pose.position.x, start.pose.pose.position.y = s
            self.initial.publish(start)
            self.spin(0.1)
            goal = PoseStamped()
            goal.header.frame_id = "odom"
            goal.pose.position.x, goal.pose.position.y = g
            self.goal.publish(goal)
            self.spin(0.5)
        assert done(), f"no such plan from the node within {timeout} s: {self.summary[-1:]}"
        self.spin(1.0)
        return json.loads(self.summary[-1])

    def wait_for(self, node, ready, timeout=30):
        """Spins until the latest summary satisfies `ready`."""
        deadline = time.time() + timeout
        while time.time() < deadline and not (self.summary and ready(json.loads(self.summary[-1]))):
            assert node.poll() is None, node.stderr.read()
            self.spin(0.1)
        assert self.summary and ready(json.loads(self.summary[-1])), self.summary[-1:]
        return json.loads(self.summary[-1])


def has_map(summary):
    return "no valid map" not in summary.get("error", "")


def test_node_plans_on_a_live_map_and_shows_markers():
    values, res, origin = ros_values()
    # nav_msgs/MapMetaData holds the resolution as a float32: the node plans with that.
    res = float(np.float32(res))
    node = launch(f"k:={K}")
    rclpy.init()
    client = MapClient(K)
    s, g = [-2.0, -0.5], [2.0, 0.5]
    try:
        client.map.publish(grid_msg(values, res, origin))
        got = client.send(node, s, g, 1, ready=has_map)
        assert "error" not in got, got
        assert len(got["costs"]) == K
        assert got["costs"][0] == pytest.approx(astar_cost(values, res, origin, s, g), rel=1e-9)
        assert len({tuple(k) for k in got["class_keys"]}) == K, "classes are distinct"
        for i in range(K):
            msg = client.paths[i]
            assert msg.header.frame_id == "odom"
            for p in msg.poses:
                j = int((p.pose.position.y - origin[1]) // res)
                c = int((p.pose.position.x - origin[0]) // res)
                assert values[j, c] == 0, f"class {i} passes map cell ({c}, {j}) = {values[j, c]}"
        lines = [m for m in client.markers[-1].markers if m.type == Marker.LINE_STRIP]
        labels = [m for m in client.markers[-1].markers if m.type == Marker.TEXT_VIEW_FACING]
        assert len(lines) == K and len(labels) == K
        assert labels[0].text.startswith("#1 ")
        # A second map replaces the first: a wall across the arena's middle (x = 0.5 m,
        # from the bottom wall up to y = 0.7 m, above the start and goal) forces a detour.
        walled = values.copy()
        i0 = int((0.5 - origin[0]) / res)
        walled[: int((0.7 - origin[1]) / res), i0 : i0 + 2] = 100
        want2 = astar_cost(walled, res, origin, s, g)
        client.map.publish(grid_msg(walled, res, origin))
        # The node replans to the last goal when the map arrives.
        got2 = client.wait_for(node, lambda r: bool(r.get("costs")) and abs(r["costs"][0] - want2) < 1e-9 * want2)
        assert got2["costs"][0] == pytest.approx(want2, rel=1e-9)
        assert want2 > got["costs"][0] + 0.1
        # A goal that is not a finite point: the reason, and the node lives on.
        nan_goal = PoseStamped()
        nan_goal.header.frame_id = "odom"
        nan_goal.pose.position.x = float("nan")
        client.goal.publish(nan_goal)
        client.wait_for(node, lambda r: "not a finite point" in r.get("error", ""))
        # Bad input: a map whose size does not match its data; the node says why, lives on.
        bad = grid_msg(values, res, origin)
        bad.info.width = 10
        client.map.publish(bad)
        client.wait_for(node, lambda r: "width × height" in r.get("error", ""))
        # A goal with no valid map is answered with the reason.
        err = client.send(node, s, g, len(client.summary) + 1)
        assert "no valid map" in err["error"], err
        # The good map again (the node replans to the last goal), then a goal off the map:
        # an error, and the classes' markers are deleted.
        client.map.publish(grid_msg(values, res, origin))
        client.wait_for(node, lambda r: r.get("costs") == got["costs"])
        err = client.send(node, s, [50.0, 50.0], len(client.summary) + 1)
        assert "outside" in err["error"], err
        deleted = [m for m in client.markers[-1].markers if m.action == Marker.DELETE]
        assert len(deleted) == 2 * K
    finally:
        client.node.destroy_node()
        rclpy.shutdown()
        stop(node)


def test_replanning_at_a_period_keeps_the_followed_class():
    """With replan_period and keep_class, moving the start alone (no new goal) replans at the
    period from the new start in the followed class, where a plain plan from there would
    pass the discs on the other side."""
    node = launch(f"scene:={SCENE}", "k:=1", "keep_class:=true", "replan_period:=0.3")
    rclpy.init()
    client = Client(1)
    s, g = [1.0, 2.0], [18.0, 19.0]
    s2 = [10.41, 6.08]
    try:
        client.request(node, s, g, 1)
        first = [[p.pose.position.x, p.pose.position.y] for p in client.paths[0].poses]
        n = len(client.summary)
        msg = PoseStamped()
        msg.header.frame_id = "map"
        msg.pose.position.x, msg.pose.position.y = s2
        client.start.publish(msg)
        client.spin(2.0)
        assert len(client.summary) >= n + 2, "the node replans at its period"
        second = [[p.pose.position.x, p.pose.position.y] for p in client.paths[0].poses]
        assert abs(second[0][0] - s2[0]) < 0.5 and abs(second[0][1] - s2[1]) < 0.5
        assert_kept_class(first, second, s2, g)
    finally:
        client.node.destroy_node()
        rclpy.shutdown()
        stop(node)
