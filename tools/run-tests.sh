#!/usr/bin/env bash
# tools/run-tests.sh [-j N] TEST...  run test programs (cmocka units, the sim's physics tests), N
# at a time (default: the machine's cores), and print each one's output whole, in the order
# given, so a parallel run reads like a serial one. Exits 1 if any program failed (each is
# named: "FAILED: path"). The programs are pure computation (no network, no shared files):
# running them side by side only shortens make check's wall time.
set -u
case "${1:-}" in
--help|-h) echo "usage: $0 [-j N] TEST..."; sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
    echo "  -j N: N programs at a time (default: the cores). --help, --version: this text, the version."
    echo "  exit codes: 0 all passed, 1 a program failed, 2 usage (no program, not executable, bad -j)"
    exit 0 ;;
--version) echo "run-tests.sh 1.0"; exit 0 ;;
-j) [ $# -ge 2 ] || { echo "run-tests.sh: -j needs a number" >&2; exit 2; }; jobs=$2; shift 2 ;;
-*) echo "run-tests.sh: unknown option '$1' (-j N, then the programs; --help)" >&2; exit 2 ;;
*) jobs=$(nproc 2>/dev/null || echo 1) ;;
esac
case "$jobs" in
    ''|*[!0-9]*|0) echo "run-tests.sh: -j wants a positive number, not '$jobs'" >&2; exit 2 ;;
esac
[ $# -gt 0 ] || { echo "usage: tools/run-tests.sh [-j N] TEST..." >&2; exit 2; }
for t in "$@"; do
    [ -x "$t" ] || { echo "run-tests.sh: $t is not an executable test program" >&2; exit 2; }
done

# each program's output and exit status, until they are printed in order
logs=$(mktemp -d "${TMPDIR:-/tmp}/bk-run-tests.XXXXXX")
trap 'rm -rf "$logs"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Program i writes its output to $logs/i.out and its exit status to $logs/i.rc.
i=0
for t in "$@"; do
    printf '%s\0%s\0' "$i" "$t"
    i=$((i + 1))
done | xargs -0 -n 2 -P "$jobs" sh -c '"$2" > "$0/$1.out" 2>&1; echo $? > "$0/$1.rc"' "$logs"

fail=0
i=0
for t in "$@"; do
    echo "== $t"
    cat "$logs/$i.out"
    rc=$(cat "$logs/$i.rc" 2>/dev/null || echo missing)
    if [ "$rc" != 0 ]; then
        echo "FAILED: $t (exit status $rc)"
        fail=1
    fi
    i=$((i + 1))
done
exit $fail
