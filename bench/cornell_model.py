#!/usr/bin/env python3
"""Checks a csgkit model of the Cornell box against fixtures/cornell/scene.json, or writes one.

  python3 bench/cornell_model.py check models/cornell.scad [--csgkit target/release/csgkit]
  python3 bench/cornell_model.py scad > /tmp/cornell.scad      # a model built from scene.json

`check` runs `csgkit tree --format json` (docs/tree-json.md) and requires, for every quad of
scene.json, a face of one leaf (a polygon with the quad's 4 corners in cyclic order, or the two
triangles (v0,v1,v2), (v0,v2,v3)) whose outward normal is the quad's front side, on a leaf whose
`color()` is the surface's albedo; it also compares the literal numbers of the model's `camera(...)`
and `light(...)` statements with scene.json. Corners must match to 1e-6 mm. Standard library only.
Exit status 0 when everything matches, 1 with a list of what does not.

`scad` writes each wall as a slab 10 mm thick behind its quad (front = the exact quad, as two
triangles) and each block as one polyhedron (top, four sides, bottom at y = 0).
"""

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SCENE_JSON = REPO / "fixtures" / "cornell" / "scene.json"
TOLERANCE = 1e-6
WALL_THICKNESS = 10.0


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def normal(points):
    """Newell's normal of a polygon (counter-clockwise seen from its front)."""
    n = [0.0, 0.0, 0.0]
    for i, p in enumerate(points):
        q = points[(i + 1) % len(points)]
        n[0] += (p[1] - q[1]) * (p[2] + q[2])
        n[1] += (p[2] - q[2]) * (p[0] + q[0])
        n[2] += (p[0] - q[0]) * (p[1] + q[1])
    return n


def same_point(a, b):
    return max(abs(x - y) for x, y in zip(a, b)) <= TOLERANCE


def transform(matrix, p):
    return [sum(matrix[r][c] * v for c, v in enumerate(p)) + matrix[r][3] for r in range(3)]


# ---- scad: a model from scene.json -------------------------------------------------------------

def fmt(v):
    return "[" + ", ".join(repr(float(x)).removesuffix(".0") for x in v) + "]"


def polyhedron(points, faces_ccw):
    """OpenSCAD polyhedron: faces clockwise seen from outside, so the counter-clockwise lists reversed."""
    pts = ", ".join(fmt(p) for p in points)
    faces = ", ".join("[" + ", ".join(str(i) for i in reversed(f)) + "]" for f in faces_ccw)
    return f"polyhedron(points = [{pts}], faces = [{faces}]);"


def prism_faces(top_faces):
    """Faces of a prism whose points are 4 front corners then the 4 corners behind them."""
    sides = [[i, i + 4, (i + 1) % 4 + 4, (i + 1) % 4] for i in range(4)]
    back = [[f[0] + 4, f[2] + 4, f[1] + 4] if len(f) == 3 else [4, 7, 6, 5] for f in top_faces]
    return top_faces + back + sides


def slab(quad):
    n = normal(quad)
    length = dot(n, n) ** 0.5
    behind = [[p[i] - WALL_THICKNESS * n[i] / length for i in range(3)] for p in quad]
    return polyhedron(quad + behind, prism_faces([[0, 1, 2], [0, 2, 3]]))


def block(quads):
    top = quads[0]
    below = [[p[0], 0.0, p[2]] for p in top]
    return polyhedron(top + below, prism_faces([[0, 1, 2, 3]]))


def write_scad(scene):
    cam, light = scene["camera"], scene["light"]
    radiance = light["radiance"]
    lines = [
        "// The Cornell box of ../shared/reference/cornell/README.md (mm, y up), written by",
        "// bench/cornell_model.py from fixtures/cornell/scene.json.",
        f"camera(eye = {fmt(cam['eye'])}, center = {fmt(cam['target'])}, up = {fmt(cam['up'])}, "
        f"fov = {cam['fov_vertical_deg']!r});",
        f"light(type = \"rectangle\", corner = {fmt(light['corner'])}, u = {fmt(light['u'])}, "
        f"v = {fmt(light['v'])}, radiance = {radiance[0]!r}, "
        f"color = {fmt([c / radiance[0] for c in radiance])});",
    ]
    for surface in scene["surfaces"]:
        albedo = scene["materials"][surface["material"]]["albedo"]
        body = (slab(surface["quads"][0]) if len(surface["quads"]) == 1
                else block(surface["quads"]))
        lines.append(f"// {surface['name']}")
        lines.append(f"color({fmt(albedo)}) {body}")
    return "\n".join(lines) + "\n"


# ---- check: a model against scene.json ---------------------------------------------------------

def leaf_faces(leaf):
    """World-space faces of a box or polyhedron leaf, each counter-clockwise seen from outside."""
    m = leaf["matrix"]
    if leaf["primitive"] == "box":
        sx, sy, sz = (s / 2 for s in leaf["size"])
        corners = [[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)]
        faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
        points = corners
    elif leaf["primitive"] == "polyhedron":
        points, faces = leaf["points"], leaf["faces"]
    else:
        return []
    world = [transform(m, p) for p in points]
    return [[world[i] for i in (reversed(f) if leaf["mirrored"] else f)] for f in faces]


def leaves(node):
    if node is None:
        return
    if "primitive" in node:
        yield node
    for child in node.get("children", []):
        yield from leaves(child)


