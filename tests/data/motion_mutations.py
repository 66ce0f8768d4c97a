#!/usr/bin/python3
"""The loader's mutation table: each row is one change applied to the real kick
(motions/kick_forward.json) at test time - a JSON path and a new value, a deletion, or a raw
edit of the text - and the message the loader must print for it. A change to the kick or to
the motion format is made once, here and in the kick, not in 64 copies.

usage (from the repository root):
  /usr/bin/python3 tests/data/motion_mutations.py --out build/bad_motions [--good build/good_motions]

Writes <out>/<name>.json per malformed case and <out>/expected.txt ("<out>/<name>.json:
<message>" per line); with --good, mutations that must load (the documented limits exactly)
into that directory. The expected messages are written by hand from the loader's rules
(bk_motion_loader.h), not taken from the loader's output; tests/unit/test_loader.c loads every
file and compares. The same files seed the loader's fuzz corpus (fuzz/, make fuzz).
"""
import argparse
import copy
import json
import os
import struct

HERE = "build/bad_motions"
BASE = json.load(open("motions/kick_forward.json", encoding="utf-8"))
__version__ = "1.0"
SENT = 987654.321  # a number that appears nowhere else, replaced in the text afterwards


def dump(doc):
    return json.dumps(doc, indent=1).encode("utf-8")


def mutate(fn):
    doc = copy.deepcopy(BASE)
    fn(doc)
    return dump(doc)


def with_sentinel(fn, replacement):
    text = mutate(fn)
    assert text.count(str(SENT).encode()) == 1
    return text.replace(str(SENT).encode(), replacement)


def line_col(data, off):
    line = data[:off].count(b"\n") + 1
    col = off - (data.rfind(b"\n", 0, off) + 1) + 1
    return line, col


def setp(path, value):
    """Setter for a path like ('phases', 2, 'duration')."""
    def fn(doc):
        obj = doc
        for k in path[:-1]:
            obj = obj[k]
        obj[path[-1]] = value
    return fn


def delp(path):
    def fn(doc):
        obj = doc
        for k in path[:-1]:
            obj = obj[k]
        del obj[path[-1]]
    return fn


def many_phases(n, dynamic=None):
    def fn(doc):
        ph = doc["phases"]
        out = []
        for i in range(n):
            p = copy.deepcopy(ph[i % len(ph)])
            p["name"] = f"phase_{i}"
            if dynamic is not None:
                p["dynamic"] = dynamic
            out.append(p)
        doc["phases"] = out
    return fn


cases = []


def case(name, content, expected):
    cases.append((name, content, expected))


# --- bytes and syntax
case("empty.json", b"", "empty file")
case("whitespace_only.json", b"  \n\t\n", "empty file")
case("not_json.json", b"hello\n", "invalid JSON at line 1, column 1")
trunc = b'{\n "name": "kick_forward",\n "description": "cut off",\n'
case("truncated.json", trunc, "invalid JSON: unexpected end of file at line 4, column 1 (truncated?)")
case("truncated_in_string.json", b'{"name": "kick_fo',
     "invalid JSON: unexpected end of file at line 1, column 18 (truncated?)")
half = dump(BASE)[:2000]
case("truncated_half.json", half,
     "invalid JSON: unexpected end of file at line %d, column %d (truncated?)" % line_col(half, len(half)))
base = dump(BASE)
garbage = base + b"\n}"
case("trailing_garbage.json", garbage,
     "invalid JSON at line %d, column %d" % line_col(garbage, len(garbage) - 1))
txt = mutate(setp(("phases", 0, "description"), "SENTINEL"))
i = txt.index(b"SENTINEL")
case("non_utf8.json", txt.replace(b"SENTINEL", b"caf\xe9"), f"invalid UTF-8 at byte offset {i + 3}")
case("overlong_utf8.json", txt.replace(b"SENTINEL", b"a\xc0\xaf"), f"invalid UTF-8 at byte offset {i + 1}")
case("surrogate_utf8.json", txt.replace(b"SENTINEL", b"\xed\xa0\x80"), f"invalid UTF-8 at byte offset {i}")
case("nul_byte.json", txt.replace(b"SENTINEL", b"a\x00b"),
     f"contains a NUL byte at offset {i + 1} (not a text file)")
