#!/usr/bin/env python3
"""Reads a rosbag2 directory written by `fusionnav simulate --rosbag` with an independent reader
(the `mcap` and `mcap-ros2-support` packages: the schemas are parsed from their ros2msg text and
every CDR message is decoded with them), and checks it against the episode's metrics
(`fusionnav simulate --json`):

1. metadata.yaml is rosbag2's (storage mcap, one file, cdr), its counts are the file's;
2. every message decodes, with the schema named by its channel, in time order;
3. the counts match the episode: /map 1, /cmd_vel and /scan and the obstacles one per control
   cycle, /odom and /tf one more (the final pose), /plan one per global plan;
4. the last /odom is the episode's final pose, stamped at its navigation time.

With --node, it reads a bag that the navigation node recorded (`fusionnav-ros2 navigate --record
DIR`) instead: metadata.yaml as above; every message decodes, in time order; every topic the node
takes or publishes has messages (/map, /odom, /scan, /goal_pose in; /plan, /fusionnav/key_nodes,
/cmd_vel, /tf out; /global_costmap/costmap when the costmap is enabled, typed when there) and metadata.yaml counts them as the file does; and the
last /odom is at the goal within the tolerance.

Prints one line per check and a closing "N passed, N failed" line; exits 1 on any failure.
Usage: bag_check.py BAG_DIR EPISODE.json
       bag_check.py --node BAG_DIR GOAL_X GOAL_Y TOLERANCE
"""
import json
import math
import os
import sys

