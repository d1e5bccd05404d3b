#!/bin/sh
# setup.sh - install what tsbrdf needs (Debian 12 packages), build it, and
# run it or its tests. Safe to run again: it installs only what is missing and
# rebuilds only what changed.
#
#   ./setup.sh run ARGS...   build, then run build/tsbrdf ARGS...
#   ./setup.sh test          build with warnings as errors, run the whole suite
#   ./setup.sh deps [PKG...] only install the packages (and the extra
#                            Debian packages PKG: CI's valgrind, clang)
#   ./setup.sh build         only build (into ./build, or $TSB_BUILD_DIR)
set -eu

here=$(cd "$(dirname "$0")" && pwd)
build=${TSB_BUILD_DIR:-"$here/build"}
# python3, python3-venv (ensurepip) and libllvm19: the Mitsuba 3 test
# (tests/io/rgl_mitsuba.py) makes a venv with PyPI's mitsuba, whose
# llvm_ad_rgb variant (its chi2 sampling check) needs libLLVM 19.
packages="cmake make gcc libc6-dev pkg-config libopenexr-dev libcmocka-dev openexr groff-base python3 python3-venv libllvm19"

say() { printf 'setup.sh: %s\n' "$*" >&2; }

deps() {
    missing=""
    for p in $packages; do
        if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
            missing="$missing $p"
        fi
    done
    [ -z "$missing" ] && return 0
    say "installing:$missing"
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null 2>&1 || { say "need root (or sudo) to install:$missing"; exit 1; }
        sudo=sudo
    fi
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >&2
    # shellcheck disable=SC2086
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing >&2
}

build() {
    werror=${1:-OFF}
    cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTSB_WERROR="$werror" >/dev/null
    cmake --build "$build" --parallel "$(nproc 2>/dev/null || echo 2)" >&2
}

cmd=${1:-}
[ $# -gt 0 ] && shift
case "$cmd" in
    deps) packages="$packages $*"; deps ;;
    build) deps; build ;;
    run) deps; build >/dev/null; exec "$build/tsbrdf" "$@" ;;
    test)
        deps
        build ON
        cd "$build" && ctest --output-on-failure --timeout 600 -j "$(nproc 2>/dev/null || echo 2)"
        ;;
    *) say "usage: ./setup.sh run ARGS... | test | deps [PKG...] | build"; exit 2 ;;
esac
