#!/usr/bin/env python3
"""Makes every picture in docs/figures from the bundled data/ with the built CLI.

    python3 docs/figures/make-figures.py [--exe build/release/apps/nurbsub/nurbsub] [--out docs/figures] [--small]

--small makes the same pictures at small sizes and fewer levels (the test suite regenerates
them so in a temporary folder and checks that they are well-formed images). The commands run
are printed, one per picture; the captions in README.md and docs/ quote them.

Pictures:
  curve-levels.svg      a non-uniform cubic's control polygons at levels 0-3 with the exact curve
  grid-crease-levels.png  a non-uniform bicubic grid with a crease at levels 0-3, faces coloured
                        by knot-interval area, with isolines of the exact surface
  convergence.png       distance from each level's control polygon to the exact limit curve,
                        against level, per degree (matplotlib)
  quad-meshes-levels.png  the bundled cube (8 extraordinary vertices of valence 3) and the top
                        (valences 3 and 6) at levels 0-3 through the quad-mesh path, degree 3,
                        Catmull-Clark at the extraordinary vertices (the CLI's OBJ output drawn
                        with matplotlib)
"""
import argparse
import json
import math
import pathlib
import shlex
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data"


def shown(args):
    """The command as a reader would type it from the repository's top folder, the executable
    as `nurbsub` (build/release/apps/nurbsub/nurbsub after the README's build)."""
    out = ["nurbsub"]
    for a in args[1:]:
        a = str(a)
        if a.startswith(str(ROOT) + "/"):
            a = a[len(str(ROOT)) + 1:]
        out.append(shlex.quote(a))
    return " ".join(out)


def run(exe, *args):
    cmd = [exe, *map(str, args)]
    subprocess.run(cmd, check=True, stdin=subprocess.DEVNULL, capture_output=True, text=True)
    return cmd


# ---- The convergence plot's data --------------------------------------------------------------

def read_obj_points(path):
    pts = []
    for line in pathlib.Path(path).read_text().splitlines():
        if line.startswith("v "):
            pts.append(tuple(float(x) for x in line.split()[1:4]))
    return pts


def distance_to_polyline(p, line):
    """Distance from point p to the polyline through `line` (both 3D)."""
    best = math.inf
    for a, b in zip(line, line[1:]):
        ab = [b[i] - a[i] for i in range(3)]
        ap = [p[i] - a[i] for i in range(3)]
        den = sum(x * x for x in ab)
        t = 0.0 if den == 0 else max(0.0, min(1.0, sum(ab[i] * ap[i] for i in range(3)) / den))
        q = [a[i] + t * ab[i] for i in range(3)]
        best = min(best, math.dist(p, q))
    return best


def degree_variant(points, degree):
    """The bundled non-uniform cubic's control points with another degree: clamped ends and the
    same non-uniform interior intervals pattern (0.7, 0.8, 0.6, 1.3, 0.6, ...)."""
    n = len(points)
    pattern = [0.7, 0.8, 0.6, 1.3, 0.6, 0.9, 1.1]
    interior = n - degree - 1
    knots = [0.0] * (degree + 1)
    for i in range(interior + 1):
        knots.append(knots[-1] + pattern[i % len(pattern)])
    knots = knots[:-1] + [knots[-1]] * (degree + 1)
    return {"type": "curve", "degree": degree, "knots": knots, "points": points}


def convergence(exe, work, degrees, levels, samples):
    """Per degree, the largest distance of a control point of each level to the exact curve
    (sampled at `samples` points by `nurbsub evaluate`), and the commands used."""
    src = json.loads((DATA / "curve-cubic-nonuniform.json").read_text())
    results, commands = {}, []
    for d in degrees:
        model = work / f"degree-{d}.json"
        model.write_text(json.dumps(degree_variant(src["points"], d)))
        exact = work / f"degree-{d}-exact.obj"
        commands.append(run(exe, "evaluate", model, "-o", exact, "--samples", samples))
        line = [(x, y, z) for x, y, z in read_obj_points(exact)]
        dist = []
        for k in range(levels + 1):
            out = work / f"degree-{d}-level-{k}.json"
            commands.append(run(exe, "subdivide", model, "-o", out, "--levels", k))
            pts = json.loads(out.read_text())["points"]
            dist.append(max(distance_to_polyline((p[0], p[1], 0.0), line) for p in pts))
        results[d] = dist
    return results, commands


