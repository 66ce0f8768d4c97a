#!/usr/bin/python3
"""lcm2idl.py - generate the DDS side of the wire contract from lcmtypes/*.lcm.

The .lcm files are the one source of truth. From them this tool writes
  --idl FILE     OMG IDL for Cyclone DDS's idlc, ROS 2 naming: module bezkick { module msg {
                 module dds_ { struct SensorFrame_ {...}; }; }; }; constants go into
                 module <Name>_Constants (as rosidl does), fixed arrays stay fixed arrays.
  --conv-h FILE  C declarations of the LCM <-> DDS converters (one pair per type)
  --conv-c FILE  their definitions: field by field, with a compile-time check that each
                 field has the same size on both sides
  --fields-h/-c  bk_bus_<type>_finite(): 1 when every float/double field is finite (used by
                 the bus to drop NaN/inf packets on both transports)
  --ros2 DIR     a ROS 2 message package "bezkick_msgs" (package.xml, CMakeLists.txt,
                 msg/*.msg, action/Kick.action): the same types as ROS 2 messages, so a ROS 2
                 node on Cyclone DDS talks to bezkickd directly; arrays of rank 2 or more are
                 flattened row-major (ROS 2 .msg has only 1-D arrays; the CDR bytes are the
                 same), the field's comment says how; QoS of each topic in the message's
                 header comment
ROS 2 conventions on the DDS side (docs/runtime.md "ROS 2"): the DDS/ROS package is the LCM
package + "_msgs" (bezkick_msgs); every DDS message starts with a std_msgs/Header (stamp: the
sender's wall clock, CLOCK_REALTIME, when the sample is written, i.e. the robot-clock
timestamp_us of the body mapped to wall time at publication; frame_id FRAME_ID); an int8 array
whose comment says "NUL-padded" is text, a bounded string on DDS (string<N-1>: the same N bytes
in C; CDR length + bytes + NUL); 25-joint arrays get the joint names as a JOINT_NAMES constant.
The LCM side has neither header nor strings (LCM 1.3.1 decodes string lengths unchecked).
Only what the contract uses is supported (scalars, fixed-size arrays of any rank, consts);
anything else is an error, so a new field type cannot slip through unconverted.
"""
import argparse
import os
import re
import sys

# LCM primitive -> (IDL type, C type of the lcm-gen struct, is floating point)
PRIMS = {
    "int8_t": ("int8", "int8_t", False),
    "int16_t": ("int16", "int16_t", False),
    "int32_t": ("int32", "int32_t", False),
    "int64_t": ("int64", "int64_t", False),
    "byte": ("uint8", "uint8_t", False),
    "float": ("float", "float", True),
    "double": ("double", "double", True),
    "boolean": ("boolean", "int8_t", False),
}

FIELD_RE = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s+([A-Za-z_][A-Za-z0-9_]*)((?:\s*\[\s*[0-9]+\s*\])*)\s*;$")
CONST_RE = re.compile(r"^const\s+([A-Za-z_][A-Za-z0-9_]*)\s+([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([-+0-9.eExX]+)\s*;$")


class LcmError(Exception):
    pass


# The robot frame (hip midpoint, x forward, y left, z up) under its ROS name (REP 120).
FRAME_ID = "base_link"
# Every DDS message carries this first: std_msgs/Header, as ROS 2 lays it out (CDR of a
# bounded string is that of a string, so string<63> here is byte for byte ROS 2's string).
HEADER_IDL = """module builtin_interfaces { module msg { module dds_ {
  @final struct Time_ {
    int32 sec;
    uint32 nanosec;
  };
}; }; };
module std_msgs { module msg { module dds_ {
  @final struct Header_ {
    builtin_interfaces::msg::dds_::Time_ stamp;
    string<63> frame_id;
  };
}; }; };
"""
# LoLA order (lcmtypes/sensor_frame_t.lcm): the names that go beside every 25-joint array.
JOINT_NAMES = ("HeadYaw,HeadPitch,LShoulderPitch,LShoulderRoll,LElbowYaw,LElbowRoll,LWristYaw,"
               "LHipYawPitch,LHipRoll,LHipPitch,LKneePitch,LAnklePitch,LAnkleRoll,RHipRoll,"
               "RHipPitch,RKneePitch,RAnklePitch,RAnkleRoll,RShoulderPitch,RShoulderRoll,"
               "RElbowYaw,RElbowRoll,RWristYaw,LHand,RHand")


