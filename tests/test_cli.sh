#!/bin/sh
# test_cli.sh - checks the command-line tool ravac-match.
#
#   sh tests/test_cli.sh build/ravac-match
#
# Runs the tool on the corpus pair horse0/horse5 (if the corpus is there: $RAVAC_DATA, default
# ../shared/data; otherwise prints "SKIPPED corpus pair") and on small files generated in a
# temporary directory for the error cases. Prints one line per check ("ok NAME" or
# "FAIL NAME: why") and a last line "command-line checks: N passed, N failed" (not the bare form, which is the
# summary line of make test); exits 1 if any check failed.

bin=$1
if [ -z "$bin" ] || [ ! -x "$bin" ]; then
    echo "usage: sh tests/test_cli.sh PATH/TO/ravac-match (got '$bin', not an executable)" >&2
    exit 2
fi
data=${RAVAC_DATA:-../shared/data}
horses=$data/meshes/tosca-lowres

check=cli
. "$(dirname "$0")/check_common.sh" # $tmp, pass NAME, fail NAME WHY

# run ARGS...: runs the tool; exit status in $rc, output in $tmp/out and $tmp/err.
run() {
    "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
    rc=$?
}

# first_err: the first line of stderr, for failure messages.
first_err() { head -n 1 "$tmp/err"; }

# expect NAME STATUS TEXT ARGS...: the tool exits with STATUS, stderr contains TEXT (a fixed
# string; empty: anything), and for STATUS 1 stderr is exactly one line.
expect() {
    name=$1 status=$2 text=$3
    shift 3
    run "$@"
    if [ "$rc" -ne "$status" ]; then
        fail "$name" "exit status $rc, expected $status ($(first_err))"
    elif [ -n "$text" ] && ! grep -qF -- "$text" "$tmp/err"; then
        fail "$name" "stderr does not contain '$text' ($(first_err))"
    elif [ "$status" -eq 1 ] && [ "$(wc -l <"$tmp/err")" -ne 1 ]; then
        fail "$name" "stderr has $(wc -l <"$tmp/err") lines, expected one"
    else
        pass "$name"
    fi
}

# check_tsv NAME FILE: FILE has the header line and at least 3 extremity rows.
check_tsv() {
    header=$(head -n 1 "$2")
    rows=$(awk -F '\t' 'NR > 1 && $1 == "extremity" && NF == 4 && $2 ~ /^[0-9]+$/ &&
                        $3 ~ /^[0-9]+$/ && $4 ~ /^[0-9]+\.[0-9][0-9][0-9][0-9][0-9][0-9]$/' "$2" |
           wc -l)
    if [ "$header" != "$(printf 'kind\tsource\ttarget\tconfidence')" ]; then
        fail "$1" "bad header line '$header'"
    elif [ "$rows" -lt 3 ]; then
        fail "$1" "$rows well-formed extremity rows, expected at least 3"
    else
        pass "$1 ($rows pairs)"
    fi
}

