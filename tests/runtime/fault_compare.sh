#!/usr/bin/env bash
# fault_compare.sh MODE - one fault injected two ways, compared (issue 22): through nao_sim's
# --fault (sim_host/sim_fault.cpp) and through the LCM proxy on the wire
# (tests/runtime/lcm_fault_proxy.c), each with its own fresh bezkickd, nao_sim standing in real
# time. Run inside tools/netns-run.sh (loopback only; the make target does).
#   loss     sensors:loss@1.5-1.7: a 200 ms blackout. Both paths: the watchdog trips once,
#            nao_sim counts >= 9 missed deadlines, no fall. (Before: nao_sim's injection took
#            no time, 0 trips and 0 missed deadlines, where the proxy tripped it once.)
#   reorder  sensors:reorder@1.5-2.5: frames swapped in pairs for 1 s. Both: 20..30 frames
#            dropped as out of order by bezkickd (25 pairs), no watchdog trip, no fall.
#   accel    accel:zero@1.5-2.5: the accelerometer reads zeros for 1 s. Both paths give the
#            firmware the same frames: the same IMU_FAULT verdict (whatever the detection of
#            the day says, docs/balance.md), no fall.
#   delay    sensors:delay_ms:30@1.5-3 through the proxy only (nao_sim's delay modes replay old
#            values under a new timestamp, which no firmware can tell from fresh data): the
#            firmware flags FLAG_SENSOR_DELAYED on most of the 75 delayed frames; the same run
#            without the delay flags almost none.
#   loss20   not a comparison: 10 lockstep kicks (seeds 1..10) with 20 % of the sensor frames
#            lost (sensors:loss:p=0.2@0) against one bezkickd: every kick done, no fall, and no
#            FLAG_JOINT_FAULT (no encoder is faulty; before issue 22: 2 of 10 here, 5 of 10 in
#            the issue's runs through a proxy).
#   loss20wire  the same through the LCM proxy in real time (sensors:loss:p=0.2, proxy seed =
#            nao_sim seed 1..10), one bezkickd; about 70 s, so not in make check
#            (make fault-loss20-wire).
# Environment: BUILD (default build).
set -euo pipefail
mode=${1:?mode}
B=${BUILD:-build}
SIM=$B/bin/nao_sim
D=$B/host/bin/bezkickd
P=$B/rt/lcm_fault_proxy
work=$(mktemp -d "$B/fault-$mode.XXXXXX")
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
ROBOT_URL='udpm://239.255.76.68:7668?ttl=0'
FW_URL='udpm://239.255.76.67:7667?ttl=0'
SIM_ARGS=(--scenario stand --realtime --duration 4 --no-noise)

# run NAME PATH SPEC: PATH sim (nao_sim --fault) | proxy | none
run() {
    local name=$1 path=$2 spec=$3
    "$D" --log-level warn --lcm-url "$FW_URL" --stats-json "$work/$name.fw.json" 2> "$work/$name.fw.log" & local d=$!
    pids+=("$d")
    local url=$FW_URL extra=()
    if [ "$path" = proxy ]; then
        "$P" --robot-url "$ROBOT_URL" --fw-url "$FW_URL" --fault "$spec" --seconds 8 \
            --stats "$work/$name.proxy.json" & local p=$!
        pids+=("$p")
        url=$ROBOT_URL
    elif [ "$path" = sim ]; then
        extra=(--fault "$spec")
    fi
    sleep 0.3
    local rc=0
    "$SIM" "${SIM_ARGS[@]}" --lcm-url "$url" "${extra[@]}" --json "$work/$name.json" > "$work/$name.log" 2>&1 || rc=$?
    [ "$rc" -eq 0 ] || { echo "$name: nao_sim exited $rc"; cat "$work/$name.log"; exit 1; }
    kill -TERM "$d"; wait "$d" || true
    if [ "$path" = proxy ]; then kill "$p" 2>/dev/null || true; wait "$p" || true; fi
}

if [ "$mode" = loss20 ] || [ "$mode" = loss20wire ]; then
    "$D" --log-level warn --lcm-url "$FW_URL" 2> "$work/fw.log" & d=$!; pids+=("$d")
    sleep 0.3
    for seed in 1 2 3 4 5 6 7 8 9 10; do
        rc=0
        if [ "$mode" = loss20 ]; then
            "$SIM" --scenario kick --seed "$seed" --fault sensors:loss:p=0.2@0 --lcm-url "$FW_URL" \
                --json "$work/k$seed.json" > "$work/k$seed.log" 2>&1 || rc=$?
        else
            "$P" --robot-url "$ROBOT_URL" --fw-url "$FW_URL" --fault sensors:loss:p=0.2@0-1000 \
                --seed "$seed" --seconds 60 & px=$!; pids+=("$px")
            sleep 0.3
            "$SIM" --scenario kick --realtime --duration 6 --seed "$seed" --lcm-url "$ROBOT_URL" \
                --json "$work/k$seed.json" > "$work/k$seed.log" 2>&1 || rc=$?
            kill "$px" 2>/dev/null || true; wait "$px" || true
        fi
        [ "$rc" -eq 0 ] || { echo "$mode seed $seed: nao_sim exited $rc"; cat "$work/k$seed.log"; exit 1; }
    done
    kill -TERM "$d"; wait "$d" || true
    /usr/bin/python3 - "$work" "$mode" <<'PY'
