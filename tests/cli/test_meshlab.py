"""Every mesh format nurbsub writes opens in MeshLab (pymeshlab) with the expected vertex count,
face count (MeshLab triangulates quads) and bounding box."""
import math

import pytest

from conftest import DATA, load_json

import pymeshlab  # installed by .ci/install-deps; a missing MeshLab is a failure, not a skip

SAMPLES = ["surface-small.json", "grid-crease.obj", "tube.obj", "torus.off", "nurbs-cylinder.obj"]


def expected(model):
    """Vertex count, quad count and bounding box of the control mesh of a JSON surface."""
    pts = model["points"]
    nu, nv = len(pts), len(pts[0])
    pu, pv = model["u"].get("periodic", False), model["v"].get("periodic", False)
    quads = (nu if pu else nu - 1) * (nv if pv else nv - 1)
    flat = [p for row in pts for p in row]
    lo = [min(p[k] for p in flat) for k in range(3)]
    hi = [max(p[k] for p in flat) for k in range(3)]
    return nu * nv, quads, lo, hi


@pytest.mark.parametrize("sample", SAMPLES)
@pytest.mark.parametrize("ext", ["obj", "off", "ply"])
def test_meshlab_opens_the_output(run, tmp_path, sample, ext):
    if not (DATA / sample).exists():
        pytest.fail(f"sample {sample} is missing from data/")
    ref = tmp_path / "ref.json"
    run("subdivide", DATA / sample, "-o", ref, check=0)
    out = tmp_path / f"out.{ext}"
    # A surface model to .obj is OBJ free-form unless --polygon-mesh asks for its control net.
    run("subdivide", DATA / sample, "-o", out, "--polygon-mesh", check=0)
    verts, quads, lo, hi = expected(load_json(ref))
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(out))
    m = ms.current_mesh()
    assert m.vertex_number() == verts
    assert m.face_number() == 2 * quads
    bb = m.bounding_box()
    for k in range(3):
        scale = max(1.0, abs(lo[k]), abs(hi[k]))
        # MeshLab keeps vertices as float for OBJ/OFF; allow single precision.
        assert math.isclose(bb.min()[k], lo[k], abs_tol=1e-6 * scale)
        assert math.isclose(bb.max()[k], hi[k], abs_tol=1e-6 * scale)


def test_meshlab_opens_evaluated_surfaces(run, tmp_path):
    out = tmp_path / "limit.ply"
    run("evaluate", DATA / "surface-small.json", "-o", out, "--samples", "20", "30", check=0)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(out))
    assert ms.current_mesh().vertex_number() == 600
