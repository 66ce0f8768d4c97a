#!/usr/bin/env bash
# Put together what a Nao V6 needs (docs/robot.md "What to copy"): the V6 builds of bezkickd,
# bezkick-lola and bezkick-kick, the motions, the systemd user units and the shared libraries
# they load that are not part of a C runtime (LCM, Cyclone DDS and its dependencies, cJSON,
# glib), as found by ldd on this machine.
#   tools/nao-bundle.sh OUT_DIR        (make nao-bundle: build/nao-v6/bundle)
# The result is copied to /home/nao/bezkick on the robot (scp -r OUT_DIR nao@ROBOT:bezkick).
set -euo pipefail
case "${1:-}" in
"") echo "usage: $0 OUT_DIR" >&2; exit 2 ;;
--help|-h) echo "usage: $0 OUT_DIR"; sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 bundle written, 1 a V6 build missing (make nao), 2 usage"
    exit 0 ;;
--version) echo "nao-bundle.sh 1.0"; exit 0 ;;
-*) echo "nao-bundle.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
esac
out=$1
root=$(cd "$(dirname "$0")/.." && pwd)
B=${BUILD:-$root/build}
rm -rf "$out"
mkdir -p "$out/bin" "$out/lib" "$out/motions" "$out/systemd"
for p in bezkickd bezkick-lola bezkick-kick; do
    [ -x "$B/nao-v6/bin/$p" ] || { echo "nao-bundle: $B/nao-v6/bin/$p missing (make nao)" >&2; exit 1; }
    cp "$B/nao-v6/bin/$p" "$out/bin/"
done
cp "$root"/motions/*.json "$out/motions/"
cp "$root"/firmware/lola/deploy/*.service "$out/systemd/"
# Shared libraries, except the C library the robot has (libc, libm, libpthread, ld.so).
for p in "$out"/bin/*; do
    ldd "$p" | awk '$3 ~ /^\// {print $3}'
done | sort -u | while read -r lib; do
    case "$(basename "$lib")" in
    libc.so*|libm.so*|libpthread.so*|libdl.so*|librt.so*|ld-linux*) ;;
    *) cp -L "$lib" "$out/lib/" ;;
    esac
done
glibc=$(objdump -T "$out"/bin/* | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1)
cat > "$out/README.txt" <<TXT
bezkick for a Nao V6 (docs/robot.md). Copy this directory to /home/nao/bezkick.
Needs the robot's C library at ${glibc#GLIBC_} or newer (check: ldd --version on the robot).
bin/ programs, lib/ their shared libraries (LD_LIBRARY_PATH=\$HOME/bezkick/lib),
motions/ the motion files, systemd/ user units for ~/.config/systemd/user/.
TXT
echo "nao-bundle: $out ($(ls "$out/lib" | wc -l) libraries; needs ${glibc})"