def cyclic_match(face, quad):
    if len(face) != len(quad):
        return False
    return any(all(same_point(face[(s + i) % 4], quad[i]) for i in range(4)) for s in range(4))


def triangle_match(face, triangle):
    return len(face) == 3 and any(
        all(same_point(face[(s + i) % 3], triangle[i]) for i in range(3)) for s in range(3))


def find_quad(all_leaves, quad):
    """The leaf holding the quad as a face (or the fan pair of triangles), or None, with a note."""
    fan = [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]]
    other = [[quad[0], quad[1], quad[3]], [quad[1], quad[2], quad[3]]]
    for leaf in all_leaves:
        faces = leaf_faces(leaf)
        if any(cyclic_match(f, quad) for f in faces):
            return leaf, "one face"
        if all(any(triangle_match(f, t) for f in faces) for t in fan):
            return leaf, "triangles (v0,v1,v2),(v0,v2,v3)"
        if all(any(triangle_match(f, t) for f in faces) for t in other):
            return leaf, "triangles on the OTHER diagonal (v0,v1,v3),(v1,v2,v3)"
    return None, None


def literal_numbers(source, statement):
    """The numbers of `statement(...)` in the source, by argument name, when written literally."""
    match = re.search(statement + r"\s*\(([^;]*)\)\s*;", source)
    if not match:
        return None
    args = {}
    for name, value in re.findall(r"(\w+)\s*=\s*(\[[^\]]*\]|[-+\d.eE]+|\"[^\"]*\")", match.group(1)):
        if value.startswith('"'):
            args[name] = value.strip('"')
        elif value.startswith("["):
            try:
                args[name] = [float(x) for x in value.strip("[]").split(",")]
            except ValueError:
                pass
        else:
            args[name] = float(value)
    return args


def close(a, b, relative=1e-6):
    a = a if isinstance(a, list) else [a]
    b = b if isinstance(b, list) else [b]
    return len(a) == len(b) and all(abs(x - y) <= relative * max(1.0, abs(y)) for x, y in zip(a, b))


def check(model, csgkit, scene):
    tree = json.loads(subprocess.run([csgkit, "tree", "--format", "json", str(model)],
                                     check=True, capture_output=True, text=True).stdout)
    all_leaves = list(leaves(tree["root"]))
    problems = []
    for surface in scene["surfaces"]:
        albedo = scene["materials"][surface["material"]]["albedo"]
        for k, quad in enumerate(surface["quads"]):
            where = f"{surface['name']} quad {k}"
            leaf, how = find_quad(all_leaves, quad)
            if leaf is None:
                flipped, _ = find_quad(all_leaves, quad[::-1])
                problems.append(f"{where}: leaf {flipped['leaf']} has it facing the wrong way"
                                if flipped else f"{where}: no leaf has a face with corners {quad}")
                continue
            if "OTHER" in how:
                problems.append(f"{where}: {how}")
            colour = leaf["color"]
            if colour is None or not close(colour[:3], albedo):
                problems.append(f"{where}: leaf {leaf['leaf']} colour {colour}, expected {albedo}")
            print(f"ok  {where}: leaf {leaf['leaf']} ({leaf['primitive']}), {how}")
    source = Path(model).read_text()
    cam, light = scene["camera"], scene["light"]
    expected = {
        "camera": {"eye": cam["eye"], "center": cam["target"], "up": cam["up"],
                   "fov": cam["fov_vertical_deg"]},
        "light": {"type": "rectangle", "corner": light["corner"], "u": light["u"],
                  "v": light["v"]},
    }
    for statement, want in expected.items():
        got = literal_numbers(source, statement)
        if got is None:
            problems.append(f"{statement}(...): not found as a statement with literal arguments")
            continue
        for name, value in want.items():
            if name not in got:
                problems.append(f"{statement}: argument {name} missing or not a literal")
            elif isinstance(value, str) and got[name] != value:
                problems.append(f"{statement}: {name} = {got[name]!r}, expected {value!r}")
            elif not isinstance(value, str) and not close(got[name], value):
                problems.append(f"{statement}: {name} = {got[name]}, expected {value}")
    if "radiance" in (got := literal_numbers(source, "light") or {}):
        colour = got.get("color", [1.0, 1.0, 1.0])
        radiance = got["radiance"]
        radiance = radiance if isinstance(radiance, list) else [radiance] * 3
        emitted = [r * c for r, c in zip(radiance, colour)]
        if not close(emitted, light["radiance"], 1e-5):
            problems.append(f"light: radiance*color = {emitted}, expected {light['radiance']}")
    else:
        problems.append("light: no literal radiance (the reference gives radiance, not power)")
    for p in problems:
        print(f"BAD {p}")
    print(f"{len(problems)} problems" if problems else "the model matches scene.json")
    return not problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub_parsers = parser.add_subparsers(dest="command", required=True)
    check_parser = sub_parsers.add_parser("check", help="check a model against scene.json")
    check_parser.add_argument("model")
    check_parser.add_argument("--csgkit", default=str(REPO / "target" / "release" / "csgkit"))
    sub_parsers.add_parser("scad", help="write a model built from scene.json to standard output")
    args = parser.parse_args()
    scene = json.loads(SCENE_JSON.read_text())
    if args.command == "scad":
        sys.stdout.write(write_scad(scene))
    else:
        sys.exit(0 if check(args.model, args.csgkit, scene) else 1)


if __name__ == "__main__":
    main()
