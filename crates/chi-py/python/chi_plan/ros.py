"""A ROS 2 node that plans with chi: ``python -m chi_plan.ros``.

Parameters: ``scene`` (path to a scene file, required), ``k`` (classes, default 3),
``frame_id`` (default ``map``), ``keep_class`` (default false).

Subscribes to ``start_pose`` and ``goal_pose`` (geometry_msgs/PoseStamped). On each goal it
plans from the latest start (the scene's start until one arrives) and publishes class i's path
as nav_msgs/Path on ``chi/class_<i>`` (i = 0 … k − 1, cheapest first) and a summary on
``chi/summary`` (std_msgs/String, JSON: ``{"costs", "class_keys", "stop"}``). Poses face the
next move; in space-time scenes each is stamped with its time (seconds from the plan), else
with its arc length at 1 unit per second.

With ``keep_class:=true`` a new plan stays in the class of the path published last (from the
new start, through the point of it nearest the new start, to the new goal; the planner joins
the reference to the start and goal cells by straight segments), so the robot does not flip
sides between plans; ``k`` is then 1. Space-time scenes do not support it: every plan starts
at the scene's first time, so the followed path's times do not carry over; the node says so
in its log at start-up and in every summary (``"keep_class": "unsupported …"``).

Needs the ROS 2 Python wheels (``ros-rclpy``, ``ros-nav-msgs``, ``ros-geometry-msgs``,
``ros-std-msgs``, a middleware such as ``ros-rmw-fastrtps-cpp``); ``import chi_plan`` itself
does not.
"""

from __future__ import annotations

import json
import math
import sys
from typing import List, Optional

import numpy as np
import rclpy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from rclpy.node import Node
from std_msgs.msg import String

from . import ChiError, Planner


def stamp_of(t: float):
    """(sec, nanosec) of a time in seconds, nanoseconds carried into seconds (2.9999999999 s
    is (3, 0), not (2, 0)); negative times are clamped to 0."""
    ns = max(0, int(round(t * 1e9)))
    return divmod(ns, 1_000_000_000)


def _yaw_quaternion(dx: float, dy: float):
    yaw = math.atan2(dy, dx) if (dx or dy) else 0.0
    return math.sin(yaw / 2.0), math.cos(yaw / 2.0)


class ChiPlanNode(Node):
    """The chi planner as a ROS 2 node (see the module docs)."""

    def __init__(self) -> None:
        super().__init__("chi_plan_node")
        self.declare_parameter("scene", "")
        self.declare_parameter("k", 3)
        self.declare_parameter("frame_id", "map")
        self.declare_parameter("keep_class", False)
        scene = self.get_parameter("scene").get_parameter_value().string_value
        if not scene:
            raise ChiError("scene: give the scene file as a parameter (scene:=PATH)")
        with open(scene, encoding="utf-8") as f:
            self._scene = json.load(f)
        self._planner = Planner(self._scene)
        self._k = int(self.get_parameter("k").get_parameter_value().integer_value)
        self._frame = self.get_parameter("frame_id").get_parameter_value().string_value
        self._keep = self.get_parameter("keep_class").get_parameter_value().bool_value
        self._sd = len(self._scene["workspace"]["min"])
        self._time = "time" in self._scene
        self._keep_note = None
        if self._keep and self._time:
            self._keep_note = (
                "unsupported in space-time scenes (each plan starts at the scene's first time); "
                "planning without it"
            )
            self.get_logger().warning(f"keep_class: {self._keep_note}")
        self._start: List[float] = list(self._scene["start"])
        self._followed: Optional[np.ndarray] = None
        self._paths = [self.create_publisher(Path, f"chi/class_{i}", 10) for i in range(self._k)]
        self._summary = self.create_publisher(String, "chi/summary", 10)
        self.create_subscription(PoseStamped, "start_pose", self._on_start, 10)
        self.create_subscription(PoseStamped, "goal_pose", self._on_goal, 10)

    def _point(self, msg: PoseStamped) -> List[float]:
        p = msg.pose.position
        return [p.x, p.y, p.z][: self._sd]

    def _on_start(self, msg: PoseStamped) -> None:
        self._start = self._point(msg)

    def _reference(self, goal: List[float]) -> Optional[np.ndarray]:
        if not (self._keep and self._followed is not None) or self._keep_note:
            return None
        path = self._followed[:, : self._sd]
        nearest = int(np.argmin(np.linalg.norm(path - np.asarray(self._start), axis=1)))
        return np.vstack([self._start, path[nearest:], goal])

    def _on_goal(self, msg: PoseStamped) -> None:
        goal = self._point(msg)
        reference = self._reference(goal)
        try:
            plan = self._planner.plan(
                self._start,
                goal,
                k=1 if reference is not None else self._k,
                same_class_as=reference,
            )
        except ChiError as e:
            self.get_logger().error(str(e))
            self._summary.publish(String(data=json.dumps({"error": str(e)})))
            return
        stamp = self.get_clock().now().to_msg()
        for i, c in enumerate(plan.classes[: self._k]):
            self._paths[i].publish(self._path_msg(c.path, stamp))
        if plan.classes:
            self._followed = plan.classes[0].path
        self._summary.publish(
            String(
                data=json.dumps(
                    {
                        "costs": [c.cost for c in plan.classes],
                        "class_keys": [c.class_key.tolist() for c in plan.classes],
                        "stop": plan.stats.get("stop"),
                        **({"keep_class": self._keep_note} if self._keep_note else {}),
                    }
                )
            )
        )

    def _path_msg(self, path: np.ndarray, stamp) -> Path:
        out = Path()
        out.header.frame_id = self._frame
        out.header.stamp = stamp
        travelled = 0.0
        for j, p in enumerate(path):
            ps = PoseStamped()
            ps.header.frame_id = self._frame
            if j > 0:
                travelled += float(np.linalg.norm(p[: self._sd] - path[j - 1][: self._sd]))
            t = float(p[self._sd]) if self._time else travelled
            ps.header.stamp.sec, ps.header.stamp.nanosec = stamp_of(t)
            ps.pose.position.x = float(p[0])
            ps.pose.position.y = float(p[1])
            ps.pose.position.z = float(p[2]) if self._sd == 3 else 0.0
            a, b = (j, j + 1) if j + 1 < len(path) else (max(j - 1, 0), j)
            z, w = _yaw_quaternion(path[b][0] - path[a][0], path[b][1] - path[a][1])
            ps.pose.orientation.z, ps.pose.orientation.w = z, w
            out.poses.append(ps)
        return out


def main(args: Optional[List[str]] = None) -> int:
    """Runs the node until shut down."""
    rclpy.init(args=args)
    try:
        node = ChiPlanNode()
    except (ChiError, OSError) as e:
        print(f"chi_plan_node: {e}", file=sys.stderr)
        rclpy.shutdown()
        return 1
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
