#!/bin/sh
# Install check: builds ravac with CMake (tests off), installs it into a temporary prefix,
# then builds tests/consumer against the installed package twice and runs it:
#   (a) CMake: find_package(ravac) with CMAKE_PREFIX_PATH=<prefix>, ravac::ravac_shared
#   (b) pkg-config --cflags --libs ravac, compiled with cc
# and again (c) against the tree of `make install PREFIX=...`.
# Run from anywhere: sh tests/check_install.sh. Needs cmake, cc, pkg-config. Exit 0 = pass.
set -eu

root=$(cd "$(dirname "$0")/.." && pwd)
CC=${CC:-cc}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ravac-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
build=$tmp/build
prefix=$tmp/prefix
jobs=$(nproc 2>/dev/null || echo 2)

for tool in cmake "$CC" pkg-config; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "check_install: $tool not found" >&2
        exit 1
    fi
done

run() {
    echo "+ $*"
    "$@"
}

# quiet LOG COMMAND...: runs COMMAND with its output in $tmp/LOG, shown only on failure.
quiet() {
    log=$tmp/$1
    shift
    echo "+ $*"
    "$@" >"$log" 2>&1 || { cat "$log"; echo "check_install: FAILED: $*" >&2; exit 1; }
}

echo "== configure, build and install ravac into $prefix"
quiet configure.log cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DRAVAC_BUILD_TESTS=OFF -DCMAKE_INSTALL_PREFIX="$prefix"
quiet build.log cmake --build "$build" -j "$jobs"
quiet install.log cmake --install "$build"
(cd "$prefix" && find . -type f -o -type l | sort | sed 's|^\./|  installed: |')

# The library directory CMake chose (lib, lib64 or lib/<multiarch>): where ravac.pc went.
pc=$(find "$prefix" -name ravac.pc -path '*/pkgconfig/*' | head -n 1)
if [ -z "$pc" ]; then
    echo "check_install: ravac.pc not installed" >&2
    exit 1
fi
libdir=$(dirname "$(dirname "$pc")")
echo "== library directory: $libdir"
LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export LD_LIBRARY_PATH
echo "LD_LIBRARY_PATH=$LD_LIBRARY_PATH"

echo "== (a) consumer with CMake find_package(ravac)"
quiet consumer-configure.log cmake -S "$root/tests/consumer" -B "$tmp/consumer-cmake" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix"
quiet consumer-build.log cmake --build "$tmp/consumer-cmake"
run "$tmp/consumer-cmake/ravac-consumer"

echo "== (b) consumer with pkg-config"
PKG_CONFIG_PATH="$libdir/pkgconfig"
export PKG_CONFIG_PATH
flags=$(pkg-config --cflags --libs ravac)
echo "pkg-config --cflags --libs ravac: $flags"
echo "pkg-config --modversion ravac: $(pkg-config --modversion ravac)"
# shellcheck disable=SC2086 # the flags are words
run "$CC" -std=c99 -Wall -Wextra -Wpedantic -Werror "$root/tests/consumer/main.c" $flags \
    -o "$tmp/consumer-pkgconfig"
run "$tmp/consumer-pkgconfig"

echo "== (c) make install PREFIX=...: the same two consumers against that tree"
mprefix=$tmp/make-prefix
quiet make-install.log make -C "$root" --no-print-directory install PREFIX="$mprefix"
(cd "$mprefix" && find . -type f -o -type l | sort | sed 's|^\./|  installed: |')
LD_LIBRARY_PATH="$mprefix/lib:$LD_LIBRARY_PATH"
quiet make-consumer-configure.log cmake -S "$root/tests/consumer" -B "$tmp/make-consumer-cmake" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$mprefix"
quiet make-consumer-build.log cmake --build "$tmp/make-consumer-cmake"
run "$tmp/make-consumer-cmake/ravac-consumer"
PKG_CONFIG_PATH="$mprefix/lib/pkgconfig"
flags=$(pkg-config --cflags --libs ravac)
echo "pkg-config --cflags --libs ravac: $flags"
# shellcheck disable=SC2086 # the flags are words
run "$CC" -std=c99 -Wall -Wextra -Wpedantic -Werror "$root/tests/consumer/main.c" $flags \
    -o "$tmp/make-consumer-pkgconfig"
run "$tmp/make-consumer-pkgconfig"

echo "== install check passed"
