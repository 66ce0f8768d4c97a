#!/usr/bin/env bash
# nao_replay renders a recorded trace headless: a 1 s stand against the stand-in firmware is
# recorded with nao_sim --trace, then replayed to PNG frames (every 25th frame: 2 images) and a
# strip; each must be a PNG of the requested size and not blank. Run inside tools/netns-run.sh.
#   tests/sim/replay_check.sh NAO_SIM NAO_REPLAY RESPONDER OUTDIR
set -euo pipefail
sim=$1 replay=$2 responder=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
$responder --idle 5 >"$out/responder.log" 2>&1 &
rp=$!
"$sim" --scenario stand --duration 1 --seed 3 --trace "$out/stand.csv" --json "$out/stand.json" 2>"$out/sim.log"
kill "$rp" 2>/dev/null || true
wait "$rp" 2>/dev/null || true
"$replay" --trace "$out/stand.csv" --out "$out/frames" --every 25 --size 320x180
"$replay" --trace "$out/stand.csv" --out "$out/strip" --strip 3 --size 160x120
# Centring on the kick (issue 23): the same trace with the ball set rolling at frame 30 (as a
# contact would); nao_replay must find the contact there, put it in the middle of a strip and
# among the frames whatever --every picks.
/usr/bin/python3 - "$out/stand.csv" "$out/kick.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]
f, bx = h.index("frame"), h.index("ball_x")
for r in rows[1:]:
    k = int(float(r[f]))
    if k >= 30:
        r[bx] = "%.6f" % (float(r[bx]) + 0.02 * (k - 29))
csv.writer(open(sys.argv[2], "w", newline=""), lineterminator="\n").writerows(rows)
PY
"$replay" --trace "$out/kick.csv" --out "$out/kstrip" --strip 3 --size 160x120 --direction 20 > "$out/kstrip.txt"
grep -q "contact at frame 30" "$out/kstrip.txt" || { echo "FAIL replay: contact not found at frame 30: $(cat "$out/kstrip.txt")"; exit 1; }
"$replay" --trace "$out/kick.csv" --out "$out/kframes" --every 7 --size 160x120 > "$out/kframes.txt"
[ -f "$out/kframes/frame_00030.png" ] || { echo "FAIL replay: the contact frame 30 is not among the frames: $(ls "$out/kframes")"; exit 1; }
echo "ok   replay: contact found at frame 30, in the strip and among the --every 7 frames"
/usr/bin/python3 - "$out" <<'PY'
import glob, os, sys, zlib, struct
out = sys.argv[1]
def png(path):
    d = open(path, "rb").read()
    assert d[:8] == b"\x89PNG\r\n\x1a\n", path + ": not a PNG"
    w, h = struct.unpack(">II", d[16:24])
    raw, i = b"", 8
    while i < len(d):
        n = struct.unpack(">I", d[i:i + 4])[0]
        if d[i + 4:i + 8] == b"IDAT":
            raw += d[i + 8:i + 8 + n]
        i += 12 + n
    px = zlib.decompress(raw)
    return w, h, len(set(px))
frames = sorted(glob.glob(os.path.join(out, "frames", "frame_*.png")))
fail = 0
if len(frames) != 2:
    print("FAIL replay: %d frames, want 2 (frames 0 and 25 of 50)" % len(frames)); fail = 1
for f in frames + [os.path.join(out, "strip", "strip.png"), os.path.join(out, "kstrip", "strip.png")]:
    w, h, distinct = png(f)
    want = (480, 120) if f.endswith("strip.png") else (320, 180)
    ok = (w, h) == want and distinct > 20
    print("%s replay %s: %dx%d, %d distinct byte values" % ("ok  " if ok else "FAIL", os.path.relpath(f, out), w, h, distinct))
    fail |= not ok
sys.exit(fail)
PY
