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
        # The reference the node keeps: from s2 to the followed path's nearest point, along
        # it, to g2; joined to the new path's ends (the start and goal cell centres), so
        # same class ⇔ equal χ around every hole.
        nearest = min(range(len(first)), key=lambda i: (first[i][0] - s2[0]) ** 2 + (first[i][1] - s2[1]) ** 2)
        reference = [second[0], s2] + first[nearest:] + [g2, second[-1]]
        plain = chi_plan.plan(SCENE, k=1, start=s2, goal=g2)[0].path
        scene = json.loads(SCENE.read_text())
        holes = [o["center"] for o in scene["obstacles"][:4]]
        x = chi_plan.chi(holes, [second, reference, plain])
        assert abs(x[0] - x[1]).max() < 1e-9, x
        # Without the guard the plan would have switched class here.
        assert abs(x[2] - x[1]).max() > 0.5, x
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
