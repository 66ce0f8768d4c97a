#!/usr/bin/env bash
# nao_sim's refusals and failures seen from the command line (run inside tools/netns-run.sh):
# a ball overlapping a foot is refused with exit 2 and a message naming
# the problem; bad pendulum rig values likewise; a real-time run with no firmware fails with
# exit 1 and says why, as lockstep does.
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
expect realtime_no_firmware 1 "realtime: no joint command" --scenario stand --realtime --duration 5 --first-timeout 0.5
expect lockstep_no_firmware 1 "lockstep: no joint command" --scenario stand --duration 5 --first-timeout 0.5
exit $fail
