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
  boundary-rules.png    top: data/disc-5.obj (an open star, an interior vertex of valence 5, 5
                        boundary corners) at level 3 under each boundary rule (clamped, edge-only,
                        edge-and-corner), its control mesh faintly through the surface; bottom:
                        data/cube-crease.obj (the cube, its top face's edges a crease of sharpness
                        2.5) at levels 0-3, the edges still sharp in red (matplotlib)
"""
import argparse
import json
import math
import pathlib
import re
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


def bare(cmd):
    """shown(cmd) with the folder of its output (a temporary one) left off every path in it."""
    return shown(cmd).replace(str(pathlib.Path(cmd[4]).parent) + "/", "")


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


def read_obj_creases(path):
    """The sharp edges of an OBJ's `t crease` lines: {(i, j): sharpness}, 0-based, i < j."""
    creases = {}
    for line in pathlib.Path(path).read_text().splitlines():
        w = line.split()
        if len(w) > 2 and w[0] == "t" and w[1] == "crease":
            ni, nf = (int(x) for x in w[2].split("/")[:2])
            ints, floats = [int(x) for x in w[3:3 + ni]], [float(x) for x in w[3 + ni:3 + ni + nf]]
            for p in range(ni // 2):
                i, j = ints[2 * p], ints[2 * p + 1]
                creases[(min(i, j), max(i, j))] = floats[p if nf > 1 else 0]
    return creases


LIGHT = (0.4, -0.5, 0.77)


def view_of(elev_degrees, azim_degrees):
    elev, azim = math.radians(elev_degrees), math.radians(azim_degrees)
    return elev_degrees, azim_degrees, (math.cos(elev) * math.cos(azim), math.cos(elev) * math.sin(azim), math.sin(elev))


def draw_mesh(ax, pts, faces, view, linewidth, control=None, creases=None, small=False, edge_colour=(0.1, 0.1, 0.2),
              zoom=None, alpha=None):
    """The OBJ faces on a 3D axis, back faces culled (the faces are outward oriented: matplotlib
    has no depth test), shaded by their normal's angle to a fixed light; `control`, a (points,
    faces) pair, drawn faintly underneath; `creases`, edges of (pts, faces), drawn in red."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    elev, azim, eye = view
    polys, shade, front = [], [], []
    for f in faces:
        p = [pts[i] for i in f]
        a = [p[2][j] - p[0][j] for j in range(3)]
        b = [p[3 % len(p)][j] - p[1][j] for j in range(3)]
        n = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
        length = math.sqrt(sum(x * x for x in n)) or 1.0
        if sum(n[j] * eye[j] for j in range(3)) <= 0:
            continue
        polys.append(p)
        front.append(f)
        shade.append(max(0.0, sum(n[j] * LIGHT[j] for j in range(3)) / length))
    colours = [(0.35 + 0.55 * t, 0.45 + 0.45 * t, 0.75 + 0.2 * t) + (() if alpha is None else (alpha,)) for t in shade]
    if control is not None:
        ax.computed_zorder = False
        cpts, cfaces = control
        edges = {tuple(sorted((f[i], f[(i + 1) % len(f)]))) for f in cfaces for i in range(len(f))}
        ax.add_collection3d(Line3DCollection([(cpts[i], cpts[j]) for i, j in sorted(edges)],
                                             colors=[(0.8, 0.4, 0.1, 0.85)], linewidths=0.5 if small else 0.9,
                                             zorder=1))
    ax.add_collection3d(Poly3DCollection(polys, facecolors=colours, edgecolors=edge_colour,
                                         linewidths=linewidth, zorder=2))
    if creases:
        seen = {tuple(sorted((f[i], f[(i + 1) % len(f)]))) for f in front for i in range(len(f))}
        lines = [(pts[i], pts[j]) for i, j in sorted(creases) if (i, j) in seen]
        ax.computed_zorder = False
        ax.add_collection3d(Line3DCollection(lines, colors=[(0.85, 0.1, 0.1)], linewidths=1.0 if small else 1.8,
                                             zorder=3))
    everything = pts + (control[0] if control is not None else [])
    lo = [min(p[j] for p in everything) for j in range(3)]
    hi = [max(p[j] for p in everything) for j in range(3)]
    c, r = [(lo[j] + hi[j]) / 2 for j in range(3)], max(hi[j] - lo[j] for j in range(3)) / 2
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.view_init(elev=elev, azim=azim)
    if zoom is not None:
        ax.set_box_aspect(None, zoom=zoom)
    ax.set_axis_off()


def quad_mesh_levels(exe, work, meshes, levels, out, small):
    """Each mesh at levels 0..levels (nurbsub subdivide MESH -o level.obj --levels K), one row
    per mesh, faces shaded by their normal's angle to a light."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    commands = []
    fig = plt.figure(figsize=(2 * (levels + 1), 2.1 * len(meshes)) if small else (3.2 * (levels + 1), 3.3 * len(meshes)),
                     dpi=60 if small else 110)
    view = view_of(24, -58)
    for row, mesh in enumerate(meshes):
        for k in range(levels + 1):
            path = work / f"{mesh.stem}-{k}.obj"
            commands.append(run(exe, "subdivide", mesh, "-o", path, "--levels", k))
            pts, faces = read_obj_mesh(path)
            ax = fig.add_subplot(len(meshes), levels + 1, row * (levels + 1) + k + 1, projection="3d")
            draw_mesh(ax, pts, faces, view, 0.3 if k < 3 else 0.1)
            ax.set_title(f"{mesh.name}, level {k}" if k == 0 else f"level {k}", fontsize=8 if small else 10)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return commands


BOUNDARY_RULES = {"clamped": "# nurbsub-boundary clamped", "edge-only": "t interpolateboundary 1/0/0 2",
                  "edge-and-corner": "t interpolateboundary 1/0/0 1"}


def boundary_rules(exe, work, open_mesh, creased, levels, out, small):
    """Top row: `open_mesh` at `levels` under each boundary rule (`--boundary RULE` when the CLI
    has it, else a copy of the file with the rule's OBJ line), its control mesh faintly
    underneath (seen through the surface). Bottom row: `creased` (a closed mesh with `t crease`
    lines) at levels 0..levels, the edges still sharp (sharpness > 0, as the output OBJ's
    `t crease` lines say) in red. Refuses to draw rules that give the same points (a rule that
    did not reach the subdivision)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    help_text = subprocess.run([exe, "subdivide", "--help"], stdin=subprocess.DEVNULL, capture_output=True,
                               text=True).stdout
    flag = re.search(r"^\s*--boundary\b", help_text, re.M) is not None
    commands, results = [], {}
    fig = plt.figure(figsize=(2 * (levels + 1), 4.8) if small else (3.2 * (levels + 1), 7.8), dpi=60 if small else 110)
    grid = fig.add_gridspec(2, 3 * (levels + 1), height_ratios=[1.3, 1])
    control = read_obj_mesh(open_mesh)
    top_view = view_of(58, -62)
    for col, rule in enumerate(BOUNDARY_RULES):
        path = work / f"{open_mesh.stem}-{rule}-{levels}.obj"
        if flag:
            commands.append(run(exe, "subdivide", open_mesh, "-o", path, "--levels", levels, "--boundary", rule))
        else:
            source = work / f"{open_mesh.stem}-{rule}.obj"
            source.write_text(open_mesh.read_text() + BOUNDARY_RULES[rule] + "\n")
            commands.append(run(exe, "subdivide", source, "-o", path, "--levels", levels))
        pts, faces = read_obj_mesh(path)
        results[rule] = pts
        ax = fig.add_subplot(grid[0, col * (levels + 1):(col + 1) * (levels + 1)], projection="3d")
        draw_mesh(ax, pts, faces, top_view, 0.15, control=control, small=small, edge_colour=(0.2, 0.25, 0.45, 0.2),
                  zoom=1.25, alpha=0.75)
        ax.set_title(f"{open_mesh.name}, level {levels},\nboundary {rule}" if col == 0 else f"boundary {rule}",
                     fontsize=8 if small else 10)
    if len({tuple(p) for p in results.values()}) < len(results):
        raise RuntimeError(f"{open_mesh.name}: two boundary rules gave the same points: "
                           + ", ".join(f"{rule} {len(p)} points" for rule, p in results.items()))
    crease_view = view_of(24, -58)
    for k in range(levels + 1):
        path = work / f"{creased.stem}-{k}.obj"
        commands.append(run(exe, "subdivide", creased, "-o", path, "--levels", k))
        pts, faces = read_obj_mesh(path)
        sharp = {e: s for e, s in read_obj_creases(path).items() if s > 0}
        ax = fig.add_subplot(grid[1, 3 * k:3 * k + 3], projection="3d")
        draw_mesh(ax, pts, faces, crease_view, 0.3 if k < 3 else 0.1, creases=sharp, small=small)
        left = f"sharpness {max(sharp.values()):g}" if sharp else "sharpness 0 (smooth)"
        ax.set_title((f"{creased.name}, level {k},\n" if k == 0 else f"level {k},\n") + left, fontsize=8 if small else 10)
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
        rule_commands = boundary_rules(exe, pathlib.Path(tmp), DATA / "disc-5.obj", DATA / "cube-crease.obj", levels,
                                       out / "boundary-rules.png", a.small)

    for cmd in made:
        print(shown(cmd))
    print(f"convergence.png: {len(commands)} nurbsub evaluate/subdivide runs on data/curve-cubic-nonuniform.json's "
          "points with degrees 2-5, then matplotlib")
    for d, dist in results.items():
        print(f"  degree {d}: " + " ".join(f"{x:.3g}" for x in dist))
    print(f"quad-meshes-levels.png: {len(quad_commands)} runs of the form "
          f"{shown(quad_commands[-1]).replace(str(pathlib.Path(quad_commands[-1][4]).parent) + '/', '')}, "
          "drawn with matplotlib")
    print(f"boundary-rules.png: {len(rule_commands)} runs, drawn with matplotlib:")
    for c, rule in zip(rule_commands, BOUNDARY_RULES):
        text = bare(c)
        if "--boundary" not in c:
            text += f" ({pathlib.Path(c[2]).name}: data/{pathlib.Path(c[2]).name.replace('-' + rule, '')} and the line " \
                    f"`{BOUNDARY_RULES[rule]}`)"
        print("  " + text)
    print(f"  {bare(rule_commands[-1])} for K = 0..{levels}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