def ros_package(lcm_package):
    """bezkick -> bezkick_msgs (the ROS convention for a message-only package)."""
    return lcm_package + "_msgs"


def is_text(ftype, dims, comment):
    """An int8 1-D array documented as NUL-padded text: a bounded string on DDS / ROS 2."""
    return ftype == "int8_t" and len(dims) == 1 and "NUL-padded" in (comment or "")


def has_joints(fields):
    return any(len(d) == 1 and d[0] == 25 for _, _, d in fields)



def _bk_version():
    import os as _os
    import sys as _sys
    _sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
    import bk_version
    return bk_version.version()

def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return "\n".join(line.split("//", 1)[0] for line in text.splitlines())


def parse_lcm(path):
    """Return (package, struct_name, fields, consts) of a one-struct .lcm file."""
    with open(path, encoding="utf-8") as f:
        text = strip_comments(f.read())
    m = re.search(r"\bpackage\s+([A-Za-z_][A-Za-z0-9_]*)\s*;", text)
    if not m:
        raise LcmError(f"{path}: no package statement")
    package = m.group(1)
    m = re.search(r"\bstruct\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{(.*)\}", text, flags=re.S)
    if not m:
        raise LcmError(f"{path}: no struct")
    name, body = m.group(1), m.group(2)
    fields, consts = [], []
    for stmt in body.split(";"):
        stmt = " ".join(stmt.split())
        if not stmt:
            continue
        stmt += ";"
        c = CONST_RE.match(stmt)
        if c:
            if c.group(1) not in PRIMS or PRIMS[c.group(1)][0] == "boolean":
                raise LcmError(f"{path}: const {c.group(2)}: unsupported type {c.group(1)}")
            consts.append((c.group(1), c.group(2), c.group(3)))
            continue
        fm = FIELD_RE.match(stmt)
        if not fm:
            raise LcmError(f"{path}: cannot parse '{stmt}'")
        ftype, fname, dims = fm.group(1), fm.group(2), fm.group(3)
        if ftype not in PRIMS:
            raise LcmError(f"{path}: field {fname}: type {ftype} is not supported "
                           "(the contract uses fixed-size primitive fields only)")
        dims = [int(d) for d in re.findall(r"[0-9]+", dims)]
        if any(d <= 0 for d in dims):
            raise LcmError(f"{path}: field {fname}: array size must be > 0")
        fields.append((ftype, fname, dims))
    if not fields:
        raise LcmError(f"{path}: struct {name} has no fields")
    return package, name, fields, consts


def dds_name(lcm_name):
    """sensor_frame_t -> SensorFrame_ (ROS 2: pkg::msg::dds_::Name_)."""
    base = lcm_name[:-2] if lcm_name.endswith("_t") else lcm_name
    return "".join(p.capitalize() for p in base.split("_") if p) + "_"


def c_types(package, name):
    return f"{package}_{name}", f"{ros_package(package)}_msg_dds__{dds_name(name)}"


def gen_idl(types, comments=None):
    comments = comments or {}
    out = ["// Generated by tools/lcm2idl.py from the lcmtypes/ contract. Do not edit.", "",
           HEADER_IDL]
    packages = sorted({t[0] for t in types})
    for pkg in packages:
        out.append(f"module {ros_package(pkg)} {{ module msg {{ module dds_ {{")
        for package, name, fields, consts in types:
            if package != pkg:
                continue
            dn = dds_name(name)
            if consts or has_joints(fields):
                out.append(f"  module {dn}Constants {{")
                for ctype, cname, cval in consts:
                    out.append(f"    const {PRIMS[ctype][0]} {cname} = {cval};")
                if has_joints(fields):
                    out.append(f'    const string JOINT_NAMES = "{JOINT_NAMES}";')
                out.append("  };")
            out.append(f"  @final struct {dn} {{")
            out.append("    std_msgs::msg::dds_::Header_ header;")
            for ftype, fname, dims in fields:
                # A leading '_' is IDL's escape: the name stays fname, even where fname is
                # an IDL keyword (the contract has a field called "sequence").
                if is_text(ftype, dims, comments.get(name, {}).get(fname)):
                    out.append(f"    string<{dims[0] - 1}> _{fname};")
                    continue
                arr = "".join(f"[{d}]" for d in dims)
                out.append(f"    {PRIMS[ftype][0]} _{fname}{arr};")
            out.append("  };")
        out.append("}; }; };")
    return "\n".join(out) + "\n"


