#!/usr/bin/env bash
# cli_test.sh - the command-line conventions of every program and tool (issues 13 and 23,
# docs/cli.md):
#   - --version prints bezkick's one version (firmware/engine/bk_version.h) under the
#     program's own name and exits 0;
#   - --help exits 0 and lists --version and the exit codes;
#   - an unknown argument is refused with exit 2 and ONE line on stderr;
#   - one flag per concept: the old spellings (--target-angle, --mirror) are refused with one
#     line naming the new flag; --direction DEG, --foot left|right and --ball X,Y[,Z] are
#     spelled alike everywhere; angles come out in degrees (region's stand_yaw);
#   - bezkickd --max-seconds takes fractions; bezkick-kick without arguments prints its help.
# Environment: BUILD (default build).
set -uo pipefail
# Output is matched from here-strings (grep -q PATTERN <<< "$out") or by a grep that reads it all
# (> /dev/null): with pipefail, `producer | grep -q` fails when grep exits before the producer
# has written everything (SIGPIPE). One check-cli failure under load (bezkick-kick without arguments,
# exit 2) may have been that; its message now prints the output, in case it was not.
B=${BUILD:-build}
V=$(sed -n 's/#define BEZKICK_VERSION "\(.*\)"/\1/p' firmware/engine/bk_version.h)
[ -n "$V" ] || { echo "cli_test: no version in bk_version.h"; exit 1; }
P=/usr/bin/python3
fail=0
n_checked=0
bad() { echo "cli_test: FAIL: $*"; fail=1; }
one_line() { # NAME TEXT: TEXT is exactly one non-empty line
    local lines
    lines=$(printf '%s' "$2" | grep -c '')
    [ "$lines" -eq 1 ] || bad "$1: usage error is $lines lines, expected 1: $(printf '%s' "$2" | head -3 | tr '\n' '|')"
}
check() { # NAME CMD... : --version, --help, --no-such-option
    local name=$1; shift
    local out rc base=${name%.*}
    n_checked=$((n_checked + 1))
    out=$("$@" --version 2>&1); rc=$?
    [ $rc -eq 0 ] || bad "$name --version: exit $rc"
    case "$name" in
    *.sh) grep -qF "$name" <<< "$out" || bad "$name --version: '$out' does not name $name" ;;
    *) grep -qF "$V" <<< "$out" || bad "$name --version: '$out' lacks $V"
       grep -qE "^($name|$base)( |$)" <<< "$out" || bad "$name --version: '$out' does not start with its name" ;;
    esac
    out=$("$@" --help 2>&1); rc=$?
    [ $rc -eq 0 ] && [ -n "$out" ] || bad "$name --help: exit $rc"
    grep -q -- "--version" <<< "$out" || bad "$name --help does not list --version"
    grep -qi "exit codes" <<< "$out" || bad "$name --help does not list the exit codes"
    out=$("$@" --no-such-option 2>&1 >/dev/null); rc=$?
    [ $rc -eq 2 ] || bad "$name --no-such-option: exit $rc, expected 2"
    one_line "$name --no-such-option" "$out"
}
refused() { # DESC NEW CMD...: exit 2, one line on stderr that names NEW
    local desc=$1 new=$2; shift 2
    local out rc=0
    out=$("$@" 2>&1 >/dev/null) || rc=$?
    [ $rc -eq 2 ] || bad "$desc: exit $rc, expected 2"
    one_line "$desc" "$out"
    grep -qF -- "$new" <<< "$out" || bad "$desc: '$out' does not point at $new"
}
progs="bezkickd bezkickd-fixed bezkick-kick bezkick-motion nao_sim nao_replay bench_kinematics bk_fk_dump bezkick-lola"
for b in $progs; do
    [ -x "$B/bin/$b" ] || { bad "$B/bin/$b missing (make all)"; continue; }
    check "$b" "$B/bin/$b"
