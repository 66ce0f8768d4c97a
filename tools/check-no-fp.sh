#!/usr/bin/env bash
# Prove that libraries contain no floating-point instruction: no x87 (f...), no SSE/AVX
# scalar or packed arithmetic, conversion or move (...ss/sd/ps/pd, cvt..., any %xmm/%ymm/%zmm
# or %st/%mm operand), and no call to a soft-float helper (__addsf3, __muldf3, ...).
#   check-no-fp.sh LIB.a...                     every member
#   check-no-fp.sh --members a.o,b.o LIB.a...   only these members (the libfixmath objects used)
set -euo pipefail
case "${1:-}" in
--help|-h) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 clean, 1 a floating-point instruction, 2 usage or no such library"
    exit 0 ;;
--version) echo "check-no-fp.sh 1.0"; exit 0 ;;
--members) ;;
-*) echo "check-no-fp.sh: unknown option '$1'" >&2; exit 2 ;;
esac
members=""
if [ "${1:-}" = "--members" ]; then members=${2:-}; shift 2 || true; fi
[ $# -ge 1 ] || { echo "usage: check-no-fp.sh [--members a.o,b.o] LIB.a..." >&2; exit 2; }
status=0
for lib in "$@"; do
    [ -f "$lib" ] || { echo "check-no-fp: $lib: no such library" >&2; exit 2; }
    abs=$(realpath "$lib"); tmp=$(mktemp -d)
    ( cd "$tmp" && ar x "$abs" ${members//,/ } )
    n=0; bad=""
    for o in "$tmp"/*.o; do
        # objdump lines: "  addr:\tbytes\tmnemonic operands"; keep the instruction text.
        ins=$(objdump -d --no-show-raw-insn "$o" | awk -F'\t' 'NF >= 2 && $1 ~ /^ *[0-9a-f]+:$/ {print $2}')
        n=$((n + $(printf '%s\n' "$ins" | grep -c . || true)))
        hit=$(printf '%s\n' "$ins" | grep -E '%[xyz]mm|%st|%mm[0-7]|^f[a-z0-9]+ |^f[a-z0-9]+$|^v?cvt|^v?(add|sub|mul|div|sqrt|min|max|mov|ucomi|comi|cmp|and|or|xor|round|rcp|rsqrt)[a-z]*(ss|sd|ps|pd)( |$)|__[a-z]+[sdtx]f[0-9]|__[a-z]+[sdtx]f2' || true)
        sym=$(nm -u "$o" | awk '{print $NF}' | grep -E '^__.*(sf|df|xf|tf)[0-9]?$' || true)
        if [ -n "$hit$sym" ]; then
            bad="$bad $(basename "$o"): $(printf '%s\n' "$hit" "$sym" | grep . | sort -u | head -5 | tr '\n' ';')"
        fi
    done
    rm -rf "$tmp"
    if [ -n "$bad" ]; then
        echo "check-no-fp: $lib has floating-point instructions:$bad" >&2
        status=1
    else
        echo "check-no-fp: $lib: ok ($n instructions${members:+ in $members}, none floating point)"
    fi
done
exit $status
