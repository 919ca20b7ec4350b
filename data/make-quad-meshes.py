"""Writes the bundled meshes with extraordinary vertices (run from the repository root):
- data/cube-strip.obj: the unit cube with the strip of quads around z (its four vertical
  edges) at knot interval 2, the others 1, as a quad knot comment (docs/formats-mesh.md);
- data/icosahedron.obj: 20 triangles, 12 vertices of valence 5 (the first level makes quads:
  valence 5 at the old vertices, 3 at the face points);
- data/top-6.obj: a quad "spinning top": a hexagonal prism of 12 vertices around and 3 rings,
  each end capped by a pole of valence 6; the cap rings alternate valence 3 and 4;
- data/cup-5.obj: a quad mesh with boundary: an open cylinder of 10 vertices around and 7
  rings, capped at the top by a pole of valence 5 (its cap ring alternates valence 3 and 4), open
  at the bottom (one boundary loop of 10 vertices of valence 3); its extraordinary vertices are 6
  edges from the boundary, farther than degree 3's stencils reach (docs/quad-meshes.md);
- data/disc-5.obj: an open quad mesh (a disc) with boundary corners and no boundary rule of its
  own: a five-pointed star cut into five 6 x 6 grids around an interior vertex of valence 5 (6
  edges from the boundary, far enough for clamped at degree 3, 5 is refused), the grids' lines
  wider towards the boundary; 5 boundary corners of valence 2 (the points, raised), 25 boundary
  vertices of valence 3; every boundary rule takes it (docs/figures/boundary-rules.png);
- data/cube-crease.obj: the unit cube with one semi-sharp crease line, the loop of the top face's
  four edges at sharpness 2.5 (`t crease` lines, docs/formats-mesh.md)."""
import math

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_F = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def num(x):
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def write_obj(path, header, points, faces, comment=None, tags=()):
    with open(path, "w") as f:
        for line in header:
            f.write(f"# {line}\n")
        for p in points:
            f.write("v " + " ".join(num(c) for c in p) + "\n")
        for face in faces:
            f.write("f " + " ".join(str(i + 1) for i in face) + "\n")
        for line in tags:
            f.write(f"t {line}\n")
        if comment:
            f.write(f"# nurbsub-knots {comment}\n")


def icosahedron():
    t = (1 + math.sqrt(5)) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return v, f


def top(n, rings):
    k = 2 * n
    pts = [(math.cos(2 * math.pi * i / k), math.sin(2 * math.pi * i / k), r - 0.5 * (rings - 1))
           for r in range(rings) for i in range(k)]
    ident = lambda r, i: r * k + i % k
    faces = [(ident(r, i), ident(r, i + 1), ident(r + 1, i + 1), ident(r + 1, i))
             for r in range(rings - 1) for i in range(k)]
    bottom = len(pts)
    pts.append((0, 0, -0.5 * (rings - 1) - 0.8))
    top_ = len(pts)
    pts.append((0, 0, 0.5 * (rings - 1) + 0.8))
    for i in range(n):
        faces.append((bottom, ident(0, 2 * i + 2), ident(0, 2 * i + 1), ident(0, 2 * i)))
        faces.append((top_, ident(rings - 1, 2 * i), ident(rings - 1, 2 * i + 1), ident(rings - 1, 2 * i + 2)))
    return pts, faces


def cup(n, rings):
    """top(n, rings) without its bottom cap and pole: ring 0 is the boundary."""
    pts, faces = top(n, rings)
    bottom = rings * 2 * n
    keep = [f for f in faces if bottom not in f]
    pts = pts[:bottom] + pts[bottom + 1:]
    return pts, [tuple(i - 1 if i > bottom else i for i in f) for f in keep]


def disc(sectors, k, grow, tip, height, wave):
    """A star of `sectors` points cut into `sectors` quads around the centre (a vertex of valence
    `sectors`): quad s is the centre, corner 2s, point 2s + 1 and corner 2s + 2 of 2 * sectors
    directions, the corners at radius 1 and the points at radius `tip`, made a bilinear k x k grid
    whose lines sit at parameters (i / k)^grow (wider towards the boundary), lifted to
    z = height * (1 - r^2) + wave * r^2 * cos(sectors * angle) (a negative wave raises the points);
    faces wound counter-clockwise seen from +z."""
    corner = [(math.cos(math.pi * t / sectors), math.sin(math.pi * t / sectors)) for t in range(2 * sectors)]
    ident, pts, faces = {}, [], []

    def vertex(s, i, j):
        if i == 0 and j == 0:
            key = "centre"
        elif j == 0:
            key = (s, i)  # on the line from the centre to corner 2s, shared with the previous quad
        elif i == 0:
            key = ((s + 1) % sectors, j)
        else:
            key = (s, i, j)
        if key not in ident:
            a, c, b = corner[2 * s], corner[2 * s + 1], corner[(2 * s + 2) % (2 * sectors)]
            c = (tip * c[0], tip * c[1])
            u, v = (i / k) ** grow, (j / k) ** grow
            x, y = (a[n] * u * (1 - v) + c[n] * u * v + b[n] * (1 - u) * v for n in range(2))
            r2 = x * x + y * y
            z = height * (1 - r2) + wave * r2 * math.cos(sectors * math.atan2(y, x))
            ident[key] = len(pts)
            pts.append(tuple(round(w, 12) + 0.0 for w in (x, y, z)))
        return ident[key]

    for s in range(sectors):
        faces += [(vertex(s, i, j), vertex(s, i + 1, j), vertex(s, i + 1, j + 1), vertex(s, i, j + 1))
                  for j in range(k) for i in range(k)]
    return pts, faces


if __name__ == "__main__":
    write_obj("data/cube-strip.obj",
              ["The unit cube with the strip around z (its vertical edges) at knot interval 2,",
               "the other two strips 1: quad knot data, one [i, j, h] entry per strip that is not 1."],
              CUBE_V, CUBE_F, '{"type":"quad","version":1,"degree":3,"intervals":[[0,4,2]]}')
    v, f = icosahedron()
    write_obj("data/icosahedron.obj", ["An icosahedron: 20 triangles, 12 vertices of valence 5."], v, f)
    v, f = top(6, 3)
    write_obj("data/top-6.obj", ["A quad spinning top: two poles of valence 6, cap rings of valence 3 and 4."], v, f)
    v, f = cup(5, 7)
    write_obj("data/cup-5.obj", ["A quad cup: a pole of valence 5 at the top, the cap ring alternating valence 3 and 4,",
                                 "open at the bottom (one boundary loop of 10 vertices)."], v, f)
    v, f = disc(5, 6, 2.0, 1.8, 0.25, -0.2)
    write_obj("data/disc-5.obj", ["An open quad mesh: a five-pointed star of five 6 x 6 grids around an interior vertex of",
                                  "valence 5 (6 edges from the boundary), 5 boundary corners of valence 2 (the points), 25",
                                  "boundary vertices of valence 3. No boundary rule of its own: give one with --boundary",
                                  "or an OBJ tag line (docs/formats-mesh.md)."], v, f)
    write_obj("data/cube-crease.obj", ["The unit cube with one semi-sharp crease line: the top face's four edges at",
                                       "sharpness 2.5 (t crease lines: 0-based vertex pairs, then the sharpness)."],
              CUBE_V, CUBE_F, tags=["crease 8/1/0 4 5 5 6 6 7 7 4 2.5"])