# corpus_checks: horse0 -> horse5 to stdout, the same with --out and --threads 2.
corpus_checks() {
    if [ ! -f "$horses/horse0.obj" ] || [ ! -f "$horses/horse5.obj" ]; then
        echo "SKIPPED corpus pair ($horses/horse0.obj, horse5.obj not found)"
        return
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj"
    if [ "$rc" -ne 0 ]; then
        fail "horse0 -> horse5" "exit status $rc ($(first_err))"
        return
    fi
    check_tsv "horse0 -> horse5 to stdout" "$tmp/out"
    if grep -q '^source: 3400 vertices, [0-9]* extremities; target: .* pairs, [0-9]* dense; sampling ' "$tmp/err"
    then pass "summary line on stderr"
    else fail "summary line on stderr" "got '$(tail -n 1 "$tmp/err")'"
    fi
    cp "$tmp/out" "$tmp/stdout.tsv"
    if awk -F '\t' 'NR > 1 && $1 != "extremity" { bad = 1 } END { exit bad }' "$tmp/stdout.tsv"
    then pass "stdout without --out: the extremity rows only"
    else fail "stdout without --out: the extremity rows only" "other rows on stdout"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --out "$tmp/pairs.tsv" --threads 2 --quiet
    awk -F '\t' 'NR == 1 || $1 == "extremity"' "$tmp/pairs.tsv" >"$tmp/pairs-extremity.tsv"
    if [ "$rc" -ne 0 ]; then fail "--out with --threads 2" "exit status $rc ($(first_err))"
    elif [ -s "$tmp/out" ]; then fail "--out with --threads 2" "output on stdout besides the file"
    elif [ "$(wc -l <"$tmp/err")" -ne 1 ] ||
         ! grep -q '^source: 3400 vertices, .* pairs, [0-9]* dense; sampling ' "$tmp/err"; then
        fail "--out with --threads 2 --quiet" "stderr is not the summary line alone: '$(first_err)'"
    elif ! cmp -s "$tmp/pairs-extremity.tsv" "$tmp/stdout.tsv"; then
        fail "--out with --threads 2" "its extremity rows differ from 1 thread's on stdout"
    else pass "--out with --threads 2 --quiet: the same pairs, no progress, the summary line"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --out - --threads 2 --quiet
    if [ "$rc" -ne 0 ]; then fail "--out -" "exit status $rc ($(first_err))"
    elif ! cmp -s "$tmp/out" "$tmp/pairs.tsv"; then fail "--out -" "stdout differs from --out FILE"
    else pass "--out -: the whole TSV on stdout"
    fi
    dense=$(awk -F '\t' '$1 == "dense"' "$tmp/pairs.tsv" | wc -l)
    if [ "$dense" -ge 50 ]; then pass "dense rows in the TSV ($dense)"
    else fail "dense rows in the TSV" "$dense rows, expected at least 50"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --vertex-map "$tmp/map.txt" --quiet
    lines=$(wc -l <"$tmp/map.txt" 2>/dev/null || echo 0)
    good=$(awk '$0 ~ /^(-1|[0-9]+)$/ && $0 < 3400' "$tmp/map.txt" 2>/dev/null | wc -l)
    mapped=$(awk '$0 != "-1"' "$tmp/map.txt" 2>/dev/null | wc -l)
    if [ "$rc" -ne 0 ]; then fail "--vertex-map" "exit status $rc ($(first_err))"
    elif [ "$lines" -ne 3400 ] || [ "$good" -ne 3400 ]; then
        fail "--vertex-map" "$lines lines, $good well-formed, expected 3400"
    elif [ "$mapped" -lt 2000 ]; then fail "--vertex-map" "only $mapped of 3400 vertices mapped"
    else pass "--vertex-map: one line per source vertex, $mapped mapped"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --ply "$tmp/pic" --png "$tmp/pic.png" --quiet
    pairs=$(awk -F '\t' '$1 == "extremity"' "$tmp/out" | wc -l)
    sig=$(od -An -tx1 -N8 "$tmp/pic.png" 2>/dev/null | tr -d ' \n')
    size=$(od -An -tu1 -j16 -N8 "$tmp/pic.png" 2>/dev/null | awk '{ print $3 * 256 + $4, $7 * 256 + $8 }')
    verts=$(sed -n 's/^element vertex //p' "$tmp/pic-target.ply" 2>/dev/null)
    if [ "$rc" -ne 0 ]; then fail "--ply --png" "exit status $rc ($(first_err))"
    elif [ "$sig" != "89504e470d0a1a0a" ] || [ "$size" != "1200 600" ]; then
        fail "--png" "signature '$sig', size '$size' (expected a 1200 x 600 PNG)"
    elif [ "$verts" != "$((3400 + 42 * pairs))" ]; then
        fail "--ply" "target PLY has '$verts' vertices, expected 3400 + 42 x $pairs spheres"
    else pass "--ply and --png: two PLY files with $pairs spheres each, a 1200 x 600 PNG"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --ablate voting --quiet
    if [ "$rc" -ne 0 ]; then fail "--ablate voting" "exit status $rc ($(first_err))"
    else check_tsv "--ablate voting" "$tmp/out"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --handedness --quiet
    if [ "$rc" -ne 0 ]; then fail "--handedness" "exit status $rc ($(first_err))"
    else check_tsv "--handedness" "$tmp/out"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --numbering-free --quiet
    if [ "$rc" -ne 0 ]; then fail "--numbering-free" "exit status $rc ($(first_err))"
    else check_tsv "--numbering-free" "$tmp/out"
    fi
    run "$horses/horse0.obj" "$horses/horse5.obj" --keep-cut-tips --quiet
    if [ "$rc" -ne 0 ]; then fail "--keep-cut-tips" "exit status $rc ($(first_err))"
    else check_tsv "--keep-cut-tips" "$tmp/out"
    fi
    # --sample-votes changes the votes, so the confidences differ from the default's
    run "$horses/horse0.obj" "$horses/horse5.obj" --quiet
    cp "$tmp/out" "$tmp/out.default"
    run "$horses/horse0.obj" "$horses/horse5.obj" --sample-votes --quiet
    if [ "$rc" -ne 0 ]; then fail "--sample-votes" "exit status $rc ($(first_err))"
    else
        check_tsv "--sample-votes" "$tmp/out"
        if cmp -s "$tmp/out" "$tmp/out.default"; then fail "--sample-votes" "the same output as without it"
        else pass "--sample-votes: not the output without it"
        fi
    fi
}

