#!/usr/bin/env python3
"""Reference solids from manifold3d, for checking csgkit against an independent kernel.

Two commands, each printing one JSON object on standard output:

  manifold_ref.py tree TREE.json [--target 1e-5] [--max-segments N] [--max-triangles N] [--segments N]
      Rebuilds the lowered tree written by `csgkit tree MODEL --format json` (docs/tree-json.md) from
      manifold3d's own primitives: Manifold.sphere, .cube, .cylinder (cone frustums), .extrude and
      .revolve of CrossSection profiles (CrossSection.square, .circle, polygons by the even-odd rule),
      polyhedra through Mesh64, combined with manifold3d's booleans. Prints volume, surface area,
      genus, shell count, status, triangles, the circular segments used and a bound on the volume
      error of the faceted solid against the smooth one ("volume_bound", absolute).

  manifold_ref.py stl FILE.stl
      Loads an STL (binary or ASCII; vertices welded by exact position) into manifold3d and prints its
      status, volume, surface area, genus, shell count, triangles and vertices.

How the volume bound is obtained (rigorous unless "bound_kind" says "estimated"):
  For any boolean expression f, f(A1..Ak) Δ f(A1'..Ak') ⊂ ∪ (Ai Δ Ai'), so the volume error of the
  faceted result is at most the sum over leaves of vol(Ai Δ Ai'). For leaves whose facets are
  inscribed (every vertex on the smooth surface of a convex primitive: manifold3d's geodesic sphere
  and its cylinder/cone), Ai' ⊂ Ai and vol(Ai Δ Ai') = vol(Ai) − vol(Ai'): the analytic volume minus
  manifold3d's own measured volume of that leaf. Boxes and polyhedra are exact. Profiles: the same in
  2D for each circle (πr²|det| minus the measured polygon area), carried to 3D by the extrusion
  (height × the mean of the scale factor's area ratio) or by Pappus for a revolution (angle ×
  deficit × distance of the circle's centre from the axis). The revolution's own angular facets: every
  horizontal slice of manifold3d's revolve is, for each profile crossing at radius r, a polygon of
  the same n vertices on the circle of radius r (the triangulated quads put their extra slice points
  on that polygon's chords), so the slice differs from the true one by (1 − ρ)·(θ/2)·r² per crossing,
  ρ = sin Δ / Δ the polygon-to-sector area ratio (measured once per segment count and angle on a
  reference annulus); summed over the profile's edges this is (1 − ρ)·(θ/2)·Σ ∫ r² |dz|.
  Twisted linear extrusions have no such closed form (the twisted side is approximated to first
  order in the twist per slice): their term is estimated from two slice counts (error ∝ 1/slices),
  and "bound_kind" becomes "estimated".

How the segment counts are chosen: every term above scales like 1/n² in the number n of circular
  segments (a regular n-gon lacks 1 − n·sin(2π/n)/(2π) ≈ 2π²/(3n²) of its circle's area; manifold3d's
  geodesic sphere about 3.5 times that). A first build at n0 = 16 segments measures each leaf's bound
  D_i, its triangles T_i and the volume V0. Triangles grow like n^p (p = 2 for spheres and revolved
  circles, 1 for cylinders and extrusions), so the fewest triangles for a total bound take
  n_i = n0·(2λ·D_i / (p_i·T_i))^(1/(p_i+2)) (a Lagrange multiplier λ, found by bisection): small
  leaves and cheap cylinders get what they need without paying for the large spheres. The counts
  aim at Σ D_i·(n0/n_i)² = target·V0 (or, when the caps keep that out of reach, at 1.25 times the
  bound with every leaf at the cap), each capped by --max-segments, all together by --max-triangles, and are rounded up to a multiple of 4. The bound actually reached with the final
  counts is measured and reported, with "capped": true when a cap, not the target, decided them.

Knows nothing of csgkit's internals: it reads only the documented JSON and the STL format.
"""

import argparse
import json
import math
import sys
import time

import manifold3d as mf
import numpy as np

M3 = mf.Manifold
CS = mf.CrossSection
FIRST_SEGMENTS = 16
# Slices per full turn (over 4) and profile edges for twisted extrusions, at least.
TWIST_SEGMENTS = 256


