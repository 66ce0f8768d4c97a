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
grep -q 'module bezkick_msgs { module msg { module dds_ {' "$d/ok.idl" || { echo "modules (package bezkick_msgs)"; exit 1; }
grep -q 'float _point_target\[16\]\[3\];' "$d/ok.idl" || { echo "2-D array"; exit 1; }
# ROS 2 conventions (issue 23): a std_msgs Header first in every message, text as bounded
# strings, joint names beside the joint arrays, whole comments, the Kick action.
[ "$(grep -c 'std_msgs::msg::dds_::Header_ header;' "$d/ok.idl")" -eq "$(grep -c '@final struct [A-Z][A-Za-z]*_ {' "$d/ok.idl" | awk '{print $1 - 2}')" ] ||
    { echo "not every message starts with a Header"; exit 1; }
grep -q 'string<31> _motion;' "$d/ok.idl" || { echo "motion is not a bounded string"; exit 1; }
grep -q 'string<95> _last_error;' "$d/ok.idl" || { echo "last_error is not a bounded string"; exit 1; }
"$PY" tools/lcm2idl.py lcmtypes/*.lcm --ros2 "$d/ros2"
m=$d/ros2/msg
for t in SensorFrame JointCommand KickRequest EngineStatus LolaStatus; do
    grep -qx 'std_msgs/Header header' "$m/$t.msg" || { echo "$t.msg: no header"; exit 1; }
done
grep -q '^string<=31 motion' "$m/KickRequest.msg" || { echo "KickRequest.msg: motion not a string"; exit 1; }
grep -q '^string JOINT_NAMES="HeadYaw,.*,RHand"' "$m/SensorFrame.msg" || { echo "SensorFrame.msg: no joint names"; exit 1; }
grep -q 'no string type: LCM 1.3.1 decodes string lengths unchecked)' "$m/KickRequest.msg" ||
    { echo "KickRequest.msg: the motion comment stops at the .lcm line break"; exit 1; }
grep -q '<name>bezkick_msgs</name>' "$d/ros2/package.xml" || { echo "package.xml: not bezkick_msgs"; exit 1; }
[ "$(grep -c '^---$' "$d/ros2/action/Kick.action")" -eq 2 ] || { echo "Kick.action: not goal/result/feedback"; exit 1; }
grep -q '"action/Kick.action"' "$d/ros2/CMakeLists.txt" || { echo "CMakeLists.txt: no action"; exit 1; }
echo "test_lcm2idl: ok (5 bad contracts refused, ROS 2 names, fixed arrays, Header, strings, joint names, whole comments, Kick.action)"