txt2 = mutate(setp(("name",), "SENTINEL"))
j = txt2.index(b"SENTINEL")
case("escaped_nul.json", txt2.replace(b"SENTINEL", b"kick\\u0000x"),
     f"escaped NUL (\\u0000) at byte offset {j + 4} not allowed")
case("root_array.json", b"[]\n", "(root): must be an object, not an array")
case("root_number.json", b"42\n", "(root): must be an object, not a number")
dup = with_sentinel(setp(("phases", 0, "duration"), SENT), b'0.6,\n   "duration": 0.7')
case("duplicate_key.json", dup, "phases[0].duration: duplicate key")

# --- keys
case("unknown_top_key.json", mutate(setp(("speed",), 1)), "speed: unknown key")
case("unknown_phase_key.json", mutate(setp(("phases", 1, "colour"), "red")), "phases[1].colour: unknown key")
case("unknown_curve.json", mutate(setp(("phases", 0, "curves", "left_knee_pos"),
                                       {"p2": [0, 0, 0], "p3": [0, 0, 0]})),
     "phases[0].curves.left_knee_pos: unknown key")
case("unknown_point_key.json", mutate(setp(("phases", 3, "curves", "left_foot_pos", "p1"), [0, 0, 0])),
     "phases[3].curves.left_foot_pos.p1: unknown key")
case("missing_name.json", mutate(delp(("name",))), "name: missing (required)")
case("missing_curve.json", mutate(delp(("phases", 3, "curves", "right_hand_pos"))),
     "phases[3].curves.right_hand_pos: missing (required)")
case("missing_p3.json", mutate(delp(("phases", 0, "curves", "left_foot_pos", "p3"))),
     "phases[0].curves.left_foot_pos.p3: missing (required)")
case("missing_stand.json", mutate(delp(("phases", 5, "stand"))), "phases[5].stand: missing (required)")
case("missing_description.json", mutate(delp(("phases", 4, "description"))),
     "phases[4].description: missing (required)")
case("missing_nominal_ball.json", mutate(delp(("nominal_ball",))), "nominal_ball: missing (required)")
case("schema_number.json", mutate(setp(("$schema",), 5)), "$schema: must be a string, not a number")

# --- durations
case("duration_zero.json", mutate(setp(("phases", 2, "duration"), 0)), "phases[2].duration: must be > 0")
case("duration_negative.json", mutate(setp(("phases", 0, "duration"), -0.5)), "phases[0].duration: must be > 0")
case("duration_tiny.json", mutate(setp(("phases", 1, "duration"), 0.0001)),
     "phases[1].duration: must be at least 0.001 s")
case("duration_too_long.json", mutate(setp(("phases", 1, "duration"), 10.5)),
     "phases[1].duration: must be at most 10 s")
case("duration_string.json", mutate(setp(("phases", 0, "duration"), "0.5")),
     "phases[0].duration: must be a number, not a string")
case("duration_inf.json", with_sentinel(setp(("phases", 1, "duration"), SENT), b"1e999"),
     "phases[1].duration: must be a finite number")

# --- numbers and vectors
case("point_inf.json", with_sentinel(setp(("phases", 1, "curves", "right_foot_pos", "p2", 2), SENT), b"-1e999"),
     "phases[1].curves.right_foot_pos.p2[2]: must be a finite number")
case("point_out_of_range.json", mutate(setp(("phases", 4, "curves", "left_hand_pos", "p3", 0), 2.5)),
     "phases[4].curves.left_hand_pos.p3[0]: must be within [-1, 1] m")
case("angle_out_of_range.json", mutate(setp(("phases", 2, "curves", "right_foot_rot", "p2", 1), 4.0)),
     "phases[2].curves.right_foot_rot.p2[1]: must be within [-3.14159, 3.14159] rad")
case("vec_two_elements.json", mutate(setp(("phases", 0, "curves", "left_foot_pos", "p3"), [0.0, 0.05])),
     "phases[0].curves.left_foot_pos.p3: must be an array of 3 numbers")
