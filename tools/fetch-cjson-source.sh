#!/usr/bin/env bash
# Fetch cJSON 1.7.15 as Debian 12 ships it (source package cjson 1.7.15-1+deb12u4: the upstream
# tarball with Debian's security patches applied) for the WebAssembly build of the motion
# loader (mk/designer.mk): Debian's libcjson-dev has no wasm build, and a copy in the tree
# would be copied code.
#   tools/fetch-cjson-source.sh DEST_DIR     leaves DEST_DIR/cJSON.c and DEST_DIR/cjson/cJSON.h
# Uses apt with a private configuration (a deb-src entry for Debian 12 in a temporary
# directory; the machine's apt sources are not touched) to learn the URLs, downloads the .dsc,
# the .orig tarball and the Debian patches with apt's own helper, checks the SHA-256 of each
# against the values below and unpacks them with dpkg-source (which applies the patches and
# checks the tarballs against the .dsc once more). A DEST_DIR that already holds the unpacked
# files of this version is kept.
set -euo pipefail
case "${1:-}" in
"") echo "usage: $0 DEST_DIR" >&2; exit 2 ;;
--help|-h) echo "usage: $0 DEST_DIR"; sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 fetched (or already there), 1 not found, download or checksum failed, 2 usage"
    exit 0 ;;
--version) echo "fetch-cjson-source.sh 1.0 (cjson 1.7.15-1+deb12u4)"; exit 0 ;;
-*) echo "fetch-cjson-source.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
esac
dest=$1
VERSION=1.7.15-1+deb12u4
declare -A SHA256=(
  [cjson_1.7.15-1+deb12u4.dsc]=764c2de141d680f4fb4cada30c526dacaa30ead061b9b9c34f2b81e2df0f8439
  [cjson_1.7.15.orig.tar.gz]=5308fd4bd90cef7aa060558514de6a1a4a0819974a26e6ed13973c5f624c24b2
  [cjson_1.7.15-1+deb12u4.debian.tar.xz]=afd19a970966cf534ff1e9ec077d710a5e7e78eb4ec9b499c8bdc32e55da12cb
)
if [ -f "$dest/cJSON.c" ] && [ -f "$dest/cjson/cJSON.h" ] && [ "$(cat "$dest/.version" 2>/dev/null)" = "$VERSION" ]; then
    exit 0
fi
command -v dpkg-source >/dev/null || { echo "fetch-cjson-source: dpkg-source missing (apt-get install dpkg-dev)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/dl"
echo "fetch-cjson-source: looking up Debian's source package cjson $VERSION" >&2
# shellcheck source=lib/debian-src-apt.sh
. "$(dirname "$0")/lib/debian-src-apt.sh"
debian_src_apt_init "$tmp"
uris=$(apt-get "${APT[@]}" source --print-uris "cjson=$VERSION" 2>/dev/null | tr -d "'" | awk '$1 ~ /^http/ {print $1, $2}')
for name in "${!SHA256[@]}"; do
    uri=$(awk -v n="$name" '$2 == n {print $1}' <<<"$uris")
    [ -n "$uri" ] || { echo "fetch-cjson-source: Debian's index does not list $name" >&2; exit 1; }
    /usr/lib/apt/apt-helper download-file "$uri" "$tmp/dl/$name" "SHA256:${SHA256[$name]}" >&2
done
# --no-check: the .dsc's OpenPGP signature is not checked (no keyring for it here); its
# SHA-256 above is, and dpkg-source checks the tarballs against it.
(cd "$tmp/dl" && dpkg-source --no-check -x "cjson_$VERSION.dsc" src >/dev/null)
mkdir -p "$dest"
mkdir -p "$dest/cjson"
cp "$tmp/dl/src/cJSON.c" "$tmp/dl/src/LICENSE" "$dest/"
cp "$tmp/dl/src/cJSON.h" "$dest/cjson/"
echo "$VERSION" > "$dest/.version"
echo "fetch-cjson-source: $dest/cJSON.c (cjson $VERSION, Debian patches applied)" >&2
