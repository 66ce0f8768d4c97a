#!/usr/bin/env bash
# test_lcm2idl.sh - tools/lcm2idl.py refuses what the contract must not contain (strings,
# variable-length arrays, nested types) and names the DDS types the ROS 2 way.
set -euo pipefail
B=${BUILD:-build}
PY=${PYTHON:-/usr/bin/python3}
d=$(mktemp -d "$B/lcm2idl-test.XXXXXX")
trap 'rm -rf "$d"' EXIT
bad() { # name body: the tool must fail with a message naming the file
    printf 'package bezkick;\nstruct %s\n{\n%s\n}\n' "$1" "$2" > "$d/$1.lcm"
    if "$PY" tools/lcm2idl.py "$d/$1.lcm" --idl "$d/out.idl" 2> "$d/err"; then
        echo "lcm2idl accepted $1: $2"; exit 1
    fi
    grep -q "$1.lcm" "$d/err" || { echo "no file name in: $(cat "$d/err")"; exit 1; }
}
bad str_t 'string name;'
bad var_t 'int32_t n; float v[n];'
bad nested_t 'bezkick.sensor_frame_t f;'
bad zero_t 'float v[0];'
bad empty_t ''
"$PY" tools/lcm2idl.py lcmtypes/*.lcm --idl "$d/ok.idl"
for t in SensorFrame_ JointCommand_ KickRequest_ EngineStatus_; do
    grep -q "struct $t {" "$d/ok.idl" || { echo "no struct $t"; exit 1; }
done
grep -q 'module bezkick { module msg { module dds_ {' "$d/ok.idl" || { echo "modules"; exit 1; }
grep -q 'float _point_target\[16\]\[3\];' "$d/ok.idl" || { echo "2-D array"; exit 1; }
echo "test_lcm2idl: ok (5 bad contracts refused, ROS 2 names, fixed arrays)"
