#!/usr/bin/env python3
"""Writes the generated inputs of the hostile corpus (issue 19): commands/<cmd>/* files that are
the case themselves and inputs/* used by cases/*.case. Deterministic; rerun after changing it.
inputs/shelf.json is `fabsynth shelf examples/shelf/books_three_levels.json`'s shelf.json."""
import json, os, struct, zipfile

root = os.path.dirname(os.path.abspath(__file__))
ex = os.path.join(root, "..", "..", "..", "examples")


def out(rel, data):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def js(rel, obj):
    out(rel, json.dumps(obj, separators=(",", ":")) + "\n")


CUBE_T = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
          (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]


def cube_vertices(s):
    return [((k & 1) * s, ((k >> 1) & 1) * s, ((k >> 2) & 1) * s) for k in range(8)]


def binary_stl(tris, declared=None):
    b = b"fabsynth hostile corpus".ljust(80, b" ")
    b += struct.pack("<I", len(tris) if declared is None else declared)
    for t in tris:
        b += struct.pack("<3f", 0, 0, 0)
        for v in t:
            b += struct.pack("<3f", *v)
        b += b"\0\0"
    return b


def cube_tris(s, skip=()):
    v = cube_vertices(s)
    return [tuple(v[i] for i in t) for k, t in enumerate(CUBE_T) if k not in skip]


# --- slice
out("inputs/cube.stl", binary_stl(cube_tris(10)))
out("commands/slice/stl_header_says_3_body_holds_12.stl", binary_stl(cube_tris(10), declared=3))
out("commands/slice/cube_missing_a_wall.stl", binary_stl(cube_tris(10, skip=(4, 5))))
out("commands/slice/cube_20nm.stl", binary_stl(cube_tris(2e-5)))

rels = ('<?xml version="1.0"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/'
        'relationships"><Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.'
        'microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')


def model_3mf(items, s=1.0):
    verts = "".join(f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in cube_vertices(s))
    tris = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in CUBE_T)
    return ('<?xml version="1.0"?><model unit="millimeter" xmlns="http://schemas.microsoft.com/'
            '3dmanufacturing/core/2015/02"><resources><object id="1" type="model"><mesh><vertices>'
            f'{verts}</vertices><triangles>{tris}</triangles></mesh></object></resources><build>'
            f'{items}</build></model>')


def entry(name):  # a fixed date: reruns give the same bytes
    return zipfile.ZipInfo(name, date_time=(2024, 1, 1, 0, 0, 0))


def write_3mf(rel, model, config=None):
    path = os.path.join(root, rel)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr(entry("_rels/.rels"), rels, zipfile.ZIP_DEFLATED)
        z.writestr(entry("3D/3dmodel.model"), model, zipfile.ZIP_DEFLATED)
        if config:
            z.writestr(entry("Metadata/Slic3r_PE_model.config"), config, zipfile.ZIP_DEFLATED)


# 10 000 build items 3 mm apart: 300 x 300 mm, over the default 200 mm bed.
items = "".join(f'<item objectid="1" transform="1 0 0 0 1 0 0 0 1 {i % 100 * 3} {i // 100 * 3} 0"/>'
                for i in range(10000))
write_3mf("inputs/3mf_10000_build_items.3mf", model_3mf(items))
write_3mf("commands/slice/3mf_extruder_99.3mf", model_3mf('<item objectid="1"/>', 10),
          '<?xml version="1.0"?><config><object id="1"><metadata type="object" key="extruder" '
          'value="99"/></object></config>')

verts = "".join(f"<vertex><coordinates><x>{x}</x><y>{y}</y><z>{z}</z></coordinates></vertex>"
                for x, y, z in cube_vertices(1))
tris = "".join(f"<triangle><v1>{a}</v1><v2>{b}</v2><v3>{c}</v3></triangle>" for a, b, c in CUBE_T)
inst = "".join(f'<instance objectid="0"><deltax>{i % 316 * 3}</deltax><deltay>{i // 316 * 3}</deltay>'
               "</instance>" for i in range(100000))
amf = (f'<?xml version="1.0"?><amf unit="millimeter"><object id="0"><mesh><vertices>{verts}'
       f'</vertices><volume>{tris}</volume></mesh></object><constellation id="1">{inst}'
       "</constellation></amf>")
with zipfile.ZipFile(os.path.join(root, "inputs/amf_100000_instances.amf"), "w",
                     zipfile.ZIP_DEFLATED) as z:
    z.writestr(entry("instances.amf"), amf, zipfile.ZIP_DEFLATED)

out("inputs/long_value.ini", "perimeters = 2\nlayer_height = " + "9" * 100000 + "x\n")
out("inputs/good.ini", "layer_height = 0.2\n")
out("inputs/bom.ini", b"\xef\xbb\xbflayer_height = thick\n")
out("inputs/z_1e308.gcode", ";LAYER_CHANGE\n;Z:1e308\nG1 Z1e308 F600\nG1 X10 Y10 E1\n"
    ";TYPE:External perimeter\nG1 X20 Y10 E2\nG1 X20 Y20 E3\n")

# --- topopt
bracket = json.load(open(os.path.join(ex, "topopt", "bracket.json")))


def topopt(rel, **change):
    j = json.loads(json.dumps(bracket))
    for k, v in change.items():
        j[k] = v
    js(rel, j)