def plot(results, levels, out, small):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(4, 3) if small else (7, 4.5), dpi=60 if small else 110)
    ks = list(range(levels + 1))
    for d, dist in results.items():
        ax.semilogy(ks, dist, marker="o", label=f"degree {d}")
    ref = [results[min(results)][0] * 4.0 ** -k for k in ks]
    ax.semilogy(ks, ref, "k--", linewidth=1, label="1/4 per level (h²)")
    ax.set_xlabel("level")
    ax.set_ylabel("largest distance of a control point to the limit curve")
    ax.set_title("Control polygons converge to the exact curve")
    ax.grid(True, which="both", linewidth=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


# ---- Quad meshes with extraordinary vertices ---------------------------------------------------

def read_obj_mesh(path):
    """Vertices and faces (0-based corner lists) of a polygon-mesh OBJ."""
    pts, faces = [], []
    for line in pathlib.Path(path).read_text().splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            pts.append(tuple(float(x) for x in w[1:4]))
        elif w[0] == "f":
            faces.append([int(c.split("/")[0]) - 1 for c in w[1:]])
    return pts, faces


def quad_mesh_levels(exe, work, meshes, levels, out, small):
    """Each mesh at levels 0..levels (nurbsub subdivide MESH -o level.obj --levels K), one row
    per mesh, faces shaded by their normal's angle to a light."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    commands = []
    fig = plt.figure(figsize=(2 * (levels + 1), 2.1 * len(meshes)) if small else (3.2 * (levels + 1), 3.3 * len(meshes)),
                     dpi=60 if small else 110)
    light = (0.4, -0.5, 0.77)
    elev, azim = math.radians(24), math.radians(-58)
    eye = (math.cos(elev) * math.cos(azim), math.cos(elev) * math.sin(azim), math.sin(elev))
    for row, mesh in enumerate(meshes):
        for k in range(levels + 1):
            path = work / f"{mesh.stem}-{k}.obj"
            commands.append(run(exe, "subdivide", mesh, "-o", path, "--levels", k))
            pts, faces = read_obj_mesh(path)
            polys, shade = [], []
            for f in faces:
                p = [pts[i] for i in f]
                a = [p[2][j] - p[0][j] for j in range(3)]
                b = [p[3 % len(p)][j] - p[1][j] for j in range(3)]
                n = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
                length = math.sqrt(sum(x * x for x in n)) or 1.0
                if sum(n[j] * eye[j] for j in range(3)) <= 0:
                    continue  # facing away (the faces are outward oriented): matplotlib has no depth test
                polys.append(p)
                shade.append(max(0.0, sum(n[j] * light[j] for j in range(3)) / length))
            ax = fig.add_subplot(len(meshes), levels + 1, row * (levels + 1) + k + 1, projection="3d")
            colours = [(0.35 + 0.55 * t, 0.45 + 0.45 * t, 0.75 + 0.2 * t) for t in shade]
            ax.add_collection3d(Poly3DCollection(polys, facecolors=colours, edgecolors=(0.1, 0.1, 0.2),
                                                 linewidths=0.3 if k < 3 else 0.1))
            lo = [min(p[j] for p in pts) for j in range(3)]
            hi = [max(p[j] for p in pts) for j in range(3)]
            c, r = [(lo[j] + hi[j]) / 2 for j in range(3)], max(hi[j] - lo[j] for j in range(3)) / 2
            ax.set_xlim(c[0] - r, c[0] + r)
            ax.set_ylim(c[1] - r, c[1] + r)
            ax.set_zlim(c[2] - r, c[2] + r)
            ax.view_init(elev=math.degrees(elev), azim=math.degrees(azim))
            ax.set_axis_off()
            ax.set_title(f"{mesh.name}, level {k}" if k == 0 else f"level {k}", fontsize=8 if small else 10)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return commands


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=str(ROOT / "build/release/apps/nurbsub/nurbsub"))
    ap.add_argument("--out", default=str(ROOT / "docs/figures"))
    ap.add_argument("--small", action="store_true", help="small sizes and fewer levels (for the tests)")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    exe = a.exe
    levels = 2 if a.small else 3
    made = []

    made.append(run(exe, "subdivide", DATA / "curve-cubic-nonuniform.json", "-o", out / "curve-levels.svg",
                    "--levels", levels))
    made.append(run(exe, "subdivide", DATA / "grid-crease.obj", "-o", out / "grid-crease-levels.png",
                    "--levels", levels, "--isolines", 4 if a.small else 8, "--png-width", 600 if a.small else 1800))
    with tempfile.TemporaryDirectory() as tmp:
        results, commands = convergence(exe, pathlib.Path(tmp), [2, 3, 4, 5], 3 if a.small else 6,
                                        201 if a.small else 2001)
    plot(results, 3 if a.small else 6, out / "convergence.png", a.small)
    with tempfile.TemporaryDirectory() as tmp:
        quad_commands = quad_mesh_levels(exe, pathlib.Path(tmp), [DATA / "cube.obj", DATA / "top-6.obj"],
                                         levels, out / "quad-meshes-levels.png", a.small)

    for cmd in made:
        print(shown(cmd))
    print(f"convergence.png: {len(commands)} nurbsub evaluate/subdivide runs on data/curve-cubic-nonuniform.json's "
          "points with degrees 2-5, then matplotlib")
    for d, dist in results.items():
        print(f"  degree {d}: " + " ".join(f"{x:.3g}" for x in dist))
    print(f"quad-meshes-levels.png: {len(quad_commands)} runs of the form "
          f"{shown(quad_commands[-1]).replace(str(pathlib.Path(quad_commands[-1][4]).parent) + '/', '')}, "
          "drawn with matplotlib")
    return 0


if __name__ == "__main__":
    sys.exit(main())