def loops(dims, depth=0):
    """Index variable names and the C for-loop headers of a fixed array."""
    idx = [f"i{k}" for k in range(len(dims))]
    heads = [f"for ({i} = 0; {i} < {d}; ++{i})" for i, d in zip(idx, dims)]
    return idx, heads


def gen_conv_h(types, idl_header):
    out = ["/* Generated by tools/lcm2idl.py from the lcmtypes/ contract. Do not edit.",
           " * LCM <-> DDS converters, field by field. */",
           "#ifndef BK_BUS_DDS_CONV_H", "#define BK_BUS_DDS_CONV_H", "",
           f'#include "{idl_header}"']
    for package, name, _, _ in types:
        out.append(f'#include "{package}_{name}.h"')
    out.append("")
    for package, name, _, _ in types:
        lt, dt = c_types(package, name)
        out.append(f"void bk_dds_from_lcm_{name}({dt} *d, const {lt} *l);")
        out.append(f"void bk_lcm_from_dds_{name}({lt} *l, const {dt} *d);")
    out += ["", "#endif", ""]
    return "\n".join(out)


def gen_conv_c(types, conv_header, comments=None):
    comments = comments or {}
    out = ["/* Generated by tools/lcm2idl.py from the lcmtypes/ contract. Do not edit. */",
           "#include <string.h>",
           "#include <time.h>",
           f'#include "{conv_header}"', "",
           "/* std_msgs/Header of a sample written now: the wall clock (ROS time), and the robot",
           " * frame's ROS name. The body's timestamp_us keeps the sender's own clock, so a",
           " * reader maps robot time to wall time per sample (docs/runtime.md \"ROS 2\"). */",
           "static void bk_dds_header_now(std_msgs_msg_dds__Header_ *h)",
           "{",
           "    struct timespec ts;",
           "    if (clock_gettime(CLOCK_REALTIME, &ts) != 0)",
           "        ts.tv_sec = ts.tv_nsec = 0;",
           "    h->stamp.sec = (int32_t)ts.tv_sec;",
           "    h->stamp.nanosec = (uint32_t)ts.tv_nsec;",
           "    memset(h->frame_id, 0, sizeof h->frame_id);",
           f'    memcpy(h->frame_id, "{FRAME_ID}", sizeof "{FRAME_ID}");',
           "}", ""]
    for package, name, fields, _ in types:
        lt, dt = c_types(package, name)
        # Every field has the same size on both sides, or the build stops here.
        for ftype, fname, dims in fields:
            out.append(f"typedef char bk_size_check_{name}_{fname}[(sizeof ((({lt} *)0)->{fname})"
                       f" == sizeof ((({dt} *)0)->{fname})) ? 1 : -1];")
        out.append("")
        for direction in ("to_dds", "to_lcm"):
            if direction == "to_dds":
                out.append(f"void bk_dds_from_lcm_{name}({dt} *d, const {lt} *l)")
                dst, src = "d", "l"
            else:
                out.append(f"void bk_lcm_from_dds_{name}({lt} *l, const {dt} *d)")
                dst, src = "l", "d"
            out.append("{")
            maxrank = max(len(f[2]) for f in fields)
            if maxrank:
                out.append("    int " + ", ".join(f"i{k}" for k in range(maxrank)) + ";")
            if direction == "to_dds":
                out.append("    bk_dds_header_now(&d->header);")
            for ftype, fname, dims in fields:
                if is_text(ftype, dims, comments.get(name, {}).get(fname)):
                    # LCM's NUL-padded bytes <-> a bounded string of one byte less: the last
                    # byte is always the terminator on the DDS side.
                    n = dims[0]
                    if direction == "to_dds":
                        out.append(f"    for (i0 = 0; i0 < {n - 1}; ++i0)")
                        out.append(f"        d->{fname}[i0] = (char)l->{fname}[i0];")
                        out.append(f"    d->{fname}[{n - 1}] = '\\0';")
                    else:
                        # up to the terminator, zeros after it (a reader's buffer beyond the
                        # string is not the sender's)
                        out.append(f"    for (i0 = 0; i0 < {n - 1} && d->{fname}[i0] != '\\0'; ++i0)")
                        out.append(f"        l->{fname}[i0] = (int8_t)d->{fname}[i0];")
                        out.append(f"    for (; i0 < {n}; ++i0)")
                        out.append(f"        l->{fname}[i0] = 0;")
                    continue
                idx, heads = loops(dims)
                sub = "".join(f"[{i}]" for i in idx)
                if ftype == "boolean":
                    # DDS bool holds 0/1; LCM's boolean is an int8 0/1 on the wire.
                    expr = (f"({src}->{fname}{sub} != 0)" if direction == "to_dds"
                            else f"(int8_t)({src}->{fname}{sub} ? 1 : 0)")
                else:
                    expr = f"{src}->{fname}{sub}"
                pad = "    "
                for h in heads:
                    out.append(pad + h)
                    pad += "    "
                out.append(f"{pad}{dst}->{fname}{sub} = {expr};")
            out.append("}")
            out.append("")
    return "\n".join(out)


