#!/usr/bin/env bash
# Put together what a Nao V6 needs (docs/robot.md "What to copy"): the V6 builds of bezkickd,
# bezkick-lola and bezkick-kick, the motions, the systemd units, and every shared library they
# load - the C library and the dynamic loader included - as found by ldd on this machine, so
# the bundle runs in a root file system that holds nothing else (make check-nao-bundle). The
# programs get the bundled loader as their ELF interpreter and PREFIX/lib, $ORIGIN/../lib as
# their RPATH (patchelf), so the robot's own glibc version does not matter.
#   tools/nao-bundle.sh OUT_DIR [PREFIX]   (make nao-bundle: build/nao-v6/bundle)
# PREFIX is where the bundle lives on the robot (default /home/nao/bezkick: the interpreter
# path is absolute); from anywhere else run DIR/lib/ld-linux-x86-64.so.2 --library-path DIR/lib
# DIR/bin/PROG.
set -euo pipefail
case "${1:-}" in
"") echo "usage: $0 OUT_DIR [PREFIX]" >&2; exit 2 ;;
--help|-h) echo "usage: $0 OUT_DIR [PREFIX]"; sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 bundle written, 1 a V6 build or patchelf missing (make nao; tools/install-deps.sh), or the glibc check failed, 2 usage"
    exit 0 ;;
--version) echo "nao-bundle.sh 2.0"; exit 0 ;;
-*) echo "nao-bundle.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
esac
out=$1
prefix=${2:-/home/nao/bezkick}
root=$(cd "$(dirname "$0")/.." && pwd)
B=${BUILD:-$root/build}
command -v patchelf >/dev/null || { echo "nao-bundle: patchelf missing (tools/install-deps.sh)" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out/bin" "$out/lib" "$out/motions" "$out/systemd" "$out/robots"
progs=(bezkickd bezkick-lola bezkick-kick)
for p in "${progs[@]}"; do
    [ -x "$B/nao-v6/bin/$p" ] || { echo "nao-bundle: $B/nao-v6/bin/$p missing (make nao)" >&2; exit 1; }
    cp "$B/nao-v6/bin/$p" "$out/bin/"
done
cp "$root"/motions/*.json "$out/motions/"
cp "$root"/firmware/lola/deploy/*.service "$out/systemd/"
cp "$root"/firmware/lola/deploy/robots/* "$out/robots/"
# Every library the programs load, the loader and libc included.
interp=""
for p in "${progs[@]}"; do
    ldd "$B/nao-v6/bin/$p" | awk '$3 ~ /^\// {print $3} $1 ~ /^\// {print $1}'
done | sort -u | while read -r lib; do
    cp -L "$lib" "$out/lib/"
done
interp=$(basename "$(patchelf --print-interpreter "$out/bin/bezkickd")")
[ -f "$out/lib/$interp" ] || { echo "nao-bundle: loader $interp not copied" >&2; exit 1; }
for p in "${progs[@]}"; do
    # PREFIX/lib first: $ORIGIN needs /proc to expand, which a bare root file system lacks.
    patchelf --set-interpreter "$prefix/lib/$interp" --force-rpath --set-rpath "$prefix/lib:\$ORIGIN/../lib" "$out/bin/$p"
done
# A library with its own RUNPATH (libddsc) would look for its dependencies only there.
for l in "$out"/lib/*; do
    [ "$(basename "$l")" = "$interp" ] && continue
    if [ -n "$(patchelf --print-rpath "$l")" ]; then
        patchelf --set-rpath "$prefix/lib" "$l"
    fi
done
# The glibc check over everything in the bundle: the newest GLIBC_ version any program or
# library asks for must be one the bundled libc defines.
need=$(objdump -T "$out"/bin/* "$out"/lib/* 2>/dev/null | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1)
have=$(objdump -p "$out/lib/libc.so.6" | awk '/Version definitions/,0' | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1)
if [ "$(printf '%s\n%s\n' "$need" "$have" | sort -V | tail -1)" != "$have" ]; then
    echo "nao-bundle: the bundle needs $need, its libc.so.6 has only $have" >&2
    exit 1
fi
cat > "$out/README.txt" <<TXT
bezkick for a Nao V6 (docs/robot.md). Copy this directory to $prefix
(scp -r bundle nao@ROBOT:bezkick).
Self-contained: lib/ holds every library the programs load, with this machine's C library
($have, newest symbol used: $need) and its loader lib/$interp, which the programs name as
their ELF interpreter ($prefix/lib/$interp). The robot's own glibc is not used, only its
Linux kernel (3.2 or newer). From another directory DIR:
DIR/lib/$interp --library-path DIR/lib DIR/bin/PROG ARGS.
bin/ programs, motions/ the motion files, robots/ per-robot calibration (docs/robot.md
"Calibration"), systemd/ the units (user units for ~/.config/systemd/user/, one system unit).
TXT
echo "nao-bundle: $out for $prefix ($(ls "$out/lib" | wc -l) libraries with the loader; uses up to $need of its $have)"
