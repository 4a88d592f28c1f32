#!/bin/sh
# test_bench.sh - checks the evaluation harness ravac-bench on data it makes itself.
#
#   sh tests/test_bench.sh build
#
# Writes the demo pair (build/ravac-make-pair) into a temporary data directory with a suite of
# one pair (the creature onto itself, identity truth), and runs ravac-bench on it plain, with
# --crop and with --crop and --renumber: the cut target has fewer vertices, its cut vertices
# count as without counterpart, and a crop of a shape onto itself keeps most of the rest;
# --crop-radius and --crop-scale set the cut's radius and scale.
# Prints one line per check and a last line "harness checks: N passed, N failed"; exits 1 if
# any check failed.

b=$1
if [ -z "$b" ] || [ ! -x "$b/ravac-bench" ] || [ ! -x "$b/ravac-make-pair" ]; then
    echo "usage: sh tests/test_bench.sh BUILD_DIR (with ravac-bench and ravac-make-pair)" >&2
    exit 2
fi
check=bench
. "$(dirname "$0")/check_common.sh" # $tmp, pass NAME, fail NAME WHY

mkdir -p "$tmp/data/meshes" "$tmp/data/pairs"
"$b/ravac-make-pair" "$tmp/data/meshes" >/dev/null || { echo "FAIL ravac-make-pair"; exit 1; }
printf 'source\ttarget\ttruth\nmeshes/creature.obj\tmeshes/creature.obj\tidentity\n' \
    >"$tmp/data/pairs/self.tsv"

# column NAME FILE: the value of column NAME in the first data row of the TSV FILE.
column() {
    awk -F '\t' -v name="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i }
                              NR == 2 { print $c }' "$2"
}

# bench TAG ARGS...: one run into $tmp/TAG.tsv; fails TAG when it does not exit 0.
bench() {
    tag=$1
    shift
    if "$b/ravac-bench" --data "$tmp/data" --suite self --quiet --tsv "$tmp/$tag.tsv" "$@" \
        >"$tmp/$tag.out" 2>&1; then
        pass "$tag: exits 0"
    else
        fail "$tag" "exit status $? ($(tail -n 1 "$tmp/$tag.out"))"
    fi
}

bench plain
bench crop --crop 3
bench crop-renumber --crop 3 --renumber 5
n=$(column n_tgt "$tmp/plain.tsv")
[ -n "$n" ] && pass "plain: a pair ran" || fail plain "no n_tgt in the TSV"
case "$(column false "$tmp/plain.tsv")" in
    "" | NaN | nan) pass "plain: no false matches measured (every vertex has a counterpart)" ;;
    *)
    fail plain "false matches measured on a pair without cut vertices: '$(column false "$tmp/plain.tsv")'" ;;
esac
cut=""
for tag in crop crop-renumber; do
    vs=$(awk -F '\t' 'NR > 1 && $2 == "meshes/creature.obj" { print $3 }' "$tmp/$tag.tsv.shapes.tsv")
    vt=$(awk -F '\t' 'NR > 1 && $2 == "meshes/creature.obj (cut)" { print $3 }' "$tmp/$tag.tsv.shapes.tsv")
    if [ -n "$vs" ] && [ -n "$vt" ] && [ "$vt" -lt "$vs" ]; then
        pass "$tag: the target is cut ($vt of $vs vertices)"
        cut="$cut $vt"
    else
        fail "$tag" "no cut target in the shapes TSV (source '$vs', cut '$vt')"
    fi
    f=$(column false "$tmp/$tag.tsv") c=$(column coverage "$tmp/$tag.tsv")
    if awk -v f="$f" -v c="$c" 'BEGIN { exit !(f != "" && c != "" && f + 0 <= 0.5 && c + 0 >= 0.5) }'; then
        pass "$tag: false matches $f, coverage $c measured on the cut vertices"
    else
        fail "$tag" "false matches '$f', coverage '$c'"
    fi
done
set -- $cut
[ "$#" -eq 2 ] && [ "$1" = "$2" ] && pass "crop-renumber: the same cut as without --renumber" ||
    fail crop-renumber "cut vertex counts '$cut'"

# --crop-radius and --crop-scale fix what --crop draws: a larger radius keeps fewer vertices,
# and the cut target's diameter follows the scale (a ratio of 4 between two scales).
bench crop-r10 --crop 3 --crop-radius 0.1 --crop-scale 1
bench crop-r30 --crop 3 --crop-radius 0.3 --crop-scale 4
shape_column() { # shape_column NAME TAG: of the cut target in $tmp/TAG.tsv.shapes.tsv
    awk -F '\t' -v name="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i }
        NR > 1 && $2 == "meshes/creature.obj (cut)" { print $c }' "$tmp/$2.tsv.shapes.tsv"
}
v10=$(shape_column vertices crop-r10) v30=$(shape_column vertices crop-r30)
d10=$(shape_column diameter crop-r10) d30=$(shape_column diameter crop-r30)
if [ -n "$v10" ] && [ -n "$v30" ] && [ "$v30" -lt "$v10" ]; then
    pass "crop-radius: 0.3 keeps fewer vertices than 0.1 ($v30 against $v10)"
else
    fail crop-radius "vertices '$v30' (0.3) against '$v10' (0.1)"
fi
if awk -v a="$d10" -v b="$d30" 'BEGIN { exit !(a > 0 && b > 2.5 * a) }'; then
    pass "crop-scale: the target scaled by 4 has diameter $d30 against $d10 at scale 1"
else
    fail crop-scale "diameters '$d30' (scale 4) against '$d10' (scale 1)"
fi

echo "harness checks: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