class TreeError(Exception):
    """The JSON is not a csgkit-tree this script understands."""


class Accounting:
    """Collects each leaf's bound on vol(A Δ A') and triangle count while a tree is built."""

    def __init__(self):
        self.rigorous = 0.0
        self.estimated = 0.0
        self.leaves = 0
        self.current = None
        self.deficit = {}  # leaf number → its bound
        self.triangles = {}  # leaf number → triangles of the leaf alone

    def add(self, amount, rigorous=True):
        # Round-off can make a measured deficit of an inscribed leaf a hair negative.
        amount = abs(amount)
        if rigorous:
            self.rigorous += amount
        else:
            self.estimated += amount
        self.deficit[self.current] = self.deficit.get(self.current, 0.0) + amount


def affine3(matrix):
    """The 3×4 affine part of a row-major 4×4 matrix."""
    m = np.array(matrix, dtype=np.float64)
    if m.shape != (4, 4):
        raise TreeError(f"a solid's matrix must be 4×4, got {m.shape}")
    return m[:3, :4]


def affine2(matrix):
    """The 2×3 affine part of a row-major 3×3 matrix."""
    m = np.array(matrix, dtype=np.float64)
    if m.shape != (3, 3):
        raise TreeError(f"a profile's matrix must be 3×3, got {m.shape}")
    return m[:2, :3]


def det3(a):
    return abs(float(np.linalg.det(a[:, :3])))


def det2(a):
    return abs(float(np.linalg.det(a[:, :2])))


def sphere_segments(n):
    """manifold3d rounds a sphere's segments up to a multiple of four."""
    return max(4, 4 * math.ceil(n / 4))


# ---------------------------------------------------------------- profiles (2D)


class Profile:
    """A built profile: the CrossSection and its circles' area deficits with their centres."""

    def __init__(self, section, deficits):
        self.section = section
        self.deficits = deficits  # [(area deficit, (x, y) centre of the circle)]


def build_profile(node, n):
    if "op" in node:
        kids = [build_profile(child, n) for child in node["children"]]
        sections = [k.section for k in kids]
        deficits = [d for k in kids for d in k.deficits]
        op = node["op"]
        if op == "union":
            section = CS.batch_boolean(sections, mf.OpType.Add)
        elif op == "intersection":
            section = CS.batch_boolean(sections, mf.OpType.Intersect)
        elif op == "difference":
            section = CS.batch_boolean(sections, mf.OpType.Subtract)
        else:
            raise TreeError(f"unknown 2D operation {op!r}")
        return Profile(section, deficits)
    shape = node.get("primitive")
    a = affine2(node["matrix"])
    if shape == "square":
        sx, sy = node["size"]
        return Profile(CS.square((sx, sy), True).transform(a), [])
    if shape == "circle":
        r = float(node["r"])
        section = CS.circle(r, max(3, n)).transform(a)
        centre = (float(a[0, 2]), float(a[1, 2]))
        return Profile(section, [(math.pi * r * r * det2(a) - section.area(), centre)])
    if shape == "polygon":
        outlines = [np.array(o, dtype=np.float64) for o in node["outlines"]]
        return Profile(CS(outlines, mf.FillRule.EvenOdd).transform(a), [])
    raise TreeError(f"unknown 2D shape {shape!r}")


def polygon_edges(section):
    """Every boundary edge of a CrossSection as ((x0, y0), (x1, y1))."""
    for poly in section.to_polygons():
        pts = np.asarray(poly, dtype=np.float64)
        if len(pts) < 2:
            continue
        yield from zip(pts, np.roll(pts, -1, axis=0))


_revolve_ratio_cache = {}


def revolve_ratio(n, angle):
    """Area of manifold3d's revolved slice polygon over the true sector's, for n segments and angle°.

    Measured on the annulus r ∈ [1, 2], z ∈ [0, 1], whose true revolved volume is (θ/2)·3."""
    key = (n, angle)
    if key not in _revolve_ratio_cache:
        ring = M3.revolve(CS.square((1.0, 1.0)).translate((1.0, 0.0)), n, angle)
        _revolve_ratio_cache[key] = ring.volume() / (math.radians(angle) / 2.0 * 3.0)
    return _revolve_ratio_cache[key]


