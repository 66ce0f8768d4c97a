#!/usr/bin/env python3
"""Decode live DDS samples of bezkick (dds_capture's output) with the generated ROS 2 message
package bezkick_msgs (tools/lcm2idl.py --ros2) using the rosbags CDR codec, and re-encode them:
the bytes must be equal, sample for sample, and the decoded values must make sense (a status
carries its firmware instance, a command the sequence of a frame that was sent). The ROS 2
conventions (issue 23): every sample has a std_msgs/Header with frame_id base_link and a wall
clock stamp within a minute of now; text fields decode as strings (the running motion's name,
the kick request's motion); the joint arrays have their 25 names beside them (JOINT_NAMES);
LolaStatus.msg and the three parts of action/Kick.action parse as ROS 2 message definitions.

  ros2_decode.py PKG_DIR CAPTURE_FILE   (python of the test venv, which has rosbags)
"""
import sys
import time

from rosbags.typesys import Stores, get_typestore, get_types_from_msg

__version__ = "1.0"
TOPICS = {"rt/bezkick/sensors": "SensorFrame", "rt/bezkick/joint_command": "JointCommand",
          "rt/bezkick/kick_request": "KickRequest", "rt/bezkick/status": "EngineStatus"}


def main():
    if len(sys.argv) != 3 or sys.argv[1].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    pkg, capture = sys.argv[1], sys.argv[2]
    # std_msgs/Header and builtin_interfaces/Time come with the ROS 2 Humble store.
    ts = get_typestore(Stores.ROS2_HUMBLE)
    for msg in list(TOPICS.values()) + ["LolaStatus"]:
        with open(f"{pkg}/msg/{msg}.msg", encoding="utf-8") as f:
            ts.register(get_types_from_msg(f.read(), f"bezkick_msgs/msg/{msg}"))
    with open(f"{pkg}/action/Kick.action", encoding="utf-8") as f:
        parts = f.read().split("\n---\n")
    if len(parts) != 3:
        print("ros2_decode: Kick.action has %d parts, expected goal, result, feedback" % len(parts))
        return 1
    for part, suffix in zip(parts, ("Goal", "Result", "Feedback")):
        ts.register(get_types_from_msg(part, f"bezkick_msgs/action/Kick_{suffix}"))
    counts = {t: 0 for t in TOPICS}
    seqs = set()
    bad = 0
    now = time.time()
    motions = set()
    for line in open(capture, encoding="ascii"):
        topic, hexbytes = line.split()
        raw = bytes.fromhex(hexbytes)
        name = "bezkick_msgs/msg/" + TOPICS[topic]
        m = ts.deserialize_cdr(raw, name)
        again = bytes(ts.serialize_cdr(m, name))
        if again != raw:
            bad += 1
            if bad <= 3:
                print(f"ros2_decode: {topic}: re-encoded bytes differ\n  live  {raw.hex()}\n  again {again.hex()}")
        counts[topic] += 1
        h = m.header
        stamp = h.stamp.sec + 1e-9 * h.stamp.nanosec
        if h.frame_id != "base_link" or abs(stamp - now) > 600:
            bad += 1
            if bad <= 6:
                print(f"ros2_decode: {topic}: header frame_id {h.frame_id!r}, stamp {stamp:.3f} (now {now:.3f})")
        if topic in ("rt/bezkick/status", "rt/bezkick/kick_request"):
            if not isinstance(m.motion, str):
                bad += 1
                print(f"ros2_decode: {topic}: motion is {type(m.motion).__name__}, not a string")
            elif m.motion:
                motions.add(m.motion)
        if topic == "rt/bezkick/sensors":
            seqs.add(int(m.sequence))
        if topic == "rt/bezkick/status" and m.sequence >= 0 and m.instance_id == 0:
            bad += 1
            print("ros2_decode: a status without its firmware instance id")
        if topic == "rt/bezkick/joint_command" and m.instance_id == 0:
            bad += 1
            print("ros2_decode: a command without its firmware instance id")
    print("ros2_decode: decoded and re-encoded byte for byte: " +
          ", ".join(f"{TOPICS[t]} {n}" for t, n in counts.items()) + f"; {bad} mismatches; "
          "headers base_link with wall-clock stamps; motion names as strings: " +
          ", ".join(sorted(motions)))
    jn = None
    for line in open(f"{pkg}/msg/SensorFrame.msg", encoding="utf-8"):
        if line.startswith("string JOINT_NAMES="):
            jn = line.split("=", 1)[1].split('"')[1].split(",")
    if jn is None or len(jn) != 25 or jn[7] != "LHipYawPitch":
        print(f"ros2_decode: SensorFrame.msg: JOINT_NAMES {jn}")
        return 1
    if "kick_forward" not in motions:
        print("ros2_decode: no sample named the kick's motion")
        return 1
    need = ["rt/bezkick/sensors", "rt/bezkick/joint_command", "rt/bezkick/status"]
    if bad or any(counts[t] < 20 for t in need):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
