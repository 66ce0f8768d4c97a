#!/usr/bin/env bash
# fuzz-run.sh run|check NAME... - run the libFuzzer harnesses of fuzz/ (built by mk/fuzz.mk).
#   run    each harness for $FUZZ_SECONDS on build/fuzz/corpus/NAME (seeded from fuzz/corpus/NAME,
#          the loader also from motions/ and the mutation table); prints executions, coverage
#          (edges), features and crashes; crash inputs go to build/fuzz/crashes/NAME/
#   check  replay fuzz/corpus/NAME and fuzz/regressions/NAME once, then a $FUZZ_SECONDS smoke
#          run on a scratch copy; exit 1 on any crash
# Environment: BUILD (default build), FUZZ_SECONDS (default 60), FUZZ_JOBS (default 1).
set -euo pipefail
usage() { echo "usage: $0 run|check NAME...  (loader packet request engine)" >&2; }
case "${1:-}" in
--help|-h) usage 2>&1
    echo "  --help, --version: this text, the version. exit codes: 0 no crash, 1 a crash, 2 usage or a harness missing"
    exit 0 ;;
--version) echo "fuzz-run.sh 1.0"; exit 0 ;;
run|check) mode=$1; shift ;;
*) usage; exit 2 ;;
esac
[ $# -ge 1 ] || { usage; exit 2; }
B=${BUILD:-build}
S=${FUZZ_SECONDS:-60}
case "$S" in ''|*[!0-9]*) echo "fuzz-run.sh: FUZZ_SECONDS must be whole seconds" >&2; exit 2 ;; esac
fail=0
printf '%-8s %6s %12s %10s %7s %7s %7s %s\n' harness mode executions exec/s edges features crashes corpus
for n in "$@"; do
    bin=$B/fuzz/fuzz_$n
    [ -x "$bin" ] || { echo "fuzz-run.sh: $bin missing (make fuzz-build)" >&2; exit 2; }
    args=(-rss_limit_mb=2048 -print_final_stats=1)
    [ "$n" = loader ] && args+=(-dict=fuzz/json.dict -max_len=65536)
    [ "$n" = packet ] && args+=(-max_len=8192)
    crashes=$B/fuzz/crashes/$n
    mkdir -p "$crashes"
    seeds=(fuzz/corpus/$n)
    [ "$n" = loader ] && seeds+=(motions build/bad_motions build/good_motions)
    log=$B/fuzz/$n.$mode.log
    if [ "$mode" = check ]; then
        # every committed input once (corpus and fixed crashes), then a short run
        replay=(fuzz/corpus/$n)
        [ -d fuzz/regressions/$n ] && replay+=(fuzz/regressions/$n)
        if ! "$bin" "${args[@]}" -runs=0 "${replay[@]}" > "$log.replay" 2>&1; then
            echo "fuzz-run.sh: $n: a committed input fails (log: $log.replay)" >&2
            tail -n 30 "$log.replay" >&2
            fail=1
            continue
        fi
        corpus=$(mktemp -d "$B/fuzz/smoke-$n.XXXXXX")
    else
        corpus=$B/fuzz/corpus/$n
        mkdir -p "$corpus"
    fi
    rc=0
    jobs=()
    [ "${FUZZ_JOBS:-1}" -gt 1 ] && jobs=(-fork="$FUZZ_JOBS")
    "$bin" "${args[@]}" "${jobs[@]}" -max_total_time="$S" -artifact_prefix="$crashes/" \
        "$corpus" "${seeds[@]}" > "$log" 2>&1 || rc=$?
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{s+=$2} END {print s+0}')
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | awk '{s+=$2} END {print s+0}')
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | awk '{print $2}')
    ft=$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 | awk '{print $2}')
    ncrash=$(find "$crashes" -type f | wc -l)
    ncorp=$(find "$corpus" -type f | wc -l)
    printf '%-8s %6s %12s %10s %7s %7s %7s %s\n' "$n" "$mode" "${execs:-0}" "${rate:-0}" "${cov:-?}" "${ft:-?}" "$ncrash" "$ncorp"
    echo "$(date -u +%FT%TZ) $n $mode seconds=$S executions=${execs:-0} edges=${cov:-?} features=${ft:-?} crashes=$ncrash corpus=$ncorp" >> "$B/fuzz/summary.txt"
    if [ "$rc" -ne 0 ] || [ "$ncrash" -ne 0 ]; then
        echo "fuzz-run.sh: $n: crash (exit $rc); inputs in $crashes, log $log" >&2
        grep -m 5 -E 'ERROR|runtime error|promise broken' "$log" >&2 || true
        fail=1
    fi
    [ "$mode" = check ] && rm -rf "$corpus"
done
exit $fail
