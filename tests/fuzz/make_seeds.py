#!/usr/bin/env python3
"""make_seeds.py OUT_DIR [DATA_DIR]: writes a seed corpus for fuzz_ravac in its input layout:
small generated shapes (a subdivided octahedron with spikes, MIT like the rest), and, when
the evaluation corpus is there (DATA_DIR, default ../shared/data), patches cut from its
smallest meshes (grown from a vertex to at most 300 vertices, sampled with h = 8 so that a run stays short) and decimated copies (every
k-th triangle). Seeds are written under OUT_DIR, never into the repository."""
import math
import os
import struct
import sys


def encode(meshes, mode=0, tweak=(0, 0, 0, 0)):
    out = struct.pack("<B4B", mode, *tweak)
    for v, f in meshes:
        out += struct.pack("<HH", len(v), len(f))
        out += b"".join(struct.pack("<3f", *p) for p in v)
        out += b"".join(struct.pack("<3H", *t) for t in f)
    return out


def spiky(level=2, spikes=5):
    """An octahedron subdivided `level` times onto the sphere, some vertices pushed out."""
    v = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    f = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    for _ in range(level):
        mid, nf = {}, []
        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = [(x + y) / 2 for x, y in zip(v[a], v[b])]
                n = math.sqrt(sum(c * c for c in p))
                v.append(tuple(c / n for c in p))
                mid[key] = len(v) - 1
            return mid[key]
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    step = max(1, len(v) // spikes)
    v = [tuple(c * (1.0 + 0.8 * (i // step % 3 + 1) if i % step == 0 else 1.0) for c in p)
         for i, p in enumerate(v)]
    return v, f


def read_obj(path):
    v, f = [], []
    for line in open(path):
        t = line.split()
        if t and t[0] == "v":
            v.append(tuple(float(x) for x in t[1:4]))
        elif t and t[0] == "f":
            idx = [int(x.split("/")[0]) - 1 for x in t[1:]]
            f += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    return v, f


def compact(v, f):
    used = sorted({i for t in f for i in t})
    new = {old: k for k, old in enumerate(used)}
    return [v[i] for i in used], [tuple(new[i] for i in t) for t in f]


def patch(v, f, start, limit):
    """Triangles grown breadth first from vertex start until limit vertices are used."""
    by_vertex = {}
    for k, t in enumerate(f):
        for i in t:
            by_vertex.setdefault(i, []).append(k)
    seen_v, seen_f, queue = {start}, set(), [start]
    while queue and len(seen_v) < limit:
        i = queue.pop(0)
        for k in by_vertex.get(i, []):
            if k in seen_f:
                continue
            seen_f.add(k)
            for j in f[k]:
                if j not in seen_v:
                    seen_v.add(j)
                    queue.append(j)
    return compact(v, [f[k] for k in sorted(seen_f)])


def main():
    out = sys.argv[1]
    data = sys.argv[2] if len(sys.argv) > 2 else "../shared/data"
    os.makedirs(out, exist_ok=True)
    seeds = {}
    a = spiky(2, 5)
    seeds["spiky-copy"] = encode([a])
    seeds["spiky-two"] = encode([a, spiky(2, 4)], mode=1)
    seeds["spiky-flags"] = encode([spiky(1, 4)], mode=0x02, tweak=(10, 5, 3, 2))
    lowres = os.path.join(data, "meshes", "tosca-lowres")
    if os.path.isdir(lowres):
        for name in ("horse0", "cat0", "centaur0", "michael0"):
            path = os.path.join(lowres, name + ".obj")
            if not os.path.exists(path):
                continue
            v, f = read_obj(path)
            seeds[name + "-patch"] = encode([patch(v, f, 0, 300)], tweak=(8, 0, 0, 0))
            seeds[name + "-decimated"] = encode([compact(v, f[::8])])
            seeds[name + "-pair"] = encode([patch(v, f, 0, 250), patch(v, f, len(v) // 2, 250)],
                                           mode=1, tweak=(8, 0, 0, 0))
    for name, blob in seeds.items():
        with open(os.path.join(out, name), "wb") as fh:
            fh.write(blob)
    print("fuzz seeds: %d in %s" % (len(seeds), out))


if __name__ == "__main__":
    main()
