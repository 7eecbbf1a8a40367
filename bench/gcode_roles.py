#!/usr/bin/env python3
"""Filament (mm of filament pushed) per ;TYPE: role of a G-code file (fabsynth, PrusaSlicer).

usage: gcode_roles.py FILE.gcode            -> JSON {role: mm}
       gcode_roles.py OURS.gcode THEIRS.gcode -> one line of ratios per role group
Only moves with XY motion and positive E count (retractions and primes do not)."""
import json
import re
import sys

GROUPS = {  # the groups issue 22 compares (overhang perimeters are perimeters)
    "perimeter": ("External perimeter", "Perimeter", "Overhang perimeter"),
    "solid": ("Solid infill",),
    "top": ("Top solid infill",),
    "bridge": ("Bridge infill",),
    "sparse": ("Internal infill",),
    "gap": ("Gap fill",),
}


def roles(path):
    out = {}
    role, e, relative = "none", 0.0, False
    num = re.compile(r"([XYZEF])(-?[\d.]+)")
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith(";TYPE:"):
                role = line[6:].strip()
                continue
            code = line.split(";", 1)[0].strip()
            if not code:
                continue
            if code.startswith("M83"):
                relative = True
            elif code.startswith("M82"):
                relative = False
            elif code.startswith("G92"):
                for k, v in num.findall(code):
                    if k == "E":
                        e = float(v)
            elif code.startswith(("G1 ", "G0 ", "G1\t", "G2", "G3")):
                words = dict(num.findall(code))
                if "E" not in words:
                    continue
                v = float(words["E"])
                de = v if relative else v - e
                if not relative:
                    e = v
                if de > 0 and ("X" in words or "Y" in words):
                    out[role] = out.get(role, 0.0) + de
    return out


def grouped(r):
    return {g: sum(r.get(n, 0.0) for n in names) for g, names in GROUPS.items()}


if __name__ == "__main__":
    if len(sys.argv) == 2:
        print(json.dumps(roles(sys.argv[1]), indent=1, sort_keys=True))
    else:
        a, b = grouped(roles(sys.argv[1])), grouped(roles(sys.argv[2]))
        print(" ".join("%s %s" % (g, ("%.3f" % (a[g] / b[g])) if b[g] > 0 else
                                  ("-" if a[g] == 0 else "+%.0f" % a[g])) for g in GROUPS))