case("vec_string_element.json", mutate(setp(("phases", 6, "curves", "right_foot_pos", "p2", 0), "0")),
     "phases[6].curves.right_foot_pos.p2[0]: must be a number, not a string")
case("ball_null.json", mutate(setp(("nominal_ball",), None)), "nominal_ball: must be an array of 3 numbers")

# --- phases
case("empty_phases.json", mutate(setp(("phases",), [])), "phases: must not be empty")
case("phases_object.json", mutate(setp(("phases",), {})), "phases: must be an array, not an object")
case("too_many_phases.json", mutate(many_phases(17)), "phases: too many phases (17, max 16)")
case("too_many_dynamic.json", mutate(many_phases(16, ["right_foot_pos", "left_hand_pos"])),
     "phases: too many dynamic curves (32, max 16)")
case("curves_array.json", mutate(setp(("phases", 0, "curves"), [])),
     "phases[0].curves: must be an object, not an array")
case("phase_not_object.json", mutate(setp(("phases", 2), "kick")), "phases[2]: must be an object, not a string")

# --- names
case("unknown_stand.json", mutate(setp(("phases", 1, "stand"), "one")),
     'phases[1].stand: unknown stand case "one" (expected both, left or right)')
case("unknown_limb_dynamic.json", mutate(setp(("phases", 2, "dynamic"), ["right_knee"])),
     'phases[2].dynamic[0]: unknown limb "right_knee" (expected left_foot_pos, right_foot_pos, '
     'left_hand_pos or right_hand_pos)')
case("dynamic_rotation.json", mutate(setp(("phases", 2, "dynamic"), ["right_foot_rot"])),
     "phases[2].dynamic[0]: rotation curves cannot be dynamic")
case("dynamic_duplicate.json", mutate(setp(("phases", 3, "dynamic"), ["right_foot_pos", "right_foot_pos"])),
     'phases[3].dynamic[1]: duplicate limb "right_foot_pos"')
case("dynamic_not_array.json", mutate(setp(("phases", 3, "dynamic"), "right_foot_pos")),
     "phases[3].dynamic: must be an array of limb names, not a string")
case("duplicate_phase_name.json", mutate(setp(("phases", 3, "name"), "strike_out")),
     'phases[3].name: duplicate phase name "strike_out" (also phases[2])')
case("name_too_long.json", mutate(setp(("name",), "k" * 40)), "name: too long (40 bytes, max 31)")
case("name_empty.json", mutate(setp(("name",), "")), "name: must not be empty")
case("phase_name_bad_chars.json", mutate(setp(("phases", 1, "name"), "lift foot")),
     "phases[1].name: may contain only letters, digits, '_' and '-'")
case("description_too_long.json", mutate(setp(("description",), "d" * 600)),
     "description: too long (600 bytes, max 511)")
case("unknown_foot.json", mutate(setp(("kicking_foot",), "middle")),
     'kicking_foot: unknown foot "middle" (expected left or right)')
case("foot_number.json", mutate(setp(("kicking_foot",), 1)), "kicking_foot: must be a string, not a number")

# --- balance
case("balance_unknown_key.json", mutate(setp(("balance", "com_z"), {})), "balance.com_z: unknown key")
case("balance_alpha_zero.json", mutate(setp(("balance", "gyro_alpha"), 0)), "balance.gyro_alpha: must be > 0")
case("balance_alpha_big.json", mutate(setp(("balance", "gyro_alpha"), 1.5)),
     "balance.gyro_alpha: must be within [0, 1]")
case("balance_preview_fraction.json", mutate(setp(("balance", "com_preview_frames"), 12.5)),
     "balance.com_preview_frames: must be a whole number")
case("balance_preview_big.json", mutate(setp(("balance", "com_preview_frames"), 51)),
     "balance.com_preview_frames: must be within [1, 50] frames")
case("balance_negative_gain.json", mutate(setp(("balance", "gyro_roll", "kp"), -0.1)),
     "balance.gyro_roll.kp: must be within [0, 100]")
case("balance_gain_unknown.json", mutate(setp(("balance", "com_x", "kq"), 1)), "balance.com_x.kq: unknown key")
case("balance_not_object.json", mutate(setp(("balance",), [])), "balance: must be an object, not an array")
case("balance_capture_resume_number.json", mutate(setp(("balance", "capture_resume"), 1)),
     "balance.capture_resume: must be true or false")
