#!/usr/bin/env python3
"""bk_logs.py - bezkick's LCM traffic in the tools people use: MCAP files, Foxglove, trace CSV.

  bk_logs.py record --out FILE.mcap [--seconds S] [--lcm-url URL]
        record the live LCM session (every BEZKICK_* channel) into an MCAP file
  bk_logs.py from-lcmlog LOG --out FILE.mcap
        convert an lcm-logger log into the same MCAP
  bk_logs.py serve [--host 127.0.0.1] [--port 8765] [--seconds S] [--lcm-url URL]
        serve the live channels to Foxglove (foxglove-sdk's WebSocket server; in Foxglove:
        Open connection -> Foxglove WebSocket -> ws://HOST:PORT)
  bk_logs.py to-csv LOG --out FILE.csv
        convert an lcm-logger log into nao_sim's --trace CSV (one row per sensor frame), so
        nao_replay and the plots work on robot data (docs/logs.md says which columns are
        measured and which are filled in)

Topics: /bezkick/sensors, /bezkick/joint_command, /bezkick/kick_request, /bezkick/status,
/bezkick/lola_status (the ROS 2 names of the LCM channels BEZKICK_SENSORS, ...). Every message is
JSON with a JSON Schema made from lcmtypes/*.lcm (the one source of the wire contract): NUL-padded
text fields become strings, arrays of rank 2 nested lists, and every message gets
"timestamp": {"sec", "nsec"} (the log time: when it was received, wall clock) so Foxglove lines
the topics up; log_time in the MCAP is the same instant. The LCM types come from lcm-gen
(`make lcm-python`, build/gen/lcm-py; --types DIR); the lcm, mcap and foxglove-sdk modules
from the venv `make logs-venv` makes (build/venv/logs; PyPI, pinned in mk/logs.mk).
"""
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

import bk_version  # noqa: E402
import lcm2idl  # noqa: E402

CHANNELS = {"BEZKICK_SENSORS": ("sensor_frame_t", "/bezkick/sensors"),
            "BEZKICK_COMMAND": ("joint_command_t", "/bezkick/joint_command"),
            "BEZKICK_KICK_REQUEST": ("kick_request_t", "/bezkick/kick_request"),
            "BEZKICK_STATUS": ("engine_status_t", "/bezkick/status"),
            "BEZKICK_LOLA_STATUS": ("lola_status_t", "/bezkick/lola_status")}
JSON_TYPES = {"int8_t": "integer", "int16_t": "integer", "int32_t": "integer", "int64_t": "integer",
              "byte": "integer", "float": "number", "double": "number", "boolean": "boolean"}
JOINTS = lcm2idl.JOINT_NAMES.split(",")


