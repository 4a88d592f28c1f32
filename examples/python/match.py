#!/usr/bin/env python3
"""match.py SOURCE.obj TARGET.obj [--dense] - matches two OBJ meshes through the ctypes
binding and prints the extremity pairs as TSV (the header and rows of `ravac-match`), then
the dense rows with --dense. A summary goes to stderr.

    make shared && python3 examples/python/match.py build/data/creature.obj \
        build/data/creature-part.obj
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ravac  # noqa: E402


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    if len(args) != 2 or any(a not in ("--dense",) for a in argv[1:] if a.startswith("--")):
        sys.stderr.write(__doc__)
        return 2
    try:
        shapes = [ravac.Shape(*ravac.load_obj(path)) for path in args]
        c = ravac.match(shapes[0], shapes[1], flags=ravac.NO_FULL_MAP)
    except (OSError, ValueError, ravac.Error) as e:
        sys.stderr.write("match.py: %s\n" % e)
        return 1
    print("kind\tsource\ttarget\tconfidence")
    rows = [("extremity", p) for p in c.extremities()]
    if "--dense" in argv:
        rows += [("dense", p) for p in c.dense()]
    for kind, p in rows:
        print("%s\t%d\t%d\t%.6f" % (kind, p.source, p.target, p.confidence))
    sys.stderr.write("ravac %d.%d.%d: %d and %d extremities, %d pairs, %d dense\n" % (
        ravac.library_version() + (len(shapes[0].extremities()), len(shapes[1].extremities()),
                                   len(c.extremities()), len(c.dense()))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
