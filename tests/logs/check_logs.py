#!/usr/bin/env python3
"""check_logs.py - the checks of tests/logs/logs_check.sh (python of the logs venv).

  check_logs.py mcap FILE.mcap SIM_TRACE.csv   read the MCAP back with the mcap library
  check_logs.py csv ROBOT.csv SIM_TRACE.csv    bk_logs.py to-csv's output against nao_sim's trace
  check_logs.py foxglove ws://HOST:PORT OUT    a Foxglove WebSocket client (stdlib sockets):
                                               waits for bezkick's topics, subscribes, receives
Exit 0 when every check holds, 1 otherwise (the failures are printed).
"""
import base64
import csv
import json
import os
import socket
import struct
import sys
import time

__version__ = "1.0"
TOPICS = ["/bezkick/sensors", "/bezkick/joint_command", "/bezkick/kick_request", "/bezkick/status"]


def fail(msg):
    print("check_logs: FAIL: " + msg)
    return 1


def sim_rows(path):
    return list(csv.DictReader(open(path, newline="")))


def check_mcap(path, sim_csv):
    from mcap.reader import make_reader
    sim = sim_rows(sim_csv)
    counts, schemas, msgs = {}, {}, {t: [] for t in TOPICS}
    last_t = {}
    bad = 0
    with open(path, "rb") as f:
        r = make_reader(f)
        summary = r.get_summary()
        for schema, channel, message in r.iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            schemas[channel.topic] = schema
            if channel.message_encoding != "json" or schema.encoding != "jsonschema":
                bad += 1
            d = json.loads(message.data)
            if channel.topic in msgs:
                msgs[channel.topic].append(d)
            ts = d["timestamp"]["sec"] * 1_000_000_000 + d["timestamp"]["nsec"]
            if ts != message.log_time or message.log_time < last_t.get(channel.topic, 0):
                bad += 1
            last_t[channel.topic] = message.log_time
    if bad:
        return fail("%s: %d messages with a wrong encoding or time" % (path, bad))
    if summary is None or not summary.statistics or summary.statistics.message_count != sum(counts.values()):
        return fail("%s: no summary / statistics, or they disagree with the messages" % path)
    for t in TOPICS:
        if t not in schemas:
            return fail("%s: no topic %s (got %s)" % (path, t, sorted(counts)))
        js = json.loads(schemas[t].data)
        if js.get("type") != "object" or "timestamp" not in js["properties"]:
            return fail("%s: %s: schema %s is not bezkick's" % (path, t, schemas[t].name))
    # every sensor frame nao_sim sent during the kick was recorded, in order
    seqs = [m["sequence"] for m in msgs["/bezkick/sensors"]]
    if len(seqs) < len(sim) or seqs != sorted(seqs) or seqs[-1] - seqs[0] + 1 != len(seqs):
        gaps = sorted(set(range(seqs[0], seqs[-1] + 1)) - set(seqs))[:10] if seqs else []
        return fail("%s: %d sensor frames (%s..%s; missing %s), nao_sim sent %d"
                    % (path, len(seqs), seqs[:1], seqs[-1:], gaps, len(sim)))
    g = [m["gyro"] for m in msgs["/bezkick/sensors"]][-len(sim):]
    dev = max(abs(a[0] - float(s["gyro_meas_x"])) for a, s in zip(g, sim))
    if dev > 1e-5:
        return fail("%s: gyro x differs from nao_sim's trace by %.3g" % (path, dev))
    names = {m["motion"] for m in msgs["/bezkick/status"]}
    if not all(isinstance(n, str) for n in names) or "kick_forward" not in names:
        return fail("%s: status motion names %s" % (path, names))
    if len(msgs["/bezkick/kick_request"]) != 1 or msgs["/bezkick/kick_request"][0]["motion"] != "kick_forward":
        return fail("%s: kick requests %s" % (path, msgs["/bezkick/kick_request"]))
    if not any(m["state"] == 1 for m in msgs["/bezkick/status"]):
        return fail("%s: no status with the kick running" % path)
    print("check_logs: %s: %s; schemas %s; %d sensor frames = nao_sim's, gyro within %.1g; motion names %s"
          % (os.path.basename(path), ", ".join("%s %d" % (t, counts[t]) for t in TOPICS),
             ", ".join(sorted({s.name for s in schemas.values()})), len(seqs), dev, sorted(names)))
    return 0


def check_csv(robot_csv, sim_csv):
    rob, sim = sim_rows(robot_csv), sim_rows(sim_csv)
    if len(rob) < len(sim):
        return fail("%s: %d rows, nao_sim's trace %d" % (robot_csv, len(rob), len(sim)))
    rob = rob[-len(sim):]  # the log may start a few frames earlier (none here: the same frames)
    # measured values only: nao_sim's torso_roll / torso_pitch columns are the true angles
    cols = ["gyro_meas_x", "gyro_meas_y", "gyro_meas_z"]
    cols += [c for c in sim[0] if c.startswith("meas_") or c.startswith("cmd_")]
    worst = (0.0, None)
    for c in cols:
        if c not in rob[0]:
            return fail("%s: no column %s" % (robot_csv, c))
        for a, b in zip(rob, sim):
            if b[c] in ("", "nan") or a[c] == "nan":
                continue
            d = abs(float(a[c]) - float(b[c]))
            if d > worst[0]:
                worst = (d, c)
    if worst[0] > 1e-5:
        return fail("%s: %s differs from nao_sim's trace by %.3g" % (robot_csv, worst[1], worst[0]))
    for c in ("torso_x", "torso_qw", "ball_x", "rig_x", "pendulum_angle", "state", "phase"):
        if c not in rob[0]:
            return fail("%s: no replay column %s" % (robot_csv, c))
    print("check_logs: %s: %d frames, %d measured and commanded columns equal nao_sim's trace (within %.1g)"
          % (os.path.basename(robot_csv), len(rob), len(cols), worst[0]))
    return 0