# make_files: small meshes for the error cases.
make_files() {
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' >"$tmp/tet.obj"
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n' >"$tmp/range.obj"
    printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n' >"$tmp/flat.obj"
    printf 'v 1 2 banana\n\001\002\377 \000 garbage\n' >"$tmp/garbage.obj"
    printf 'this is not a mesh\n' >"$tmp/garbage.off"
}

# error_checks: bad input exits 1 naming the file, bad arguments exit 2.
error_checks() {
    t=$tmp/tet.obj
    expect "missing file" 1 "$tmp/missing.obj" "$tmp/missing.obj" "$t"
    expect "garbage OBJ" 1 "$tmp/garbage.obj: line 1" "$tmp/garbage.obj" "$t"
    expect "garbage OFF as target" 1 "$tmp/garbage.off" "$t" "$tmp/garbage.off"
    expect "OBJ index out of range" 1 "$tmp/range.obj: line 5" "$tmp/range.obj" "$t"
    expect "unknown extension" 1 "$tmp/mesh.stl" "$tmp/mesh.stl" "$t"
    expect "mesh ravac refuses" 1 "$tmp/flat.obj: invalid mesh" "$tmp/flat.obj" "$t"
    expect "too few extremities" 1 "$t: only" "$t" "$t"
    expect "--out in a missing directory" 1 "$tmp/nodir/p.tsv: cannot create" \
        "$t" "$t" --out "$tmp/nodir/p.tsv"
    expect "--out onto an input mesh" 1 "overwrite an input mesh" "$t" "$t" --out "$t"
    if [ -s "$t" ]; then pass "input mesh left intact"; else fail "input mesh left intact" "emptied"; fi
    expect "unknown flag" 2 "usage:" "$t" "$t" --frobnicate
    expect "missing flag value" 2 "usage:" "$t" "$t" --out
    expect "bad --threads" 2 "usage:" "$t" "$t" --threads 0
    expect "bad --source-scale" 2 "usage:" "$t" "$t" --source-scale -3
    expect "bad --ablate" 2 "usage:" "$t" "$t" --ablate everything
    expect "one mesh only" 2 "usage:" "$t"
    expect "--vertex-map too few extremities" 1 "$t: only" "$t" "$t" --vertex-map "$tmp/map.txt"
    expect "--help" 0 "" --help
    if grep -q '^usage:' "$tmp/out"; then pass "--help prints the usage on stdout"
    else fail "--help prints the usage on stdout" "no usage line"
    fi
}

corpus_checks
make_files
error_checks
echo "command-line checks: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
