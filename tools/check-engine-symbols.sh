#!/usr/bin/env bash
# Prove that the engine libraries reference no allocator, no stdio and no double-precision
# libm routine (the float build may use the ...f routines only). Usage: check-engine-symbols.sh LIB.a...
set -euo pipefail
case "${1:-}" in
--help|-h) sed -n '2,3p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 clean, 1 a forbidden symbol, 2 usage or no such library"
    exit 0 ;;
--version) echo "check-engine-symbols.sh 1.0"; exit 0 ;;
"") echo "usage: $0 LIB.a..." >&2; exit 2 ;;
-*) echo "check-engine-symbols.sh: unknown option '$1'" >&2; exit 2 ;;
esac
forbidden='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|printf|fprintf|sprintf|snprintf|vprintf|vfprintf|puts|fputs|putchar|fopen|fclose|fread|fwrite|fgets|open|read|write|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|exp|exp2|expm1|log|log2|log10|log1p|pow|sqrt|cbrt|hypot|fabs|floor|ceil|round|lround|trunc|fmod|remainder|modf|frexp|ldexp|sincos|fmin|fmax|nearbyint|rint)$'
status=0
for lib in "$@"; do
    [ -f "$lib" ] || { echo "check-engine-symbols: $lib: no such library" >&2; exit 2; }
    # nm -u lists the undefined (referenced) symbols; strip any @GLIBC version suffix.
    bad=$(nm -u "$lib" | awk '{print $NF}' | sed 's/@.*//' | grep -E "$forbidden" | sort -u || true)
    if [ -n "$bad" ]; then
        echo "check-engine-symbols: $lib references forbidden symbols:" $bad >&2
        status=1
    else
        echo "check-engine-symbols: $lib: ok ($(nm -u "$lib" | awk '{print $NF}' | sort -u | tr '\n' ' '))"
    fi
done
exit $status