# --------------------------------------------------------------------------- Foxglove client

def ws_connect(host, port, timeout=10.0):
    s = socket.create_connection((host, port), timeout=timeout)
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(("GET / HTTP/1.1\r\nHost: %s:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n"
               "Sec-WebSocket-Protocol: foxglove.sdk.v1, foxglove.websocket.v1\r\n\r\n" % (host, port, key)).encode())
    buf = b""
    while b"\r\n\r\n" not in buf:
        chunk = s.recv(4096)
        if not chunk:
            raise OSError("connection closed during the handshake")
        buf += chunk
    head, rest = buf.split(b"\r\n\r\n", 1)
    if b" 101 " not in head.split(b"\r\n", 1)[0]:
        raise OSError("handshake refused: " + head.decode(errors="replace"))
    return s, rest


class Frames:
    def __init__(self, sock, rest):
        self.s, self.buf = sock, rest

    def _need(self, n):
        while len(self.buf) < n:
            chunk = self.s.recv(65536)
            if not chunk:
                raise OSError("connection closed")
            self.buf += chunk

    def next(self):
        self._need(2)
        b0, b1 = self.buf[0], self.buf[1]
        n, off = b1 & 0x7F, 2
        if n == 126:
            self._need(4)
            n, off = struct.unpack(">H", self.buf[2:4])[0], 4
        elif n == 127:
            self._need(10)
            n, off = struct.unpack(">Q", self.buf[2:10])[0], 10
        self._need(off + n)
        payload, self.buf = self.buf[off:off + n], self.buf[off + n:]
        return b0 & 0x0F, payload

    def send_text(self, text):
        data = text.encode()
        mask = os.urandom(4)
        hdr = bytes([0x81])
        n = len(data)
        hdr += bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack(">H", n)
        self.s.sendall(hdr + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))


def check_foxglove(url, out):
    hostport = url.split("//", 1)[1].rstrip("/")
    host, port = hostport.rsplit(":", 1)
    t_end = time.monotonic() + 18
    sock = None
    while sock is None:
        try:
            sock, rest = ws_connect(host, int(port))
        except OSError:
            if time.monotonic() > t_end:
                return fail("no Foxglove server at %s" % url)
            time.sleep(0.2)
    fr = Frames(sock, rest)
    chans, subscribed, got, info = {}, {}, {}, None
    asked = {}  # topic -> when it was last subscribed
    sock.settimeout(0.5)

    def subscribe(c):
        sid = len([k for k in subscribed if k.startswith("#")]) + 1
        subscribed["#%d" % sid] = c["topic"]
        subscribed[c["topic"]] = c["id"]
        asked[c["topic"]] = time.monotonic()
        fr.send_text(json.dumps({"op": "subscribe", "subscriptions": [{"id": sid, "channelId": c["id"]}]}))
    while time.monotonic() < t_end:
        # A subscription sent right after a new channel's advertisement can reach the server
        # before the channel is registered for this client ("unknown channel"): ask again.
        for t, when in list(asked.items()):
            if not got.get(t) and time.monotonic() - when > 1.0:
                subscribe(next(c for c in chans.values() if c["topic"] == t))
        try:
            op, payload = fr.next()
        except socket.timeout:
            continue
        except OSError:
            break
        if op == 1:
            m = json.loads(payload)
            if m.get("op") == "serverInfo":
                info = m
            elif m.get("op") == "advertise":
                for c in m["channels"]:
                    chans[c["id"]] = c
                    if c["topic"] in TOPICS and c["topic"] not in asked:
                        subscribe(c)
        elif op == 2 and payload[:1] == b"\x01":
            sid = struct.unpack("<I", payload[1:5])[0]
            topic = subscribed.get("#%d" % sid)
            if topic:
                got[topic] = got.get(topic, 0) + 1
                if got[topic] == 1:
                    json.loads(payload[13:])  # a JSON message body
        elif op == 8:
            break
        if all(got.get(t, 0) >= 20 for t in ("/bezkick/sensors", "/bezkick/joint_command", "/bezkick/status")):
            break
    sock.close()
    with open(out, "w", encoding="utf-8") as f:
        json.dump({"server": info and info.get("name"), "channels": list(chans.values()), "received": got}, f, indent=1)
    if info is None:
        return fail("no serverInfo from %s" % url)
    for t in ("/bezkick/sensors", "/bezkick/joint_command", "/bezkick/status"):
        c = [c for c in chans.values() if c["topic"] == t]
        if not c:
            return fail("topic %s not advertised (got %s)" % (t, sorted(x["topic"] for x in chans.values())))
        if c[0]["encoding"] != "json" or c[0].get("schemaEncoding") != "jsonschema" or "properties" not in json.loads(c[0]["schema"]):
            return fail("topic %s: encoding %s / %s" % (t, c[0]["encoding"], c[0].get("schemaEncoding")))
        if got.get(t, 0) < 20:
            return fail("topic %s: %d messages received" % (t, got.get(t, 0)))
    print("check_logs: Foxglove server '%s' at %s: %d topics advertised with JSON Schemas; received %s"
          % (info.get("name"), url, len(chans), ", ".join("%s %d" % kv for kv in sorted(got.items()))))
    return 0


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("mcap", "csv", "foxglove"):
        print(__doc__, file=sys.stderr)
        return 0 if "--help" in sys.argv else 2
    mode, a, b = sys.argv[1:]
    return {"mcap": check_mcap, "csv": check_csv, "foxglove": check_foxglove}[mode](a, b)


if __name__ == "__main__":
    sys.exit(main())
