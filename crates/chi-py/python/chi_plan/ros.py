"""A ROS 2 node that plans with chi: ``python -m chi_plan.ros``.

Parameters:

* ``scene`` — a scene file. When it is given it is the map; when it is not, the node plans on
  the ``nav_msgs/OccupancyGrid`` arriving on ``map_topic`` (default ``map``), subscribed with
  the QoS map_server publishes (reliable, transient local), and rebuilds its planner on every
  new map: origin, resolution, row-major data with row 0 at the origin's y, −1 unknown, a
  value occupied from ``occupied_threshold`` (65 on the 0–100 scale); ``unknown``
  (``blocked``, the default, or ``free``), ``robot_radius`` and ``min_hole`` (holes smaller
  than this area carry no class key) say the rest.
* ``k`` (classes, 3), ``frame_id`` (default: the map's frame; ``map`` for scenes),
  ``keep_class`` (false), ``replan_period`` (seconds; 0 plans only on a new goal or map),
  ``max_seconds`` (a time limit on each search; 0 none), ``epsilon`` (1), ``smooth`` (false:
  shorten each path within its class, see ``query.smooth``) and ``smooth_rounds`` (0).

Subscribes to ``start_pose`` (geometry_msgs/PoseStamped), ``initialpose``
(PoseWithCovarianceStamped, what RViz's "2D Pose Estimate" sends) and ``goal_pose``
(PoseStamped, RViz's "2D Goal Pose"). It plans from the latest start and publishes class i's
path as nav_msgs/Path on ``chi/class_<i>`` (cheapest first), a summary on ``chi/summary``
(std_msgs/String, JSON: ``costs``, ``class_keys``, ``stop``, ``plan_seconds``, or ``error``
with the reason) and ``chi/markers`` (visualization_msgs/MarkerArray: one LINE_STRIP per
class in the pictures' colours and a text marker with its rank and cost; markers of classes
that no longer come back are deleted). Poses face the next move; in space-time scenes each is
stamped with its time, else with its arc length at 1 unit per second.

With ``keep_class:=true`` a new plan stays in the class of the path published last (from the
new start, through the point of it nearest the new start, to the goal; the planner joins the
reference to the start and goal cells by straight segments), so the robot does not flip sides
between plans; ``k`` is then 1. With ``replan_period`` it replans at that rate from the latest
start. Space-time scenes do not support ``keep_class`` (every plan starts at the scene's
first time); the node says so at start-up and in every summary.

Bad input — a map whose width × height is not its data's length, a resolution that is not
positive, a rotated origin, a pose that is not finite, a start or goal outside the map or on a
blocked cell — is logged in one line and answered with an empty plan whose reason is in
``chi/summary``; the node keeps running.

Needs the ROS 2 Python wheels (``ros-rclpy``, ``ros-nav-msgs``, ``ros-geometry-msgs``,
``ros-std-msgs``, ``ros-visualization-msgs``, a middleware such as ``ros-rmw-fastrtps-cpp``);
``import chi_plan`` itself does not.
"""

from __future__ import annotations

import json
import math
import sys
import time
from typing import List, Optional

import numpy as np
import rclpy
from geometry_msgs.msg import Point, PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid, Path
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

from . import ChiError, Planner

# The pictures' class colours (Tableau 10), cycled past ten classes.
PALETTE = [
    (78, 121, 167), (242, 142, 43), (225, 87, 89), (118, 183, 178), (89, 161, 79),
    (237, 201, 72), (176, 122, 161), (255, 157, 167), (156, 117, 95), (186, 176, 172),
]


def stamp_of(t: float):
    """(sec, nanosec) of a time in seconds, nanoseconds carried into seconds (2.9999999999 s
    is (3, 0), not (2, 0)); negative times are clamped to 0."""
    ns = max(0, int(round(t * 1e9)))
    return divmod(ns, 1_000_000_000)


