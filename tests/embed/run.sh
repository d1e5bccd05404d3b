#!/bin/sh
# run.sh - the install_embed test: install a build of tsbrdf into a fresh
# prefix, move that prefix (the tree must be relocatable), build consumer.c
# against it with pkg-config (shared and static) and with find_package
# (tests/embed/CMakeLists.txt), and check that every build prints, byte for
# byte, what the installed `tsbrdf eval` prints. Also checks that the
# header, both libraries, the program, the pkg-config file, the CMake
# package and the man pages are in place, and builds and runs the
# README's embedding example (f). Writes only under a temporary
# directory, which it removes.
#
#   sh run.sh BUILD_DIR [CC [PKG_CONFIG [CMAKE [CONFIG]]]]
set -eu

build=$1
cc=${2:-cc}
pkgconfig=${3:-pkg-config}
cmake=${4:-cmake}
config=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)

fail() {
    printf 'install_embed: %s\n' "$*" >&2
    exit 1
}
# Runs a command quietly; on failure shows what it printed.
quiet() {
    if ! "$@" >"$tmp/log" 2>&1; then
        cat "$tmp/log" >&2
        fail "failed: $*"
    fi
}

command -v "$pkgconfig" >/dev/null 2>&1 ||
    fail "pkg-config not found ('$pkgconfig'); install it (setup.sh does: apt-get install pkg-config)"
command -v "$cc" >/dev/null 2>&1 || fail "C compiler not found: $cc"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/tsbrdf-embed.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM

# (a) Install, then move the tree: nothing may remember where it was put.
quiet "$cmake" --install "$build" --prefix "$tmp/staged" ${config:+--config "$config"}
mv "$tmp/staged" "$tmp/prefix"
prefix=$tmp/prefix

# (e) What must be in place. libdir is lib or lib/<multiarch>.
pc=$(find "$prefix" -name tsbrdf.pc -path '*/pkgconfig/*')
[ -n "$pc" ] || fail "no tsbrdf.pc installed under lib*/pkgconfig"
libdir=$(dirname "$(dirname "$pc")")
for f in include/tsbrdf.h bin/tsbrdf; do
    [ -f "$prefix/$f" ] || fail "not installed: $f"
done
cmp -s "$source_dir/include/tsbrdf.h" "$prefix/include/tsbrdf.h" ||
    fail "installed tsbrdf.h differs from include/tsbrdf.h"
for f in libtsbrdf.a libtsbrdf.so cmake/tsbrdf/tsbrdfConfig.cmake \
    cmake/tsbrdf/tsbrdfConfigVersion.cmake cmake/tsbrdf/tsbrdfTargets.cmake; do
    [ -e "$libdir/$f" ] || fail "not installed: ${libdir#"$prefix"/}/$f"
done
for page in "$source_dir"/man/*.[13]; do
    [ -f "$page" ] || continue
    name=$(basename "$page")
    section=${name##*.}
    found=$(find "$prefix" -path "*/man/man$section/$name")
    [ -n "$found" ] || fail "man page not installed: man$section/$name"
    cmp -s "$page" "$found" || fail "installed $name differs from man/$name"
done

if command -v readelf >/dev/null 2>&1; then
    needs_libtsbrdf() { readelf -d "$1" | grep -q 'NEEDED.*libtsbrdf'; }
else
    needs_libtsbrdf() { [ "$2" = yes ]; } # cannot tell: assume as expected
fi
needs_libtsbrdf "$prefix/bin/tsbrdf" no &&
    fail "the installed program needs libtsbrdf.so (it should link the static library)"

# (b) pkg-config, the shared library (found at run time through the rpath)
# and the static one (--static adds OpenEXR, OpenMP and libm).
PKG_CONFIG_PATH=$libdir/pkgconfig
export PKG_CONFIG_PATH
[ -f "$("$pkgconfig" --variable=includedir tsbrdf)/tsbrdf.h" ] ||
    fail "pkg-config's includedir has no tsbrdf.h: $("$pkgconfig" --variable=includedir tsbrdf)"
cflags=$("$pkgconfig" --cflags tsbrdf) || fail "pkg-config --cflags tsbrdf failed"
libs=$("$pkgconfig" --libs tsbrdf) || fail "pkg-config --libs tsbrdf failed"
static_libs=""
for word in $("$pkgconfig" --static --libs tsbrdf); do
    [ "$word" = -ltsbrdf ] && word=$libdir/libtsbrdf.a # not the .so beside it
    static_libs="$static_libs $word"