import json, os, sys
JOINT_FAULT = 4194304
rows = [json.load(open(os.path.join(sys.argv[1], "k%d.json" % s))) for s in range(1, 11)]
jf = sum(1 for o in rows if o["status_flags_seen"] & JOINT_FAULT)
done = sum(1 for o in rows if o["request_state"] == "done")
fell = sum(1 for o in rows if o["fell"])
print("%s: 10 kicks with 20 %% sensor loss (%s): %d done, %d fell, JOINT_FAULT in %d; ball %s m"
      % (sys.argv[2], "nao_sim --fault, lockstep" if sys.argv[2] == "loss20" else "LCM proxy, real time",
         done, fell, jf, " ".join("%.2f" % o["ball_distance_m"] for o in rows)))
sys.exit(0 if jf == 0 and done == 10 and fell == 0 else 1)
PY
    rm -rf "$work"
    exit 0
fi
case "$mode" in
loss) SPEC=sensors:loss@1.5-1.7 ;;
reorder) SPEC=sensors:reorder@1.5-2.5 ;;
accel) SPEC=accel:zero@1.5-2.5 ;;
delay) SPEC=sensors:delay_ms:30@1.5-3 ;;
*) echo "unknown mode $mode" >&2; exit 2 ;;
esac
if [ "$mode" = delay ]; then
    run plain none ""
    run proxy proxy "$SPEC"
else
    run sim sim "$SPEC"
    run proxy proxy "$SPEC"
fi
/usr/bin/python3 - "$mode" "$work" "$SPEC" <<'PY'
import json, os, sys
mode, work, spec = sys.argv[1], sys.argv[2], sys.argv[3]
def load(name):
    o = json.load(open(os.path.join(work, name + ".json")))
    fw = json.load(open(os.path.join(work, name + ".fw.json")))
    return o, fw
IMU_FAULT, DELAYED = 16777216, 512
fails = []
names = ("plain", "proxy") if mode == "delay" else ("sim", "proxy")
res = {n: load(n) for n in names}
for n in names:
    o, fw = res[n]
    print("%s %-5s: fell %s missed_deadlines %s | bezkickd frames %s watchdog_trips %s out_of_order %s "
          "gaps %s delayed_frames %s | flags seen IMU_FAULT %s SENSOR_DELAYED %s"
          % (spec, n, o["fell"], o["missed_deadlines"], fw["frames"], fw["watchdog_trips"],
             fw["out_of_order"], fw["sequence_gaps"], fw.get("delayed_frames"),
             bool(o["status_flags_seen"] & IMU_FAULT), bool(o["status_flags_seen"] & DELAYED)))
    if o["fell"]:
        fails.append("%s: fell" % n)
if mode == "loss":
    for n in names:
        o, fw = res[n]
        if fw["watchdog_trips"] != 1:
            fails.append("%s: watchdog_trips %s, expected 1" % (n, fw["watchdog_trips"]))
        if o["missed_deadlines"] < 9:
            fails.append("%s: missed_deadlines %s, expected >= 9" % (n, o["missed_deadlines"]))
    if abs(res["sim"][0]["missed_deadlines"] - res["proxy"][0]["missed_deadlines"]) > 3:
        fails.append("missed deadlines differ by more than 3 between the paths")
elif mode == "reorder":
    for n in names:
        o, fw = res[n]
        if not 20 <= fw["out_of_order"] <= 30:
            fails.append("%s: out_of_order %s, expected 20..30" % (n, fw["out_of_order"]))
        if fw["watchdog_trips"] != 0:
            fails.append("%s: watchdog_trips %s, expected 0" % (n, fw["watchdog_trips"]))
    if abs(res["sim"][1]["out_of_order"] - res["proxy"][1]["out_of_order"]) > 2:
        fails.append("out_of_order differs by more than 2 between the paths")
elif mode == "accel":
    a = bool(res["sim"][0]["status_flags_seen"] & IMU_FAULT)
    b = bool(res["proxy"][0]["status_flags_seen"] & IMU_FAULT)
    if a != b:
        fails.append("IMU_FAULT seen %s through nao_sim, %s through the proxy" % (a, b))
    pz = json.load(open(os.path.join(work, "proxy.proxy.json")))
    if not 45 <= pz["zeroed"] <= 55:
        fails.append("the proxy zeroed %s frames, expected 50" % pz["zeroed"])
elif mode == "delay":
    plain, proxy = res["plain"][1], res["proxy"][1]
    if proxy["delayed_frames"] < 60:
        fails.append("proxy: %s of 75 delayed frames flagged, expected >= 60" % proxy["delayed_frames"])
    if not res["proxy"][0]["status_flags_seen"] & DELAYED:
        fails.append("proxy: nao_sim never saw FLAG_SENSOR_DELAYED")
    if plain["delayed_frames"] > plain["frames"] // 20:
        fails.append("plain: %s of %s frames flagged delayed with no delay" % (plain["delayed_frames"], plain["frames"]))
if fails:
    print("fault_compare %s: FAIL: %s" % (mode, "; ".join(fails)))
    sys.exit(1)
print("fault_compare %s: ok" % mode)
PY
rm -rf "$work"
