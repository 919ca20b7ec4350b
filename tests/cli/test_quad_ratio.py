"""--ratio on the quad-mesh path against the grid path: a torus with random strip intervals, once
as a JSON mesh model (the quad path) and once as a periodic JSON surface (the grid path). Every
strip keeps the direction of its first level, so the two give the same points (to rounding) and
the same interval on every edge, at every level and for every ratio; and a level written to a
file and subdivided again continues the same way."""
import itertools
import json
import math
import random

import pytest

NU, NV = 5, 4


def torus_inputs(tmp_path, seed=7):
    rnd = random.Random(seed)
    hu = [round(rnd.uniform(0.3, 2.0), 3) for _ in range(NU)]
    hv = [round(rnd.uniform(0.3, 2.0), 3) for _ in range(NV)]
    pts = []
    for i in range(NU):
        row = []
        for j in range(NV):
            a, b = 2 * math.pi * i / NU, 2 * math.pi * j / NV
            row.append([(2 + 0.7 * math.cos(b)) * math.cos(a), (2 + 0.7 * math.cos(b)) * math.sin(a),
                        0.7 * math.sin(b) + 0.1 * i])
        pts.append(row)
    grid = tmp_path / "torus-grid.json"
    grid.write_text(json.dumps({
        "type": "surface", "points": pts,
        "u": {"degree": 3, "periodic": True, "intervals": hu},
        "v": {"degree": 3, "periodic": True, "intervals": hv}}))
    node = lambda i, j: (i % NU) * NV + j % NV
    faces = [[node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]
             for i in range(NU) for j in range(NV)]
    intervals = [[node(i, 0), node(i + 1, 0), hu[i]] for i in range(NU)]
    intervals += [[node(0, j), node(0, j + 1), hv[j]] for j in range(NV)]
    mesh = tmp_path / "torus-mesh.json"
    mesh.write_text(json.dumps({"type": "mesh", "degree": 3,
                                "points": [p for row in pts for p in row],
                                "faces": faces, "intervals": intervals}))
    return grid, mesh


def nearest_map(points, targets, tol):
    """Index of the target each point coincides with (within tol), by buckets of size tol."""
    buckets = {}
    for k, q in enumerate(targets):
        buckets.setdefault(tuple(math.floor(c / tol) for c in q), []).append(k)
    out = []
    for p in points:
        key = tuple(math.floor(c / tol) for c in p)
        found = [k for d in itertools.product((-1, 0, 1), repeat=3)
                 for k in buckets.get(tuple(a + b for a, b in zip(key, d)), [])
                 if math.dist(p, targets[k]) <= tol]
        assert len(found) == 1, f"{p}: {len(found)} grid points within {tol}"
        out.append(found[0])
    return out


def subdivide(run, src, out, levels, ratio):
    run("subdivide", src, "-o", out, "--levels", levels, "--ratio", ratio, check=0)
    return json.loads(out.read_text())


def compare_with_grid(grid_out, mesh_out):
    g_pts = [tuple(p) for row in grid_out["points"] for p in row]
    nv = len(grid_out["points"][0])
    hu, hv = grid_out["u"]["intervals"], grid_out["v"]["intervals"]
    size = math.dist([min(c) for c in zip(*g_pts)], [max(c) for c in zip(*g_pts)])
    m_pts = [tuple(p) for p in mesh_out["points"]]
    assert len(m_pts) == len(g_pts)
    where = nearest_map(m_pts, g_pts, 1e-13 * size)
    assert sorted(where) == list(range(len(g_pts)))
    # Every strip's interval where the grid has it: an edge (i, j) - (i + 1, j) carries u
    # interval i (odd degree: interval i on the edge from point i to i + 1).
    nu = len(grid_out["points"])
    for a, b, h in mesh_out["intervals"]:
        (ia, ja), (ib, jb) = divmod(where[a], nv), divmod(where[b], nv)
        if ja == jb:
            lo = ia if (ia + 1) % nu == ib else ib
            assert h == hu[lo], (a, b, h, hu[lo])
        else:
            assert ia == ib
            lo = ja if (ja + 1) % nv == jb else jb
            assert h == hv[lo], (a, b, h, hv[lo])


@pytest.mark.parametrize("ratio", [0.3, 0.5, 0.8])
@pytest.mark.parametrize("levels", [1, 2, 3])
def test_quad_path_equals_grid_path_for_every_ratio(run, tmp_path, ratio, levels):
    grid, mesh = torus_inputs(tmp_path)
    g = subdivide(run, grid, tmp_path / "g.json", levels, ratio)
    m = subdivide(run, mesh, tmp_path / "m.json", levels, ratio)
    compare_with_grid(g, m)


@pytest.mark.parametrize("ext", ["json", "obj", "om"])
def test_one_level_at_a_time_through_a_file_equals_levels_at_once(run, tmp_path, ext):
    grid, mesh = torus_inputs(tmp_path, seed=11)
    src = mesh
    for level in range(1, 4):
        step = tmp_path / f"step-{level}.{ext}"
        run("subdivide", src, "-o", step, "--ratio", 0.3, check=0)
        src = step
    last = tmp_path / "last.json"
    run("convert", src, last, check=0)
    g = subdivide(run, grid, tmp_path / "g.json", 3, 0.3)
    compare_with_grid(g, json.loads(last.read_text()))


def test_a_file_that_carries_its_ratios_keeps_them_and_says_so(run, tmp_path):
    """An output written with --ratio carries each strip's ratio with its direction, as knot data;
    knot data win over the command line (as the degree does), so a later run keeps them, and the
    note says that --ratio does not apply to those strips instead of ignoring it silently."""
    grid, mesh = torus_inputs(tmp_path, seed=5)
    first = tmp_path / "first.json"
    p = run("subdivide", mesh, "-o", first, "--ratio", 0.3, check=0)
    assert "ratio of their own" not in p.stderr  # the input carries none
    again = tmp_path / "again.json"
    p = run("subdivide", first, "-o", again, "--ratio", 0.7, check=0)
    strips = 2 * (NU + NV)  # one level splits each strip in two
    assert f"{first}: {strips} of {strips} strips carry a new-knot ratio of their own" in p.stderr
    assert "--ratio does not apply to them" in p.stderr
    # The strips kept 0.3: two levels of the grid at 0.3, not 0.3 then 0.7.
    compare_with_grid(subdivide(run, grid, tmp_path / "g.json", 2, 0.3), json.loads(again.read_text()))
