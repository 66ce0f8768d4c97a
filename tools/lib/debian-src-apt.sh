# debian-src-apt.sh - sourced by tools/fetch-*-source.sh: apt with a private configuration that
# knows Debian 12's source packages (a deb-src entry in a temporary directory; the machine's apt
# sources and lists are not touched), for fetching a source package's files by checksum.
#   debian_src_apt_init TMPDIR   fills the array APT with apt-get's -o options for TMPDIR and
#                                runs `apt-get update` on that private list
debian_src_apt_init() {
    local tmp=$1
    mkdir -p "$tmp/lists/partial" "$tmp/cache/archives/partial" "$tmp/sources"
    cat > "$tmp/sources/debian-src.sources" <<SRC
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    APT=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$tmp/sources"
         -o "Dir::State::Lists=$tmp/lists" -o "Dir::Cache=$tmp/cache" -o "Debug::NoLocking=1"
         -o "APT::Sandbox::User=root")
    apt-get "${APT[@]}" -q update >/dev/null
}
