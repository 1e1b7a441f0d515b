#!/usr/bin/env python3
"""End-to-end check of fusionnav-ros2 from an independent DDS implementation (Eclipse Cyclone
DDS's Python binding), with the ROS 2 wire names and types only: no ROS installation.

Waits for /map (rt/map, transient local) and /odom, sends a goal on rt/goal_pose
(geometry_msgs::msg::dds_::PoseStamped_, reliable, volatile, depth 10: what RViz2's
"2D Goal Pose" tool publishes), then watches /plan, /cmd_vel, /odom and
/fusionnav_sim/collisions until the robot stops at the goal or the time runs out, and asserts:

1. /plan arrives, starts within 1.5 cells of the robot, ends within 1.5 cells of the goal, and
   every pose of it lies in a free cell (value 0) of /map;
2. a subscriber that joins after the goal is reached still receives /map (transient local),
   the same map;
3. the robot reaches the goal (within --tolerance) and the last command is a zero twist;
4. the simulated robot reports no collision;
5. every /cmd_vel respects the velocity limits (and is planar);
6. /cmd_vel keeps the control rate while driving: mean rate within 20 % of --rate, no gap
   longer than --max-gap seconds.

Prints its figures (time to goal, messages seen per topic, /cmd_vel rate), one line per check
and a closing "N passed, N failed" line; exits 1 on any failure.
"""
import argparse
import math
import os
import sys
import time
from dataclasses import dataclass, field

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.annotations import final
from cyclonedds.idl.types import array, float32, float64, int8, int32, sequence, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


# --- ROS 2 Jazzy types, as rosidl maps them to DDS (module::msg::dds_::Name_) --------------
@final
@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@final
@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@final
@dataclass
class UInt32(IdlStruct, typename="std_msgs::msg::dds_::UInt32_"):
    data: uint32 = 0


@final
@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@final
@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@final
@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@final
@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@final
@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


@final
@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@final
@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose = field(default_factory=Pose)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@final
@dataclass
class TwistWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist = field(default_factory=Twist)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@final
@dataclass
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@final
@dataclass
class MapMetaData(IdlStruct, typename="nav_msgs::msg::dds_::MapMetaData_"):
    map_load_time: Time = field(default_factory=Time)
    resolution: float32 = 0.0
    width: uint32 = 0
    height: uint32 = 0
    origin: Pose = field(default_factory=Pose)


@final
@dataclass
class OccupancyGrid(IdlStruct, typename="nav_msgs::msg::dds_::OccupancyGrid_"):
    header: Header = field(default_factory=Header)
    info: MapMetaData = field(default_factory=MapMetaData)
    data: sequence[int8] = field(default_factory=list)


