#!/usr/bin/env bash
# Fetch LCM 1.3.1's upstream sources as Debian 12 ships them (the source package lcm
# 1.3.1+repack1-3, its .orig tarball) for the 32-bit (Nao V3-V5) LCM build, mk/runtime_v5.mk.
#   tools/fetch-lcm-source.sh DEST_FILE
# Uses apt with a private configuration (a deb-src entry for Debian 12 in a temporary
# directory; the machine's apt sources are not touched) to learn the tarball's URL, downloads it
# with apt's own helper and checks the SHA-256 that Debian's .dsc lists. A file already at
# DEST_FILE with the right checksum is kept.
set -euo pipefail
case "${1:-}" in
"") echo "usage: $0 DEST_FILE" >&2; exit 2 ;;
--help|-h) echo "usage: $0 DEST_FILE"; sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 fetched (or already there), 1 not found or download failed, 2 usage"
    exit 0 ;;
--version) echo "fetch-lcm-source.sh 1.0 (lcm 1.3.1+repack1)"; exit 0 ;;
-*) echo "fetch-lcm-source.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
esac
dest=$1
SHA256=abf293e54aff3d073cb4f9d4d5a261eab0e5ffea02e13fd601715c11612b85e8
NAME=lcm_1.3.1+repack1.orig.tar.gz
if [ -f "$dest" ] && echo "$SHA256  $dest" | sha256sum -c --quiet 2>/dev/null; then exit 0; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "fetch-lcm-source: looking up Debian's source package lcm" >&2
# shellcheck source=lib/debian-src-apt.sh
. "$(dirname "$0")/lib/debian-src-apt.sh"
debian_src_apt_init "$tmp"
uri=$(apt-get "${APT[@]}" source --print-uris lcm=1.3.1+repack1-3 2>/dev/null | tr -d "'" | awk -v n="$NAME" '$2 == n {print $1}')
[ -n "$uri" ] || { echo "fetch-lcm-source: Debian's index does not list $NAME" >&2; exit 1; }
/usr/lib/apt/apt-helper download-file "$uri" "$tmp/$NAME" "SHA256:$SHA256" >&2
mkdir -p "$(dirname "$dest")"
mv "$tmp/$NAME" "$dest"
echo "fetch-lcm-source: $dest (sha256 $SHA256)" >&2