case("balance_one_leg_unknown.json", mutate(setp(("balance", "one_leg"), "zmp")),
     'balance.one_leg: must be "pid" or "capture_point"')
case("balance_one_leg_number.json", mutate(setp(("balance", "one_leg"), 1)),
     'balance.one_leg: must be "pid" or "capture_point"')
case("balance_one_leg_gain_big.json", mutate(setp(("balance", "one_leg_gains"), {"hip_max": 0.9})),
     "balance.one_leg_gains.hip_max: must be within [0, 0.8] rad")
case("balance_one_leg_stance_far.json", mutate(setp(("balance", "one_leg_gains"), {"stance_x": -0.05})),
     "balance.one_leg_gains.stance_x: must be within [-0.04, 0.04] m")
case("balance_one_leg_push_far.json", mutate(setp(("balance", "one_leg_gains"), {"push_max": 0.1})),
     "balance.one_leg_gains.push_max: must be within [0, 0.08] m")
case("balance_one_leg_push_lag_negative.json", mutate(setp(("balance", "one_leg_gains"), {"push_lag": -0.01})),
     "balance.one_leg_gains.push_lag: must be within [0, 0.2] s")
case("balance_one_leg_gain_unknown.json", mutate(setp(("balance", "one_leg_gains"), {"hip_gain": 1})),
     "balance.one_leg_gains.hip_gain: unknown key")
case("balance_one_leg_gains_array.json", mutate(setp(("balance", "one_leg_gains"), [1])),
     "balance.one_leg_gains: must be an object, not an array")

# --- region boxes per direction (issue 19)
BOX = {"inward_turn_deg": 0, "back_m": 0.01, "forward_m": 0.04, "inward_m": 0.05, "outward_m": 0.05}
BOX15 = dict(BOX, inward_turn_deg=15)
case("region_boxes_one.json", mutate(setp(("region",), {"boxes": [BOX]})),
     "region.boxes: needs 2 to 6 boxes, not 1")
case("region_boxes_seven.json", mutate(setp(("region",), {"boxes": [dict(BOX, inward_turn_deg=t) for t in range(7)]})),
     "region.boxes: needs 2 to 6 boxes, not 7")
case("region_boxes_number.json", mutate(setp(("region",), {"boxes": 3})),
     "region.boxes: must be an array, not a number")
case("region_boxes_and_scalars.json", mutate(setp(("region",), {"boxes": [BOX, BOX15], "back_m": 0.01})),
     "region.back_m: unknown key")
case("region_box_missing.json",
     mutate(setp(("region",), {"boxes": [BOX, {k: v for k, v in BOX15.items() if k != "forward_m"}]})),
     "region.boxes[1].forward_m: missing (a box needs all of inward_turn_deg, back_m, forward_m, "
     "inward_m, outward_m)")
case("region_box_unsorted.json", mutate(setp(("region",), {"boxes": [BOX15, BOX]})),
     "region.boxes[1].inward_turn_deg: 0 deg: the boxes' turns must ascend strictly")
case("region_box_big.json", mutate(setp(("region",), {"boxes": [dict(BOX, inward_m=0.2), BOX15]})),
     "region.boxes[0].inward_m: must be within [0, 0.1] m")
case("region_box_turn_big.json", mutate(setp(("region",), {"boxes": [BOX, dict(BOX, inward_turn_deg=95)]})),
     "region.boxes[1].inward_turn_deg: must be within [-90, 90] deg")
case("region_box_not_object.json", mutate(setp(("region",), {"boxes": [BOX, 1]})),
     "region.boxes[1]: must be an object, not a number")
case("region_box_unknown_key.json", mutate(setp(("region",), {"boxes": [BOX, dict(BOX15, side_m=0.01)]})),
     "region.boxes[1].side_m: unknown key")