def _yaw_quaternion(dx: float, dy: float):
    yaw = math.atan2(dy, dx) if (dx or dy) else 0.0
    return math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def grid_of(msg: OccupancyGrid) -> np.ndarray:
    """The message's cells as an int8 [row, column] array, row 0 at the origin; raises
    ChiError for a size that does not match the data, a resolution that is not positive, or a
    rotated origin."""
    w, h = msg.info.width, msg.info.height
    if w == 0 or h == 0 or w * h != len(msg.data):
        raise ChiError(f"map: width × height = {w} × {h} but the data has {len(msg.data)} cells")
    r = msg.info.resolution
    if not (math.isfinite(r) and r > 0):
        raise ChiError(f"map: the resolution must be a positive number, not {r}")
    q = msg.info.origin.orientation
    if abs(q.x) > 1e-9 or abs(q.y) > 1e-9 or abs(q.z) > 1e-9:
        raise ChiError("map: the origin is rotated; only maps aligned with their frame are supported")
    return np.asarray(msg.data, dtype=np.int8).reshape(h, w)


class ChiPlanNode(Node):
    """The chi planner as a ROS 2 node (see the module docs)."""

    def __init__(self) -> None:
        super().__init__("chi_plan_node")
        for name, default in [
            ("scene", ""), ("map_topic", "map"), ("k", 3), ("frame_id", ""),
            ("occupied_threshold", 65), ("unknown", "blocked"), ("robot_radius", 0.0), ("min_hole", 0.0),
            ("keep_class", False), ("replan_period", 0.0), ("max_seconds", 0.0), ("epsilon", 1.0),
            ("smooth", False), ("smooth_rounds", 0),
        ]:
            self.declare_parameter(name, default)
        param = lambda name: self.get_parameter(name).value  # noqa: E731
        self._k = int(param("k"))
        self._keep = bool(param("keep_class"))
        self._frame = str(param("frame_id"))
        self._options = {
            "max_seconds": float(param("max_seconds")) or None,
            "epsilon": float(param("epsilon")),
            "smooth": bool(param("smooth")) or None,
            "smooth_rounds": int(param("smooth_rounds")) or None,
        }
        self._map_options = {
            "unknown": str(param("unknown")),
            "occupied_threshold": int(param("occupied_threshold")),
            "robot_radius": float(param("robot_radius")),
            "min_hole": float(param("min_hole")),
        }
        self._planner: Optional[Planner] = None
        self._start: Optional[List[float]] = None
        self._goal: Optional[List[float]] = None
        self._followed: Optional[np.ndarray] = None
        self._published = 0
        self._sd, self._time, self._keep_note = 2, False, None
        scene = str(param("scene"))
        if scene:
            with open(scene, encoding="utf-8") as f:
                self._scene = json.load(f)
            self._planner = Planner(scene)
            self._sd = len(self._scene["workspace"]["min"]) if "workspace" in self._scene else 2
            self._time = "time" in self._scene
            self._start = list(self._scene.get("start", [])) or None
            self._frame = self._frame or "map"
        else:
            qos = QoSProfile(
                depth=1,
                reliability=ReliabilityPolicy.RELIABLE,
                durability=DurabilityPolicy.TRANSIENT_LOCAL,
            )
            self.create_subscription(OccupancyGrid, str(param("map_topic")), self._on_map, qos)
        if self._keep and self._time:
            self._keep_note = (
                "unsupported in space-time scenes (each plan starts at the scene's first time); "
                "planning without it"
            )
            self.get_logger().warning(f"keep_class: {self._keep_note}")
        self._paths = [self.create_publisher(Path, f"chi/class_{i}", 10) for i in range(self._k)]
        self._summary = self.create_publisher(String, "chi/summary", 10)
        self._markers = self.create_publisher(MarkerArray, "chi/markers", 10)
        self.create_subscription(PoseStamped, "start_pose", self._on_start, 10)
        self.create_subscription(PoseWithCovarianceStamped, "initialpose", self._on_start, 10)
        self.create_subscription(PoseStamped, "goal_pose", self._on_goal, 10)
        period = float(param("replan_period"))
        if period > 0:
            self.create_timer(period, self._replan)

    # Inputs.

    def _point(self, msg) -> Optional[List[float]]:
        p = msg.pose.pose.position if isinstance(msg, PoseWithCovarianceStamped) else msg.pose.position
        point = [p.x, p.y, p.z][: self._sd]
        if not all(math.isfinite(v) for v in point):
            self._fail(f"pose: {point} is not a finite point")
            return None
        return point

    def _on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid = grid_of(msg)
            o = msg.info.origin.position
            self._planner = Planner.from_occupancy(
                grid, msg.info.resolution, (o.x, o.y), **self._map_options
            )
        except ChiError as e:
            self._planner = None
            self._fail(str(e))
            return
        if not self.get_parameter("frame_id").value:
            self._frame = msg.header.frame_id or "map"
        self._followed = None
        self.get_logger().info(f"map: {msg.info.width} × {msg.info.height} at {msg.info.resolution}")
        self._replan()

    def _on_start(self, msg) -> None:
        point = self._point(msg)
        if point is not None:
            self._start = point

    def _on_goal(self, msg: PoseStamped) -> None:
        point = self._point(msg)
        if point is None:
            return
        self._goal = point
        if self._planner is None:
            self._fail("map: no valid map yet (waiting for one on the map topic)")
        elif self._start is None:
            self._fail("start: no start pose yet (send start_pose or initialpose)")
        else:
            self._replan()

    # Planning and outputs.

    def _reference(self) -> Optional[np.ndarray]:
        if not (self._keep and self._followed is not None) or self._keep_note:
            return None
        path = self._followed[:, : self._sd]
        nearest = int(np.argmin(np.linalg.norm(path - np.asarray(self._start), axis=1)))
        return np.vstack([self._start, path[nearest:], self._goal])

    def _fail(self, reason: str) -> None:
        """Logs `reason` and publishes an empty plan with it."""
        self.get_logger().error(reason)
        self._publish_markers([])
        self._summary.publish(String(data=json.dumps({"error": reason, "costs": [], "class_keys": []})))

    def _replan(self) -> None:
        if self._planner is None or self._start is None or self._goal is None:
            return
        reference = self._reference()
        began = time.monotonic()
        try:
            plan = self._planner.plan(
                self._start,
                self._goal,
                k=1 if reference is not None else self._k,
                same_class_as=reference,
                **self._options,
            )
        except ChiError as e:
            self._fail(str(e))
            return
        seconds = time.monotonic() - began
        stamp = self.get_clock().now().to_msg()
        for i, c in enumerate(plan.classes[: self._k]):
            self._paths[i].publish(self._path_msg(c.path, stamp))
        if plan.classes:
            self._followed = plan.classes[0].path
        self._publish_markers(plan.classes[: self._k], stamp)
        self._summary.publish(
            String(
                data=json.dumps(
                    {
                        "costs": [c.cost for c in plan.classes],
                        "class_keys": [c.class_key.tolist() for c in plan.classes],
                        "stop": plan.stats.get("stop"),
                        "reason": plan.stats.get("reason"),
                        "plan_seconds": seconds,
                        **({"keep_class": self._keep_note} if self._keep_note else {}),
                    }
                )
            )
        )

    def _publish_markers(self, classes, stamp=None) -> None:
        """One LINE_STRIP and one label per class; markers of classes beyond these deleted."""
        stamp = stamp or self.get_clock().now().to_msg()
        out = MarkerArray()
        for i, c in enumerate(classes):
            r, g, b = PALETTE[i % len(PALETTE)]
            line = Marker()
            line.header.frame_id, line.header.stamp = self._frame or "map", stamp
            line.ns, line.id, line.type, line.action = "chi_classes", i, Marker.LINE_STRIP, Marker.ADD
            line.pose.orientation.w = 1.0
            line.scale.x = 0.05
            line.color.r, line.color.g, line.color.b, line.color.a = r / 255, g / 255, b / 255, 1.0
            for p in c.path:
                z = float(p[2]) if self._sd == 3 else 0.0
                line.points.append(Point(x=float(p[0]), y=float(p[1]), z=z))
            label = Marker()
            label.header = line.header
            label.ns, label.id, label.type, label.action = "chi_labels", i, Marker.TEXT_VIEW_FACING, Marker.ADD
            mid = c.path[len(c.path) // 2]
            label.pose.position.x, label.pose.position.y = float(mid[0]), float(mid[1])
            label.pose.orientation.w = 1.0
            label.scale.z = 0.2
            label.color = line.color
            label.text = f"#{i + 1} {c.cost:.2f}"
            out.markers += [line, label]
        for i in range(len(classes), self._published):
            for ns in ("chi_classes", "chi_labels"):
                gone = Marker()
                gone.header.frame_id, gone.header.stamp = self._frame or "map", stamp
                gone.ns, gone.id, gone.action = ns, i, Marker.DELETE
                out.markers.append(gone)
        self._published = len(classes)
        self._markers.publish(out)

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
    except (ChiError, OSError, ValueError) as e:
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