class Types:
    """The LCM types: their JSON schemas (from lcmtypes/*.lcm) and decoders (lcm-gen Python)."""

    def __init__(self, types_dir, lcm_dir=os.path.join(ROOT, "lcmtypes")):
        self.defs, self.text = {}, {}
        for name, _topic in CHANNELS.values():
            path = os.path.join(lcm_dir, name + ".lcm")
            _pkg, n, fields, consts = lcm2idl.parse_lcm(path)
            comments = lcm2idl.field_comments(path)
            self.defs[n] = (fields, consts, comments)
            self.text[n] = {f for t, f, d in fields if lcm2idl.is_text(t, d, comments.get(f))}
        sys.path.insert(0, types_dir)
        try:
            import bezkick  # noqa: F401  (lcm-gen's package)
        except ImportError as e:
            raise SystemExit("bk_logs: no lcm-gen Python types in %s (make lcm-python): %s" % (types_dir, e))
        import importlib
        self.cls = {n: getattr(importlib.import_module("bezkick." + n), n) for n in self.defs}

    def schema(self, name):
        fields, consts, comments = self.defs[name]
        props = {"timestamp": {"type": "object", "title": "time:receive",
                               "description": "when the message was received (wall clock)",
                               "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}}}
        for ftype, fname, dims in fields:
            if fname in self.text[name]:
                p = {"type": "string", "maxLength": dims[0] - 1}
            else:
                p = {"type": JSON_TYPES[ftype]}
                for d in reversed(dims):
                    p = {"type": "array", "items": p, "minItems": d, "maxItems": d}
            c = comments.get(fname)
            if c:
                p["description"] = c
            if len(dims) == 1 and dims[0] == 25:
                p["description"] = (p.get("description", "") + "; joints in LoLA order: " + ", ".join(JOINTS)).lstrip("; ")
            props[fname] = p
        return {"title": "bezkick." + name, "type": "object", "properties": props,
                "description": "bezkick %s (lcmtypes/%s.lcm); constants: %s" %
                (name, name, ", ".join("%s=%s" % (c[1], c[2]) for c in consts) or "none")}

    def to_dict(self, name, data, t_ns):
        m = self.cls[name].decode(data)
        out = {"timestamp": {"sec": t_ns // 1_000_000_000, "nsec": t_ns % 1_000_000_000}}
        for _ftype, fname, _dims in self.defs[name][0]:
            v = getattr(m, fname)
            if fname in self.text[name]:
                b = bytes((x & 0xFF) for x in v)
                v = b.split(b"\0", 1)[0].decode("utf-8", "replace")
            elif isinstance(v, (list, tuple)):
                v = _plain(v)
            elif isinstance(v, float) and not math.isfinite(v):
                v = None  # JSON has no NaN; a bad float the bus would have dropped anyway
            out[fname] = v
        return out


def _plain(v):
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


class McapOut:
    """An MCAP file with one JSON channel (jsonschema) per LCM channel that appears."""

    def __init__(self, path, types):
        from mcap.writer import Writer
        self.f = open(path, "wb")
        self.w = Writer(self.f)
        self.w.start(profile="", library="bezkick bk_logs.py " + bk_version.version())
        self.types, self.chan, self.seq = types, {}, {}

    def write(self, channel, data, t_ns):
        if channel not in CHANNELS:
            return False
        name, topic = CHANNELS[channel]
        if channel not in self.chan:
            sid = self.w.register_schema(name="bezkick." + name, encoding="jsonschema",
                                         data=json.dumps(self.types.schema(name)).encode())
            self.chan[channel] = self.w.register_channel(topic=topic, message_encoding="json", schema_id=sid,
                                                         metadata={"lcm_channel": channel})
            self.seq[channel] = 0
        msg = self.types.to_dict(name, data, t_ns)
        self.w.add_message(channel_id=self.chan[channel], log_time=t_ns, publish_time=t_ns,
                           sequence=self.seq[channel], data=json.dumps(msg, separators=(",", ":")).encode())
        self.seq[channel] += 1
        return True

    def close(self):
        self.w.finish()
        self.f.close()


def _stop_on_term():
    """A flag that SIGTERM and SIGINT set: record/serve then finish cleanly (the MCAP gets its
    summary and index either way)."""
    import signal
    stop = [False]

    def on(_sig, _frm):
        stop[0] = True
    signal.signal(signal.SIGTERM, on)
    signal.signal(signal.SIGINT, on)
    return stop


def _pump(lc, stop, seconds, idle=None):
    """Handle LCM messages until the flag is set or the time is up. Every packet waiting on
    the socket is taken before idle() runs (the slow part: JSON, writing), so a burst (a
    lockstep SIL run sends thousands per second) is not lost in the kernel's buffer."""
    import select
    t_end = time.monotonic() + seconds if seconds else None
    while not stop[0] and (t_end is None or time.monotonic() < t_end):
        try:
            ready = select.select([lc.fileno()], [], [], 0.05)[0]
            if ready:
                lc.handle()
                continue
        except OSError:
            # a signal interrupts LCM's read before Python runs its handler: let it run
            time.sleep(0.01)
            if stop[0]:
                break
            raise
        if idle:
            idle()
    if idle:
        idle()


QUEUE_MESSAGES = 100000


def _subscribe_all(lc, handler):
    """Every BEZKICK_ channel. LCM keeps at most 30 undelivered messages per subscription and
    drops the rest (its default queue capacity): a recorder busy writing for 0.1 s while a
    5-channel burst arrives lost 5 consecutive sensor frames with it. A recorder queues all."""
    lc.subscribe("BEZKICK_.*", handler).set_queue_capacity(QUEUE_MESSAGES)


def _lcm(url):
    try:
        import lcm
    except ImportError:
        raise SystemExit("bk_logs: needs the lcm module (make logs-venv; run with build/venv/logs/bin/python)")
    return lcm.LCM(_with_recv_buffer(url or os.environ.get("LCM_DEFAULT_URL") or LCM_URL))


LCM_URL = "udpm://239.255.76.67:7667?ttl=0"  # LCM's own default
RECV_BUF_BYTES = 4 << 20


def _with_recv_buffer(url):
    """A recorder must not lose a frame when the machine is busy for a moment: ask the kernel
    for a 4 MiB socket buffer (~2000 of bezkick's packets, seconds of traffic; Linux caps it at
    net.core.rmem_max) unless the URL names its own. LCM's default is the system's 208 KiB,
    about 100 packets: a Python recorder starved of the CPU for 0.6 s on a loaded 2-core
    machine lost 3 of 250 sensor frames with it."""
    if not url.startswith("udpm://") or "recv_buf_size=" in url:
        return url
    return url + ("&" if "?" in url else "?") + "recv_buf_size=%d" % RECV_BUF_BYTES


def cmd_record(a, types):
    lc = _lcm(a.lcm_url)
    stop = _stop_on_term()
    out = McapOut(a.out, types)
    n, pending = [0], []

    def on(ch, data):
        pending.append((ch, bytes(data), time.time_ns()))  # stamped on arrival, written when idle

    def drain():
        while pending:
            ch, data, t = pending.pop(0)
            if out.write(ch, data, t):
                n[0] += 1
    _subscribe_all(lc, on)
    _pump(lc, stop, a.seconds, drain)
    out.close()
    print("bk_logs: %d messages on %d topics -> %s" % (n[0], len(out.chan), a.out))
    return 0


def _read_lcmlog(path):
    try:
        import lcm
    except ImportError:
        raise SystemExit("bk_logs: needs the lcm module (make logs-venv; run with build/venv/logs/bin/python)")
    try:
        log = lcm.EventLog(path, "r")
    except (IOError, OSError, ValueError) as e:
        raise SystemExit("bk_logs: cannot read %s: %s" % (path, e))
    for ev in log:
        # lcm-logger's timestamp: receive time, microseconds since the epoch
        yield ev.channel, ev.data, int(ev.timestamp) * 1000


def cmd_from_lcmlog(a, types):
    out = McapOut(a.out, types)
    n = sum(1 for ch, data, t in _read_lcmlog(a.log) if out.write(ch, data, t))
    out.close()
    print("bk_logs: %d messages on %d topics from %s -> %s" % (n, len(out.chan), a.log, a.out))
    return 0 if n else 1


def cmd_serve(a, types):
    try:
        import foxglove
        from foxglove import Channel, Schema
    except ImportError:
        raise SystemExit("bk_logs: needs foxglove-sdk (make logs-venv; run with build/venv/logs/bin/python)")
    lc = _lcm(a.lcm_url)
    stop = _stop_on_term()
    server = foxglove.start_server(host=a.host, port=a.port, name="bezkick")
    # Every topic advertised from the start: a client sees (and subscribes to) them before
    # the first message, and none of a short burst is lost.
    chans = {ch: Channel(topic, message_encoding="json",
                         schema=Schema(name="bezkick." + name, encoding="jsonschema",
                                       data=json.dumps(types.schema(name)).encode()))
             for ch, (name, topic) in CHANNELS.items()}
    n = [0]

    def on(ch, data):
        if ch not in CHANNELS:
            return
        name, _topic = CHANNELS[ch]
        t = time.time_ns()
        chans[ch].log(json.dumps(types.to_dict(name, data, t), separators=(",", ":")).encode(), log_time=t)
        n[0] += 1
    _subscribe_all(lc, on)
    print("bk_logs: serving the LCM channels to Foxglove at ws://%s:%d" % (a.host, server.port), flush=True)
    _pump(lc, stop, a.seconds)
    server.stop()
    print("bk_logs: served %d messages" % n[0])
    return 0


# nao_sim --trace columns that robot data can fill (the rest of nao_sim's are the simulator's
# ground truth: true gyro, the world poses). docs/logs.md lists them.
STAND_TORSO_Z = 0.31  # m above the floor: the stand pose's torso origin in nao_sim's traces (an estimate)


def cmd_to_csv(a, types):
    sensors, commands, status, request = [], {}, [], None
    for ch, data, t in _read_lcmlog(a.log):
        if ch == "BEZKICK_SENSORS":
            sensors.append((t, types.cls["sensor_frame_t"].decode(data)))
        elif ch == "BEZKICK_COMMAND":
            c = types.cls["joint_command_t"].decode(data)
            commands[c.sequence] = c
        elif ch == "BEZKICK_STATUS":
            s = types.cls["engine_status_t"].decode(data)
            if s.state != 4:  # STATE_PASSIVE: a second instance, not the robot's firmware
                status.append(s)
        elif ch == "BEZKICK_KICK_REQUEST" and request is None:
            request = types.cls["kick_request_t"].decode(data)
    if not sensors:
        print("bk_logs: %s has no BEZKICK_SENSORS message" % a.log, file=sys.stderr)
        return 1
    by_seq = {}
    for s in status:
        by_seq[s.sequence] = s
    if request is not None and request.use_ball:
        bx, by = request.ball_position[0], request.ball_position[1]
    else:
        bx, by = 20.0, 20.0  # no ball in the log: out of the picture
    cols = ["frame", "time_s", "gyro_meas_x", "gyro_meas_y", "gyro_meas_z", "torso_roll", "torso_pitch",
            "torso_tilt_deg", "com_tilt_x", "com_tilt_y", "gyro_offset_roll", "gyro_offset_pitch", "state",
            "phase", "ball_x", "ball_y", "pendulum_contact"]
    cols += ["cmd_" + j for j in JOINTS] + ["meas_" + j for j in JOINTS]
    cols += ["torso_x", "torso_y", "torso_z", "torso_qw", "torso_qx", "torso_qy", "torso_qz", "ball_z", "ball_qw",
             "ball_qx", "ball_qy", "ball_qz", "rig_x", "rig_y", "rig_yaw", "pendulum_angle"]
    t0 = sensors[0][1].timestamp_us
    last_st, last_cmd = None, None
    rows = 0
    with open(a.out, "w", encoding="utf-8") as f:
        f.write(",".join(cols) + "\n")
        for k, (_t, m) in enumerate(sensors):
            st = by_seq.get(m.sequence, last_st)
            last_st = st
            cmd = commands.get(m.sequence, last_cmd)
            last_cmd = cmd
            roll, pitch = m.torso_angle[0], m.torso_angle[1]
            tilt = math.degrees(math.acos(max(-1.0, min(1.0, math.cos(roll) * math.cos(pitch)))))
            # torso orientation from the IMU's roll and pitch (yaw unknown: 0)
            cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2)
            q = (cr * cp, sr * cp, cr * sp, -sr * sp)
            nan = float("nan")
            row = [k, (m.timestamp_us - t0) * 1e-6, m.gyro[0], m.gyro[1], m.gyro[2], roll, pitch, tilt,
                   st.com_tilt[0] if st else nan, st.com_tilt[1] if st else nan,
                   st.gyro_offset[0] if st else nan, st.gyro_offset[1] if st else nan,
                   st.state if st else -1, st.phase if st else -1, bx, by, 0]
            row += [cmd.joint_position[j] if cmd else nan for j in range(25)]
            row += [m.joint_position[j] for j in range(25)]
            row += [0.0, 0.0, STAND_TORSO_Z, q[0], q[1], q[2], q[3], 0.0335, 1, 0, 0, 0, 20, 20, 0, 0]
            f.write(",".join("%.9g" % v if isinstance(v, float) else str(v) for v in row) + "\n")
            rows += 1
    print("bk_logs: %d frames (%d commands, %d statuses) from %s -> %s" % (rows, len(commands), len(status), a.log, a.out))
    return 0


def main(argv=None):
    ap = bk_version.parser(prog="bk_logs.py", description=__doc__.split("\n\n")[0],
                           epilog="\n".join(__doc__.split("\n")[2:]),
                           exit_codes="0 done, 1 nothing to convert or a missing module/input, 2 usage")
    ap.add_argument("--types", default=os.path.join(ROOT, "build", "gen", "lcm-py"),
                    help="lcm-gen's Python types (make lcm-python; default %(default)s)")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record", help="live LCM -> MCAP")
    r.add_argument("--out", required=True)
    r.add_argument("--seconds", type=float, help="stop after S s (default: until Ctrl-C or SIGTERM)")
    r.add_argument("--lcm-url")
    c = sub.add_parser("from-lcmlog", help="lcm-logger log -> MCAP")
    c.add_argument("log")
    c.add_argument("--out", required=True)
    s = sub.add_parser("serve", help="live LCM -> Foxglove WebSocket")
    s.add_argument("--host", default="127.0.0.1", help="listen address (default 127.0.0.1: this machine only)")
    s.add_argument("--port", type=int, default=8765)
    s.add_argument("--seconds", type=float)
    s.add_argument("--lcm-url")
    t = sub.add_parser("to-csv", help="lcm-logger log -> nao_sim trace CSV")
    t.add_argument("log")
    t.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    try:
        types = Types(a.types)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 1
    fn = {"record": cmd_record, "from-lcmlog": cmd_from_lcmlog, "serve": cmd_serve, "to-csv": cmd_to_csv}[a.cmd]
    try:
        return fn(a, types)
    except SystemExit as e:
        if isinstance(e.code, str):
            print(e.code, file=sys.stderr)
            return 1
        raise


if __name__ == "__main__":
    sys.exit(main())