# ---------------------------------------------------------------- solids (3D)


def build_solid(node, segments, acc):
    """The manifold of a solid node; `segments(leaf number)` gives each leaf's circular segments."""
    if "op" in node:
        kids = [build_solid(child, segments, acc) for child in node["children"]]
        op = node["op"]
        if op == "union":
            if boxes_disjoint(kids):
                return M3.compose(kids)  # no boolean needed: nothing overlaps or touches
            return M3.batch_boolean(kids, mf.OpType.Add)
        if op == "intersection":
            return M3.batch_boolean(kids, mf.OpType.Intersect)
        if op == "difference":
            return M3.batch_boolean(kids, mf.OpType.Subtract)
        raise TreeError(f"unknown operation {op!r}")
    acc.leaves += 1
    acc.current = node.get("leaf")
    solid = build_leaf(node, segments(acc.current), acc)
    acc.triangles[acc.current] = solid.num_tri()
    return solid


def boxes_disjoint(solids):
    """True when the solids' bounding boxes are pairwise separated (with a gap) along some axis."""
    if len(solids) < 2:
        return True
    b = np.array([s.bounding_box() for s in solids], dtype=np.float64)  # xmin ymin zmin xmax ymax zmax
    lo, hi = b[:, None, :3], b[None, :, 3:]
    # Overlap (or touching) on all three axes, for each ordered pair.
    meets = np.all((b[:, None, :3] <= b[None, :, 3:]) & (b[None, :, :3] <= b[:, None, 3:]), axis=2)
    del lo, hi
    np.fill_diagonal(meets, False)
    return not meets.any()


def build_leaf(node, n, acc):
    kind = node.get("primitive")
    a = affine3(node["matrix"])
    if kind == "sphere":
        r = float(node["r"])
        solid = M3.sphere(r, sphere_segments(n)).transform(a)
        acc.add(4.0 / 3.0 * math.pi * r**3 * det3(a) - solid.volume())
        return solid
    if kind == "box":
        return M3.cube(tuple(float(s) for s in node["size"]), True).transform(a)
    if kind == "cylinder":
        h, r1, r2 = float(node["h"]), float(node["r1"]), float(node["r2"])
        solid = M3.cylinder(h, r1, r2, max(3, n)).transform(a)
        acc.add(math.pi * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0 * det3(a) - solid.volume())
        return solid
    if kind == "polyhedron":
        return build_polyhedron(node).transform(a)
    if kind == "linear_extrude":
        return build_linear_extrude(node, n, acc).transform(a)
    if kind == "rotate_extrude":
        return build_rotate_extrude(node, n, acc).transform(a)
    raise TreeError(f"unknown primitive {kind!r}")


def build_polyhedron(node):
    points = np.array(node["points"], dtype=np.float64)
    triangles = []
    for face in node["faces"]:
        if len(face) == 3:
            triangles.append(face)
            continue
        triangles.extend(triangulate_face(points, face))
    mesh = mf.Mesh64(
        vert_properties=np.ascontiguousarray(points),
        tri_verts=np.ascontiguousarray(np.array(triangles, dtype=np.uint64).reshape(-1, 3)),
    )
    return M3(mesh)


def triangulate_face(points, face):
    """Triangles of a planar face (counter-clockwise from outside), by projection along its normal."""
    p = points[face]
    normal = np.zeros(3)
    for i in range(len(p)):  # Newell's normal: robust for non-convex faces
        q, r = p[i], p[(i + 1) % len(p)]
        normal += np.array(
            [(q[1] - r[1]) * (q[2] + r[2]), (q[2] - r[2]) * (q[0] + r[0]), (q[0] - r[0]) * (q[1] + r[1])]
        )
    axis = int(np.argmax(np.abs(normal)))
    u, v = [(1, 2), (2, 0), (0, 1)][axis]
    flat = p[:, [u, v]]
    if normal[axis] < 0:  # keep the projected polygon counter-clockwise
        flat = flat[:, ::-1]
    tris = mf.triangulate([np.ascontiguousarray(flat)])
    return [[face[i] for i in t] for t in np.asarray(tris)]