# --- derived points and total duration (issue 13)
LIMBS = ["left_foot_pos", "right_foot_pos", "left_foot_rot", "right_foot_rot", "left_hand_pos",
         "right_hand_pos"]


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def eq6_violation(doc):
    """The first derived P1 outside the workspace, as the loader computes it (bk_real = float):
    Q1 = P3 + (P3 - P2) * (d_next / d_prev)."""
    ph = doc["phases"]
    for i in range(1, len(ph)):
        r = f32(f32(ph[i]["duration"]) / f32(ph[i - 1]["duration"]))
        for limb in LIMBS:
            p2 = [f32(v) for v in ph[i - 1]["curves"][limb]["p2"]]
            p3 = [f32(v) for v in ph[i - 1]["curves"][limb]["p3"]]
            q = [f32(p3[k] + f32(f32(p3[k] - p2[k]) * r)) for k in range(3)]
            lim = f32(3.14159265358979323846) if limb.endswith("rot") else 1.0
            if any(not abs(v) <= lim for v in q):
                unit = "rad" if limb.endswith("rot") else "m"
                return (f"phases[{i}].curves.{limb}: derived P1 (equation 6) "
                        f"[{'%.4g' % q[0]}, {'%.4g' % q[1]}, {'%.4g' % q[2]}] {unit} lies outside the "
                        f"workspace [{'%g' % -lim}, {'%g' % lim}] {unit}: P3 - P2 of phases[{i - 1}] is "
                        f"scaled by the duration ratio {'%g' % f32(ph[i]['duration'])} / "
                        f"{'%g' % f32(ph[i - 1]['duration'])}")
    return None


def far_p1_at(k):
    def fn(doc):
        doc["phases"][k]["duration"] = 0.001
        doc["phases"][k + 1]["duration"] = 10.0
    return fn


# the first phase of the kick whose end tangent is not zero: a 0.001 s phase before a 10 s one
K = next(k for k in range(len(BASE["phases"]) - 1)
         if any(BASE["phases"][k]["curves"][l]["p2"] != BASE["phases"][k]["curves"][l]["p3"] for l in
                ["left_foot_pos", "right_foot_pos", "left_foot_rot", "right_foot_rot", "left_hand_pos",
                 "right_hand_pos"]))
far_p1 = far_p1_at(K)
far = copy.deepcopy(BASE)
far_p1(far)
case("derived_p1_far.json", mutate(far_p1), eq6_violation(far))


def all_minimum(doc):
    for p in doc["phases"]:
        p["duration"] = 0.001


tot = f32(0.0)
for _ in BASE["phases"]:
    tot = f32(tot + f32(0.001))
case("minimum_phases_only.json", mutate(all_minimum),
     "phases: total duration %g s is shorter than one 0.02 s frame (the motion would end in its "
     "first frame)" % tot)

# Mutations that must load: the documented limits exactly.
good = []
good.append(("duration_minimum_exact.json", mutate(setp(("phases", len(BASE["phases"]) - 1, "duration"), 0.001))))
good.append(("duration_maximum_exact.json", mutate(setp(("phases", 0, "duration"), 10.0))))


def main():
    ap = argparse.ArgumentParser(description="write the loader's mutation cases of the real kick")
    ap.add_argument("--out", default=HERE, help="directory for the malformed cases (default %(default)s)")
    ap.add_argument("--good", help="directory for the mutations that must load")
    ap.add_argument("--version", action="version", version="%(prog)s " + __version__)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for f in os.listdir(a.out):
        if f.endswith(".json"):
            os.remove(os.path.join(a.out, f))
    assert all(c[2] for c in cases), "a case without its expected message"
    with open(os.path.join(a.out, "expected.txt"), "w", encoding="utf-8") as exp:
        exp.write("# <file>: <json path>: <message> as the loader must print it; "
                  "generated by tests/data/motion_mutations.py\n")
        for name, content, expected in cases:
            with open(os.path.join(a.out, name), "wb") as f:
                f.write(content)
            exp.write(f"{a.out}/{name}: {expected}\n")
    if a.good:
        os.makedirs(a.good, exist_ok=True)
        for name, content in good:
            with open(os.path.join(a.good, name), "wb") as f:
                f.write(content)
    print(f"{len(cases)} malformed motions written to {a.out}" +
          (f", {len(good)} that must load to {a.good}" if a.good else ""))


if __name__ == "__main__":
    main()
