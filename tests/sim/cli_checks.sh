#!/usr/bin/env bash
# nao_sim's refusals and failures seen from the command line (run inside tools/netns-run.sh):
# a ball overlapping a foot is refused with exit 2 and a message naming
# the problem; bad pendulum rig values and physics options likewise; a real-time run with no firmware fails with
# exit 4 (no firmware heard) and says why, as lockstep does; its JSON gives no ball distance.
#   tests/sim/cli_checks.sh NAO_SIM OUTDIR
set -uo pipefail
sim=$1 out=$2
mkdir -p "$out"
fail=0
expect() {  # expect NAME RC PATTERN ARGS...
    local name=$1 want=$2 pat=$3
    shift 3
    "$sim" "$@" >"$out/$name.out" 2>"$out/$name.err"
    local rc=$?
    if [ "$rc" -eq "$want" ] && grep -q -- "$pat" "$out/$name.err"; then
        echo "ok   $name: exit $rc, '$(grep -m1 -- "$pat" "$out/$name.err" | cut -c1-110)'"
    else
        echo "FAIL $name: exit $rc (want $want), stderr: $(head -c 300 "$out/$name.err")"
        fail=1
    fi
}
expect ball_on_toe 2 "overlaps a foot" --scenario kick --ball 0.12,-0.05
expect ball_under_foot 2 "overlaps a foot" --scenario kick --ball 0.03,0.05
expect rope_too_long 2 "pendulum-rope" --scenario pendulum --pendulum-rope 0.9
expect bob_mass_zero 2 "pendulum-mass" --scenario pendulum --pendulum-mass 0
expect angle_too_big 2 "pendulum-angle" --scenario pendulum --pendulum-angle 120
# issue 20: the physics options refuse what they cannot model
expect backlash_bad 2 "backlash wants" --scenario stand --backlash -1
expect mass_model_bad 2 "mass-model wants v5 or v33" --scenario stand --mass-model v4
expect kp_scale_bad 2 "servo-kp-scale wants" --scenario stand --servo-kp-scale 0
expect kd_scale_bad 2 "servo-kd-scale wants" --scenario stand --servo-kd-scale x
expect sole_friction_bad 2 "sole-friction wants" --scenario stand --sole-friction 0
expect bob_restitution_bad 2 "bob-restitution wants" --scenario pendulum --bob-restitution 1
expect realtime_no_firmware 4 "realtime: no joint command" --scenario stand --realtime --duration 5 --first-timeout 0.5
expect lockstep_no_firmware 4 "lockstep: no joint command" --scenario stand --duration 5 --first-timeout 0.5
# issue 22: no firmware, a kick: exit 4 and no distance (before: exit 0 and 3.0 m for --ball 3,0)
expect kick_no_firmware 4 "no joint command" --scenario kick --ball 3,0 --realtime --duration 3 --first-timeout 0.5 --json "$out/kick_no_fw.json"
if grep -q '"ball_distance_m": null' "$out/kick_no_fw.json" && grep -q '"exit_code": 4' "$out/kick_no_fw.json"; then
    echo "ok   kick_no_firmware: JSON ball_distance_m null, exit_code 4"
else
    echo "FAIL kick_no_firmware: JSON $(grep -E 'ball_distance_m|exit_code' "$out/kick_no_fw.json" | tr -d '\n')"; fail=1
fi
exit $fail
