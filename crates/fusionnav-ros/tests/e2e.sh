#!/usr/bin/env bash
# End-to-end test of fusionnav-ros against a real ROS 1 master, on loopback only.
#
# Starts `rosmaster --core` on a free port of 127.0.0.1, the map server (the scenario's map),
# the simulated robot (the scenario's true world, moving obstacle included) and the navigator
# (with the scenario's robot settings), sends a goal from rospy exactly as RViz does, and
# asserts (tests/e2e_goal.py): /plan arrives and runs from the robot to the goal through free
# cells; the robot reaches the goal without collision; every /cmd_vel respects the limits and
# comes on time at the control rate. `e2e-willow.sh` runs it on the 1.1 M-cell Willow Garage map.
# Every process it started is ended on exit, whatever happens (trap).
#
# Installs the Debian ROS packages when they are missing (root, as on CI).
# Usage: crates/fusionnav-ros/tests/e2e.sh [SCENARIO.toml]   (default: the paper's dynamic one)
# Env: FUSIONNAV_ROS_BIN=path (skip the build), E2E_TIMEOUT=seconds for the drive (default 240);
# for another scenario MAP, GOAL_X, GOAL_Y, NAV_PARAMS, MAX_SPEED, MAX_YAW_RATE_DEG, GOAL_TOLERANCE,
# CONTROL_RATE (Hz, the navigator's 1 / dwa/control_period).
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
CRATE="$(cd "$HERE/.." && pwd)"
REPO="${FUSIONNAV_REPO:-$(cd "$CRATE/../.." && pwd)}"
SCENARIO="${1:-$REPO/experiments/scenarios/paper-dynamic.toml}"
# The paper-dynamic goal, paper cell (24, 5) = the centre of 0-based cell (23, 4) on 1 m cells.
GOAL_X="${GOAL_X:-23.5}"
GOAL_Y="${GOAL_Y:-4.5}"
# The scenario's settings the navigator must share (robot radius, local-map obstacle inset, the
# paper profile and the paper's improved A*, as the scenario file says `profile = "paper"`).
NAV_PARAMS=(${NAV_PARAMS:-_robot/radius:=0.1 _obstacle_inset:=0.5 _profile:=paper _improved/adaptive_heuristic:=exp-neg _improved/detour_guard:=false})
MAP="${MAP:-$REPO/experiments/maps/paper-30x30.txt}"

log() { printf '[e2e] %s\n' "$*"; }
# Debian's ROS packages are for the system Python, whatever python3 comes first on PATH.
PY=/usr/bin/python3

# --- 1. ROS 1 from Debian, when missing ----------------------------------------------------
DEBS=(python3-rosmaster python3-rospy python3-rostopic ros-std-msgs ros-geometry-msgs
      ros-nav-msgs ros-sensor-msgs python3-std-msgs python3-geometry-msgs python3-nav-msgs
      python3-sensor-msgs)
if ! command -v rosmaster >/dev/null 2>&1 \
   || ! "$PY" -c 'import rospy, rostopic, nav_msgs.msg, geometry_msgs.msg, sensor_msgs.msg, std_msgs.msg' 2>/dev/null; then
    log "installing ${DEBS[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -q "${DEBS[@]}" >/dev/null 2>&1 \
        || { apt-get update -q >/dev/null && apt-get install -y -q "${DEBS[@]}" >/dev/null; }
fi

# The vendored message definitions must be the installed ones (same MD5 sums on the wire).
for f in $(cd "$CRATE/msg" && find . -name '*.msg' | sort); do
    if ! cmp -s "$CRATE/msg/$f" "/usr/share/${f#./}"; then
        log "FAIL: msg/$f differs from /usr/share/${f#./}"; exit 1
    fi
done