done
# shellcheck disable=SC2086
quiet "$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$tmp/consumer_pc" \
    "$here/consumer.c" $cflags $libs -Wl,-rpath,"$libdir"
# shellcheck disable=SC2086
quiet "$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$tmp/consumer_pc_static" \
    "$here/consumer.c" $cflags $static_libs
# (f) The README's embedding example, from its first line to the closing
# brace of main (indented by four spaces there), built like consumer.c
# with pkg-config, shared and static: each must print the line the README
# shows after it, and that line must be what the installed `tsbrdf eval`
# prints.
awk '/^    \/\* gold\.c - /{on = 1} on {print} on && /^    }$/ {exit}' \
    "$source_dir/README.md" | sed 's/^    //' >"$tmp/gold.c"
[ -s "$tmp/gold.c" ] || fail "README.md has no embedding example (gold.c)"
readme_says=$(sed -n '/^    \$ cc -o gold gold\.c/{n;s/^    //;p;q}' "$source_dir/README.md")
"$prefix/bin/tsbrdf" eval --material gold 30 30 0 >"$tmp/expected" ||
    fail "installed tsbrdf eval --material gold 30 30 0 failed"
[ "$readme_says" = "$(cat "$tmp/expected")" ] ||
    fail "README.md says gold.c prints '$readme_says', tsbrdf eval prints '$(cat "$tmp/expected")'"
# shellcheck disable=SC2086
quiet "$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$tmp/gold" \
    "$tmp/gold.c" $cflags $libs -Wl,-rpath,"$libdir"
# shellcheck disable=SC2086
quiet "$cc" -std=c99 -Wall -Wextra -pedantic -Werror -o "$tmp/gold_static" \
    "$tmp/gold.c" $cflags $static_libs
for exe in gold gold_static; do
    "$tmp/$exe" >"$tmp/got" || fail "README.md's gold.c ($exe) failed"
    cmp -s "$tmp/expected" "$tmp/got" ||
        fail "README.md's gold.c ($exe) printed '$(cat "$tmp/got")', tsbrdf eval printed '$(cat "$tmp/expected")'"
done

needs_libtsbrdf "$tmp/consumer_pc" yes ||
    fail "consumer built with pkg-config --libs does not use libtsbrdf.so"
needs_libtsbrdf "$tmp/consumer_pc_static" no &&
    fail "consumer built with pkg-config --static still needs libtsbrdf.so"

# (c) find_package(tsbrdf), from the moved prefix and nowhere else.
quiet "$cmake" -S "$here" -B "$tmp/cmake" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
found=$(sed -n 's/^tsbrdf_DIR:[A-Z]*=//p' "$tmp/cmake/CMakeCache.txt")
[ "$found" = "$libdir/cmake/tsbrdf" ] ||
    fail "find_package(tsbrdf) found '$found', not $libdir/cmake/tsbrdf"
quiet "$cmake" --build "$tmp/cmake"
needs_libtsbrdf "$tmp/cmake/consumer" yes ||
    fail "consumer linked to tsbrdf::tsbrdf does not use libtsbrdf.so"
needs_libtsbrdf "$tmp/cmake/consumer_static" no &&
    fail "consumer linked to tsbrdf::tsbrdf_static needs libtsbrdf.so"

# (d) Every build against the installed program, byte for byte: the default
# material and two presets, on the specular side, in the plane and out of
# it, at grazing and exactly 90 degrees, and below the horizon.
count=0
for material in "" paper-fig8 gold; do
    for triple in "45 50 0" "30 60 180" "0 0 0" "10 20 45" "75 85 0" \
        "60 90 0" "89.5 89 -90" "95 10 0" "30 -120 30"; do
        # shellcheck disable=SC2086
        set -- ${material:+--material "$material"} $triple
        "$prefix/bin/tsbrdf" eval "$@" >"$tmp/expected" ||
            fail "installed tsbrdf eval $* failed"
        for exe in consumer_pc consumer_pc_static cmake/consumer cmake/consumer_static; do
            "$tmp/$exe" "$@" >"$tmp/got" || fail "$exe $* failed"
            cmp -s "$tmp/expected" "$tmp/got" ||
                fail "$exe $*: printed '$(cat "$tmp/got")', tsbrdf eval printed '$(cat "$tmp/expected")'"
        done
        count=$((count + 1))
    done
done
printf 'install_embed: %d angle triples, 4 consumer builds (pkg-config shared and static, find_package shared and static) agree with the installed tsbrdf eval\n' "$count"