def build_linear_extrude(node, n, acc):
    profile = build_profile(node["profile"], n)
    height = float(node["height"])
    twist = float(node.get("twist", 0.0))
    sx, sy = (float(s) for s in node.get("scale", [1.0, 1.0]))
    # Mean over the height of the area scale (1 + (sx−1)t)(1 + (sy−1)t).
    area_factor = 1.0 + ((sx - 1.0) + (sy - 1.0)) / 2.0 + (sx - 1.0) * (sy - 1.0) / 3.0
    profile_deficit = sum(d for d, _ in profile.deficits)
    acc.add(profile_deficit * height * area_factor)
    if twist == 0.0:
        return M3.extrude(profile.section, height, 0, 0.0, (sx, sy))
    # OpenSCAD's positive twist turns clockwise seen from +z; manifold3d's counter-clockwise.
    # The side between slices is ruled, off the true twisted surface to first order in the
    # twist per slice: estimate from two slice counts (error ∝ 1/slices).
    slices = max(16, math.ceil(abs(twist) / 360.0 * 4 * max(n, TWIST_SEGMENTS)))
    section = densify(profile.section, max(n, TWIST_SEGMENTS))
    coarse = M3.extrude(section, height, slices, -twist, (sx, sy))
    fine = M3.extrude(section, height, 2 * slices, -twist, (sx, sy))
    acc.add(2.0 * abs(coarse.volume() - fine.volume()), rigorous=False)
    return fine


def densify(section, n):
    """Splits long profile edges: the twisted side's error grows with the square of edge length."""
    polys = section.to_polygons()
    perimeter = sum(float(np.linalg.norm(b - a)) for a, b in polygon_edges(section))
    longest = perimeter / n
    out = []
    for poly in polys:
        pts = np.asarray(poly, dtype=np.float64)
        dense = []
        for a, b in zip(pts, np.roll(pts, -1, axis=0)):
            k = max(1, math.ceil(float(np.linalg.norm(b - a)) / longest))
            for i in range(k):
                dense.append(a + (b - a) * (i / k))
        out.append(np.array(dense))
    return CS(out, mf.FillRule.EvenOdd)