def gen_fields_h(types):
    out = ["/* Generated by tools/lcm2idl.py from the lcmtypes/ contract. Do not edit.",
           " * bk_bus_<type>_finite: 1 when every floating-point field is finite. */",
           "#ifndef BK_BUS_FIELDS_H", "#define BK_BUS_FIELDS_H", ""]
    for package, name, _, _ in types:
        out.append(f'#include "{package}_{name}.h"')
    out.append("")
    for package, name, _, _ in types:
        lt, _ = c_types(package, name)
        out.append(f"int bk_bus_{name}_finite(const {lt} *m);")
    out += ["", "#endif", ""]
    return "\n".join(out)


def gen_fields_c(types, fields_header):
    out = ["/* Generated by tools/lcm2idl.py from the lcmtypes/ contract. Do not edit. */",
           f'#include "{fields_header}"', "",
           "/* x - x is 0 for a finite x and NaN for NaN or inf; no libm, no double macro. */",
           "static int bk_f_ok(float x) { return (x - x) == 0.0f; }"]
    if any(f[0] == "double" for t in types for f in t[2]):
        out.append("static int bk_d_ok(double x) { return (x - x) == 0.0; }")
    out.append("")
    for package, name, fields, _ in types:
        lt, _ = c_types(package, name)
        out.append(f"int bk_bus_{name}_finite(const {lt} *m)")
        out.append("{")
        fl = [f for f in fields if PRIMS[f[0]][2]]
        if not fl:
            out.append("    (void)m;")
            out.append("    return 1;")
            out.append("}")
            out.append("")
            continue
        maxrank = max(len(f[2]) for f in fl)
        if maxrank:
            out.append("    int " + ", ".join(f"i{k}" for k in range(maxrank)) + ";")
        for ftype, fname, dims in fl:
            fn = "bk_f_ok" if ftype == "float" else "bk_d_ok"
            idx, heads = loops(dims)
            sub = "".join(f"[{i}]" for i in idx)
            pad = "    "
            for h in heads:
                out.append(pad + h)
                pad += "    "
            out.append(f"{pad}if (!{fn}(m->{fname}{sub})) return 0;")
        out.append("    return 1;")
        out.append("}")
        out.append("")
    return "\n".join(out)


# ROS 2 .msg primitive names.
ROS2 = {"int8_t": "int8", "int16_t": "int16", "int32_t": "int32", "int64_t": "int64",
        "byte": "uint8", "float": "float32", "double": "float64", "boolean": "bool"}
# Topic and QoS of each type (bk_bus_dds.c): the 50 Hz topics are best effort (a default,
# reliable ROS 2 subscriber does not match them: use rclpy.qos.qos_profile_sensor_data).
ROS2_TOPICS = {
    "sensor_frame_t": ("/bezkick/sensors", "best effort, keep last 1 (readers: 16), volatile; 50 Hz, robot -> firmware"),
    "joint_command_t": ("/bezkick/joint_command", "best effort, keep last 1 (readers: 16), volatile; one per sensor frame, firmware -> robot"),
    "kick_request_t": ("/bezkick/kick_request", "reliable, keep last 8, volatile; behaviour -> firmware"),
    "engine_status_t": ("/bezkick/status", "best effort, keep last 1 (readers: 16), volatile; one per frame and per request, firmware -> anyone"),
    "lola_status_t": ("(LCM channel BEZKICK_LOLA_STATUS only)", "(not on DDS: bezkick-lola publishes it on LCM)"),
}


