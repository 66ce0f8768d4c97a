#!/usr/bin/env bash
# Standing under bezkickd's stand behaviour: 10 s in lockstep, torso tilt below 2 deg, not
# fallen; then the lockstep determinism check again with the real firmware in the loop (a
# kick, same seed twice). Run inside tools/netns-run.sh.
#   tests/sim/stand_bezkickd.sh NAO_SIM BEZKICKD OUTDIR
set -euo pipefail
sim=$1 fw=$2 out=$3
mkdir -p "$out"
fail=0
"$fw" --motions motions --transport lcm >"$out/stand.fw.log" 2>&1 &
fwpid=$!
sleep 0.3
if ! "$sim" --scenario stand --duration 10 --seed 3 --lockstep --json "$out/stand.json" \
    --trace "$out/stand.csv" 2>"$out/stand.log"; then
    echo "FAIL nao_sim stand run failed:"; cat "$out/stand.log" "$out/stand.fw.log"; fail=1
fi
kill "$fwpid" 2>/dev/null || true
wait "$fwpid" 2>/dev/null || true
if [ $fail -eq 0 ]; then
    /usr/bin/python3 - "$out/stand.json" <<'PY' || fail=1
import json, sys
o = json.load(open(sys.argv[1]))
ok = (o["fell"] is False and o["max_torso_tilt_deg"] < 2.0 and o["sim_seconds"] >= 10.0
      and o["frames"] == 500 and o["error"] is None)
print("%s stand 10 s under bezkickd: fell=%s max tilt %.3f deg, %d frames, %.1fx real time"
      % ("ok  " if ok else "FAIL", o["fell"], o["max_torso_tilt_deg"], o["frames"], o["realtime_factor"]))
sys.exit(0 if ok else 1)
PY
fi
tests/sim/lockstep_repeat.sh "$sim" "$fw --motions motions" "$out/repeat" kick || fail=1
exit $fail
