#!/usr/bin/env bash
# daemon_test.sh SCENARIO - one bezkickd scenario against the scripted robot (rt_robot).
# Run inside tools/netns-run.sh (the make targets do): loopback only, nothing leaves the host.
#   lockstep  a kick over LCM: one command per frame, bit for bit equal to the offline engine
#   watchdog  frames stop mid-kick for 300 ms: HOLD statuses, no commands, recovery
#   garbage   thousands of bad packets on every channel (ASan+UBSan bezkickd): counters exact
#   dds       the same kick over DDS and over LCM: identical commands
#   log       lcm-logger records a session; lcm-logplayer replays its sensor and request
#             channels into a fresh bezkickd, which publishes the same commands
#   v6        the lockstep scenario with the Nao V6 build (-march=silvermont)
# Environment: BUILD (default build).
set -euo pipefail
scenario=${1:?scenario}
B=${BUILD:-build}
ROBOT=$B/rt/rt_robot
D=$B/host/bin/bezkickd
work=$(mktemp -d "$B/rt-$scenario.XXXXXX")
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# start_daemon BIN ARGS... : bezkickd in the background, its pid in $dpid
start_daemon() {
    local bin=$1; shift
    "$bin" --log-level warn --stats-json "$work/stats.json" "$@" 2>>"$work/bezkickd.log" &
    dpid=$!
    pids+=("$dpid")
}
# stop_daemon: SIGTERM, expect exit 0 and a stats file
stop_daemon() {
    kill -TERM "$dpid"
    local rc=0
    wait "$dpid" || rc=$?
    if [ "$rc" -ne 0 ]; then echo "bezkickd exited $rc"; cat "$work/bezkickd.log"; exit 1; fi
    grep -q '"latency_us"' "$work/stats.json" || { echo "no stats file"; exit 1; }
}

KICK=(--frames 220 --kick-at 20 --ball 0.15,-0.05,-0.1925 --dir 0.2)
case "$scenario" in
lockstep|v6)
    [ "$scenario" = v6 ] && D=$B/nao-v6/bin/bezkickd
    start_daemon "$D"
    "$ROBOT" "${KICK[@]}"
    stop_daemon
    echo "$scenario: bezkickd $(cat "$work/stats.json" | tr -d '\n' | sed 's/  */ /g')"
    ;;
watchdog)
    start_daemon "$D"
    "$ROBOT" "${KICK[@]}" --stall-at 60 --stall-ms 300
    stop_daemon
    grep -q '"watchdog_trips": 1' "$work/stats.json" || { echo "watchdog_trips != 1"; cat "$work/stats.json"; exit 1; }
    ;;
garbage)
    start_daemon "$B/asan/bin/bezkickd"
    "$ROBOT" --garbage --frames 400 --kick-at 30 --ball 0.15,-0.05,-0.1925
    stop_daemon
    ;;
dds)
    start_daemon "$D" --transport dds
    "$ROBOT" --transport dds "${KICK[@]}" --record "$work/dds.txt"
    stop_daemon
    start_daemon "$D" --transport lcm
    "$ROBOT" --transport lcm "${KICK[@]}" --record "$work/lcm.txt"
    stop_daemon
    cmp "$work/dds.txt" "$work/lcm.txt" || { echo "DDS and LCM commands differ"; exit 1; }
    echo "dds: $(wc -l < "$work/dds.txt") commands identical over DDS and LCM"
    ;;
log)
    lcm-logger -q -f "$work/s1.lcm" & lp=$!; pids+=("$lp")
    start_daemon "$D"
    # 5 ms per frame: lock-step at full speed outruns lcm-logger's queue
    "$ROBOT" "${KICK[@]}" --period-ms 5
    stop_daemon
    sleep 0.2; kill -INT "$lp"; wait "$lp" || true
    start_daemon "$D"
    "$ROBOT" --wait-only
    lcm-logger -q -c BEZKICK_COMMAND -f "$work/s2.lcm" & lp=$!; pids+=("$lp")
    sleep 0.2
    lcm-logplayer -e '^BEZKICK_(SENSORS|KICK_REQUEST)$' "$work/s1.lcm"
    sleep 0.3
    stop_daemon
    kill -INT "$lp"; wait "$lp" || true
    "$B/rt/rt_logcmp" "$work/s1.lcm" "$work/s2.lcm"
    ;;
*)
    echo "unknown scenario $scenario" >&2; exit 2 ;;
esac
rm -rf "$work"
echo "$scenario: ok"
