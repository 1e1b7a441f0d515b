#!/usr/bin/env bash
# The ROS end-to-end test (e2e.sh) on a large SLAM map: the Willow Garage office, 1165 x 945 cells
# at 0.05 m (1.1 M cells), scenario experiments/robot-scale/willow-corridor.toml: 33 m along the
# main corridor past two boxes the robot does not know and two people crossing. The navigator gets
# the scenario's robot, DWA and navigator settings as private parameters (robust profile, costmap
# on); the checks are e2e.sh's, with the scenario's limits and the 10 Hz control rate.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../../.." && pwd)"
export MAP="$REPO/crates/fusionnav/tests/data/ros/willow-full-0.05.yaml"
export GOAL_X=45.0 GOAL_Y=17.5 GOAL_TOLERANCE=0.25 MAX_SPEED=0.6 CONTROL_RATE=10
export NAV_PARAMS="_robot/radius:=0.2 _robot/sensor_range:=4.0 _dwa/max_speed:=0.6 \
_dwa/collision_radius:=0.28 _dwa/clearance_cap:=0.5 _navigator/d_th:=0.4 _navigator/lookahead:=1.0 \
_goal_tolerance:=0.25 _local_resolution:=0.05"
# 400 s: the robot drives the corridor in 152-156 s of simulated time (76 s before session
# 24, when it began to slow for what may come out of the doors along it).
export E2E_TIMEOUT="${E2E_TIMEOUT:-400}"
exec bash "$HERE/e2e.sh" "$REPO/experiments/robot-scale/willow-corridor.toml"
