#!/usr/bin/env python3
"""End-to-end check of fusionnav-ros over a real ROS master (rospy).

Waits for /map and /odom, sends a goal on /move_base_simple/goal exactly as RViz's
"2D Nav Goal" tool does (a geometry_msgs/PoseStamped in the fixed frame, stamped now, on a
publisher with queue_size=1), then watches /plan, /cmd_vel, /odom and the simulated robot's
~collisions until the robot stops at the goal or the time runs out, and asserts:

1. /plan arrives, starts within a cell of the robot, ends at the goal, and every pose of it
   lies in a free cell (value 0) of /map;
2. the robot reaches the goal (within --tolerance) and the last command is a zero twist;
3. the simulated robot reports no collision;
4. every /cmd_vel respects the velocity limits (and is planar);
5. with --control-rate, /cmd_vel keeps that rate: every command arrives less than --max-late
   control periods after its slot on a regular schedule at that rate (no cycle skipped or stalled).

Prints one line per check and a closing "N passed, N failed" line; exits 1 on any failure.
"""
import argparse
import math
import sys
import threading
import time

import rospy
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from std_msgs.msg import UInt32


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"))
    ap.add_argument("--yaw", type=float, default=0.0)
    ap.add_argument("--frame", default="map")
    ap.add_argument("--tolerance", type=float, default=0.5)
    ap.add_argument("--max-speed", type=float, default=3.0)
    ap.add_argument("--min-speed", type=float, default=0.0)
    ap.add_argument("--max-yaw-rate-deg", type=float, default=40.0)
    ap.add_argument("--collisions-topic", default="/fusionnav_sim/collisions")
    ap.add_argument("--timeout", type=float, default=240.0)
    ap.add_argument("--control-rate", type=float, default=None, metavar="HZ")
    ap.add_argument("--max-late", type=float, default=1.0, metavar="PERIODS")
    args = ap.parse_args(rospy.myargv()[1:])

    rospy.init_node("e2e_goal", anonymous=True, disable_signals=True)
    lock = threading.Lock()
    st = {"map": None, "odom": None, "plans": [], "cmds": [], "collisions": None,
          "traj": [], "goal_sent": None}

    def on_map(m):
        with lock:
            st["map"] = m

    def on_odom(m):
        with lock:
            p = m.pose.pose.position
            st["odom"] = (p.x, p.y)
            if st["goal_sent"] is not None:
                st["traj"].append((p.x, p.y))

    def on_plan(m):
        with lock:
            if st["goal_sent"] is not None:
                st["plans"].append((time.time(), m))

    def on_cmd(m):
        with lock:
            if st["goal_sent"] is not None:
                st["cmds"].append((time.time(), m))

    def on_coll(m):
        with lock:
            st["collisions"] = m.data

    rospy.Subscriber("/map", OccupancyGrid, on_map)
    rospy.Subscriber("/odom", Odometry, on_odom)
    rospy.Subscriber("/plan", Path, on_plan)
    rospy.Subscriber("/cmd_vel", Twist, on_cmd)
    rospy.Subscriber(args.collisions_topic, UInt32, on_coll)

    deadline = time.time() + 60
    while time.time() < deadline and (st["map"] is None or st["odom"] is None):
        time.sleep(0.1)
    if st["map"] is None or st["odom"] is None:
        print("FAIL: no /map or no /odom within 60 s")
        print("0 passed, 1 failed")
        return 1

    # What RViz's 2D Nav Goal tool does: rviz/default_plugin/tools/goal_tool.cpp publishes a
    # PoseStamped in the fixed frame, stamped now, z = 0, orientation = yaw about z.
    pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1)
    deadline = time.time() + 30
    while pub.get_num_connections() == 0 and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)
    goal = PoseStamped()
    goal.header.frame_id = args.frame
    goal.header.stamp = rospy.Time.now()
    goal.pose.position.x, goal.pose.position.y = args.goal
    goal.pose.orientation.z = math.sin(args.yaw / 2)
    goal.pose.orientation.w = math.cos(args.yaw / 2)
    with lock:
        start = st["odom"]
        st["goal_sent"] = time.time()
    pub.publish(goal)
    print("goal sent: (%.3f, %.3f) in frame %s; robot at (%.3f, %.3f)"
          % (args.goal[0], args.goal[1], args.frame, start[0], start[1]))

    gx, gy = args.goal
    reached_at = None
    deadline = time.time() + args.timeout
    while time.time() < deadline:
        time.sleep(0.1)
        with lock:
            x, y = st["odom"]
            cmds = list(st["cmds"])
        if math.hypot(x - gx, y - gy) <= args.tolerance and reached_at is None:
            reached_at = time.time()
        # Done when the robot is at the goal and the navigator has sent its final zero twist.
        if reached_at is not None and cmds and time.time() - reached_at > 1.0:
            last = cmds[-1][1]
            if last.linear.x == 0.0 and last.angular.z == 0.0:
                break
    time.sleep(0.5)

    with lock:
        plans, cmds, traj = list(st["plans"]), list(st["cmds"]), list(st["traj"])
        grid, collisions, sent = st["map"], st["collisions"], st["goal_sent"]
    results = []

    def check(name, ok, detail):
        results.append(ok)
        print("%s: %s (%s)" % ("ok" if ok else "FAIL", name, detail))

    # 1. The plan.
    if not plans:
        check("/plan arrives", False, "no /plan after the goal")
    else:
        plan_at, plan = plans[0]
        poses = [(p.pose.position.x, p.pose.position.y) for p in plan.poses]
        info = grid.info
        res, ox, oy = info.resolution, info.origin.position.x, info.origin.position.y
        q = info.origin.orientation
        oyaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        c, s = math.cos(oyaw), math.sin(oyaw)
        bad = []
        for (px, py) in poses:
            dx, dy = px - ox, py - oy
            cx = int(math.floor((c * dx + s * dy) / res))
            cy = int(math.floor((-s * dx + c * dy) / res))
            inside = 0 <= cx < info.width and 0 <= cy < info.height
            if not inside or grid.data[cy * info.width + cx] != 0:
                bad.append((round(px, 3), round(py, 3)))
        d0 = math.hypot(poses[0][0] - start[0], poses[0][1] - start[1]) if poses else float("inf")
        d1 = math.hypot(poses[-1][0] - gx, poses[-1][1] - gy) if poses else float("inf")
        check("/plan arrives", True, "%d poses in frame %s, %.2f s after the goal"
              % (len(poses), plan.header.frame_id, plan_at - sent))
        check("/plan starts at the robot", d0 <= 1.5 * res, "first pose %.3f m from the robot" % d0)
        check("/plan ends at the goal", d1 <= 1e-6, "last pose %.2e m from the goal" % d1)
        check("/plan runs through free cells", not bad,
              "every one of %d poses in a free cell" % len(poses) if not bad
              else "%d poses not in free cells, e.g. %s" % (len(bad), bad[:5]))
        print("  replans published: %d" % (len(plans) - 1))

    # 2. The goal.
    dmin = min((math.hypot(x - gx, y - gy) for (x, y) in traj), default=float("inf"))
    check("robot reaches the goal", reached_at is not None,
          "closest %.3f m (tolerance %.2f m), after %.1f s"
          % (dmin, args.tolerance, (reached_at or time.time()) - sent))
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(traj, traj[1:]))
    print("  driven: %.2f m, %d odometry messages" % (length, len(traj)))
    last_zero = bool(cmds) and cmds[-1][1].linear.x == 0.0 and cmds[-1][1].angular.z == 0.0
    check("navigator ends with a zero twist", last_zero, "%d /cmd_vel messages" % len(cmds))

    # 3. Collisions.
    check("no collision", collisions == 0, "~collisions = %s" % collisions)

    # 4. Velocity limits.
    wmax = math.radians(args.max_yaw_rate_deg)
    eps = 1e-9
    over = [m for (_, m) in cmds
            if not (args.min_speed - eps <= m.linear.x <= args.max_speed + eps)
            or abs(m.angular.z) > wmax + eps
            or m.linear.y != 0.0 or m.linear.z != 0.0 or m.angular.x != 0.0 or m.angular.y != 0.0]
    vmax = max((m.linear.x for (_, m) in cmds), default=0.0)
    wpeak = max((abs(m.angular.z) for (_, m) in cmds), default=0.0)
    check("every /cmd_vel within the limits", bool(cmds) and not over,
          "%d commands, v max %.3f m/s (limit %.2f), |w| max %.2f deg/s (limit %.1f), %d over"
          % (len(cmds), vmax, args.max_speed, math.degrees(wpeak), args.max_yaw_rate_deg, len(over)))

    # 5. The control rate. Command k is due at t0 + k T (T the control period, t0 the earliest
    # offset that puts no command before its slot); it is on time when it arrives before the next
    # slot, so a skipped or stalled cycle (every later command a period behind) fails the check.
    if args.control_rate:
        period = 1.0 / args.control_rate
        until = (reached_at or time.time()) + 1.0
        times = [t for (t, _) in cmds if t <= until]
        if len(times) < 3:
            check("/cmd_vel on time", False, "%d commands" % len(times))
        else:
            t0 = min(t - k * period for k, t in enumerate(times))
            lateness = sorted(t - k * period - t0 for k, t in enumerate(times))
            gaps = sorted(b - a for a, b in zip(times, times[1:]))
            rate = (len(times) - 1) / (times[-1] - times[0])
            late = [x for x in lateness if x >= args.max_late * period]
            check("/cmd_vel on time", not late,
                  "%.2f Hz (control rate %.2f Hz), %d commands, behind their slot: median %.1f ms, "
                  "p99 %.1f ms, max %.1f ms; gaps median %.1f ms, max %.1f ms; %d late"
                  % (rate, args.control_rate, len(times), 1e3 * lateness[len(lateness) // 2],
                     1e3 * lateness[int(0.99 * (len(lateness) - 1))], 1e3 * lateness[-1],
                     1e3 * gaps[len(gaps) // 2], 1e3 * gaps[-1], len(late)))

    passed = sum(results)
    failed = len(results) - passed
    print("%d passed, %d failed" % (passed, failed))
    rospy.signal_shutdown("done")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
