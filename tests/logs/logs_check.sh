#!/usr/bin/env bash
# logs_check.sh - a recorded SIL session in the tools people use (issue 23): the real bezkickd
# and nao_sim kick once over LCM while lcm-logger and `bk_logs.py record` record the bus; then
#   - the live MCAP and the one converted from the lcm-logger log are read back with the mcap
#     library (tests/logs/check_logs.py): topics, JSON Schemas, every sensor frame of the kick,
#     text as strings, receive-time stamps;
#   - `bk_logs.py to-csv` turns the lcm-logger log into nao_sim's trace CSV, whose measured
#     columns must equal nao_sim's own trace frame by frame, and nao_replay renders it;
#   - `bk_logs.py serve` serves the live bus to a Foxglove WebSocket client (the client checks
#     the advertised topics and schemas and receives messages).
# Run inside tools/netns-run.sh.  tests/logs/logs_check.sh BUILD VENV_PY OUTDIR
set -euo pipefail
B=$1 PY=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
            for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
# A 4 MiB socket buffer: with the system's 208 KiB, lcm-logger lost up to 13 of 250 sensor
# frames on a CPU-starved 2-core machine (the kernel drops what its receive thread is late for).
# The recorders before the CPU hogs of a busy machine where the system lets us (root: CI).
hi=(); nice -n -5 true 2>/dev/null && hi=(nice -n -5)
"${hi[@]}" lcm-logger -q --lcm-url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304" "$out/session.lcm" & pids+=($!)
"${hi[@]}" "$PY" tools/bk_logs.py record --out "$out/live.mcap" --seconds 60 > "$out/record.log" 2>&1 & rec=$!
"$B/bin/bezkickd" --motions motions --log-level warn & pids+=($!)
"$PY" tools/bk_logs.py serve --port 18765 --seconds 60 > "$out/serve.log" 2>&1 & srv=$!
"$PY" tests/logs/check_logs.py foxglove ws://127.0.0.1:18765 "$out/foxglove.json" > "$out/client.log" 2>&1 & cli=$!
sleep 2  # the recorders and the Foxglove client are listening
"$B/bin/nao_sim" --scenario kick --ball 0.17,-0.05 --direction 0 --duration 5 --seed 4 \
    --trace "$out/sim.csv" --json "$out/sim.json" 2> "$out/sim.log"
sleep 1.5  # the recorders take the last frames off their sockets (a loaded machine is slow)
cleanup
pids=()
kill -TERM "$rec" "$srv" 2>/dev/null || true
wait "$rec" || { echo "logs_check: bk_logs.py record failed: $(cat "$out/record.log")"; exit 1; }
cat "$out/record.log"
wait "$cli" || { echo "logs_check: the Foxglove client failed:"; cat "$out/client.log" "$out/serve.log"; exit 1; }
wait "$srv" || true
cat "$out/client.log"
"$PY" tools/bk_logs.py from-lcmlog "$out/session.lcm" --out "$out/fromlog.mcap"
"$PY" tools/bk_logs.py to-csv "$out/session.lcm" --out "$out/robot.csv"
"$PY" tests/logs/check_logs.py mcap "$out/live.mcap" "$out/sim.csv"
"$PY" tests/logs/check_logs.py mcap "$out/fromlog.mcap" "$out/sim.csv"
"$PY" tests/logs/check_logs.py csv "$out/robot.csv" "$out/sim.csv"
"$B/bin/nao_replay" --trace "$out/robot.csv" --out "$out/replay" --strip 3 --size 160x120 > "$out/replay.log"
[ -s "$out/replay/strip.png" ] || { echo "logs_check: nao_replay did not render the converted log"; exit 1; }
# bad input: a file that is not an lcm log, a missing one
rc=0; "$PY" tools/bk_logs.py to-csv "$out/sim.csv" --out "$out/x.csv" 2> "$out/bad.txt" || rc=$?
[ $rc -eq 1 ] || { echo "logs_check: to-csv of a CSV: exit $rc, expected 1 ($(cat "$out/bad.txt"))"; exit 1; }
rc=0; "$PY" tools/bk_logs.py from-lcmlog "$out/nope.lcm" --out "$out/x.mcap" 2> "$out/bad.txt" || rc=$?
[ $rc -eq 1 ] || { echo "logs_check: from-lcmlog of a missing file: exit $rc, expected 1"; exit 1; }
echo "logs_check: ok (live and converted MCAP read back with the mcap library, Foxglove WebSocket served, lcm log -> trace CSV = nao_sim's own trace, replayed)"