topopt("commands/topopt/force_1e200.json",
       loads=[{"case": 0, "rect": [[94, 27], [100, 33]], "force": [0, 1e200]}])
topopt("commands/topopt/circle_radius_negative.json",
       passive=[{"type": "void", "circle": {"center": [55, 30], "radius": -8}}])
topopt("commands/topopt/passive_polygon_self_intersecting.json",
       passive=[{"type": "void", "polygon": [[40, 20], [60, 40], [60, 20], [40, 40]]}])
topopt("commands/topopt/2000_load_cases.json",
       loads=[{"case": k, "rect": [[94, 27], [100, 33]], "force": [0, -100]} for k in range(2000)])

# --- nest
def square(i, n=1, orient=(0,)):
    return {"id": i, "demand": n, "allowed_orientations": list(orient),
            "shape": {"type": "simple_polygon", "data": [[0, 0], [3, 0], [3, 3], [0, 3]]}}


js("commands/nest/orientation_1e308.json",
   {"name": "o", "strip_height": 10, "items": [square(0, 2, (0, 1e308))]})
js("commands/nest/100000_copies_of_a_square.json",
   {"name": "c", "strip_height": 30, "items": [square(0, 100000)]})
js("commands/nest/5000_distinct_triangles.json",
   {"name": "t", "strip_height": 30, "items": [
       {"id": i, "demand": 1, "shape": {"type": "simple_polygon",
                                       "data": [[0, 0], [1 + i % 7, 0], [0, 1 + i % 11]]}}
       for i in range(5000)]})
js("commands/nest/two_items_same_id.json",
   {"name": "d", "strip_height": 10, "items": [square(0), square(0)]})
js("commands/nest/bowtie_polygon.json",
   {"name": "b", "strip_height": 10, "items": [
       {"id": 0, "shape": {"type": "simple_polygon", "data": [[0, 0], [4, 3], [4, 0], [0, 1]]}}]})

js("inputs/topopt_singular.json", {
    "comment": "Emin 0 and a void column: the loaded right half is held by nothing",
    "domain": {"width": 40, "height": 20}, "element_size": 1.0,
    "material": {"E": 1, "nu": 0.3, "Emin_ratio": 0}, "volfrac": 0.5, "max_iter": 5,
    "supports": [{"segment": [[0, 0], [0, 20]], "fix": "xy"}],
    "loads": [{"case": 0, "point": [40, 10], "force": [0, -1]}],
    "passive": [{"type": "void", "rect": [[18, 0], [22, 20]]}]})
js("inputs/square_nest.json", {"name": "s", "strip_height": 10, "items": [square(0, 4)]})

# --- furniture
book = json.load(open(os.path.join(ex, "furniture", "bookshelf.json")))


def furniture(rel, edit):
    j = json.loads(json.dumps(book))
    edit(j)
    js(rel, j)


def set_part(k, key, value):
    def f(j):
        j["parts"][k][key] = value
    return f


furniture("commands/furniture/expression_assigns_width.json",
          lambda j: j["derived"].__setitem__(0, {"name": "inner", "expr": "(width = 1100)*0 + width - 2*t"}))
furniture("commands/furniture/board_1e7.json", lambda j: j.__setitem__("boards", [[1e7, 1e7]]))
furniture("commands/furniture/hole_outside_part.json",
          set_part(0, "holes", [[{"x": "depth + 50", "y": "100"}, {"x": "depth + 80", "y": "100"},
                                 {"x": "depth + 80", "y": "130"}, {"x": "depth + 50", "y": "130"}]]))
furniture("commands/furniture/outline_self_intersecting.json",
          lambda j: j["parts"].__setitem__(0, {"name": "side_left", "polygon": [
              {"x": "0", "y": "0"}, {"x": "depth", "y": "height"}, {"x": "depth", "y": "0"},
              {"x": "0", "y": "height / 2"}], "placement": j["parts"][0]["placement"]}))
furniture("commands/furniture/300_parts.json", lambda j: j.__setitem__("parts", [
    {"name": f"p{k}", "rect": {"w": "100", "h": "50"},
     "placement": {"origin": ["0", "0", str(20 * k)], "u": ["1", "0", "0"], "v": ["0", "1", "0"]}}
    for k in range(300)]))
furniture("commands/furniture/expression_100kb.json",
          lambda j: j["derived"].__setitem__(0, {"name": "inner", "expr": "width - 2*t" + " + 0" * 25000 + " + nosuch"}))

# --- mechanism
four = json.load(open(os.path.join(ex, "mechanism", "fourbar.json")))


def mechanism(rel, edit):
    j = json.loads(json.dumps(four))
    edit(j)
    js(rel, j)


mechanism("commands/mechanism/gravity_1e300.json",
          lambda j: j["simulation"].__setitem__("gravity", [0, -1e300]))
mechanism("commands/mechanism/static_part_20m_away.json",
          lambda j: j["parts"].append({"name": "far", "box": [5, 5], "center": [20000, 0], "static": True}))
phn = open(os.path.join(ex, "mechanism", "fourbar.phn"), encoding="utf-8-sig").read()
out("commands/mechanism/box_of_size_zero.phn",
    phn.replace("size := [0.140000, 0.010000]", "size := [0.0, 0.0]", 1))
