"""Meshes that are not grids, end to end: the CLI sends closed quad and polygon meshes with
extraordinary vertices through the quad-mesh path. Checked against closed forms (face counts,
Euler characteristic, all quads, every edge between two faces of opposite orientation) and
against Catmull-Clark written out here from its published rules (face point: centroid; edge
point: mean of the edge's ends and its two face points; vertex point: (Q + 2R + (n - 3)S) / n),
independent of the library; the knot data in every output format; the refusals."""
import json
import math
import struct

import pytest

from conftest import DATA

USAGE, INPUT, RESOURCE = 2, 3, 6


# ---- reading what the CLI wrote, with nothing but the file formats' own definitions ----------

def read_obj(path):
    pts, faces, knots = [], [], None
    for line in path.read_text().splitlines():
        if line.startswith("v "):
            pts.append(tuple(float(x) for x in line.split()[1:4]))
        elif line.startswith("f "):
            faces.append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
        elif line.startswith("# nurbsub-knots "):
            knots = json.loads(line[len("# nurbsub-knots "):])
    return pts, faces, knots


def read_ply(path):
    """Binary little-endian PLY as nurbsub writes it: double x, y, z (and any further double
    vertex properties), faces as `list uchar int` (and any further face properties)."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    assert header[1] == "format binary_little_endian 1.0"
    knots, elements = "", []
    for line in header:
        w = line.split()
        if w[:2] in (["comment", "nurbsub-knots"], ["comment", "nurbsub-knots+"]):
            knots += w[2]
        elif w[0] == "element":
            elements.append([w[1], int(w[2]), []])
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    pos, pts, faces = end, [], []
    for name, count, props in elements:
        for _ in range(count):
            row = []
            for p in props:
                if p[0] == "list":
                    (n,) = struct.unpack_from("<B", data, pos)
                    pos += 1
                    row.append(list(struct.unpack_from("<%di" % n, data, pos)))
                    pos += 4 * n
                elif p[0] == "double":
                    row.append(struct.unpack_from("<d", data, pos)[0])
                    pos += 8
                elif p[0] in ("uchar", "char"):
                    row.append(data[pos])
                    pos += 1
                elif p[0] in ("float",):
                    row.append(struct.unpack_from("<f", data, pos)[0])
                    pos += 4
                else:
                    raise AssertionError("unexpected PLY property " + str(p))
            if name == "vertex":
                pts.append(tuple(row[:3]))
            else:
                faces.append(row[0])
    assert pos == len(data)
    return pts, faces, (json.loads(knots) if knots else None)


def read_json_mesh(path):
    j = json.loads(path.read_text())
    assert j["type"] == "mesh"
    return [tuple(p) for p in j["points"]], j["faces"], j


# ---- closed forms ------------------------------------------------------------------------

def check_closed_manifold(pts, faces, euler):
    directed = {}
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            assert (a, b) not in directed, f"halfedge {a}->{b} twice (non-manifold or flipped face)"
            directed[(a, b)] = True
    for (a, b) in directed:
        assert (b, a) in directed, f"edge {a}-{b} has one face (a boundary)"
    edges = len(directed) // 2
    used = {v for f in faces for v in f}
    assert len(used) == len(pts)
    assert len(pts) - edges + len(faces) == euler


def strips(faces):
    """Edges related by 'opposite in a quad', by union-find: the number of strips."""
    parent = {}

    def find(e):
        while parent.setdefault(e, e) != e:
            e = parent[e]
        return e
    key = lambda a, b: (min(a, b), max(a, b))
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            find(key(a, b))
        if len(f) == 4:
            for k in range(2):
                parent[find(key(f[k], f[k + 1]))] = find(key(f[k + 2], f[(k + 3) % 4]))
    return {e: find(e) for e in parent}


# ---- Catmull-Clark from its rules --------------------------------------------------------

def catmull_clark(pts, faces):
    add = lambda *ps: tuple(sum(c) for c in zip(*ps))
    scale = lambda p, s: tuple(c * s for c in p)
    face_pt = [scale(add(*[pts[v] for v in f]), 1 / len(f)) for f in faces]
    edge_faces = {}
    for fi, f in enumerate(faces):
        for a, b in zip(f, f[1:] + f[:1]):
            edge_faces.setdefault((min(a, b), max(a, b)), []).append(fi)
    edge_pt = {e: scale(add(pts[e[0]], pts[e[1]], face_pt[fs[0]], face_pt[fs[1]]), 0.25)
               for e, fs in edge_faces.items()}
    vert_faces = {v: [] for v in range(len(pts))}
    vert_edges = {v: [] for v in range(len(pts))}
    for fi, f in enumerate(faces):
        for v in f:
            vert_faces[v].append(fi)
    for e in edge_faces:
        vert_edges[e[0]].append(e)
        vert_edges[e[1]].append(e)
    new_v = []
    for v, p in enumerate(pts):
        n = len(vert_edges[v])
        q = scale(add(*[face_pt[f] for f in vert_faces[v]]), 1 / len(vert_faces[v]))
        r = scale(add(*[scale(add(pts[a], pts[b]), 0.5) for a, b in vert_edges[v]]), 1 / n)
        new_v.append(scale(add(q, scale(r, 2), scale(p, n - 3)), 1 / n))
    index = {}
    out_pts = list(new_v)
    for e in edge_faces:
        index[("e", e)] = len(out_pts)
        out_pts.append(edge_pt[e])
    for fi in range(len(faces)):
        index[("f", fi)] = len(out_pts)
        out_pts.append(face_pt[fi])
    out_faces = []
    for fi, f in enumerate(faces):
        m = len(f)
        for k in range(m):
            a, b, z = f[k], f[(k + 1) % m], f[(k - 1) % m]
            out_faces.append([a, index[("e", (min(a, b), max(a, b)))], index[("f", fi)],
                              index[("e", (min(z, a), max(z, a)))]])
    return out_pts, out_faces


def same_point_sets(a, b, tol):
    assert len(a) == len(b)
    rest = sorted(b)
    for p in sorted(a):
        # nearest by brute force over a window of the sorted list is not safe; do it plainly
        best = min(range(len(rest)), key=lambda i: math.dist(p, rest[i]))
        assert math.dist(p, rest[best]) <= tol, f"{p}: nearest {rest[best]}"
        rest.pop(best)


def bbox(pts):
    return math.dist([min(c) for c in zip(*pts)], [max(c) for c in zip(*pts)])


def read_input(name):
    pts, faces, _ = read_obj(DATA / name)
    return pts, faces


# ---- the tests -----------------------------------------------------------------------------

def test_cube_three_levels_to_ply_with_no_other_flag(run, tmp_path):
    out = tmp_path / "cube-3.ply"
    p = run("subdivide", DATA / "cube.obj", "-o", out, "--levels", "3", check=0)
    assert "no knot data" in p.stderr and "quad-mesh path" in p.stderr
    pts, faces, knots = read_ply(out)
    assert len(faces) == 6 * 4 ** 3 and all(len(f) == 4 for f in faces)
    check_closed_manifold(pts, faces, 2)
    assert knots["type"] == "quad" and knots["degree"] == 3


@pytest.mark.parametrize("ext", ["obj", "ply", "om", "json", "off"])
def test_cube_levels_equal_catmull_clark_from_its_rules(run, tmp_path, ext):
    levels = 2
    out = tmp_path / f"cube.{ext}"
    run("subdivide", DATA / "cube.obj", "-o", out, "--levels", str(levels), check=0)
    if ext == "om":  # read back through the CLI's own .om reader, into a text format
        back = tmp_path / "cube-from-om.obj"
        run("convert", out, back, check=0)
        out, ext = back, "obj"
    if ext == "off":
        back = tmp_path / "cube-from-off.obj"
        run("convert", out, back, check=0)
        out, ext = back, "obj"
    pts, faces, _ = {"obj": read_obj, "ply": read_ply, "json": read_json_mesh}[ext](out)
    assert len(faces) == 6 * 4 ** levels and all(len(f) == 4 for f in faces)
    check_closed_manifold(pts, faces, 2)
    ref_pts, ref_faces = read_input("cube.obj")
    for _ in range(levels):
        ref_pts, ref_faces = catmull_clark(ref_pts, ref_faces)
    same_point_sets(pts, ref_pts, 1e-14 * bbox(ref_pts))


def test_one_level_vertex_point_at_an_ev_by_hand(run, tmp_path):
    # Vertex 0 of the unit cube (0, 0, 0), valence 3: its faces' centroids (Q: mean of
    # (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5) = (1/3, 1/3, 1/3)), its edges' midpoints (R:
    # mean of (0.5, 0, 0), (0, 0.5, 0), (0, 0, 0.5) = (1/6, 1/6, 1/6)), S = (0, 0, 0):
    # (Q + 2R + 0 S) / 3 = (2/9, 2/9, 2/9). The quad path keeps input vertex v as output vertex v.
    out = tmp_path / "cube-1.obj"
    run("subdivide", DATA / "cube.obj", "-o", out, check=0)
    pts, _, _ = read_obj(out)
    for c in pts[0]:
        assert abs(c - 2 / 9) < 1e-15
    # Vertex 6, (1, 1, 1): by symmetry 1 - 2/9.
    for c in pts[6]:
        assert abs(c - 7 / 9) < 1e-15


@pytest.mark.parametrize("name,levels", [("icosahedron.obj", 2), ("top-6.obj", 2)])
def test_polygon_and_valence_6_meshes_equal_catmull_clark(run, tmp_path, name, levels):
    out = tmp_path / "out.obj"
    run("subdivide", DATA / name, "-o", out, "--levels", str(levels), check=0)
    pts, faces, _ = read_obj(out)
    ref_pts, ref_faces = read_input(name)
    for _ in range(levels):
        ref_pts, ref_faces = catmull_clark(ref_pts, ref_faces)
    assert len(faces) == len(ref_faces) and all(len(f) == 4 for f in faces)
    check_closed_manifold(pts, faces, 2)
    same_point_sets(pts, ref_pts, 1e-14 * bbox(ref_pts))


def test_strip_knot_data_travels_through_the_comment(run, tmp_path):
    # cube-strip.obj: the vertical strip at interval 2, the others 1. One level halves every
    # interval: the comment names the strips that are not 1 (the four horizontal ones, at 0.5).
    out = tmp_path / "strip-1.obj"
    run("subdivide", DATA / "cube-strip.obj", "-o", out, check=0)
    pts, faces, knots = read_obj(out)
    assert knots["type"] == "quad" and knots["degree"] == 3
    sets = strips(faces)
    named = {sets[(min(a, b), max(a, b))] for a, b, _ in knots["intervals"]}
    assert len(named) == len(knots["intervals"]) == 4
    assert all(h == 0.5 for _, _, h in knots["intervals"])
    # The strips left out are the vertical ones (their edges run along z).
    for e, s in sets.items():
        if s not in named:
            assert abs(pts[e[0]][2] - pts[e[1]][2]) > 0.1
    # Subdivided again from the file equals two levels at once (the same knots read back).
    again, both = tmp_path / "again.obj", tmp_path / "both.obj"
    run("subdivide", out, "-o", again, check=0)
    run("subdivide", DATA / "cube-strip.obj", "-o", both, "--levels", "2", check=0)
    a, _, ka = read_obj(again)
    b, _, kb = read_obj(both)
    same_point_sets(a, b, 1e-15 * bbox(b))
    assert sorted(h for _, _, h in ka["intervals"]) == sorted(h for _, _, h in kb["intervals"])
    # Non-uniform knots make it differ from plain Catmull-Clark.
    cc, cc_faces = read_input("cube.obj")
    cc, cc_faces = catmull_clark(*catmull_clark(cc, cc_faces))
    assert max(min(math.dist(p, q) for q in cc) for p in b) > 1e-3


def test_json_mesh_model_in_and_out(run, tmp_path):
    src = tmp_path / "cube.json"
    pts, faces = read_input("cube-strip.obj")
    src.write_text(json.dumps({"type": "mesh", "degree": 3, "points": pts, "faces": faces,
                               "intervals": [[0, 4, 2]]}))
    out = tmp_path / "cube-1.json"
    run("subdivide", src, "-o", out, check=0)
    j = json.loads(out.read_text())
    assert j["type"] == "mesh" and j["degree"] == 3
    assert len(j["faces"]) == 24
    # One intervals entry per strip, each naming an edge of the mesh.
    sets = strips(j["faces"])
    assert len({sets[(min(a, b), max(a, b))] for a, b, _ in j["intervals"]}) == len(set(sets.values()))
    assert len(j["intervals"]) == len(set(sets.values()))
    # The same as the OBJ with the same knot data in its comment.
    ref = tmp_path / "ref.obj"
    run("subdivide", DATA / "cube-strip.obj", "-o", ref, check=0)
    assert [tuple(p) for p in j["points"]] == read_obj(ref)[0]


def test_ev_rules_and_degrees(run, tmp_path):
    outs = {}
    for rule in ["catmull-clark", "unmodified", "bounded-curvature"]:
        out = tmp_path / f"{rule}.obj"
        run("subdivide", DATA / "cube.obj", "-o", out, "--ev-rule", rule, check=0)
        outs[rule] = read_obj(out)[0]
    assert outs["catmull-clark"] != outs["unmodified"] != outs["bounded-curvature"]
    p = run("subdivide", DATA / "cube.obj", "-o", tmp_path / "x.obj", "--ev-rule", "loop")
    assert p.returncode == USAGE and "catmull-clark" in p.stderr
    p = run("subdivide", DATA / "cube.obj", "-o", tmp_path / "x.obj", "--ev-rule", "catmull-clark",
            "--degree", "5")
    assert p.returncode == INPUT and "degree" in p.stderr
    out = tmp_path / "d5.obj"
    run("subdivide", DATA / "cube.obj", "-o", out, "--degree", "5", "--levels", "2", check=0)
    pts, faces, knots = read_obj(out)
    assert knots["degree"] == 5 and len(faces) == 96
    check_closed_manifold(pts, faces, 2)
    # Even degree: the dual scheme, an n-gon around each extraordinary vertex (a note, not a failure).
    out = tmp_path / "d4.obj"
    p = run("subdivide", DATA / "cube.obj", "-o", out, "--degree", "4", check=0)
    pts, faces, _ = read_obj(out)
    assert sorted(len(f) for f in faces).count(3) == 8
    check_closed_manifold(pts, faces, 2)
    # --degree for a mesh that carries its own degree is refused.
    p = run("subdivide", DATA / "cube-strip.obj", "-o", tmp_path / "y.obj", "--degree", "5")
    assert p.returncode == USAGE and "own knot data" in p.stderr


def test_info_and_validate_on_quad_meshes(run):
    p = run("info", DATA / "top-6.obj", check=0)
    assert "valences: 3: 12 4: 24 6: 2" in p.stdout
    assert "36 with 4 sides" in p.stdout
    assert "strips: 8; intervals: 1 (8 strips)" in p.stdout
    assert "knots: none in the file" in p.stdout and "catmull-clark" in p.stdout
    p = run("info", DATA / "cube-strip.obj", check=0)
    assert "knots: from the file" in p.stdout and "intervals: 1 (2 strips), 2 (1 strip)" in p.stdout
    p = run("validate", DATA / "icosahedron.obj", check=0)
    assert "euler: 2, as expected" in p.stdout and "closed, as expected" in p.stdout
    assert "note all quads" in p.stdout


def test_resource_estimate_counts_the_quads(run, tmp_path):
    # 3 levels of the cube: 24 * 4^2 = 384 quads and 384 + 2 = 386 vertices.
    p = run("subdivide", DATA / "cube.obj", "-o", tmp_path / "c.ply", "--levels", "3", "--max-points", "385")
    assert p.returncode == RESOURCE and "386 control points" in p.stderr
    run("subdivide", DATA / "cube.obj", "-o", tmp_path / "c.ply", "--levels", "3", "--max-points", "386", check=0)
    # Degree 4: the dual of the refined mesh, one point per quad: 384.
    p = run("subdivide", DATA / "cube.obj", "-o", tmp_path / "c.ply", "--levels", "3", "--degree", "4",
            "--max-points", "383")
    assert p.returncode == RESOURCE and "384 control points" in p.stderr
    # The icosahedron: 60 quads after one level (3 per triangle), 62 vertices.
    p = run("subdivide", DATA / "icosahedron.obj", "-o", tmp_path / "i.ply", "--max-points", "61")
    assert p.returncode == RESOURCE and "62 control points" in p.stderr


def boundary_loop(faces):
    """The boundary of a mesh as one loop of vertex indices (edges used by one face, in the
    faces' direction)."""
    used = {}
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            used[(a, b)] = True
    nxt = {a: b for (a, b) in used if (b, a) not in used}
    start = min(nxt)
    loop, v = [start], nxt[start]
    while v != start:
        loop.append(v)
        v = nxt[v]
    assert len(loop) == len(nxt), "one boundary loop"
    return loop


def test_mesh_with_boundary_cup(run, tmp_path):
    # data/cup-5.obj: extraordinary vertices inside, one boundary loop of valence-3 vertices.
    pts, faces = read_input("cup-5.obj")
    # Clamped ends (not the default at degree 3 for a mesh without knot data, edge-only).
    p = run("info", DATA / "cup-5.obj", "--boundary", "clamped", check=0)
    assert "1 boundary loops, Euler characteristic 1" in p.stdout
    assert "the strip nearest the boundary 0 (clamped boundary)" in p.stdout
    assert "boundary rule: clamped (B-spline ends: interval 0 on the strip nearest the boundary; --boundary)" in p.stdout
    out = tmp_path / "cup-1.obj"
    run("subdivide", DATA / "cup-5.obj", "-o", out, "--boundary", "clamped", check=0)
    p = run("validate", out, check=0)
    assert "open, as expected" in p.stdout and "euler: 1, as expected" in p.stdout
    opts, ofaces, knots = read_obj(out)
    assert all(len(f) == 4 for f in ofaces) and knots["degree"] == 3
    # Counts from the definition: the strip along the boundary (the edges into the mesh from
    # the boundary loop) has interval 0, so those edges and the faces along the boundary are
    # split one way only.
    loop = boundary_loop(faces)
    on = set(loop)
    edges = {tuple(sorted(e)) for f in faces for e in zip(f, f[1:] + f[:1])}
    spokes = [e for e in edges if (e[0] in on) != (e[1] in on)]
    bottom = [f for f in faces if any(v in on for v in f)]
    assert len(opts) == len(pts) + (len(edges) - len(spokes)) + (len(faces) - len(bottom))
    # The boundary is the grid path's clamped side: the boundary loop refined as a closed
    # uniform cubic B-spline ((P- + 6 P + P+) / 8 at vertices, midpoints at edges), in order.
    n = len(loop)
    want = []
    for i in range(n):
        a, b, c = (pts[loop[(i + k) % n]] for k in (-1, 0, 1))
        want.append(tuple((x + 6 * y + z) / 8 for x, y, z in zip(a, b, c)))
        want.append(tuple((y + z) / 2 for y, z in zip(b, c)))
    got = [opts[v] for v in boundary_loop(ofaces)]
    shift = min(range(len(got)), key=lambda k: math.dist(got[k], want[0]))
    tol = 1e-14 * bbox(pts)
    for i, w in enumerate(want):
        assert math.dist(got[(shift + i) % len(got)], w) <= tol, f"boundary point {i}"
    # The knot data of the output (zero strips included) comes back from OBJ and .om alike:
    # both subdivide again to the same points.
    om = tmp_path / "cup-1.om"
    run("subdivide", DATA / "cup-5.obj", "-o", om, "--boundary", "clamped", check=0)
    a, b = tmp_path / "a.obj", tmp_path / "b.obj"
    run("subdivide", out, "-o", a, check=0)
    run("subdivide", om, "-o", b, check=0)
    pa, fa, ka = read_obj(a)
    pb, fb, kb = read_obj(b)
    assert fa == fb and ka == kb and len(pa) == len(pb)
    assert all(math.dist(x, y) <= tol for x, y in zip(pa, pb))
    assert "intervals: 0 (1 strip), 0.25" in run("info", a, check=0).stdout
    for ext in ("json", "ply", "off"):
        mid, again = tmp_path / f"cup-1.{ext}", tmp_path / f"again-{ext}.obj"
        run("subdivide", DATA / "cup-5.obj", "-o", mid, "--boundary", "clamped", check=0)
        run("subdivide", mid, "-o", again, check=0)
        pc, fc, kc = read_obj(again)
        assert fc == fa and kc == ka, ext
        assert all(math.dist(x, y) <= tol for x, y in zip(pc, pa)), ext
    # Degree 5 needs its extraordinary vertices farther inside: refused, naming one.
    p = run("subdivide", DATA / "cup-5.obj", "-o", tmp_path / "c5.obj", "--degree", "5", "--boundary", "clamped")
    assert p.returncode == INPUT and "extraordinary vertex " in p.stderr
    assert "too close to the boundary" in p.stderr and "cup-5.obj" in p.stderr
    # Named by the input's elements only, at the vertex's line of the file (vertex 61, line 64).
    assert "extraordinary vertex 61 " in p.stderr and "cup-5.obj:64:" in p.stderr
    assert "refined point" not in p.stderr
    assert not (tmp_path / "c5.obj").exists()


def test_refusals(run, tmp_path):
    # An open quad mesh with extraordinary vertices next to its boundary: the vertex is named
    # (under clamped; edge-only, the default, takes it).
    open_mesh = tmp_path / "open.obj"
    pts, faces = read_input("cube.obj")
    open_mesh.write_text("".join("v %r %r %r\n" % p for p in pts) +
                         "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in faces[1:]))
    p = run("subdivide", open_mesh, "-o", tmp_path / "o.obj", "--boundary", "clamped")
    assert p.returncode == INPUT and "too close to the boundary" in p.stderr
    assert "extraordinary vertex " in p.stderr
    assert not (tmp_path / "o.obj").exists()
    # Pictures are of grid surfaces.
    p = run("subdivide", DATA / "cube.obj", "-o", tmp_path / "c.svg")
    assert p.returncode == USAGE and "SVG" in p.stderr and "not a grid" in p.stderr
    assert not (tmp_path / "c.svg").exists()


def test_knots_set_interval_on_a_quad_mesh(run, tmp_path):
    # The strip of the cube's vertical edge (0, 4) at interval 2: the same knot data as
    # data/cube-strip.obj carries, so the same result.
    out = tmp_path / "strip.obj"
    run("knots", DATA / "cube.obj", "--set-interval", "0", "4", "2", "-o", out, check=0)
    _, _, knots = read_obj(out)
    assert knots["type"] == "quad" and knots["degree"] == 3 and knots["intervals"] == [[0, 4, 2]]
    a, b = tmp_path / "a.obj", tmp_path / "b.obj"
    run("subdivide", out, "-o", a, check=0)
    run("subdivide", DATA / "cube-strip.obj", "-o", b, check=0)
    assert read_obj(a)[0] == read_obj(b)[0]
    p = run("knots", DATA / "cube.obj", "--set-interval", "0", "6", "2", "-o", tmp_path / "x.obj")
    assert p.returncode == USAGE and "not an edge" in p.stderr
    p = run("knots", DATA / "cube.obj", "--set-interval", "0", "4", "-1", "-o", tmp_path / "x.obj")
    assert p.returncode == USAGE and "not negative" in p.stderr
    # A zero strip is knot data like any other; on the cube every vertex is extraordinary, so
    # subdividing refuses it, naming the vertex.
    zero = tmp_path / "zero.obj"
    run("knots", DATA / "cube.obj", "--set-interval", "0", "4", "0", "-o", zero, check=0)
    p = run("subdivide", zero, "-o", tmp_path / "z.obj")
    assert p.returncode == INPUT and "too close to a zero interval" in p.stderr
    assert "extraordinary vertex " in p.stderr and not (tmp_path / "z.obj").exists()


def test_ply_face_quality_is_the_strip_area(run, tmp_path):
    # cube-strip.obj: the side faces span the vertical strip (2) and a horizontal one (1): area 2;
    # the top and bottom faces two horizontal strips: area 1.
    out = tmp_path / "strip.ply"
    run("convert", DATA / "cube-strip.obj", out, check=0)
    data = out.read_bytes()
    header = data[:data.index(b"end_header\n")].decode()
    assert "property double quality" in header
    pos = data.index(b"end_header\n") + len(b"end_header\n") + 8 * 24  # 8 vertices of 3 doubles
    areas = []
    for _ in range(6):
        n = data[pos]
        pos += 1 + 4 * n
        areas.append(struct.unpack_from("<d", data, pos)[0])
        pos += 8 + 3  # quality, red, green, blue
    assert sorted(areas) == [1.0, 1.0, 2.0, 2.0, 2.0, 2.0]


@pytest.mark.parametrize("cmd", [["evaluate", "{cube}", "-o", "{out}.ply"], ["convert", "{cube}", "{out}.step"],
                                 ["convert", "{cube}", "{out}.svg"], ["subdivide", "{cube}", "-o", "{out}.obj", "--freeform"],
                                 ["subdivide", "{cube}", "-o", "{out}.png"]])
def test_grid_only_outputs_refused_before_any_work(run, tmp_path, cmd):
    args = [a.format(cube=DATA / "cube.obj", out=tmp_path / "x") for a in cmd]
    p = run(*args)
    assert p.returncode == USAGE and "not a grid" in p.stderr, p.stderr
    assert list(tmp_path.iterdir()) == []


def test_threads_give_the_same_file(run, tmp_path):
    a, b = tmp_path / "a.om", tmp_path / "b.om"
    run("subdivide", DATA / "top-6.obj", "-o", a, "--levels", "3", "-j", "1", check=0)
    run("subdivide", DATA / "top-6.obj", "-o", b, "--levels", "3", "-j", "2", check=0)
    assert a.read_bytes() == b.read_bytes()


def test_quad_path_errors_name_the_file_line_of_the_element(run, tmp_path):
    # The quad layer names the vertex; the CLI adds the line that defines it.
    lines = (DATA / "cube.obj").read_text().splitlines()
    lines.append("v 5 5 5")
    bad = tmp_path / "isolated.obj"
    bad.write_text("\n".join(lines) + "\n")
    p = run("subdivide", bad, "-o", tmp_path / "out.obj")
    assert p.returncode == INPUT
    assert f"{bad}:{len(lines)}: vertex 8 is isolated" in p.stderr, p.stderr
    assert not (tmp_path / "out.obj").exists()
