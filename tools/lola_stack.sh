#!/usr/bin/env bash
# The robot side of the firmware for SIL through LoLA: bezkickd and bezkick-lola together, as
# one "firmware" command for tools/sil_run.py (which starts it, then nao_sim --transport lola).
#   tools/lola_stack.sh SOCKET [bezkick-lola options...]
# Environment: BEZKICKD (default build/bin/bezkickd), BEZKICK_LOLA (build/bin/bezkick-lola),
# BEZKICKD_ARGS (extra bezkickd options), LOLA_LOG_DIR (bridge log + stats; default: none).
# Ends both on SIGTERM / SIGINT, and the other when one of them exits.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
case "${1:-}" in
"") echo "usage: $0 SOCKET [bezkick-lola options...]" >&2; exit 2 ;;
--help|-h) echo "usage: $0 SOCKET [bezkick-lola options...]"; sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 stopped by a signal, 2 usage, else the exit code of the part that ended first"
    exit 0 ;;
--version) echo "lola_stack.sh 1.0"; exit 0 ;;
-*) echo "lola_stack.sh: unknown option '$1' (SOCKET first; --help)" >&2; exit 2 ;;
esac
sock=$1; shift
fw=${BEZKICKD:-$root/build/bin/bezkickd}
br=${BEZKICK_LOLA:-$root/build/bin/bezkick-lola}
extra=()
if [ -n "${LOLA_LOG_DIR:-}" ]; then
    n=$(ls "$LOLA_LOG_DIR"/bridge.*.json 2>/dev/null | wc -l)
    extra=(--stats-json "$LOLA_LOG_DIR/bridge.$n.json" --trace "$LOLA_LOG_DIR/bridge.$n.csv")
fi
# shellcheck disable=SC2086
"$fw" --motions "$root/motions" ${BEZKICKD_ARGS:-} &
fw_pid=$!
# Lockstep runs faster than real time: the bridge's limits count per LoLA frame there
# (--wall-clock-limits off); options after SOCKET override.
"$br" --lola-socket "$sock" --answer-wait-ms 1000 --wait-firmware 10 --wall-clock-limits off "${extra[@]}" "$@" &
br_pid=$!
stop() { kill -TERM "$br_pid" "$fw_pid" 2>/dev/null; wait "$br_pid" "$fw_pid" 2>/dev/null; exit 0; }
trap stop TERM INT HUP
wait -n "$fw_pid" "$br_pid"
rc=$?
kill -TERM "$br_pid" "$fw_pid" 2>/dev/null
wait 2>/dev/null
exit $rc
