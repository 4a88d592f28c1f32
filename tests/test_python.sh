#!/bin/sh
# test_python.sh BUILD: the ctypes binding through BUILD/libravac.so. Generates the demo pair,
# runs examples/python/match.py on it and checks that it prints the same extremity and
# dense rows as BUILD/ravac-match (the C path), byte for byte; then checks the binding's
# vertex map, geodesics, error status and cancellation with a short script.
set -eu
build=${1:?usage: sh tests/test_python.sh BUILD}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ravac-python.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
export RAVAC_LIBRARY="$build/libravac.so"
"$build/ravac-make-pair" "$tmp" >/dev/null
a=$tmp/creature.obj b=$tmp/creature-part.obj
python3 "$root/examples/python/match.py" "$a" "$b" --dense >"$tmp/py.tsv" 2>"$tmp/py.err"
"$build/ravac-match" "$a" "$b" --out "$tmp/c.tsv" --quiet
cat "$tmp/py.err"
rows=$(awk -F '\t' '$1 == "extremity"' "$tmp/py.tsv" | wc -l)
if ! cmp -s "$tmp/py.tsv" "$tmp/c.tsv"; then
    echo "FAIL: Python and C outputs differ"; diff "$tmp/py.tsv" "$tmp/c.tsv" | head; exit 1
fi
if [ "$rows" -lt 3 ]; then echo "FAIL: $rows extremity pairs"; exit 1; fi
echo "ok: match.py prints the same $(($(wc -l <"$tmp/py.tsv") - 1)) rows as ravac-match ($rows extremity pairs)"
# the binding's structs must have the C layout: sizes from the compiler and from ctypes
cat >"$tmp/sizes.c" <<'C'
#include <stdio.h>
#include "ravac.h"
int main(void)
{
    printf("%zu %zu %zu %zu %zu %zu %zu\n", sizeof(ravac_mesh_desc), sizeof(ravac_hooks),
           sizeof(ravac_shape_options), sizeof(ravac_match_options), sizeof(ravac_pair),
           sizeof(ravac_extremity), sizeof(ravac_match_stats));
    return 0;
}
C
${CC:-cc} -std=c99 -I"$root" "$tmp/sizes.c" -o "$tmp/sizes"
c_sizes=$("$tmp/sizes")
py_sizes=$(python3 -c "import sys, ctypes; sys.path.insert(0, '$root/examples/python'); import ravac as r
print(*(ctypes.sizeof(t) for t in (r._MeshDesc, r._Hooks, r._ShapeOptions, r._MatchOptions, r.Pair, r.Extremity, r._Stats)))")
if [ "$c_sizes" != "$py_sizes" ]; then
    echo "FAIL: struct sizes differ: C $c_sizes, ctypes $py_sizes"; exit 1
fi
echo "ok: the 7 structs of the binding have the C sizes ($c_sizes)"
python3 - "$root/examples/python" "$a" "$b" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import ravac
a, b = (ravac.Shape(*ravac.load_obj(p)) for p in sys.argv[2:4])
c = ravac.match(a, b)
vmap = c.vertex_map()
assert len(vmap) == a.vertex_count, "vertex map length"
mapped = sum(v is not None for v in vmap)
assert mapped > a.vertex_count // 2, "vertex map covers %d of %d" % (mapped, a.vertex_count)
assert all(v is None or 0 <= v < b.vertex_count for v in vmap)
assert c.stats()["mapped_vertices"] == mapped
assert ravac.match(a, b, flags=ravac.NO_FULL_MAP).vertex_map() is None
d = a.geodesics([0])
assert d[0] == 0.0 and max(d) > 0.0
try:
    ravac.match(a, b, max_tuple=9)
    raise AssertionError("max_tuple 9 was accepted")
except ravac.Error as e:
    assert e.status == 1, e.status  # RAVAC_ERROR_INVALID_ARGUMENT
try:
    ravac.match(a, b, progress=lambda f, stage: stage == "voting")
    raise AssertionError("cancel ignored")
except ravac.Error as e:
    assert e.status == 4, e.status  # RAVAC_ERROR_CANCELLED
try:
    ravac.Shape([0, 0, 0, 1, 0, 0, 2, 0, 0], [0, 1, 2])
    raise AssertionError("a degenerate triangle was accepted")
except ravac.Error as e:
    assert e.status == 2, e.status  # RAVAC_ERROR_INVALID_MESH
print("ok: vertex map (%d of %d mapped), geodesics, statuses and cancellation" % (mapped, a.vertex_count))
PY