def field_comments(path):
    """{field: comment} from the .lcm text: the comment after the field on its line, joined
    with the comment-only lines that continue it (an LCM comment broken over lines)."""
    out = {}
    last = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"\s*[A-Za-z_][A-Za-z0-9_]*\s+([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[[^;]*\])?\s*;\s*//\s*(.*)$", line)
            if m:
                last = m.group(1)
                out[last] = m.group(2).strip()
                continue
            c = re.match(r"\s+//\s*(.*)$", line)
            if c and last is not None and line.index("//") > 8:
                out[last] = (out[last] + " " + " ".join(c.group(1).split())).strip()
                continue
            last = None
    return out


def ros2_fields(name, fields, comments):
    """The .msg lines of the body fields (after the header)."""
    out = []
    for ftype, fname, dims in fields:
        c = comments.get(name, {}).get(fname, "")
        if is_text(ftype, dims, c):
            out.append(f"string<={dims[0] - 1} {fname}" + (f"  # {c}" if c else ""))
            continue
        n = 1
        for d in dims:
            n *= d
        arr = f"[{n}]" if dims else ""
        if len(dims) > 1:
            shape = "][".join(str(d) for d in dims)
            c = (c + "; " if c else "") + f"flattened [{shape}] row-major: element [i][j] at i*{dims[1]}+j" \
                if len(dims) == 2 else (c + "; " if c else "") + f"flattened [{shape}] row-major"
        if len(dims) == 1 and dims[0] == 25:
            c = (c + "; " if c else "") + "joint i is JOINT_NAMES.split(',')[i]"
        out.append(f"{ROS2[ftype]}{arr} {fname}" + (f"  # {c}" if c else ""))
    return out


def gen_kick_action(types, comments):
    """action/Kick.action: goal = the kick request, result = how it ended, feedback = where
    the motion is. No node serves it inside bezkick (bezkickd speaks the topics); a ROS 2
    action server maps goal -> /bezkick/kick_request and /bezkick/status -> feedback and
    result (docs/runtime.md "ROS 2": the mapping, field by field)."""
    by = {t[1]: t for t in types}
    req, st = by.get("kick_request_t"), by.get("engine_status_t")
    if req is None or st is None:
        return None
    keep_req = [f for f in req[2] if f[1] not in ("request_id", "firmware_instance")]
    sfields = {f[1]: f for f in st[2]}

    def pick(names):
        return [sfields[n] for n in names if n in sfields]
    out = ["# Kick: generated by tools/lcm2idl.py from lcmtypes/kick_request_t.lcm and",
           "# engine_status_t.lcm. Do not edit. Goal = a kick request (request_id and",
           "# firmware_instance are the server's); result = how it ended; feedback = the motion's",
           "# progress, one per status frame.", ""]
    out += [f"{ROS2[c[0]]} {c[1]}={c[2]}" for c in req[3] if c[1].startswith("FOOT_")]
    out.append("")
    out += ros2_fields("kick_request_t", keep_req, comments)
    out += ["---"]
    out += [f"{ROS2[c[0]]} {c[1]}={c[2]}" for c in st[3]
            if c[1].startswith(("REQ_", "REQUEST_", "ABORT_", "PLAN_"))]
    out.append("")
    out.append("bool done  # true: the motion ran to its end (request_state REQ_DONE)")
    out += ros2_fields("engine_status_t", pick(["request_id", "request_state", "last_request_result",
                                                "abort_reason", "plan_refusal", "motion",
                                                "last_error"]), comments)
    out += ["---"]
    out += [f"{ROS2[c[0]]} {c[1]}={c[2]}" for c in st[3] if c[1].startswith("STATE_")]
    out.append("")
    out += ros2_fields("engine_status_t", pick(["state", "request_state", "motion", "phase",
                                                "phase_time", "motion_time", "flags"]), comments)
    return "\n".join(out) + "\n"


