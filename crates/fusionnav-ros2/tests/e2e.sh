#!/usr/bin/env bash
# End-to-end test of fusionnav-ros2 against an independent DDS implementation (Eclipse Cyclone
# DDS, its Python binding from PyPI), on this machine's loopback only; then the rosbag2 test.
#
# 1. Makes a virtual environment (python3 -m venv) with cyclonedds, mcap and mcap-ros2-support.
# 2. Starts the map server (the scenario's map), the simulated robot (the scenario's true
#    world, moving obstacle included; it publishes /clock) and the navigator (its parameters
#    from a ROS 2 parameters file plus -p, use_sim_time:=true), each in a ROS_DOMAIN_ID of its
#    own with loopback-only discovery, sends a goal from Cyclone DDS exactly as RViz2 does
#    (rt/goal_pose, geometry_msgs::msg::dds_::PoseStamped_), and asserts (tests/e2e_peer.py):
#    /plan from the robot to the goal through free cells; a late /map subscriber gets the map;
#    the goal reached without collision; /cmd_vel within the limits and at the control rate.
#    The navigator records what it takes and publishes (--record DIR); ended by SIGTERM, it
#    finishes the bag, which the Python mcap + mcap-ros2-support reader decodes whole
#    (tests/bag_check.py --node: every topic has messages, the last /odom is at the goal); a
#    second --record into the same directory must fail.
# 3. Records the same scenario with `fusionnav simulate --rosbag DIR` and reads the bag back
#    with the Python mcap + mcap-ros2-support reader (tests/bag_check.py): every message
#    decodes, the counts and the final pose match the episode's metrics.
# Every process it started is ended on exit, pass or fail (trap).
#
# Usage: crates/fusionnav-ros2/tests/e2e.sh [SCENARIO.toml]   (default: the paper's dynamic one)
# Env: FUSIONNAV_ROS2_BIN / FUSIONNAV_BIN = paths (skip the builds), E2E_TIMEOUT = seconds for
#      the drive (default 150), FUSIONNAV_E2E_VENV = the venv folder (default target/ros2-e2e-venv).
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
CRATE="$(cd "$HERE/.." && pwd)"
REPO="${FUSIONNAV_REPO:-$(cd "$CRATE/../.." && pwd)}"
SCENARIO="${1:-$REPO/experiments/scenarios/paper-dynamic.toml}"
MAP="${MAP:-$REPO/experiments/maps/paper-30x30.txt}"
# The paper-dynamic goal, paper cell (24, 5) = the centre of 0-based cell (23, 4) on 1 m cells.
GOAL_X="${GOAL_X:-23.5}"
GOAL_Y="${GOAL_Y:-4.5}"

log() { printf '[e2e-ros2] %s\n' "$*"; }

# --- 1. The binaries and the virtual environment ----------------------------------------------
TARGET_DIR="$(cargo metadata --format-version 1 --no-deps --manifest-path "$REPO/Cargo.toml" \
    | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
if [[ -z "${FUSIONNAV_ROS2_BIN:-}" ]]; then
    log "building fusionnav-ros2 and fusionnav (release)"
    cargo build --release --quiet --locked --manifest-path "$REPO/Cargo.toml" -p fusionnav-ros2 -p fusionnav-cli
    FUSIONNAV_ROS2_BIN="$TARGET_DIR/release/fusionnav-ros2"
    FUSIONNAV_BIN="${FUSIONNAV_BIN:-$TARGET_DIR/release/fusionnav}"
fi
BIN="$FUSIONNAV_ROS2_BIN"
CLI="${FUSIONNAV_BIN:-$TARGET_DIR/release/fusionnav}"
VENV="${FUSIONNAV_E2E_VENV:-$TARGET_DIR/ros2-e2e-venv}"
PY="$VENV/bin/python"
if ! "$PY" -c 'import cyclonedds, mcap, mcap_ros2, yaml' 2>/dev/null; then
    log "making the virtual environment $VENV (cyclonedds, mcap, mcap-ros2-support)"
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check \
        'cyclonedds==11.0.1' 'mcap==1.6.0' 'mcap-ros2-support==0.6.0' 'PyYAML==6.0.2'
fi