# --- 2. The binary ---------------------------------------------------------------------------
if [[ -z "${FUSIONNAV_ROS_BIN:-}" ]]; then
    log "building fusionnav-ros (release)"
    cargo build --release --quiet --manifest-path "$CRATE/Cargo.toml" --bin fusionnav-ros
    TARGET_DIR="$(cargo metadata --format-version 1 --no-deps --manifest-path "$CRATE/Cargo.toml" \
        | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
    FUSIONNAV_ROS_BIN="$TARGET_DIR/release/fusionnav-ros"
fi
BIN="$FUSIONNAV_ROS_BIN"

# --- 3. A private ROS world on loopback ----------------------------------------------------
WORK="$(mktemp -d -t fusionnav-ros-e2e.XXXXXX)"
PORT="$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://127.0.0.1:$PORT"
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
export ROS_HOME="$WORK/ros_home" ROS_LOG_DIR="$WORK/ros_log"
unset ROS_NAMESPACE || true
PIDS=()
cleanup() {
    local rc=$?
    # SIGINT first (the nodes shut down cleanly, the robot prints its summary), then TERM/KILL.
    for pid in "${PIDS[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
    for _ in $(seq 50); do
        local alive=0
        for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
        [[ $alive == 0 ]] && break
        sleep 0.1
    done
    for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
    sleep 0.5
    for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
    if [[ $rc != 0 ]]; then
        for f in "$WORK"/*.log; do log "---- $(basename "$f") (last 40 lines)"; tail -n 40 "$f" || true; done
    fi
    rm -rf "$WORK"
    exit $rc
}
trap cleanup EXIT INT TERM

log "rosmaster --core on $ROS_MASTER_URI"
rosmaster --core -p "$PORT" >"$WORK/master.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
    "$PY" -c "import xmlrpc.client as x; x.ServerProxy('$ROS_MASTER_URI').getSystemState('/e2e')" \
        >/dev/null 2>&1 && break
    sleep 0.1
done

log "map server: $MAP"
"$BIN" map-server "$MAP" >"$WORK/map_server.log" 2>&1 &
PIDS+=($!)
log "simulated robot: $SCENARIO"
"$BIN" sim-robot "$SCENARIO" --summary "$WORK/sim.json" >"$WORK/sim_robot.log" 2>&1 &
SIM_PID=$!
PIDS+=($SIM_PID)
log "navigator: ${NAV_PARAMS[*]}"
"$BIN" navigate "${NAV_PARAMS[@]}" >"$WORK/navigate.log" 2>&1 &
PIDS+=($!)

# --- 4. The goal and the checks --------------------------------------------------------------
set +e
"$PY" "$HERE/e2e_goal.py" --goal "$GOAL_X" "$GOAL_Y" --timeout "${E2E_TIMEOUT:-240}" \
    --max-speed "${MAX_SPEED:-3.0}" --min-speed 0.0 --max-yaw-rate-deg "${MAX_YAW_RATE_DEG:-40}" \
    --tolerance "${GOAL_TOLERANCE:-0.5}" --control-rate "${CONTROL_RATE:-10}" 2>&1 | tee "$WORK/check.log"
CHECK=${PIPESTATUS[0]}
set -e

# The robot's own account (after a clean shutdown).
kill -INT "$SIM_PID" 2>/dev/null || true
for _ in $(seq 50); do kill -0 "$SIM_PID" 2>/dev/null || break; sleep 0.1; done
set +e; wait "$SIM_PID"; SIM_RC=$?; set -e
log "simulated robot summary (exit $SIM_RC):"
cat "$WORK/sim.json" 2>/dev/null || log "(no summary)"
log "navigator log:"
grep -E 'goal|plan|stopping|moving|map:|navigator:|control cycles' "$WORK/navigate.log" | sed 's/^/    /' | tail -n 20 || true
if [[ $CHECK != 0 || $SIM_RC != 0 ]]; then
    log "FAILED (checks exit $CHECK, robot exit $SIM_RC)"
    exit 1
fi
log "passed"