def gen_ros2(types, comments, outdir):
    """The ROS 2 package: {relative path: text}."""
    files = {}
    pkg = sorted({t[0] for t in types})
    if len(pkg) != 1:
        raise LcmError("--ros2: one package expected, got " + ", ".join(pkg))
    pkg = ros_package(pkg[0])
    msgs = []
    for package, name, fields, consts in types:
        msg = dds_name(name)[:-1]
        msgs.append(msg)
        topic, qos = ROS2_TOPICS.get(name, ("(no topic)", "(not published)"))
        dds = f"rt{topic}" if topic.startswith("/") else "none"
        out = [f"# {msg}: generated by tools/lcm2idl.py from lcmtypes/{name}.lcm. Do not edit.",
               f"# DDS type {pkg}::msg::dds_::{msg}_, DDS topic {dds} (ROS 2 name {topic}).",
               f"# QoS: {qos}.",
               "# header.stamp: the sender's wall clock when it wrote the sample (the body's",
               "# timestamp_us, where there is one, is the same moment on the sender's own clock);",
               f"# header.frame_id: {FRAME_ID} (the robot frame: hip midpoint, x forward, y left, z up).",
               ""]
        for ctype, cname, cval in consts:
            out.append(f"{ROS2[ctype]} {cname}={cval}")
        if has_joints(fields):
            out.append(f"string JOINT_NAMES=\"{JOINT_NAMES}\"  # LoLA order, comma-separated")
        if consts or has_joints(fields):
            out.append("")
        out.append("std_msgs/Header header")
        out += ros2_fields(name, fields, comments)
        files[f"msg/{msg}.msg"] = "\n".join(out) + "\n"
    action = gen_kick_action(types, comments)
    if action:
        files["action/Kick.action"] = action
    files["package.xml"] = f"""<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- Generated by tools/lcm2idl.py from lcmtypes/. Do not edit. -->
<package format="3">
  <name>{pkg}</name>
  <version>{_bk_version()}</version>
  <description>bezkick's wire contract (kick engine firmware bezkickd and the robot side) as ROS 2 messages: {", ".join(msgs)}{"; action Kick" if action else ""}.</description>
  <maintainer email="bezkick@localhost">bezkick</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
"""
    ifaces = [f'  "msg/{m}.msg"' for m in msgs] + (['  "action/Kick.action"'] if action else [])
    files["CMakeLists.txt"] = f"""# Generated by tools/lcm2idl.py from lcmtypes/. Do not edit.
cmake_minimum_required(VERSION 3.8)
project({pkg})
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(action_msgs REQUIRED)
rosidl_generate_interfaces(${{PROJECT_NAME}}
{chr(10).join(ifaces)}
  DEPENDENCIES std_msgs builtin_interfaces action_msgs
)
ament_export_dependencies(rosidl_default_runtime)
ament_package()
"""
    return files


def write(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    import bk_version
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           exit_codes='0 written, 1 bad input, 2 usage')
    ap.add_argument("lcm", nargs="+", help="lcmtypes/*.lcm")
    ap.add_argument("--idl")
    ap.add_argument("--conv-h")
    ap.add_argument("--conv-c")
    ap.add_argument("--fields-h")
    ap.add_argument("--fields-c")
    ap.add_argument("--ros2", metavar="DIR", help="write the ROS 2 message package into DIR")
    ap.add_argument("--idl-header", default="bezkick.h",
                    help="name of idlc's header for --idl, as included by --conv-h")
    a = ap.parse_args()
    try:
        types = sorted((parse_lcm(p) for p in a.lcm), key=lambda t: (t[0], t[1]))
    except (LcmError, OSError) as e:
        print(f"lcm2idl: {e}", file=sys.stderr)
        return 1
    names = [t[1] for t in types]
    if len(set(names)) != len(names):
        print("lcm2idl: duplicate type names", file=sys.stderr)
        return 1
    comments = {parse_lcm(p)[1]: field_comments(p) for p in a.lcm}
    if a.idl:
        write(a.idl, gen_idl(types, comments))
    if a.conv_h:
        write(a.conv_h, gen_conv_h(types, a.idl_header))
    if a.conv_c:
        write(a.conv_c, gen_conv_c(types, os.path.basename(a.conv_h or "bk_bus_dds_conv.h"), comments))
    if a.fields_h:
        write(a.fields_h, gen_fields_h(types))
    if a.fields_c:
        write(a.fields_c, gen_fields_c(types, os.path.basename(a.fields_h or "bk_bus_fields.h")))
    if a.ros2:
        try:
            files = gen_ros2(types, comments, a.ros2)
        except LcmError as e:
            print(f"lcm2idl: {e}", file=sys.stderr)
            return 1
        for rel, text in files.items():
            write(os.path.join(a.ros2, rel), text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
