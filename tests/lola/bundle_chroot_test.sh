#!/usr/bin/env bash
# make check-nao-bundle: the V6 bundle (make nao-bundle) in a root file system that holds only
# the bundle, at its place on the robot (/home/nao/bezkick) plus an empty /tmp for LoLA's
# socket. Each program runs there (--version, --help); then a LoLA SIL through the chrooted
# programs: bezkickd and bezkick-lola inside the chroot, nao_sim outside serving LoLA's socket
# inside the chroot's /tmp, in real time (LCM between them on the namespace's loopback).
#   tests/lola/bundle_chroot_test.sh BUNDLE_DIR NAO_SIM    (run it via tools/netns-run.sh, as root)
# Exit 0 when everything holds, 1 with a line per failure, 2 when it cannot run.
set -u
bundle=${1:?usage: $0 BUNDLE_DIR NAO_SIM}
nao_sim=${2:?usage: $0 BUNDLE_DIR NAO_SIM}
root_dir=$(cd "$(dirname "$0")/../.." && pwd)
if [ "$(id -u)" -ne 0 ]; then
    echo "bundle-chroot: needs root for chroot (skipping is not allowed: run make check as root)" >&2
    exit 2
fi
work=$(mktemp -d /tmp/bk-chroot-XXXXXX)
pids=()
cleanup() {
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
    wait 2>/dev/null
    rm -rf "$work"
}
trap cleanup EXIT
R=$work/root
P=/home/nao/bezkick
mkdir -p "$R$(dirname $P)" "$R/tmp"
cp -a "$bundle" "$R$P"
fails=0
fail() { echo "bundle-chroot: FAIL $*"; fails=$((fails + 1)); }
# Nothing but the bundle in the root.
others=$(cd "$R" && find . -mindepth 1 -not -path "./home" -not -path "./home/nao" -not -path "./home/nao/bezkick*" -not -path "./tmp")
[ -z "$others" ] || fail "the root holds more than the bundle: $others"
for p in bezkickd bezkick-lola bezkick-kick; do
    interp=$(patchelf --print-interpreter "$R$P/bin/$p")
    case "$interp" in $P/lib/*) ;; *) fail "$p: ELF interpreter $interp is not in the bundle" ;; esac
    v=$(chroot "$R" "$P/bin/$p" --version 2>&1); rc=$?
    [ $rc -eq 0 ] && [[ "$v" == "$p "* ]] || fail "$p --version in the chroot: exit $rc: $v"
    h=$(chroot "$R" "$P/bin/$p" --help 2>&1); rc=$?
    [ $rc -eq 0 ] && [[ "$h" == *usage* ]] || fail "$p --help in the chroot: exit $rc: ${h:0:200}"
    echo "bundle-chroot: $p runs in the chroot: $v"
done
# The V6 bridge is LCM only: what its loader maps in the chroot holds no DDS and no C++.
loaded=$(chroot "$R" "$P/lib/ld-linux-x86-64.so.2" --list "$P/bin/bezkick-lola" 2>&1)
case "$loaded" in *libddsc*|*libstdc++*|*iceoryx*) fail "bezkick-lola loads DDS / libstdc++: $loaded" ;; esac
echo "bundle-chroot: bezkick-lola loads $(echo "$loaded" | awk '{print $1}' | xargs -n1 basename | tr '\n' ' ')"
dds=$(timeout 10 chroot "$R" "$P/bin/bezkick-lola" --transport dds --cycles 1 2>&1); rc=$?
[ $rc -ne 0 ] && [[ "$dds" == *"no DDS"* ]] || fail "bezkick-lola --transport dds in the bundle: exit $rc: $dds"
# LoLA SIL through the chrooted programs.
chroot "$R" "$P/bin/bezkickd" --motions "$P/motions" >"$work/bezkickd.log" 2>&1 &
pids+=($!)
sleep 0.3
chroot "$R" "$P/bin/bezkick-lola" --lola-socket /tmp/robocup --wait-firmware 10 \
    --stats-json /tmp/bridge.json >"$work/bridge.log" 2>&1 &
bridge_pid=$!
pids+=($bridge_pid)
"$nao_sim" --scenario kick --realtime --transport lola --lola-socket "$R/tmp/robocup" --seed 7 \
    --ball 0.17,-0.05 --duration 6 --json "$work/sim.json" >"$work/sim.log" 2>&1
sim_rc=$?
kill -TERM "$bridge_pid" 2>/dev/null
for _ in $(seq 50); do kill -0 "$bridge_pid" 2>/dev/null || break; sleep 0.1; done
[ $sim_rc -eq 0 ] || fail "nao_sim exit $sim_rc ($(tail -3 "$work/sim.log"))"
line=$(/usr/bin/python3 - "$work/sim.json" "$R/tmp/bridge.json" <<'PY'
import json, sys
fails = []
try:
    s = json.load(open(sys.argv[1]))
    b = json.load(open(sys.argv[2]))
except (OSError, ValueError) as e:
    print("FAIL no results: %s" % e)
    sys.exit(0)
if s.get("transport") != "lola": fails.append("transport %r" % s.get("transport"))
if s.get("fell"): fails.append("the robot fell")
if s.get("request_result") != 1: fails.append("kick request result %r" % s.get("request_result"))
if not (s.get("ball_distance_m") or 0) > 0.5: fails.append("ball went %r m" % s.get("ball_distance_m"))
if b["commands_received"] < 0.9 * b["frames_published"]: fails.append("%d frames, %d commands" % (b["frames_published"], b["commands_received"]))
if b["malformed_packets"] or b["parse_errors"]: fails.append("bridge saw bad input: %d/%d" % (b["malformed_packets"], b["parse_errors"]))
print(("FAIL " + "; ".join(fails)) if fails else
      "ok: kick through the chrooted bundle: ball %.2f m, max tilt %.1f deg, %d LoLA cycles, %d frames, %d commands"
      % (s["ball_distance_m"], s["max_torso_tilt_deg"], b["cycles"], b["frames_published"], b["commands_received"]))
PY
)
case "$line" in FAIL*) fail "${line#FAIL }"; cat "$work/bridge.log" "$work/bezkickd.log" | tail -20 ;; *) echo "bundle-chroot: $line" ;; esac
if [ $fails -ne 0 ]; then echo "bundle-chroot: FAILED ($fails)"; exit 1; fi
echo "bundle-chroot: passed"
