#!/bin/sh
# check_symbols.sh LIB: lists the dynamic symbols LIB defines and fails on any whose name
# does not start with ravac_ (the shared library must export the public API only), or if
# a function of the public API (every RAVAC_API declaration of ravac.h) is missing.
set -eu
lib=${1:?usage: sh tests/check_symbols.sh build/libravac.so}
root=$(cd "$(dirname "$0")/.." && pwd)
defined=$(nm -D --defined-only "$lib" | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' | sort)
bad=$(printf '%s\n' "$defined" | grep -v '^ravac_' || true)
echo "exported by $lib:"
printf '  %s\n' $defined
if [ -n "$bad" ]; then
    echo "FAIL: symbols outside the ravac_ namespace:"; printf '  %s\n' $bad
    exit 1
fi
api=$(awk '/^RAVAC_API / && match($0, /ravac_[a-z0-9_]*\(/) {
          print substr($0, RSTART, RLENGTH - 1) }' "$root/ravac.h" | sort -u)
missing=$(printf '%s\n' "$api" | while read -r f; do
    printf '%s\n' "$defined" | grep -qx "$f" || echo "$f"; done)
if [ -n "$missing" ]; then
    echo "FAIL: public functions not exported:"; printf '  %s\n' $missing
    exit 1
fi
echo "ok: $(printf '%s\n' "$defined" | wc -l) symbols, all ravac_, every public function present"
