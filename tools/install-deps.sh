#!/usr/bin/env bash
# Install the Debian 12 packages bezkick needs, only those that are missing.
#   tools/install-deps.sh          install what is missing (root), or print the apt-get line
#   tools/install-deps.sh --check  exit 0 when everything is there, 1 otherwise (no changes)
#   tools/install-deps.sh --designer [--check]  the same for the kick designer's packages only
#                                  (mk/designer.mk: emscripten, chromium, node and npm, dpkg-dev)
#   tools/install-deps.sh --help | --version
set -euo pipefail
case "${1:-}" in
--help|-h)
    sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: 0 everything there (or installed), 1 missing (--check) or install failed, 2 usage"
    exit 0 ;;
--version) echo "install-deps.sh 1.0"; exit 0 ;;
""|--check|--designer) ;;
*) echo "install-deps.sh: unknown argument '$1' (--check, --designer, --help, --version)" >&2; exit 2 ;;
esac
designer=0
if [ "${1:-}" = "--designer" ]; then
    designer=1
    shift
    case "${1:-}" in ""|--check) ;; *) echo "install-deps.sh: --designer takes only --check" >&2; exit 2 ;; esac
fi

# amd64 packages: compiler and 32-bit multilib, test framework, wire (LCM, Cyclone DDS),
# JSON, simulator (MuJoCo 2.2 and its sample programs, which ship mujoco-simulate), Eigen,
# the Python used by oracles and tools (python3-venv: the PyPI peers of the foreign-bus
# tests), clang with its runtime (libFuzzer, make fuzz; also the bk_real operator checker),
# valgrind for instruction counts, iproute2 for netns, libfixmath for the Q16.16 build
# (make fixed).
PKGS=(build-essential gcc-multilib g++-multilib pkg-config
      libcmocka-dev libcjson-dev
      liblcm-dev liblcm-bin
      cyclonedds-dev cyclonedds-tools
      libmujoco-dev libmujoco-samples libeigen3-dev
      python3 python3-numpy python3-scipy python3-matplotlib python3-jsonschema
      python3-venv
      clang libclang-rt-14-dev
      valgrind iproute2 util-linux
      libfixmath-dev
      libegl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev  # nao_replay: headless EGL rendering to PNG
      libmsgpack-dev python3-msgpack  # bezkick-lola and nao_sim --transport lola
      python3-pil  # make demo: the kick animation (GIF)
      patchelf)  # make nao-bundle: the V6 bundle names its own loader (tools/nao-bundle.sh)
# i386 packages: the 32-bit (Nao V3-V5) unit tests link cmocka and cJSON; the 32-bit bezkickd
# links glib (for LCM built from source, mk/runtime_v5.mk) and Cyclone DDS; the 32-bit fixed
# build links libfixmath.
PKGS_I386=(libcmocka-dev:i386 libcjson-dev:i386
           libglib2.0-dev:i386 cyclonedds-dev:i386 libfixmath-dev:i386)

# The kick designer (mk/designer.mk, its own list: make all does not need it): Emscripten
# for the WebAssembly build of the engine, Chromium for its browser test, node and npm for the
# front end's packages, dpkg-dev (dpkg-source) for cJSON's Debian source. npm comes with
# nodesource's nodejs, where Debian's npm package would conflict: asked for only when missing.
if [ $designer -eq 1 ]; then
    PKGS=(emscripten node-acorn chromium nodejs dpkg-dev)
    command -v npm >/dev/null 2>&1 || PKGS+=(npm)
    PKGS_I386=()
fi

missing=()
for p in "${PKGS[@]}" "${PKGS_I386[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ "${1:-}" = "--check" ]; then
    if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
    echo "install-deps: missing: ${missing[*]}" >&2
    exit 1
fi

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all packages present"
    exit 0
fi

need_i386=0
for p in "${missing[@]}"; do case "$p" in *:i386) need_i386=1 ;; esac; done

if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: not root; run this once, then make again:" >&2
    if [ $need_i386 -eq 1 ]; then
        echo "  sudo dpkg --add-architecture i386 && sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    else
        echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    fi
    exit 1
fi

if [ $need_i386 -eq 1 ] && ! dpkg --print-foreign-architectures | grep -qx i386; then
    dpkg --add-architecture i386
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
