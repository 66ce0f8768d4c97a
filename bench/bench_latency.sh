#!/usr/bin/env bash
# bench_latency.sh - bezkickd's receive-to-publish latency against the scripted robot
# (tests/runtime/rt_robot.c), 10,000 frames in lock step (as fast as bezkickd answers, one
# kick at frame 20) on each transport. Run inside tools/netns-run.sh (make bench-latency).
# Prints one row per transport: median, p99, max (us) measured by bezkickd with
# CLOCK_MONOTONIC from the sensor frame's dispatch to the command's publish (internal), and the
# same seen by the robot side (rt_robot: from the sensor frame's publish to the command's
# arrival; the transport both ways and both processes' dispatch included), and the load.
set -euo pipefail
B=${BUILD:-build}
N=${FRAMES:-10000}
work=$(mktemp -d "$B/bench-latency.XXXXXX")
printf '%-10s %8s %10s %8s %8s %8s %13s %10s %10s %6s\n' transport frames seconds median_us p99_us max_us \
    robot_med_us robot_p99 robot_max load
for t in lcm dds; do
    "$B/host/bin/bezkickd" --transport "$t" --log-level warn --stats-json "$work/$t.json" \
        2>"$work/$t.log" & pid=$!
    "$B/rt/rt_robot" --transport "$t" --frames "$N" --kick-at 20 --ball 0.15,-0.05,-0.1925 \
        --no-offline --rtt "$work/$t.rtt" > "$work/$t.robot" || { cat "$work/$t.robot" "$work/$t.log"; kill $pid; exit 1; }
    kill -TERM $pid; wait $pid
    /usr/bin/python3 - "$t" "$work/$t.json" "$work/$t.rtt" <<'PY'
import json, os, sys
t, path, rtt = sys.argv[1], sys.argv[2], sys.argv[3]
s = json.load(open(path))
l = s["latency_us"]
n, rmed, rp99, rmax = open(rtt).read().split()
load = os.getloadavg()[0]
print(f"{t:<10} {s['frames']:>8} {s['seconds']:>10.2f} {l['median']:>8} {l['p99']:>8} {l['max']:>8} "
      f"{rmed:>13} {rp99:>10} {rmax:>10} {load:>6.1f}")
PY
done
rm -rf "$work"