import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def read_bag(bag_dir):
    """metadata.yaml's rosbag2 information; per topic: count, type; last message per topic;
    whether log times are in order; messages not in ros2msg/cdr; the MCAP profile."""
    meta = yaml.safe_load(open(os.path.join(bag_dir, "metadata.yaml")))["rosbag2_bagfile_information"]
    files = meta["relative_file_paths"]
    counts, types, last = {}, {}, {}
    last_t, in_order, bad = -1, True, 0
    with open(os.path.join(bag_dir, files[0]), "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        profile = reader.get_header().profile
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            if schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
                bad += 1
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            types[channel.topic] = schema.name
            if message.log_time < last_t:
                in_order = False
            last_t = message.log_time
            last[channel.topic] = (decoded, message.log_time)
            # Touch every field the checks do not use, so a wrong layout fails here.
            if channel.topic == "/scan":
                assert len(decoded.ranges) == 360, len(decoded.ranges)
            if channel.topic == "/map":
                assert len(decoded.data) == decoded.info.width * decoded.info.height
    return meta, counts, types, last, in_order, bad, profile


def check_metadata(meta, check):
    files = meta["relative_file_paths"]
    check("metadata.yaml is rosbag2's",
          meta["storage_identifier"] == "mcap" and len(files) == 1 and files[0].endswith(".mcap")
          and all(t["topic_metadata"]["serialization_format"] == "cdr" for t in meta["topics_with_message_count"]),
          f"version {meta['version']}, {files}")


def node_main(bag_dir, gx, gy, tol):
    results = []

    def check(name, ok, detail=""):
        results.append(ok)
        print(f"[node bag] {'PASS' if ok else 'FAIL'}: {name}{': ' + detail if detail else ''}")

    meta, counts, types, last, in_order, bad, profile = read_bag(bag_dir)
    check_metadata(meta, check)
    total = sum(counts.values())
    check("every message decodes with its ros2msg schema, in time order",
          bad == 0 and in_order and profile == "ros2" and total > 0,
          f"{total} messages over {meta['duration']['nanoseconds'] * 1e-9:.1f} s")
    meta_counts = {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]}
    check("metadata.yaml counts are the file's", meta_counts == counts and meta["message_count"] == total)
    expect = {"/map": "nav_msgs/msg/OccupancyGrid", "/odom": "nav_msgs/msg/Odometry",
              "/scan": "sensor_msgs/msg/LaserScan", "/goal_pose": "geometry_msgs/msg/PoseStamped",
              "/plan": "nav_msgs/msg/Path", "/fusionnav/key_nodes": "nav_msgs/msg/Path",
              "/cmd_vel": "geometry_msgs/msg/Twist", "/tf": "tf2_msgs/msg/TFMessage"}
    missing = [t for t, ty in expect.items() if counts.get(t, 0) == 0 or types.get(t) != ty]
    # The costmap is published only when it is enabled (not in the paper profile).
    if "/global_costmap/costmap" in counts and types["/global_costmap/costmap"] != "nav_msgs/msg/OccupancyGrid":
        missing.append("/global_costmap/costmap")
    unexpected = sorted(set(counts) - set(expect) - {"/global_costmap/costmap"})
    missing += unexpected
    check("every topic in and out has messages of its type", not missing,
          json.dumps(counts, sort_keys=True) + (f"; missing or mistyped {missing}" if missing else ""))
    odom, _ = last["/odom"]
    p = odom.pose.pose.position
    d = math.hypot(p.x - gx, p.y - gy)
    goal, _ = last["/goal_pose"]
    plan, _ = last["/plan"]
    check("the last /odom is at the goal",
          d <= tol and abs(goal.pose.position.x - gx) < 1e-9 and abs(goal.pose.position.y - gy) < 1e-9
          and len(plan.poses) > 1,
          f"({p.x:.3f}, {p.y:.3f}) is {d:.3f} m from ({gx}, {gy}); last plan {len(plan.poses)} poses")
    passed = sum(results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


def main():
    if sys.argv[1] == "--node":
        return node_main(sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]))
    bag_dir, episode_path = sys.argv[1], sys.argv[2]
    episode = json.load(open(episode_path))
    results = []

    def check(name, ok, detail=""):
        results.append(ok)
        print(f"[bag] {'PASS' if ok else 'FAIL'}: {name}{': ' + detail if detail else ''}")

    meta, counts, types, last, in_order, decode_errors, profile = read_bag(bag_dir)
    check_metadata(meta, check)
    last_odom = last["/odom"]
    schemas = set(types.values())
    total = sum(counts.values())
    check("every message decodes with its ros2msg schema, in time order",
          decode_errors == 0 and in_order and profile == "ros2",
          f"{total} messages, profile {profile!r}, types {sorted(schemas)}")
    meta_counts = {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]}
    check("metadata.yaml counts are the file's", meta_counts == counts and meta["message_count"] == total,
          json.dumps(counts, sort_keys=True))
    cycles = episode["cycles"]
    expect = {"/map": 1, "/cmd_vel": cycles, "/scan": cycles, "/fusionnav_sim/obstacles": cycles,
              "/odom": cycles + 1, "/tf": cycles + 1, "/plan": episode["plans"]}
    check("message counts match the episode", counts == expect,
          f"cycles {cycles}, plans {episode['plans']} (replans {episode['replans']}); expected {json.dumps(expect, sort_keys=True)}")
    check("types are the ROS 2 ones",
          types.get("/map") == "nav_msgs/msg/OccupancyGrid" and types.get("/odom") == "nav_msgs/msg/Odometry"
          and types.get("/tf") == "tf2_msgs/msg/TFMessage" and types.get("/scan") == "sensor_msgs/msg/LaserScan"
          and types.get("/plan") == "nav_msgs/msg/Path" and types.get("/cmd_vel") == "geometry_msgs/msg/Twist"
          and types.get("/fusionnav_sim/obstacles") == "visualization_msgs/msg/MarkerArray",
          json.dumps(types, sort_keys=True))
    odom, t_ns = last_odom
    p = odom.pose.pose.position
    q = odom.pose.pose.orientation
    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    fx, fy, fyaw = episode["final_pose"]
    stamp = odom.header.stamp.sec + odom.header.stamp.nanosec * 1e-9
    dyaw = abs(math.atan2(math.sin(yaw - fyaw), math.cos(yaw - fyaw)))
    check("the last /odom is the episode's final pose at its navigation time",
          abs(p.x - fx) < 1e-9 and abs(p.y - fy) < 1e-9 and dyaw < 1e-9
          and abs(stamp - episode["nav_time_s"]) < 1e-6 and abs(t_ns * 1e-9 - episode["nav_time_s"]) < 1e-6,
          f"({p.x:.3f}, {p.y:.3f}, {math.degrees(yaw):.1f} deg) at {stamp:.2f} s; episode ({fx:.3f}, {fy:.3f}) "
          f"at {episode['nav_time_s']:.2f} s, outcome {episode['outcome']}")
    passed = sum(results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
