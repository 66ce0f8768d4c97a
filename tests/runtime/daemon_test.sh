#!/usr/bin/env bash
# daemon_test.sh SCENARIO - one bezkickd scenario against the scripted robot (rt_robot).
# Run inside tools/netns-run.sh (the make targets do): loopback only, nothing leaves the host.
#   lockstep  a kick over LCM: one command per frame, bit for bit equal to the offline engine
#   watchdog  frames stop mid-kick for 300 ms: HOLD statuses, no commands, recovery
#   garbage   thousands of bad packets on every channel (ASan+UBSan bezkickd): counters exact
#   flood     100 junk packets on BEZKICK_SENSORS before each of 300 frames (ASan bezkickd):
#             every frame answered, every junk packet counted, nothing lost in the queue
#   spoof     forged frames (sequence + 10^12, INT64_MAX / INT64_MIN sequence and timestamp)
#             between the real ones of a kick (ASan+UBSan bezkickd): all dropped and counted,
#             no real frame lost, no watchdog trip, the commands equal the offline engine
#   dds       the same kick over DDS and over LCM: identical commands
#   log       lcm-logger records a session; lcm-logplayer replays its sensor and request
#             channels into a fresh bezkickd, which publishes the same commands
#   v6        the lockstep scenario with the Nao V6 build (-march=silvermont)
#   reload    SIGHUP mid-kick with a broken motion file: old set kept, flag + error in
#             status, the kick unchanged; fixed + a new motion: SIGHUP loads it
#   fifo      a FIFO named *.json in the motion folder (issue 22): at start bezkickd exits 3
#             at once naming the file and why; on SIGHUP mid-kick the reload fails the same
#             way, the old motions are kept and the kick goes on unchanged (before: both hung)
#   foreign_dds  a newer Cyclone DDS (PyPI cyclonedds 11.0.1, venv made by make) joins the
#             domain with our four topics while nao_sim stands and bezkick-kick kicks: all of
#             bezkickd, nao_sim and bezkick-kick live and the kick finishes (Cyclone 0.10.2
#             crashed on the newer peer's type-lookup reply; our topics carry no type info)
#   second    nao_sim kicks in real time; a second bezkickd starts 2 s in: it hears the first,
#             stops commanding (PASSIVE, says so in log and status), the first keeps the robot
#             and flags it; nao_sim counts the frames answered twice; the kick is done
#   restart   bezkickd is killed mid-kick and another started: nao_sim reports this run's
#             request aborted (request_result -4, not 1); bezkick-kick exits 5 (aborted)
#   update    bezkick-kick kicks (id 71); a second bezkick-kick with the same id updates the
#             running kick: both exit 0 when it ends; a third with another id (73) is refused
#             busy (exit 3) under its own id and the kick goes on (request ownership, issue 22)
#   spam      1000 kick requests/s from other senders (other ids, a nearby ball, every 10th
#             NaN) while a kick runs over LCM: each refused under its own id (busy / NaN), the
#             kick's commands equal bit for bit the offline engine's without them, DONE
#   robot_restart  one bezkickd, nao_sim kicks four times in a row (two --realtime runs, two
#             lockstep runs, each a new robot side): every kick accepted and done, the
#             firmware logs each restart (issue 22: the second run was refused before); a
#             fifth run with a ball out of reach is refused: nao_sim exit 3, the whole reason
#             in its JSON, no ball distance
#   ros2      live DDS samples of bezkickd, nao_sim and bezkick-kick (recorded as CDR bytes by
#             dds_capture) decoded with the generated ROS 2 package (rosbags, PyPI venv) and
#             re-encoded byte for byte
#   pyclient  tools/kick_client.py (Python LCM, PyPI lcm in the venv) kicks through bezkickd,
#             then the README's Python example runs as written and ends with done
#             against nao_sim: exit 0 at DONE
#   cli       bezkick-kick against bezkickd: done (0), refused (3), no bezkickd (4);
#             bezkickd exit codes 2 (usage), 3 (motions do not load), and at start 1 (a tcpq
#             URL with no LCM server) and 4 (a --stats-json path that cannot be written)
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

KICK=(--frames 220 --kick-at 20 --ball 0.18,-0.025,-0.1925 --dir 0.2)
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
    "$ROBOT" --garbage --frames 400 --kick-at 30 --ball 0.16,-0.05,-0.1925
    stop_daemon
    ;;
