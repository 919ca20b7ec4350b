"""nurbsub.read and nurbsub.write against the CLI and against the files' own contents: reading
agrees with Python's json parser on JSON and with the CLI's `info` on every format; writing makes
the very bytes `nurbsub convert` writes, for every output format."""
import json
import re

import numpy as np
import pytest

import nurbsub
from conftest import DATA, run_cli


def cli_info(path, *options):
    """The CLI's `info` as (kind, sizes, bounds)."""
    out = run_cli("info", path, *options).stdout
    bounds = [tuple(map(float, b)) for b in re.findall(r"\[([-\d.e+]+), ([-\d.e+]+)\]", out.split("bounds:")[1])]
    return out, np.array(bounds)


def model_bounds(m):
    p = m.points.reshape(-1, m.dim)
    return np.stack([p.min(axis=0), p.max(axis=0)], axis=1)


def test_read_json_matches_the_file():
    path = DATA / "curve-cubic-nonuniform.json"
    raw = json.loads(path.read_text())
    c = nurbsub.read(path)
    assert isinstance(c, nurbsub.Curve) and c.degree == raw["degree"]
    np.testing.assert_array_equal(c.knots, raw["knots"])
    np.testing.assert_array_equal(c.points, raw["points"])


@pytest.mark.parametrize("name", ["curve-cubic-nonuniform.json", "curve-periodic-quadratic.json",
                                  "curve-rational-circle.json", "surface-small.json", "grid-crease.obj",
                                  "nurbs-cylinder.obj", "plain-grid.obj", "torus.off", "tube.obj"])
def test_read_agrees_with_cli_info(name):
    m = nurbsub.read(DATA / name)
    # read() gives a grid mesh's surface, whose open sides are clamped: the CLI's grid path,
    # which takes an open grid without knot data under the boundary rule clamped only.
    out, bounds = cli_info(DATA / name, "--boundary", "clamped")
    if isinstance(m, nurbsub.Curve):
        assert f"curve{', rational' if m.rational else ''}, {m.points.shape[0]} points, {m.dim}D" in out
    else:
        nu, nv = m.points.shape[:2]
        assert f"grid {nu} x {nv} points (u x v), {m.dim}D" in out
    np.testing.assert_array_equal(model_bounds(m), bounds)


@pytest.mark.parametrize("src,ext", [("curve-cubic-nonuniform.json", ".json"), ("curve-cubic-nonuniform.json", ".obj"),
                                     ("curve-cubic-nonuniform.json", ".svg"), ("surface-small.json", ".json"),
                                     ("grid-crease.obj", ".obj"), ("grid-crease.obj", ".off"), ("grid-crease.obj", ".ply"),
                                     ("grid-crease.obj", ".om"), ("nurbs-cylinder.obj", ".obj")])
def test_write_matches_cli_convert(tmp, src, ext):
    ours, theirs = tmp / f"py{ext}", tmp / f"cli{ext}"
    model = nurbsub.read(DATA / src)
    nurbsub.write(model, ours)
    # Models go to .obj as free-form geometry, as in the CLI; read() makes a grid mesh a Surface,
    # so the CLI, which keeps a mesh a mesh, is told with --freeform.
    mesh_source = "cstype" not in (DATA / src).read_text(errors="replace")
    flags = ["--freeform"] if ext == ".obj" and src.endswith(".obj") and mesh_source else []
    if isinstance(model, nurbsub.Curve) and ext == ".obj":
        with pytest.raises(ValueError, match="a curve has no polygon mesh"):
            nurbsub.write(model, tmp / "mesh.obj", freeform=False)
    run_cli("convert", DATA / src, theirs, *flags)
    if ext == ".om" and mesh_source:
        # The CLI writes the mesh it read, its properties in the order they were read; write()
        # the Surface's mesh: the same model, not the same bytes.
        a, b = nurbsub.read(ours), nurbsub.read(theirs)
        np.testing.assert_array_equal(a.points, b.points)
        np.testing.assert_array_equal(a.knots_u, b.knots_u)
        np.testing.assert_array_equal(a.knots_v, b.knots_v)
    else:
        assert ours.read_bytes() == theirs.read_bytes()
    # and what was written reads back to the same model
    if ext != ".svg":
        a, b = nurbsub.read(DATA / src), nurbsub.read(ours)
        # (OBJ free-form geometry is 3D: a 2D curve comes back with z = 0)
        np.testing.assert_array_equal(b.points[..., :a.dim], a.points)
        assert not b.points[..., a.dim:].any()


def test_write_svg_levels_matches_cli_subdivide(tmp):
    c = nurbsub.read(DATA / "curve-cubic-nonuniform.json")
    levels = [c, c.subdivide(), c.subdivide(2)]
    nurbsub.write(levels[-1], tmp / "py.svg", levels=levels)
    run_cli("subdivide", DATA / "curve-cubic-nonuniform.json", "-o", tmp / "cli.svg", "--levels", 2)
    assert (tmp / "py.svg").read_bytes() == (tmp / "cli.svg").read_bytes()


def test_subdivided_model_matches_cli_subdivide(tmp):
    # The CLI's subdivide output, read back, equals the binding's subdivide of the same input.
    for name in ["curve-cubic-nonuniform.json", "surface-small.json"]:
        run_cli("subdivide", DATA / name, "-o", tmp / name, "--levels", 2, "--ratio", 0.3)
        cli = json.loads((tmp / name).read_text())
        ours = nurbsub.read(DATA / name).subdivide(levels=2, ratio=0.3)
        np.testing.assert_array_equal(ours.points, np.array(cli["points"]))


def test_read_errors_carry_the_cli_messages(tmp):
    bad = tmp / "bad.json"
    bad.write_text('{"type": "curve", "degree": 3, "knots": [0, 0, 0, 0, 2, 1, 3, 3, 3, 3], '
                   '"points": [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0], [5, 1]]}')
    cli = run_cli("info", bad, check=False)
    assert cli.returncode == 3
    with pytest.raises(ValueError) as e:
        nurbsub.read(bad)
    assert str(e.value) in cli.stderr and "bad.json" in str(e.value)
    missing = tmp / "missing.json"
    cli = run_cli("info", missing, check=False)
    assert cli.returncode == 5
    with pytest.raises(OSError) as e:
        nurbsub.read(missing)
    assert str(e.value) in cli.stderr
    with pytest.raises(ValueError, match="unknown output format"):
        nurbsub.write(nurbsub.read(DATA / "curve-cubic-nonuniform.json"), tmp / "x.xyz")
    with pytest.raises(TypeError):
        nurbsub.write("not a model", tmp / "x.json")
