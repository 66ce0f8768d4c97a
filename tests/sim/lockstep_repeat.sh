#!/usr/bin/env bash
# Lockstep determinism: nao_sim runs twice with the same seed against a firmware and must write
# the same outcome (every key but the wall-clock ones: wall_seconds, realtime_factor,
# outside_physics_share, firmware_wait_share) and byte-identical traces; another seed must change the trace.
# Run inside tools/netns-run.sh (loopback only).
#   tests/sim/lockstep_repeat.sh NAO_SIM FIRMWARE_CMD OUTDIR [kick]
# FIRMWARE_CMD is started (word-split) with --transport T appended, once per run. With "kick",
# only the kick scenario is repeated (the real firmware's run).
set -euo pipefail
sim=$1 fw=$2 out=$3 only=${4:-}
mkdir -p "$out"
fail=0

run() {  # run NAME TRANSPORT NAO_SIM_ARGS...
    local name=$1 tr=$2
    shift 2
    $fw --transport "$tr" >"$out/$name.fw.log" 2>&1 &
    local fwpid=$!
    sleep 0.3
    local rc=0
    "$sim" --transport "$tr" --lockstep --json "$out/$name.json" --trace "$out/$name.csv" "$@" \
        2>"$out/$name.log" || rc=$?
    # exit 3: the request was refused (stand_responder takes no kick): an outcome, compared too
    if [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ]; then
        echo "FAIL $name: nao_sim failed (exit $rc):"; cat "$out/$name.log"; fail=1
    fi
    kill "$fwpid" 2>/dev/null || true
    wait "$fwpid" 2>/dev/null || true
}
outcome() { grep -v -E '"(wall_seconds|realtime_factor|outside_physics_share|firmware_wait_share)"' "$1"; }
same() {  # same A B WHAT
    if cmp -s <(outcome "$out/$1.json") <(outcome "$out/$2.json") && cmp -s "$out/$1.csv" "$out/$2.csv"; then
        echo "ok   $3: outcome and trace identical"
    else
        echo "FAIL $3: runs differ"; diff <(outcome "$out/$1.json") <(outcome "$out/$2.json") | head -20; fail=1
    fi
}

if [ "$only" = kick ]; then
    run kick_a lcm --scenario kick --seed 11 --ball 0.17,-0.05
    run kick_b lcm --scenario kick --seed 11 --ball 0.17,-0.05
    same kick_a kick_b "kick under the firmware, seed 11 twice"
    exit $fail
fi
for tr in lcm dds; do
    run "stand_${tr}_a" "$tr" --scenario stand --duration 3 --seed 7
    run "stand_${tr}_b" "$tr" --scenario stand --duration 3 --seed 7
    same "stand_${tr}_a" "stand_${tr}_b" "stand over $tr, seed 7 twice"
done
run kick_a lcm --scenario kick --duration 3 --seed 11 --ball 0.16,-0.05
run kick_b lcm --scenario kick --duration 3 --seed 11 --ball 0.16,-0.05
same kick_a kick_b "kick scenario over lcm, seed 11 twice"
run stand_seed8 lcm --scenario stand --duration 3 --seed 8
if cmp -s "$out/stand_lcm_a.csv" "$out/stand_seed8.csv"; then
    echo "FAIL another seed gives the same trace (noise not seeded?)"; fail=1
else
    echo "ok   seed 8 differs from seed 7"
fi
for f in "$out"/stand_lcm_a.json; do
    frames=$(grep '"frames"' "$f" | tr -dc 0-9)
    if [ "$frames" != 150 ]; then echo "FAIL 3 s should be 150 frames, got $frames"; fail=1; fi
done
exit $fail