def build_rotate_extrude(node, n, acc):
    profile = build_profile(node["profile"], n)
    angle = float(node["angle"])
    theta = math.radians(angle)
    # Profile facets, by Pappus: the lost area revolves about the axis at its centroid's radius.
    acc.add(sum(theta * d * abs(centre[0]) for d, centre in profile.deficits))
    # Angular facets: (1 − ρ)(θ/2) Σ ∫ r² |dz| over the profile's edges.
    rho = revolve_ratio(max(3, n), angle)
    r2dz = 0.0
    for (r0, z0), (r1, z1) in polygon_edges(profile.section):
        r0, r1 = max(r0, 0.0), max(r1, 0.0)
        r2dz += abs(z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0
    acc.add((1.0 - rho) * theta / 2.0 * r2dz)
    return M3.revolve(profile.section, max(3, n), angle)


# ---------------------------------------------------------------- reports


def shells_of(solid):
    """Connected components of the triangles (manifold3d's decompose() is far slower for many)."""
    if solid.is_empty():
        return 0
    mesh = solid.to_mesh()
    tris = np.asarray(mesh.tri_verts, dtype=np.int64)
    label = np.arange(len(mesh.vert_properties))
    merge_from = np.asarray(mesh.merge_from_vert, dtype=np.int64)
    if len(merge_from):
        label[merge_from] = np.asarray(mesh.merge_to_vert, dtype=np.int64)
    tris = label[tris]
    label = np.arange(len(label))
    while True:  # minimum-label propagation with pointer jumping
        smallest = label[tris].min(axis=1)
        new = label.copy()
        np.minimum.at(new, tris.ravel(), np.repeat(smallest, 3))
        new = new[new]
        if np.array_equal(new, label):
            break
        label = new
    return len(np.unique(label[tris]))


def report(solid):
    return {
        "status": str(solid.status()).split(".")[-1],
        "volume": solid.volume(),
        "surface_area": solid.surface_area(),
        "genus": solid.genus(),
        "shells": shells_of(solid),
        "triangles": solid.num_tri(),
        "vertices": solid.num_vert(),
    }


def build(tree, segments):
    acc = Accounting()
    return build_solid(tree["root"], segments, acc), acc


def check_tree(tree):
    if tree.get("format") != "csgkit-tree" or tree.get("version") != 1:
        raise TreeError("not a csgkit-tree version 1 file (see docs/tree-json.md)")
    if tree.get("dimension") != 3:
        raise TreeError("the model is 2D; only solids can be rebuilt")


def has_curves(node):
    if "op" in node:
        return any(has_curves(child) for child in node["children"])
    if node.get("primitive") in ("sphere", "cylinder", "circle"):
        return True
    return "profile" in node and has_curves(node["profile"])


def triangle_growth(node):
    """How a leaf's triangles grow with the segment count n: like n^p, p returned."""
    kind = node.get("primitive")
    if kind == "sphere" or (kind == "rotate_extrude" and has_curves(node["profile"])):
        return 2.0
    return 1.0


def leaf_nodes(node):
    if "op" in node:
        for child in node["children"]:
            yield from leaf_nodes(child)
    else:
        yield node


def choose_segments(tree, target, max_segments, max_triangles):
    """Per-leaf segment counts for the target relative bound, and whether a cap decided them.

    A first build at n0 = FIRST_SEGMENTS measures each leaf's bound D_i, its triangles T_i and the
    volume V0. With bounds D_i·(n0/n)² and triangles T_i·(n/n0)^p_i (p = 2 for spheres and
    revolved circles, 1 for cylinders and extrusions), the fewest triangles for a total bound B
    take n_i = n0·(2λ D_i / (p_i T_i))^(1/(p_i+2)) for a multiplier λ, found by bisection so that
    the total is target·V0, each n_i clipped to [n0, max_segments], the triangles to max_triangles."""
    n0 = FIRST_SEGMENTS
    fixed = (lambda leaf: n0), n0, False
    if not has_curves(tree["root"]):
        return fixed  # boxes and polyhedra only: facets do not matter
    solid, acc = build(tree, lambda leaf: n0)
    volume0 = solid.volume()
    growth = {node.get("leaf"): triangle_growth(node) for node in leaf_nodes(tree["root"])}
    curved = {leaf: d for leaf, d in acc.deficit.items() if d > 0.0}
    if not curved or volume0 <= 0.0:
        return fixed

    def counts_for(lam):
        counts = {}
        for leaf, d in curved.items():
            p, t = growth[leaf], max(1, acc.triangles[leaf])
            n = n0 * (2.0 * lam * d / (p * t)) ** (1.0 / (p + 2.0))
            counts[leaf] = min(max_segments, max(n0, n))
        return counts

    def bound(counts):
        return sum(d * (n0 / counts[leaf]) ** 2 for leaf, d in curved.items())

    def triangles(counts):
        return sum(
            t * (counts.get(leaf, n0) / n0) ** growth[leaf] for leaf, t in acc.triangles.items()
        )

    # When the caps keep the target out of reach, aim a quarter above the best bound the caps
    # allow instead of buying a little more accuracy with many more triangles.
    best = bound({leaf: max_segments for leaf in curved})
    aim = max(target * volume0, 1.25 * best)
    lo, hi = 1e-30, 1e30
    for _ in range(200):  # bisection in log λ
        mid = math.sqrt(lo * hi)
        c = counts_for(mid)
        if bound(c) > aim and triangles(c) <= max_triangles:
            lo = mid
        else:
            hi = mid
    counts = counts_for(hi)
    if triangles(counts) > max_triangles:
        counts = counts_for(lo)
    capped = bool(bound(counts) > target * volume0 * 1.0001)
    counts = {leaf: 4 * math.ceil(n / 4) for leaf, n in counts.items()}
    return (lambda leaf: counts.get(leaf, n0)), max(counts.values()), capped


def run_tree(args):
    with open(args.file, encoding="utf-8") if args.file != "-" else sys.stdin as f:
        tree = json.load(f)
    check_tree(tree)
    if tree.get("root") is None:
        out = {"status": "NoError", "volume": 0.0, "surface_area": 0.0, "genus": 0, "shells": 0,
               "triangles": 0, "vertices": 0, "segments": 0, "volume_bound": 0.0,
               "volume_bound_relative": 0.0, "bound_kind": "rigorous", "capped": False, "empty": True}
        print(json.dumps(out))
        return 0
    start = time.perf_counter()
    if args.segments:
        segments, n, capped = (lambda leaf: args.segments), args.segments, False
    else:
        segments, n, capped = choose_segments(tree, args.target, args.max_segments, args.max_triangles)
    built = time.perf_counter()
    solid, acc = build(tree, segments)
    out = report(solid)
    bound = acc.rigorous + acc.estimated
    # manifold3d works in doubles; its booleans may also merge vertices closer than its
    # tolerance: allow a few ulps of the result per triangle on top of the faceting bound.
    bound += 64 * np.finfo(np.float64).eps * abs(out["volume"])
    out.update({
        "segments": n,
        "target": args.target,
        "capped": capped,
        "volume_bound": float(bound),
        "volume_bound_relative": float(bound / out["volume"]) if out["volume"] > 0 else None,
        "bound_kind": "estimated" if acc.estimated > 0 else "rigorous",
        "leaves": acc.leaves,
        "seconds": time.perf_counter() - built,
        "seconds_choosing": built - start,
        "empty": solid.is_empty(),
    })
    print(json.dumps(out))
    return 0


# ---------------------------------------------------------------- STL


def read_stl(path):
    """Triangles (k×3×3 float32) of a binary or ASCII STL."""
    data = open(path, "rb").read()
    if len(data) >= 84:
        count = int.from_bytes(data[80:84], "little")
        if len(data) == 84 + 50 * count:
            rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
            return np.frombuffer(data, dtype=rec, count=count, offset=84)["v"].copy()
    text = data.decode("ascii", errors="strict")
    if not text.lstrip().startswith("solid"):
        raise ValueError(f"{path}: neither a binary STL (size mismatch) nor an ASCII one")
    verts = [
        [float(x) for x in line.split()[1:4]]
        for line in text.splitlines()
        if line.strip().startswith("vertex")
    ]
    if len(verts) % 3:
        raise ValueError(f"{path}: ASCII STL with {len(verts)} vertices, not a multiple of 3")
    return np.array(verts, dtype=np.float32).reshape(-1, 3, 3)


def run_stl(args):
    tris = read_stl(args.file)
    # Weld by exact position, as a slicer (and csgkit's read_stl) does.
    positions, index = np.unique(tris.reshape(-1, 3), axis=0, return_inverse=True)
    mesh = mf.Mesh(
        vert_properties=np.ascontiguousarray(positions, dtype=np.float32),
        tri_verts=np.ascontiguousarray(index.reshape(-1, 3), dtype=np.uint32),
    )
    start = time.perf_counter()
    solid = M3(mesh)
    out = report(solid)
    out.update({"file_triangles": len(tris), "seconds": time.perf_counter() - start})
    print(json.dumps(out))
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    t = sub.add_parser("tree", help="rebuild a csgkit-tree JSON file ('-': standard input)")
    t.add_argument("file")
    t.add_argument("--target", type=float, default=1e-5,
                   help="wanted bound on the relative volume error of the facets (default 1e-5)")
    t.add_argument("--max-segments", type=int, default=1024,
                   help="cap on circular segments (default 1024)")
    t.add_argument("--max-triangles", type=float, default=4e6,
                   help="cap on the leaves' estimated triangles, all together (default 4e6)")
    t.add_argument("--segments", type=int, default=0, help="use exactly this many segments")
    s = sub.add_parser("stl", help="load an STL into manifold3d")
    s.add_argument("file")
    args = parser.parse_args(argv)
    sys.setrecursionlimit(100000)
    try:
        return run_tree(args) if args.command == "tree" else run_stl(args)
    except (TreeError, ValueError, KeyError, OSError) as e:
        print(f"manifold_ref.py: {args.file}: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
