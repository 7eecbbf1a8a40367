#!/usr/bin/env python3
"""Writes random20.json: 20 random boxes on a wall, one per cell of a 5 x 4 grid (random size,
position in the cell and height jitter). The first seed from 20 up whose boxes `fabsynth shelf`
can hold is kept (tightly packed cells can leave no room for a vertical plank; see the README)."""
import json, random, subprocess, sys

def spec(seed):
    r = random.Random(seed)
    items = []
    for c in range(5):
        for lvl in range(4):
            w = r.randint(150, 300); d = r.randint(120, 240); h = r.randint(120, 240)
            x0 = 80 + c * 440 + r.randint(0, 330 - w)
            z0 = 250 + lvl * 420 + r.randint(-30, 30)
            items.append({"name": f"box {len(items) + 1}", "min": [x0, 20, z0], "max": [x0 + w, 20 + d, z0 + h]})
    return {"items": items, "plank": {"thickness": 18, "width": 250}, "stock": {"length": 2400, "kerf": 3},
            "room": {"min": [0, 0, 0], "max": [2300, 800, 2500]}}

binary = sys.argv[1] if len(sys.argv) > 1 else "build/fabsynth"
for seed in range(20, 200):
    open("examples/shelf/random20.json", "w").write(json.dumps(spec(seed), indent=1) + "\n")
    if subprocess.run([binary, "shelf", "examples/shelf/random20.json", "-o", "/tmp/random20_probe"],
                      capture_output=True).returncode == 0:
        print("seed", seed)
        break