# --- 2. A private DDS domain on loopback --------------------------------------------------------
WORK="$(mktemp -d -t fusionnav-ros2-e2e.XXXXXX)"
# A domain of its own: from the process id, away from 0 (the default) and below 232.
export ROS_DOMAIN_ID="${E2E_DOMAIN_ID:-$(( 100 + $$ % 100 ))}"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
# Cyclone DDS: the loopback interface, no multicast, unicast discovery of the local peers.
export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>"
PIDS=()
cleanup() {
    local rc=$?
    for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
    for _ in $(seq 30); do
        local alive=0
        for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
        [[ $alive == 0 ]] && break
        sleep 0.1
    done
    for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
    if [[ $rc != 0 ]]; then
        for f in "$WORK"/*.log; do [[ -f $f ]] || continue; log "---- $(basename "$f") (last 40 lines)"; tail -n 40 "$f" || true; done
    fi
    rm -rf "$WORK"
    exit $rc
}
trap cleanup EXIT INT TERM

# The scenario's settings the navigator must share (robot radius, local-map obstacle inset, the
# paper profile and the paper's improved A*, as the scenario file says `profile = "paper"`), as
# a ROS 2 parameters file, and use_sim_time by -p.
cat >"$WORK/fusionnav.yaml" <<'EOF'
fusionnav:
  ros__parameters:
    use_sim_time: true
    profile: paper             # the paper's navigator and values
    obstacle_inset: 0.5        # m, the local map's obstacle inset
    robot:
      radius: 0.1              # m
    dwa:
      max_speed: 3.0           # m/s (Table 8)
      control_period: 0.1      # s: /cmd_vel at 10 Hz
    improved:
      adaptive_heuristic: exp-neg
      detour_guard: false
EOF

log "domain $ROS_DOMAIN_ID, loopback only; map server: $MAP"
"$BIN" map-server "$MAP" >"$WORK/map_server.log" 2>&1 &
PIDS+=($!)
log "simulated robot: $SCENARIO"
"$BIN" sim-robot "$SCENARIO" --summary "$WORK/sim.json" >"$WORK/sim_robot.log" 2>&1 &
PIDS+=($!)
log "navigator: --record, --params-file fusionnav.yaml -p use_sim_time:=true"
"$BIN" navigate --record "$WORK/navbag" --ros-args --params-file "$WORK/fusionnav.yaml" \
    -p use_sim_time:=true >"$WORK/navigate.log" 2>&1 &
NAV_PID=$!
PIDS+=($NAV_PID)

# --- 3. The goal and the checks, from Cyclone DDS ---------------------------------------------
set +e
"$PY" "$HERE/e2e_peer.py" --goal "$GOAL_X" "$GOAL_Y" --timeout "${E2E_TIMEOUT:-150}" \
    --max-speed 3.0 --min-speed 0.0 --max-yaw-rate-deg 40 --rate 10 2>&1 | tee "$WORK/check.log"
CHECK=${PIPESTATUS[0]}
set -e
log "simulated robot summary:"
cat "$WORK/sim.json" 2>/dev/null | sed 's/^/    /' || log "(no summary)"
log "navigator log:"
grep -E 'goal|plan|stopping|moving|map:|error' "$WORK/navigate.log" | sed 's/^/    /' | tail -n 20 || true
COLL="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["collisions"])' "$WORK/sim.json" 2>/dev/null || echo '?')"
if [[ $CHECK != 0 || $COLL != 0 ]]; then
    log "FAILED (checks exit $CHECK, simulated robot collisions $COLL)"
    exit 1
fi
# The navigator first (SIGTERM: it finishes its bag), then the rest.
kill -TERM "$NAV_PID" 2>/dev/null || true
for _ in $(seq 50); do kill -0 "$NAV_PID" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$NAV_PID" 2>/dev/null; then log "FAIL: the navigator did not end on SIGTERM"; exit 1; fi
NAV_RC=0; wait "$NAV_PID" || NAV_RC=$?
for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
grep -E 'recorded' "$WORK/navigate.log" | sed 's/^/    /' || true
[[ $NAV_RC == 0 ]] || { log "FAIL: the navigator exited $NAV_RC on SIGTERM"; exit 1; }
"$PY" "$HERE/bag_check.py" --node "$WORK/navbag" "$GOAL_X" "$GOAL_Y" 0.5
if "$BIN" navigate --record "$WORK/navbag" >"$WORK/nav-again.log" 2>&1; then
    log "FAIL: a second navigate --record into the same directory did not fail"; exit 1
fi
grep -q 'exists already' "$WORK/nav-again.log" || { log "FAIL: no clear error for an existing node bag"; cat "$WORK/nav-again.log"; exit 1; }

# --- 4. rosbag2: record the scenario, read it back independently ------------------------------
log "recording: fusionnav simulate $(basename "$SCENARIO") --rosbag"
"$CLI" simulate "$SCENARIO" --json --rosbag "$WORK/bag" >"$WORK/episode.json"
if "$CLI" simulate "$SCENARIO" --rosbag "$WORK/bag" >"$WORK/again.log" 2>&1; then
    log "FAIL: a second --rosbag into the same directory did not fail"; exit 1
fi
grep -q 'exists already' "$WORK/again.log" || { log "FAIL: no clear error for an existing bag"; cat "$WORK/again.log"; exit 1; }
"$PY" "$HERE/bag_check.py" "$WORK/bag" "$WORK/episode.json"
log "passed"
