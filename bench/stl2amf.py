#!/usr/bin/env python3
"""stl2amf.py OUT.amf A.stl B.stl ...: one AMF object whose volumes are the STLs, volume k printed
by extruder k+1 (PrusaSlicer's slic3r.extruder metadata), for two-material comparisons."""
import struct
import sys


def read_stl(path):
    data = open(path, "rb").read()
    if data[:5] == b"solid" and b"facet" in data[:400]:
        tris, cur = [], []
        for line in data.decode(errors="replace").splitlines():
            w = line.split()
            if w and w[0] == "vertex":
                cur.append(tuple(float(x) for x in w[1:4]))
                if len(cur) == 3:
                    tris.append(tuple(cur))
                    cur = []
        return tris
    n = struct.unpack_from("<I", data, 80)[0]
    tris = []
    for k in range(n):
        v = struct.unpack_from("<12f", data, 84 + 50 * k)
        tris.append((v[3:6], v[6:9], v[9:12]))
    return tris


def main():
    out, inputs = sys.argv[1], sys.argv[2:]
    verts, index, vols = [], {}, []
    for path in inputs:
        tri_ids = []
        for t in read_stl(path):
            ids = []
            for p in t:
                key = tuple(round(c, 6) for c in p)
                if key not in index:
                    index[key] = len(verts)
                    verts.append(key)
                ids.append(index[key])
            tri_ids.append(ids)
        vols.append(tri_ids)
    with open(out, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<amf unit="millimeter">\n<object id="0">\n<mesh>\n<vertices>\n')
        for x, y, z in verts:
            f.write(f"<vertex><coordinates><x>{x}</x><y>{y}</y><z>{z}</z></coordinates></vertex>\n")
        f.write("</vertices>\n")
        for k, tris in enumerate(vols):
            f.write(f'<volume>\n<metadata type="slic3r.extruder">{k + 1}</metadata>\n')
            for a, b, c in tris:
                f.write(f"<triangle><v1>{a}</v1><v2>{b}</v2><v3>{c}</v3></triangle>\n")
            f.write("</volume>\n")
        f.write("</mesh>\n</object>\n</amf>\n")


if __name__ == "__main__":
    main()
