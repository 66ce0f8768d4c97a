#!/usr/bin/env python3
"""kick_client.py - a kick from Python over LCM: the smallest behaviour that talks to bezkickd.

It waits for bezkickd's status, sends one kick_request_t addressed to the firmware instance it
heard, and follows the request's lifecycle in engine_status_t (accepted, running, done,
aborted, refused) until it ends. Needs the `lcm` Python module (PyPI `lcm`, e.g. in a venv) and
the Python types lcm-gen makes of lcmtypes/ (`make lcm-python` writes them to
build/gen/lcm-py; --types points there).

  kick_client.py [--motion kick_forward] [--foot right|left|either] [--ball X,Y[,Z]] [--direction DEG]
                 [--lcm-url URL] [--timeout S] [--types DIR]
Exit: 0 done, 2 usage, 3 refused, 4 timeout, 5 aborted (as bezkick-kick).
"""
import argparse
import math
import os
import sys
import time

__version__ = "1.0"
HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           exit_codes='0 done, 2 usage, 3 refused, 4 timeout, 5 aborted (as bezkick-kick)')
    ap.add_argument("--motion", default="kick_forward", help="motion name (default %(default)s)")
    ap.add_argument("--foot", choices=["left", "right", "either"], default="right",
                    help="kicking foot (either: the firmware picks the foot whose region holds the ball)")
    ap.add_argument("--ball", help="X,Y ball centre in the robot frame, m (Z: -0.1925 m, the centre "
                    "of a 32.5 mm-radius ball on the ground); without it the motion runs as authored")
    ap.add_argument("--direction", type=float, default=0.0, help="target direction, degrees, 0 straight, +90 left")
    ap.add_argument("--lcm-url", default=None, help="LCM URL (default: LCM_DEFAULT_URL or LCM's own)")
    ap.add_argument("--timeout", type=float, default=15.0, help="give up after S seconds (default 15)")
    ap.add_argument("--types", default=os.path.join(HERE, "..", "build", "gen", "lcm-py"),
                    help="directory with lcm-gen's Python package 'bezkick' (default build/gen/lcm-py)")
    sys.path.insert(0, HERE)
    import bk_version
    a = ap.parse_args()
    if not -180.0 <= a.direction <= 180.0:
        ap.error("--direction: degrees, -180..180")
    ball = None
    if a.ball:
        try:
            ball = [float(v) for v in a.ball.split(",")]
        except ValueError:
            ball = []
        if len(ball) not in (2, 3) or not all(math.isfinite(v) for v in ball):
            ap.error("--ball X,Y[,Z] in metres")
        if len(ball) == 2:
            ball.append(-0.1925)
    sys.path.insert(0, a.types)
    import lcm
    from bezkick import engine_status_t, kick_request_t

    S = engine_status_t
    lc = lcm.LCM(a.lcm_url) if a.lcm_url else lcm.LCM()
    st = {"msg": None, "instance": 0}

    def on_status(channel, data):
        try:
            m = engine_status_t.decode(data)
        except ValueError:
            return  # not a status of this contract
        if m.state == S.STATE_PASSIVE:
            return
        if st["instance"] == 0:
            st["instance"] = m.instance_id
        if m.instance_id == st["instance"]:
            st["msg"] = m

    lc.subscribe("BEZKICK_STATUS", on_status)
    q = kick_request_t()
    q.request_id = int(time.time() * 1000) % 1000000000
    q.motion = list(a.motion.encode()[:31].ljust(32, b"\0"))
    q.kicking_foot = {"left": kick_request_t.FOOT_LEFT, "right": kick_request_t.FOOT_RIGHT,
                      "either": kick_request_t.FOOT_EITHER}[a.foot]
    q.use_ball = ball is not None
    q.ball_position = ball or [0.0, 0.0, 0.0]
    q.target_direction = math.radians(a.direction)
    q.com_balance = q.gyro_balance = True
    t_end = time.monotonic() + a.timeout
    sent = accepted = False
    last = None
    while time.monotonic() < t_end:
        lc.handle_timeout(20)
        m = st["msg"]
        if m is None:
            continue
        if not sent:
            q.firmware_instance = st["instance"]
            lc.publish("BEZKICK_KICK_REQUEST", q.encode())
            sent = True
            continue
        if not accepted:
            if m.last_request_id == q.request_id and m.last_request_result < 0:
                why = bytes(b & 0xff for b in m.last_error).split(b"\0")[0].decode(errors="replace")
                print(f"request {q.request_id}: refused ({m.last_request_result}): {why}")
                return 3
            if m.request_id != q.request_id:
                continue
            accepted = True
            picked = bytes(b & 0xff for b in m.motion).split(b"\0")[0].decode(errors="replace")
            print(f"request {q.request_id}: accepted by firmware instance {m.instance_id:016x}, "
                  f"motion {picked}, {'left' if m.kicking_foot == 0 else 'right'} foot")
        if m.request_id != q.request_id:
            continue
        if (m.request_state, m.phase) != last:
            print(f"frame {m.sequence}: request state {m.request_state} phase {m.phase} "
                  f"motion time {m.motion_time:.2f} s")
            last = (m.request_state, m.phase)
        if m.request_state == S.REQ_DONE:
            print("kick done")
            return 0
        if m.request_state == S.REQ_ABORTED:
            why = bytes(b & 0xff for b in m.last_error).split(b"\0")[0].decode(errors="replace")
            print(f"request {q.request_id}: aborted (reason {m.abort_reason}: {why})"
                  + (" - the robot fell" if m.fallen else ""))
            return 5
    print("kick_client: timed out", file=sys.stderr)
    return 4


if __name__ == "__main__":
    sys.exit(main())