done
for t in tools/*.py; do check "$(basename "$t")" "$P" "$t"; done
for t in tools/*.sh; do check "$(basename "$t")" "$t"; done
# Every tool runs as itself: a shebang and the exec bit (tools/x.py, not python3 tools/x.py).
for t in tools/*.py tools/*.sh; do
    [ -x "$t" ] || bad "$t is not executable"
    head -1 "$t" | grep -q '^#!' || bad "$t has no shebang"
done

# bezkick-kick without arguments: the help, not a kick.
out=$("$B/bin/bezkick-kick" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "usage: bezkick-kick" <<< "$out" || bad "bezkick-kick without arguments: exit $rc (expected 2 with the help): $(head -c 400 <<< "$out")"
"$B/bin/bezkick-kick" --help | grep "32.5 mm" > /dev/null || bad "bezkick-kick --help: ball radius not 32.5 mm"

# One flag per concept, one unit per quantity.
for b in bezkick-kick bezkick-motion nao_sim; do
    h=$("$B/bin/$b" --help)
    grep -q -- "--direction DEG" <<< "$h" || bad "$b --help: no --direction DEG"
    grep -q -- "--foot left|right" <<< "$h" || bad "$b --help: no --foot left|right"
    grep -q -- "--ball X,Y\[,Z\]" <<< "$h" || bad "$b --help: no --ball X,Y[,Z]"
    grep -qE -- "--(target-angle|mirror)" <<< "$h" && bad "$b --help still lists an old spelling"
done
for t in demo.py sil_run.py fixed_sil.py kick_client.py; do
    "$P" "tools/$t" --help | grep -- "--direction" > /dev/null || bad "$t --help: no --direction"
done
refused "nao_sim --target-angle" "--direction" "$B/bin/nao_sim" --scenario kick --target-angle 10
refused "nao_sim --target-angle (no value)" "--direction" "$B/bin/nao_sim" --target-angle
for t in demo.py sil_run.py fixed_sil.py; do
    refused "$t --target-angle" "--direction" "$P" "tools/$t" --target-angle 10
done
refused "bezkick-motion sample --mirror" "--foot" "$B/bin/bezkick-motion" sample motions/kick_forward.json --mirror
refused "bezkick-motion region --mirror" "--foot" "$B/bin/bezkick-motion" region motions/kick_forward.json --mirror
refused "bezkick-kick --direction-rad (a second unit)" "--direction-rad" "$B/bin/bezkick-kick" --direction-rad 0.3
refused "bezkick-motion unknown command" "unknown command" "$B/bin/bezkick-motion" frobnicate
refused "bezkick-motion bad --ball" "--ball" "$B/bin/bezkick-motion" sample motions/kick_forward.json --ball 1
# --ball X,Y[,Z]: nao_sim takes a Z (its ball lies on the floor, so only the floor's), refuses four.
refused "nao_sim --ball with a Z off the floor" "Z must be" "$B/bin/nao_sim" --scenario kick --ball 0.17,-0.05,-0.5
refused "nao_sim --ball with four numbers" "X,Y[,Z]" "$B/bin/nao_sim" --scenario kick --ball 0.17,-0.05,-0.1925,1
out=$("$B/bin/nao_sim" --scenario kick --ball 0.17,-0.05,-0.1925 --model /nonexistent.xml 2>&1)
grep -q -- "--ball" <<< "$out" && bad "nao_sim refused --ball X,Y,Z on the floor: $out"
# bezkick-motion sample: --ball X,Y is X,Y,-0.1925; --foot right is the authored kick_forward,
# --foot left its mirror.
m=$B/bin/bezkick-motion
cmp -s <("$m" sample motions/kick_forward.json --ball 0.17,-0.05 --direction 10 2>/dev/null) \
       <("$m" sample motions/kick_forward.json --ball 0.17,-0.05,-0.1925 --direction 10 2>/dev/null) ||
    bad "bezkick-motion sample: --ball X,Y differs from X,Y,-0.1925"
cmp -s <("$m" sample motions/kick_forward.json) <("$m" sample motions/kick_forward.json --foot right) ||
    bad "bezkick-motion sample --foot right differs from the authored (right-foot) motion"
cmp -s <("$m" sample motions/kick_forward.json) <("$m" sample motions/kick_forward.json --foot left) &&
    bad "bezkick-motion sample --foot left is not mirrored"
# region: stand_yaw in degrees (the planner turns the standing foot 10-30 % of the target's
# turn: for -30 deg that is 3-9 deg; the same number in rad would be below 0.2).
r=$("$m" region motions/kick_forward.json --direction -30) || bad "region -30: exit $?"
yaw=$(echo "$r" | awk '{for (i = 1; i < NF; ++i) if ($i == "stand_yaw") print $(i + 1)}')
awk -v y="$yaw" 'BEGIN { exit !(y + 0 > 1 && y + 0 < 45) }' || bad "region -30: stand_yaw '$yaw' is not in degrees"
rl=$("$m" region motions/kick_forward.json --direction 30 --foot left)
yawl=$(echo "$rl" | awk '{for (i = 1; i < NF; ++i) if ($i == "stand_yaw") print $(i + 1)}')
awk -v a="$yaw" -v b="$yawl" 'BEGIN { exit !((a + b) * (a + b) < 1e-6) }' ||
    bad "region --foot left +30 (stand_yaw $yawl) is not the mirror of the right foot's -30 ($yaw)"
"$B/bin/bezkick-motion" --help | grep "stand_yaw.*degrees\|in degrees" > /dev/null || bad "bezkick-motion --help: region's stand_yaw unit"
# feet: a motion file whose regions hold kicks with the feet touching fails (exit 1), each such
# kick on a line; tests/data/feet_touch_kick_inside.json is d873ad0's kick_inside (its lift and
# sweep touch the standing foot by up to 24.5 mm at +20..+45 deg).
out=$("$m" feet tests/data/feet_touch_kick_inside.json --foot right --step 15); rc=$?
[ $rc -eq 1 ] || bad "feet on a touching motion: exit $rc (expected 1)"
grep -q "feet touch by" <<< "$out" || bad "feet on a touching motion: no kick listed"
echo "$out" | tail -n 1 | grep -qE "^feet: [1-9][0-9]* kicks over [1-9][0-9]* direction regions: [1-9][0-9]* with the feet touching" ||
    bad "feet: summary line: $(echo "$out" | tail -n 1)"
# region --motion kick where the planner gives the direction to the other foot (outward 30-74.5
# deg): exit 1, the reason naming that foot's motion; the other foot has the region.
out=$("$m" region --motion kick --foot right --direction -60 2>&1 >/dev/null); rc=$?
[ $rc -eq 1 ] || bad "region --motion kick right -60: exit $rc (expected 1: the left foot's)"
grep -q "the left foot kicks it (kick_cross)" <<< "$out" || bad "region --motion kick right -60: reason '$out'"
"$m" region --motion kick --foot left --direction -60 | grep -q "motion kick_cross" ||
    bad "region --motion kick left -60: not kick_cross"
refused "bezkick-motion feet without a motion" "give a FILE" "$m" feet
refused "bezkick-motion feet --step 0" "--step" "$m" feet tests/data/feet_touch_kick_inside.json --step 0

# bezkickd --max-seconds takes fractions (private network namespace: no packet leaves).
for d in bezkickd bezkickd-fixed; do
    t0=$(date +%s.%N)
    rc=0; tools/netns-run.sh "$B/bin/$d" --motions motions --max-seconds 0.4 --log-level error || rc=$?
    t1=$(date +%s.%N)
    [ $rc -eq 0 ] || bad "$d --max-seconds 0.4: exit $rc"
    awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(b - a < 5) }' || bad "$d --max-seconds 0.4 ran $(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}') s"
done
out=$("$B/bin/bezkickd" --max-seconds abc 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] || bad "bezkickd --max-seconds abc: exit $rc"
one_line "bezkickd --max-seconds abc" "$out"

[ $fail -eq 0 ] && echo "cli_test: ok: $n_checked programs and tools: --version ($V) under their own names, --help with --version and exit codes, one-line usage errors; old spellings refused with a pointer; --direction/--foot/--ball alike; degrees out"
exit $fail