@final
@dataclass
class Path(IdlStruct, typename="nav_msgs::msg::dds_::Path_"):
    header: Header = field(default_factory=Header)
    poses: sequence[PoseStamped] = field(default_factory=list)


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def cell_value(grid, x, y):
    """The /map value of the cell holding world point (x, y), or None off the map."""
    info = grid.info
    o = info.origin
    yaw = yaw_of(o.orientation)
    dx, dy = x - o.position.x, y - o.position.y
    c, s = math.cos(-yaw), math.sin(-yaw)
    gx, gy = (c * dx - s * dy) / info.resolution, (s * dx + c * dy) / info.resolution
    cx, cy = math.floor(gx), math.floor(gy)
    if not (0 <= cx < info.width and 0 <= cy < info.height):
        return None
    return grid.data[cy * info.width + cx]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", "0")))
    ap.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"))
    ap.add_argument("--frame", default="map")
    ap.add_argument("--tolerance", type=float, default=0.5)
    ap.add_argument("--max-speed", type=float, default=3.0)
    ap.add_argument("--min-speed", type=float, default=0.0)
    ap.add_argument("--max-yaw-rate-deg", type=float, default=40.0)
    ap.add_argument("--rate", type=float, default=10.0, help="the control rate, Hz")
    ap.add_argument("--max-gap", type=float, default=1.0, help="longest /cmd_vel gap allowed while driving, s")
    ap.add_argument("--timeout", type=float, default=150.0)
    args = ap.parse_args()

    dp = DomainParticipant(args.domain)
    latched = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.TransientLocal,
                  Policy.History.KeepLast(1))
    reliable = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
                   Policy.History.KeepLast(10))
    deep = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
               Policy.History.KeepLast(1000))
    t_map = Topic(dp, "rt/map", OccupancyGrid)
    t_odom = Topic(dp, "rt/odom", Odometry)
    t_plan = Topic(dp, "rt/plan", Path)
    t_cmd = Topic(dp, "rt/cmd_vel", Twist)
    t_goal = Topic(dp, "rt/goal_pose", PoseStamped)
    t_coll = Topic(dp, "rt/fusionnav_sim/collisions", UInt32)
    r_map = DataReader(dp, t_map, qos=latched)
    r_odom = DataReader(dp, t_odom, qos=deep)
    r_plan = DataReader(dp, t_plan, qos=Qos(Policy.Reliability.Reliable(duration(seconds=1)),
                                           Policy.Durability.Volatile, Policy.History.KeepLast(10)))
    r_cmd = DataReader(dp, t_cmd, qos=deep)
    r_coll = DataReader(dp, t_coll, qos=latched)
    w_goal = DataWriter(dp, t_goal, qos=reliable)

    seen = {"/map": 0, "/odom": 0, "/plan": 0, "/cmd_vel": 0, "/fusionnav_sim/collisions": 0}
    st = {"map": None, "odom": None, "odom_stamp": Time(), "plans": [], "cmds": [], "coll": None,
          "traj": []}

    def drain(goal_sent):
        for m in r_map.take(N=10):
            seen["/map"] += 1
            st["map"] = m
        for m in r_odom.take(N=1000):
            seen["/odom"] += 1
            p = m.pose.pose.position
            st["odom"] = (p.x, p.y)
            st["odom_stamp"] = m.header.stamp
            if goal_sent:
                st["traj"].append((p.x, p.y))
        for m in r_plan.take(N=10):
            seen["/plan"] += 1
            if goal_sent:
                st["plans"].append((m, st["odom"]))
        now = time.monotonic()
        for m in r_cmd.take(N=1000):
            seen["/cmd_vel"] += 1
            if goal_sent:
                st["cmds"].append((now, m))
        for m in r_coll.take(N=10):
            seen["/fusionnav_sim/collisions"] += 1
            st["coll"] = m.data

    # 1. The map and the robot.
    t0 = time.monotonic()
    while (st["map"] is None or st["odom"] is None) and time.monotonic() - t0 < 60:
        drain(False)
        time.sleep(0.05)
    if st["map"] is None or st["odom"] is None:
        print(f"[peer] FAIL: no /map ({st['map'] is not None}) or /odom ({st['odom'] is not None}) within 60 s")
        print("0 passed, 1 failed")
        return 1
    info = st["map"].info
    print(f"[peer] /map {info.width} x {info.height} at {info.resolution:.3f} m/cell; robot at "
          f"({st['odom'][0]:.2f}, {st['odom'][1]:.2f}); discovery + map took {time.monotonic() - t0:.1f} s")

    # 2. The goal, once the navigator's subscription is matched (RViz2 publishes when clicked;
    # the goal is sent once, on a matched writer, as a click after start-up is).
    t1 = time.monotonic()
    while not w_goal.get_matched_subscriptions() and time.monotonic() - t1 < 30:
        time.sleep(0.05)
    start = st["odom"]
    goal = PoseStamped(header=Header(stamp=st["odom_stamp"], frame_id=args.frame),
                       pose=Pose(position=Point(x=args.goal[0], y=args.goal[1])))
    w_goal.write(goal)
    sent = time.monotonic()
    print(f"[peer] goal ({args.goal[0]}, {args.goal[1]}) sent on rt/goal_pose from ({start[0]:.2f}, {start[1]:.2f})")

    # 3. Drive.
    reached_at = None
    while time.monotonic() - sent < args.timeout:
        drain(True)
        pos = st["odom"]
        d = math.hypot(pos[0] - args.goal[0], pos[1] - args.goal[1])
        if reached_at is None and d <= args.tolerance:
            reached_at = time.monotonic()
        # Done when at the goal and the last command is zero (the navigator finished), or 3 s
        # after arriving in any case.
        if reached_at is not None:
            last = st["cmds"][-1][1] if st["cmds"] else None
            if (last is not None and last.linear.x == 0.0 and last.angular.z == 0.0
                    and time.monotonic() - reached_at > 0.5) or time.monotonic() - reached_at > 3.0:
                break
        time.sleep(0.02)
    time.sleep(0.3)
    drain(True)

    # 4. A late subscriber still gets the map (transient local).
    late_dp = DomainParticipant(args.domain)
    late = DataReader(late_dp, Topic(late_dp, "rt/map", OccupancyGrid), qos=latched)
    t2 = time.monotonic()
    late_map = None
    while late_map is None and time.monotonic() - t2 < 15:
        got = late.take(N=1)
        if got:
            late_map = got[0]
        time.sleep(0.05)
    late_s = time.monotonic() - t2

    # --- checks -----------------------------------------------------------------------------
    results = []

    def check(name, ok, detail=""):
        results.append(ok)
        print(f"[peer] {'PASS' if ok else 'FAIL'}: {name}{': ' + detail if detail else ''}")

    grid = st["map"]
    res = grid.info.resolution
    if st["plans"]:
        plan, robot_then = st["plans"][0]
        poses = [(p.pose.position.x, p.pose.position.y) for p in plan.poses]
        blocked = [(x, y) for (x, y) in poses if cell_value(grid, x, y) != 0]
        d_start = math.hypot(poses[0][0] - start[0], poses[0][1] - start[1]) if poses else math.inf
        d_goal = math.hypot(poses[-1][0] - args.goal[0], poses[-1][1] - args.goal[1]) if poses else math.inf
        check("/plan runs from the robot to the goal through free cells",
              bool(poses) and d_start <= 1.5 * res and d_goal <= 1.5 * res and not blocked
              and plan.header.frame_id == args.frame,
              f"{len(poses)} poses, frame {plan.header.frame_id!r}, starts {d_start:.3f} m from the robot, "
              f"ends {d_goal:.3f} m from the goal, {len(blocked)} not in a free cell {blocked[:3]}")
    else:
        check("/plan runs from the robot to the goal through free cells", False, "no /plan received")
    check("a late subscriber receives /map (transient local)",
          late_map is not None and late_map.info.width == grid.info.width
          and late_map.info.height == grid.info.height and list(late_map.data) == list(grid.data),
          f"after {late_s:.2f} s" if late_map is not None else "nothing within 15 s")
    pos = st["odom"]
    d = math.hypot(pos[0] - args.goal[0], pos[1] - args.goal[1])
    last = st["cmds"][-1][1] if st["cmds"] else None
    time_to_goal = (reached_at - sent) if reached_at else None
    check("the robot reaches the goal and stops",
          reached_at is not None and d <= args.tolerance and last is not None
          and last.linear.x == 0.0 and last.angular.z == 0.0,
          f"final ({pos[0]:.2f}, {pos[1]:.2f}), {d:.3f} m from the goal"
          + (f", after {time_to_goal:.1f} s" if time_to_goal else ""))
    check("no collision", st["coll"] == 0, f"/fusionnav_sim/collisions = {st['coll']}")
    wmax = math.radians(args.max_yaw_rate_deg)
    bad = [m for _, m in st["cmds"]
           if not (args.min_speed - 1e-9 <= m.linear.x <= args.max_speed + 1e-9
                   and abs(m.angular.z) <= wmax + 1e-9
                   and m.linear.y == 0.0 and m.linear.z == 0.0
                   and m.angular.x == 0.0 and m.angular.y == 0.0)]
    vmax = max((m.linear.x for _, m in st["cmds"]), default=0.0)
    wseen = max((abs(m.angular.z) for _, m in st["cmds"]), default=0.0)
    check("every /cmd_vel within the velocity limits",
          bool(st["cmds"]) and not bad,
          f"{len(st['cmds'])} commands, v max {vmax:.3f} m/s (limit {args.max_speed}), "
          f"|w| max {math.degrees(wseen):.1f} deg/s (limit {args.max_yaw_rate_deg}), {len(bad)} outside")
    # The control rate while driving: from the first to the last command before arrival.
    end = reached_at if reached_at else time.monotonic()
    times = [t for t, _ in st["cmds"] if t <= end]
    if len(times) >= 2:
        span = times[-1] - times[0]
        rate = (len(times) - 1) / span if span > 0 else 0.0
        gaps = sorted(b - a for a, b in zip(times, times[1:]))
        p95 = gaps[int(0.95 * (len(gaps) - 1))]
        check("/cmd_vel keeps the control rate",
              abs(rate - args.rate) <= 0.2 * args.rate and gaps[-1] <= args.max_gap,
              f"{rate:.2f} Hz over {span:.1f} s (expected {args.rate} Hz), gap p95 {p95 * 1e3:.0f} ms, "
              f"max {gaps[-1] * 1e3:.0f} ms (limit {args.max_gap * 1e3:.0f} ms)")
    else:
        check("/cmd_vel keeps the control rate", False, f"{len(times)} commands")

    print("[peer] figures: time to goal "
          + (f"{time_to_goal:.1f} s" if time_to_goal else "-")
          + "; messages seen " + ", ".join(f"{k} {v}" for k, v in seen.items()))
    passed = sum(results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
