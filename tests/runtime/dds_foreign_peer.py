#!/usr/bin/env python3
"""A DDS participant made with another Cyclone DDS (the PyPI `cyclonedds` binding, 11.x) on
bezkick's domain: it builds the four types from the generated IDL (build/gen/dds/bezkick.idl),
creates the four topics and subscribes to all of them, and publishes samples of the status and
command types on two topics of its own (rt/bezkick_peer/...: it must not steer the kick it
watches, and a status on bezkick's own topic would be a second firmware, which bezkickd answers
by stopping) for a given time. It prints one summary line of what it received, as JSON.

Used by tests/runtime/daemon_test.sh foreign_dds (make check-runtime-foreign-dds): bezkickd,
nao_sim and bezkick-kick on 0.10.2 must live while this newer peer's type information and
type-lookup traffic reach them.

  dds_foreign_peer.py --idl build/gen/dds/bezkick.idl --seconds 6 [--domain 0]
"""
import argparse
import json
import re
import sys
import time

from cyclonedds.domain import DomainParticipant
from cyclonedds.topic import Topic
from cyclonedds.sub import DataReader
from cyclonedds.pub import DataWriter
from cyclonedds.core import Qos, Policy
from cyclonedds.idl import make_idl_struct
import cyclonedds.idl.types as T

__version__ = "1.0"

SCALARS = {"int8": T.int8, "int16": T.int16, "int32": T.int32, "int64": T.int64,
           "float": T.float32, "double": T.float64, "boolean": bool, "uint8": T.uint8,
           "uint32": T.uint32}
TOPICS = {"SensorFrame_": "rt/bezkick/sensors", "JointCommand_": "rt/bezkick/joint_command",
          "KickRequest_": "rt/bezkick/kick_request", "EngineStatus_": "rt/bezkick/status"}


def parse_idl(path):
    """The generated IDL's structs: {name: (module path, [(field, type, [dims])])} (only what
    lcm2idl emits: scalars, fixed arrays, bounded strings 'string<N>', and the nested
    std_msgs Header_ / builtin_interfaces Time_ of every message)."""
    text = open(path, encoding="utf-8").read()
    out = {}
    for mm in re.finditer(r"module (\w+) \{ module msg \{ module dds_ \{(.*?)\n\}; \}; \};", text, re.S):
        for m in re.finditer(r"struct (\w+) \{(.*?)\};", mm.group(2), re.S):
            fields = []
            for fm in re.finditer(r"([\w:<>]+) _?(\w+)((?:\[\d+\])*);", m.group(2)):
                dims = [int(d) for d in re.findall(r"\[(\d+)\]", fm.group(3))]
                fields.append((fm.group(2), fm.group(1), dims))
            out[m.group(1)] = (mm.group(1) + "::msg::dds_::", fields)
    return out


def make_type(name, structs, made=None):
    made = {} if made is None else made
    if name in made:
        return made[name]
    module, fields = structs[name]
    spec = {}
    for fname, ftype, dims in fields:
        sm = re.match(r"string<(\d+)>$", ftype)
        if sm:
            t = T.bounded_str[int(sm.group(1))]
        elif "::" in ftype:
            t = make_type(ftype.split("::")[-1], structs, made)
        else:
            t = SCALARS[ftype]
        for d in reversed(dims):
            t = T.array[t, d]
        spec[fname] = t
    cls = make_idl_struct(name, module + name, spec)
    cls.__idl_annotations__["extensibility"] = "final"
    made[name] = cls
    return cls


def blank(cls, fields, structs=None, made=None):
    """An all-zero sample with sequence -7 (far from the robot's)."""
    def zero(ftype, dims):
        if not dims:
            if ftype.startswith("string<"):
                return ""
            if "::" in ftype:
                sub = structs[ftype.split("::")[-1]]
                return make_type(ftype.split("::")[-1], structs, made)(**{f: zero(t, d) for f, t, d in sub[1]})
            return False if ftype == "boolean" else (0.0 if ftype in ("float", "double") else 0)
        return [zero(ftype, dims[1:]) for _ in range(dims[0])]
    v = {f: zero(t, d) for f, t, d in fields}
    v["sequence"] = -7
    return cls(**v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--idl", required=True, help="generated bezkick.idl")
    ap.add_argument("--seconds", type=float, default=6.0, help="how long to run, s")
    ap.add_argument("--domain", type=int, default=0, help="DDS domain id")
    ap.add_argument("--version", action="version", version="%(prog)s " + __version__)
    a = ap.parse_args()

    structs = parse_idl(a.idl)
    dp = DomainParticipant(a.domain)
    best_effort = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1))
    reliable = Qos(Policy.Reliability.Reliable(max_blocking_time=100_000_000), Policy.History.KeepLast(8))
    readers, writers, types = {}, {}, {}
    made = {}
    for name, topic in TOPICS.items():
        cls = make_type(name, structs, made)
        types[name] = cls
        q = reliable if name == "KickRequest_" else best_effort
        tp = Topic(dp, topic, cls, qos=q)
        readers[name] = DataReader(dp, tp, qos=q)
        if name in ("EngineStatus_", "JointCommand_"):
            own = Topic(dp, topic.replace("rt/bezkick/", "rt/bezkick_peer/"), cls, qos=q)
            writers[name] = DataWriter(dp, own, qos=q)
    got = {n: 0 for n in TOPICS}
    sent = 0
    t_end = time.monotonic() + a.seconds
    while time.monotonic() < t_end:
        for n, r in readers.items():
            got[n] += len(r.take(N=64))
        # A status and a command from a foreign program: sequence far away from the robot's,
        # so a receiver that trusted it would show it.
        writers["EngineStatus_"].write(blank(types["EngineStatus_"], structs["EngineStatus_"][1], structs, made))
        writers["JointCommand_"].write(blank(types["JointCommand_"], structs["JointCommand_"][1], structs, made))
        sent += 2
        time.sleep(0.02)
    print(json.dumps({"received": got, "sent": sent}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
