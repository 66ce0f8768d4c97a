#!/usr/bin/env bash
# Speed of the SIL loop: nao_sim in lockstep with bezkickd, a 20 s stand and a kick; prints the
# real-time factor, the share of wall time spent outside mj_step (transport + firmware +
# sensor models) and the load average beside them. Run inside tools/netns-run.sh.
#   tests/sim/bench_sim.sh NAO_SIM "FIRMWARE_CMD" OUTDIR   (FIRMWARE_CMD word-split, + --transport lcm)
set -euo pipefail
sim=$1 fw=$2 out=$3
mkdir -p "$out"
echo "bench-sim: firmware: $fw"
for sc in stand kick; do
    $fw --transport lcm >"$out/$sc.fw.log" 2>&1 &
    fwpid=$!
    sleep 0.3
    args=(--scenario "$sc" --seed 1 --lockstep --json "$out/$sc.json")
    [ "$sc" = stand ] && args+=(--duration 20)
    "$sim" "${args[@]}" 2>"$out/$sc.log" || { cat "$out/$sc.log"; kill $fwpid; exit 1; }
    kill "$fwpid" 2>/dev/null || true
    wait "$fwpid" 2>/dev/null || true
    /usr/bin/python3 - "$out/$sc.json" "$sc" <<'PY'
import json, os, sys
o = json.load(open(sys.argv[1]))
print("bench-sim %-5s: %5d frames, %6.2f s sim in %6.3f s wall: %5.1fx real time, %4.1f %% of wall time outside mj_step (%4.1f %% waiting for the firmware: transport + bezkickd), %4.1f %% of the physics steps in sub-steps; load average %.1f on %d cores (wall figures vary with it)"
      % (sys.argv[2], o["frames"], o["sim_seconds"], o["wall_seconds"], o["realtime_factor"],
         100 * o["outside_physics_share"], 100 * o["firmware_wait_share"],
         100 * o.get("substepped_share", 0.0), os.getloadavg()[0], os.cpu_count() or 1))
PY
done