flood)
    start_daemon "$B/asan/bin/bezkickd"
    "$ROBOT" --flood 100 --frames 300 --kick-at 30 --ball 0.16,-0.05,-0.1925
    stop_daemon
    ;;
spoof)
    start_daemon "$B/asan/bin/bezkickd"
    "$ROBOT" --spoof "${KICK[@]}"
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
reload)
    mkdir "$work/motions"
    cp motions/*.json "$work/motions/"
    start_daemon "$D" --motions "$work/motions"
    "$ROBOT" --wait-only
    printf '{"name": "broken", ' > "$work/motions/zz_broken.json"
    "$ROBOT" "${KICK[@]}" --motions motions --hup-at 40 --hup-pid "$dpid"
    grep -q 'motion reload failed' "$work/bezkickd.log" || { echo "reload failure not logged"; exit 1; }
    # fix it: a valid copy of kick_forward under another name; SIGHUP loads the new set
    sed 's/"name": *"kick_forward"/"name": "kick_copy"/' motions/kick_forward.json > "$work/motions/zz_broken.json"
    grep -q '"kick_copy"' "$work/motions/zz_broken.json" || { echo "test set-up: rename failed"; exit 1; }
    kill -HUP "$dpid"
    sleep 0.3
    "$ROBOT" "${KICK[@]}" --motion kick_copy --no-offline
    stop_daemon
    ;;
spam)
    start_daemon "$D"
    "$ROBOT" "${KICK[@]}" --period-ms 20 --spam 1000
    stop_daemon
    ;;
robot_restart)
    start_daemon "$D" --log-level info
    n=0
    for mode in --realtime --realtime --lockstep --lockstep; do
        n=$((n + 1))
        rc=0; "$B/bin/nao_sim" --scenario kick $mode --duration 8 --json "$work/sim$n.json" > "$work/sim$n.log" 2>&1 || rc=$?
        /usr/bin/python3 - "$work/sim$n.json" "$n $mode" "$rc" <<'PY'
import json, sys
o = json.load(open(sys.argv[1]))
print("robot_restart: run %s: exit %s, request %s (%s) %s, ball %s m, fell %s"
      % (sys.argv[2], sys.argv[3], o["request_state"], o["request_result"], o["request_error"],
         o["ball_distance_m"], o["fell"]))
assert sys.argv[3] == "0", "nao_sim exit %s" % sys.argv[3]
assert o["request_state"] == "done" and o["request_result"] == 1, o["request_error"]
assert not o["fell"]
PY
    done
    # a refused kick: exit 3, the whole reason in the JSON, no distance (issue 22); the run
    # ends 1 s after the refusal, not at the kick's 20 s limit (settling takes at most 5 s)
    rc=0; "$B/bin/nao_sim" --scenario kick --ball 0.40,-0.05 --json "$work/refused.json" > "$work/refused.log" 2>&1 || rc=$?
    /usr/bin/python3 - "$work/refused.json" "$rc" <<'PY'
import json, sys
o = json.load(open(sys.argv[1]))
print("robot_restart: a ball 0.40 m ahead: exit %s, %s: %s (%d characters), ball_distance_m %s"
      % (sys.argv[2], o["request_state"], o["request_error"], len(o["request_error"] or ""), o["ball_distance_m"]))
assert sys.argv[2] == "3" and o["exit_code"] == 3, "exit %s" % sys.argv[2]
assert o["request_state"] == "refused" and o["request_result"] == -6, o
assert o["request_error"].endswith("across the kick line)"), "reason cut: %r" % o["request_error"]
assert o["ball_distance_m"] is None
assert o["sim_seconds"] <= 6.5, "a refused kick ran %.2f s of sim time" % o["sim_seconds"]
PY
    stop_daemon
    c=$(grep -c "the robot side restarted" "$work/bezkickd.log" || true)
    [ "$c" -eq 4 ] || { echo "bezkickd logged $c robot-side restarts, expected 4"; cat "$work/bezkickd.log"; exit 1; }
    ;;
fifo)
    mkdir "$work/motions"
    cp motions/*.json "$work/motions/"
    mkfifo "$work/motions/x.json"
    rc=0; timeout 8 "$D" --motions "$work/motions" --max-seconds 1 2> "$work/start.log" || rc=$?
    cat "$work/start.log"
    [ "$rc" -eq 3 ] || { echo "bezkickd with a FIFO in its motion folder: exit $rc, expected 3"; exit 1; }
    grep -q "x.json: cannot read: is a FIFO" "$work/start.log" || { echo "the FIFO was not named"; exit 1; }
    rm "$work/motions/x.json"
    start_daemon "$D" --motions "$work/motions"
    "$ROBOT" --wait-only
    mkfifo "$work/motions/x.json"
    "$ROBOT" "${KICK[@]}" --motions motions --hup-at 40 --hup-pid "$dpid"
    grep -q 'motion reload failed, keeping the old set: .*x.json: cannot read: is a FIFO' "$work/bezkickd.log" || { echo "reload failure not logged"; cat "$work/bezkickd.log"; exit 1; }
    stop_daemon
    ;;
foreign_dds)
    V=$B/venv/peer
    if [ -f "$V/SKIP" ]; then echo "foreign_dds: SKIPPED: $(cat "$V/SKIP")"; rm -rf "$work"; exit 0; fi
    start_daemon "$D" --transport dds
    "$B/bin/nao_sim" --scenario stand --realtime --transport dds --duration 10 --no-noise \
        --json "$work/sim.json" > "$work/sim.log" 2>&1 & sp=$!; pids+=("$sp")
    sleep 1
    "$V/bin/python" tests/runtime/dds_foreign_peer.py --idl "$B/gen/dds/bezkick.idl" --seconds 7 \
        > "$work/peer.json" 2> "$work/peer.log" & pp=$!; pids+=("$pp")
    sleep 2
    rc=0; "$B/host/bin/bezkick-kick" --transport dds --ball 0.16,-0.05 --timeout 6 > "$work/kick.txt" 2>&1 || rc=$?
    cat "$work/kick.txt"
    [ "$rc" -eq 0 ] || { echo "bezkick-kick with a newer DDS peer on the bus: exit $rc, expected 0"; exit 1; }
    rc=0; wait "$pp" || rc=$?
    [ "$rc" -eq 0 ] || { echo "the foreign peer exited $rc"; cat "$work/peer.log"; exit 1; }
    kill -0 "$dpid" 2>/dev/null || { echo "bezkickd died while the newer peer was on the bus"; cat "$work/bezkickd.log"; exit 1; }
    rc=0; wait "$sp" || rc=$?
    [ "$rc" -eq 0 ] || { echo "nao_sim exited $rc with a newer DDS peer on the bus"; cat "$work/sim.log"; exit 1; }
    stop_daemon
    cat "$work/peer.json"
    # the peer really talked to us: it received sensors, commands and status from our programs
    /usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["received"]; bad=[k for k in ("SensorFrame_","JointCommand_","EngineStatus_") if r[k] < 50]; sys.exit("peer received too little: %s" % r if bad else 0)' "$work/peer.json"
    echo "foreign_dds: bezkickd, nao_sim and bezkick-kick lived; peer $(cat "$work/peer.json")"
    ;;
ros2)
    V=$B/venv/peer
    if [ -f "$V/SKIP" ]; then echo "ros2: SKIPPED: $(cat "$V/SKIP")"; rm -rf "$work"; exit 0; fi
    start_daemon "$D" --transport dds
    "$B/bin/nao_sim" --scenario stand --realtime --transport dds --duration 13 --no-noise \
        > "$work/sim.log" 2>&1 & sp=$!; pids+=("$sp")
    "$B/rt/dds_capture" 12 150 > "$work/capture.txt" 2> "$work/capture.log" & cp=$!
    sleep 1.5
    # A kick request is one sample, sent once bezkick-kick has heard bezkickd; a loaded machine
    # can let it be taken before the capture's participant has discovered the new client. Ask
    # again (a new client, a new request) until the capture holds one.
    for try in 1 2 3 4; do
        "$B/host/bin/bezkick-kick" --transport dds --ball 0.16,-0.05 --timeout 2 >> "$work/kick.txt" 2>&1 || true
        grep -q "rt/bezkick/kick_request" "$work/capture.txt" && break
        echo "ros2: no kick request captured on try $try; again"
    done
    wait "$cp"
    cat "$work/capture.log"
    wait "$sp" || true
    stop_daemon
    "$V/bin/python" tests/runtime/ros2_decode.py "$B/gen/ros2/bezkick_msgs" "$work/capture.txt"
    grep -q "rt/bezkick/kick_request" "$work/capture.txt" || { echo "no kick request captured"; exit 1; }
    ;;
pyclient)
    V=$B/venv/peer
    if [ -f "$V/SKIP" ]; then echo "pyclient: SKIPPED: $(cat "$V/SKIP")"; rm -rf "$work"; exit 0; fi
    start_daemon "$D"
    "$B/bin/nao_sim" --scenario stand --realtime --duration 7 --no-noise > "$work/sim.log" 2>&1 & sp=$!; pids+=("$sp")
    sleep 1
    rc=0; "$V/bin/python" tools/kick_client.py --ball 0.179,-0.025 --direction 10 --timeout 5 \
        --types "$B/gen/lcm-py" > "$work/py.txt" 2>&1 || rc=$?
    cat "$work/py.txt"
    [ "$rc" -eq 0 ] || { echo "kick_client.py: exit $rc, expected 0"; exit 1; }
    wait "$sp" || true
    # The README's Python example, as written there (the first python block of "Talking to
    # bezkickd"): it must end by itself (done, aborted or refused), here with done.
    /usr/bin/python3 - README.md "$work/readme.py" <<'PY'
import sys
text = open(sys.argv[1]).read().split("## Talking to bezkickd", 1)[1]
open(sys.argv[2], "w").write(text.split("```python\n", 1)[1].split("```", 1)[0])
PY
    "$B/bin/nao_sim" --scenario stand --realtime --duration 8 --no-noise > "$work/sim2.log" 2>&1 & sp=$!; pids+=("$sp")
    sleep 1
    rc=0; PYTHONPATH="$B/gen/lcm-py" timeout 15 "$V/bin/python" "$work/readme.py" > "$work/readme.txt" 2>&1 || rc=$?
    cat "$work/readme.txt"
    [ "$rc" -eq 0 ] || { echo "README example: exit $rc (124: it did not end by itself)"; exit 1; }
    grep -q "^done: kick_inside" "$work/readme.txt" || { echo "README example: not done with kick_inside"; exit 1; }
    wait "$sp" || true
    stop_daemon
    ;;
second)
    start_daemon "$D" --log-level info
    d1=$dpid
    "$B/bin/nao_sim" --scenario kick --realtime --duration 9 --no-noise --json "$work/sim.json" \
        > "$work/sim.log" 2>&1 & sp=$!; pids+=("$sp")
    sleep 2
    "$D" --log-level info --stats-json "$work/stats2.json" 2> "$work/bezkickd2.log" & d2=$!; pids+=("$d2")
    rc=0; wait "$sp" || rc=$?
    [ "$rc" -eq 0 ] || { echo "nao_sim exited $rc"; cat "$work/sim.log"; exit 1; }
    kill -TERM "$d2"; wait "$d2" || true
    dpid=$d1; stop_daemon
    cat "$work/bezkickd2.log" | grep -E "another firmware|commands this robot" | head -3
    grep -q 'we stop commanding' "$work/bezkickd2.log" || { echo "second bezkickd did not stop commanding"; cat "$work/bezkickd2.log"; exit 1; }
    grep -q '"passive": 1' "$work/stats2.json" || { echo "second bezkickd not passive"; cat "$work/stats2.json"; exit 1; }
    grep -q '"passive": 0' "$work/stats.json" || { echo "first bezkickd went passive"; cat "$work/stats.json"; exit 1; }
    grep -q 'another firmware instance' "$work/bezkickd.log" || { echo "first bezkickd did not log the second"; exit 1; }
    /usr/bin/python3 - "$work/sim.json" "$work/stats.json" <<'PY'
import json, sys
o = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2]))
print("second: nao_sim firmware_instances %s two_instance_frames %s request_state %s fell %s; first bezkickd foreign_packets %s"
      % (o["firmware_instances"], o["two_instance_frames"], o["request_state"], o["fell"], s["foreign_packets"]))
assert o["firmware_instances"] == 2, "nao_sim did not see two instances"
assert o["two_instance_frames"] <= 3, "the second firmware kept answering frames"
assert o["request_state"] == "done" and o["request_result"] == 1, o
assert s["foreign_packets"] > 0
PY
    ;;
restart)
    start_daemon "$D" --log-level info
    "$B/bin/nao_sim" --scenario kick --realtime --duration 9 --no-noise --json "$work/sim.json" \
        > "$work/sim.log" 2>&1 & sp=$!; pids+=("$sp")
    for _ in $(seq 100); do grep -q "started" "$work/bezkickd.log" && break; sleep 0.05; done
    sleep 0.5
    kill -KILL "$dpid"; wait "$dpid" || true
    start_daemon "$D" --log-level info
    rc=0; wait "$sp" || rc=$?
    [ "$rc" -eq 0 ] || { echo "nao_sim exited $rc"; cat "$work/sim.log"; exit 1; }
    /usr/bin/python3 - "$work/sim.json" <<'PY'
import json, sys
o = json.load(open(sys.argv[1]))
print("restart: nao_sim request_result %s request_state %s: %s" % (o["request_result"], o["request_state"], o["request_error"]))
assert o["request_result"] == -4 and o["request_state"] == "aborted", o
PY
    # bezkick-kick: the same from the caller's side
    "$B/bin/nao_sim" --scenario stand --realtime --duration 8 --no-noise > "$work/sim2.log" 2>&1 & sp=$!; pids+=("$sp")
    sleep 1
    "$B/host/bin/bezkick-kick" --ball 0.16,-0.05 --timeout 6 > "$work/kick.txt" 2>&1 & kp=$!
    for _ in $(seq 100); do grep -q "running" "$work/kick.txt" && break; sleep 0.05; done
    kill -KILL "$dpid"; wait "$dpid" || true
    start_daemon "$D"
    rc=0; wait "$kp" || rc=$?
    cat "$work/kick.txt"
    [ "$rc" -eq 5 ] || { echo "bezkick-kick after a firmware restart: exit $rc, expected 5 (aborted)"; exit 1; }
    wait "$sp" || true
    stop_daemon
    ;;
update)
    start_daemon "$D"
    "$B/bin/nao_sim" --scenario stand --realtime --duration 8 --no-noise > "$work/sim.log" 2>&1 & sp=$!; pids+=("$sp")
    sleep 1
    K=$B/host/bin/bezkick-kick
    "$K" --ball 0.16,-0.05 --id 71 --timeout 6 > "$work/kick1.txt" 2>&1 & k1=$!
    for _ in $(seq 100); do grep -q "phase lift_foot" "$work/kick1.txt" && break; sleep 0.05; done
    rc3=0; "$K" --ball 0.16,-0.06 --id 73 --timeout 3 > "$work/kick3.txt" 2>&1 || rc3=$?
    rc2=0; "$K" --ball 0.16,-0.06 --id 71 --timeout 6 > "$work/kick2.txt" 2>&1 || rc2=$?
    rc1=0; wait "$k1" || rc1=$?
    cat "$work/kick1.txt" "$work/kick3.txt" "$work/kick2.txt"
    [ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] || { echo "update: exits $rc1 and $rc2, expected 0 and 0"; exit 1; }
    [ "$rc3" -eq 3 ] || { echo "another request while the kick runs: exit $rc3, expected 3 (refused busy)"; exit 1; }
    grep -q "request 73: refused (busy): request 73: busy: motion 'kick_forward' of request 71 is running" "$work/kick3.txt" || { echo "the busy refusal did not name request 73 and the running request 71"; exit 1; }
    grep -q "updating the running motion" "$work/kick2.txt" || { echo "the update was not an update"; exit 1; }
    grep -q "request 73 refused" "$work/bezkickd.log" || { echo "the log line of the refusal has no request id"; cat "$work/bezkickd.log"; exit 1; }
    wait "$sp" || true
    stop_daemon
    ;;
cli)
    K=$B/host/bin/bezkick-kick
    rc=0; "$K" > "$work/noargs.txt" 2>&1 || rc=$?
    [ "$rc" -eq 2 ] && grep -q "usage: bezkick-kick" "$work/noargs.txt" || { echo "bezkick-kick without arguments: exit $rc, expected 2 and the help"; exit 1; }
    "$K" --version | grep -q "^bezkick-kick [0-9]" || { echo "bezkick-kick --version"; exit 1; }
    rc=0; "$K" --timeout 1 >/dev/null 2>&1 || rc=$?
    [ "$rc" -eq 4 ] || { echo "bezkick-kick without bezkickd: exit $rc, expected 4"; exit 1; }
    rc=0; "$K" --foot middle >/dev/null 2>&1 || rc=$?
    [ "$rc" -eq 2 ] || { echo "bezkick-kick bad option: exit $rc, expected 2"; exit 1; }
    rc=0; "$D" --frames 0 2>/dev/null || rc=$?
    [ "$rc" -eq 2 ] || { echo "bezkickd --frames 0: exit $rc, expected 2"; exit 1; }
    # issue 22: transport errors and output files fail at start, not after a session
    rc=0; timeout 10 "$D" --lcm-url tcpq://127.0.0.1:7700 --max-seconds 30 2> "$work/tcpq.log" || rc=$?
    [ "$rc" -eq 1 ] && grep -q "no LCM tcpq server at 127.0.0.1:7700" "$work/tcpq.log" || { echo "bezkickd with no tcpq server: exit $rc, expected 1 at start"; cat "$work/tcpq.log" | head -5; exit 1; }
    [ "$(wc -l < "$work/tcpq.log")" -le 2 ] || { echo "bezkickd with no tcpq server printed $(wc -l < "$work/tcpq.log") lines"; exit 1; }
    rc=0; timeout 10 "$D" --stats-json /nonexistent/x.json --max-seconds 30 2> "$work/stats-bad.log" || rc=$?
    [ "$rc" -eq 4 ] && grep -q -- "--stats-json /nonexistent/x.json: cannot write" "$work/stats-bad.log" || { echo "bezkickd --stats-json /nonexistent/x.json: exit $rc, expected 4 at start"; cat "$work/stats-bad.log"; exit 1; }
    mkdir "$work/bad"; echo '{' > "$work/bad/x.json"
    rc=0; "$D" --motions "$work/bad" 2>/dev/null || rc=$?
    [ "$rc" -eq 3 ] || { echo "bezkickd with a broken motion dir: exit $rc, expected 3"; exit 1; }
    start_daemon "$D"
    "$ROBOT" --frames 800 --period-ms 2 --no-offline & rp=$!; pids+=("$rp")
    sleep 0.2
    rc=0; "$K" --motion nope --timeout 5 > "$work/refused.txt" || rc=$?
    [ "$rc" -eq 3 ] || { echo "unknown motion: exit $rc, expected 3"; cat "$work/refused.txt"; exit 1; }
    grep -q "unknown motion 'nope'" "$work/refused.txt" || { echo "no reason printed"; exit 1; }
    "$K" --ball 0.179,-0.025 --direction 10 --timeout 10 > "$work/kick.txt"
    grep -q 'kick done' "$work/kick.txt" || { echo "no 'kick done'"; exit 1; }
    cat "$work/kick.txt"
    # Issue 23: the lifecycle names phases and flags (read from motions/), not raw numbers.
    grep -q "motion kick_forward  phase strike_out" "$work/kick.txt" || { echo "bezkick-kick: no phase names"; exit 1; }
    if grep -qE "phase [0-9]|flags 0x" "$work/kick.txt"; then echo "bezkick-kick: a raw phase number or flag word"; exit 1; fi
    # --foot either at -60 deg, a direction only the left foot kicks: the left foot's kick_cross
    # (bk_rt_foot.h), over the real bus
    "$K" --motion kick --foot either --ball 0.1697,-0.0009 --direction -60 --timeout 10 > "$work/either.txt" ||
        { echo "bezkick-kick --foot either: exit $?"; cat "$work/either.txt"; exit 1; }
    grep -q "motion kick_cross, left foot" "$work/either.txt" && grep -q 'kick done' "$work/either.txt" ||
        { echo "bezkick-kick --foot either at -60 deg: not the left foot's kick_cross, done"; cat "$work/either.txt"; exit 1; }
    wait "$rp"
    stop_daemon
    ;;
*)
    echo "unknown scenario $scenario" >&2; exit 2 ;;
esac
rm -rf "$work"
echo "$scenario: ok"
