#!/usr/bin/env python3
"""Least length over one tool's beads of any path across a ring of a layer (bench notes).

usage: bench/ooze_crossing_floor.py GCODE LAYER TOOL TOOL_OFFSET_X CX CY R_IN R_OUT [from-disc]

Stamps the layer's extrusions of TOOL (0-based; nozzle = carriage + TOOL_OFFSET_X in x;
rampart and refill left out) at 0.1 mm and runs an 8-neighbour Dijkstra whose cost is the
length over those beads, from the cells inside radius R_IN of (CX, CY) that have no bead to the
first cell beyond R_OUT. That is what another nozzle's travel across the ring must pass over
(ooze_travel_mm, Case 1), at least, if it crosses in travel. With `from-disc` every cell inside
R_IN is a start, beads or not: the least length from the edge of a disc the nozzle must reach
(e.g. the rose's cap, printed on the star's top: LAYER is then the layer below the cap's first).
"""
import heapq
import math
import sys


def main():
    src, layer_wanted, tool_wanted = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    off, cx, cy, r_in, r_out = map(float, sys.argv[4:9])
    res = 0.1
    n = int(2 * (r_out + 2) / res)
    x0, y0 = cx - n * res / 2, cy - n * res / 2
    img = bytearray(n * n)

    def stamp(a, b, w=0.45):
        r = w / 2
        steps = max(1, int(math.dist(a, b) / (res / 2)))
        for k in range(steps + 1):
            t = k / steps
            px, py = a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t
            for j in range(max(0, int((py - r - y0) / res)), min(n, int((py + r - y0) / res) + 2)):
                for i in range(max(0, int((px - r - x0) / res)), min(n, int((px + r - x0) / res) + 2)):
                    qx, qy = x0 + (i + 0.5) * res, y0 + (j + 0.5) * res
                    if (qx - px) ** 2 + (qy - py) ** 2 <= r * r:
                        img[j * n + i] = 1

    layer, x, y, tool, typ = -1, 0.0, 0.0, 0, ""
    for line in open(src):
        if line.startswith(";LAYER_CHANGE"):
            layer += 1
        elif line.startswith(";TYPE:"):
            typ = line[6:].strip()
        elif line[:1] == "T" and line[1:2].isdigit():
            tool = int(line[1:].split()[0])
        elif line.startswith("G1"):
            nx, ny, e = x, y, None
            for w in line.split(";")[0].split()[1:]:
                if w[0] == "X":
                    nx = float(w[1:])
                elif w[0] == "Y":
                    ny = float(w[1:])
                elif w[0] == "E":
                    e = float(w[1:])
            if (layer == layer_wanted and tool == tool_wanted and e is not None and e > 0
                    and typ not in ("Rampart", "Refill") and (nx, ny) != (x, y)):
                stamp((x + off, y), (nx + off, ny))
            x, y = nx, ny

    def radius2(c):
        j, i = divmod(c, n)
        return (x0 + (i + 0.5) * res - cx) ** 2 + (y0 + (j + 0.5) * res - cy) ** 2

    dist = [math.inf] * (n * n)
    from_disc = len(sys.argv) > 9 and sys.argv[9] == "from-disc"
    heap = [(0.0, c) for c in range(n * n)
            if radius2(c) < r_in * r_in and (from_disc or not img[c])]
    for _, c in heap:
        dist[c] = 0.0
    heapq.heapify(heap)
    moves = [(di, dj, math.hypot(di, dj) * res) for di in (-1, 0, 1) for dj in (-1, 0, 1)
             if di or dj]
    while heap:
        d, c = heapq.heappop(heap)
        if d > dist[c]:
            continue
        if radius2(c) > r_out * r_out:
            print(f"{d:.2f}")
            return
        j, i = divmod(c, n)
        for di, dj, step in moves:
            ii, jj = i + di, j + dj
            if 0 <= ii < n and 0 <= jj < n:
                cc = jj * n + ii
                nd = d + (step if img[cc] else 0.0)
                if nd < dist[cc]:
                    dist[cc] = nd
                    heapq.heappush(heap, (nd, cc))
    print("no path")


if __name__ == "__main__":
    main()
