"""nurbsub.read_mesh and nurbsub.write_mesh: every mesh format the CLI reads and writes, round
trips bit for bit, the points checked against pymeshlab's own readers, and a written file
subdivided by the CLI as subdivide_mesh subdivides the same arrays."""
import json

import numpy as np
import pytest

import nurbsub
from conftest import DATA, run_cli

FORMATS = ["obj", "off", "ply", "om", "json"]


def faces_list(faces):
    return [list(map(int, f)) for f in faces]


def cube_with_intervals():
    m = nurbsub.read_mesh(DATA / "cube.obj")
    # Three strips (one per axis) get different intervals; the cube's points are exact.
    m["intervals"] = np.array([[0, 1, 0.75], [1, 2, 1.5], [0, 4, 2.25]])
    m["degree"] = 3
    return m


def test_read_cube_obj():
    m = nurbsub.read_mesh(DATA / "cube.obj")
    assert set(m) == {"points", "faces", "intervals", "degree", "boundary", "creases", "corners", "crease_method"}
    assert m["boundary"] is None and m["creases"] is None and m["corners"] is None and m["crease_method"] is None
    # The file's own lines (data/cube.obj), 1-based there.
    assert m["points"].tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                                    [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
    assert m["faces"].tolist() == [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4],
                                   [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
    assert m["faces"].dtype == np.int64
    assert m["intervals"] is None and m["degree"] is None
    with pytest.raises(ValueError, match="nurbsub.read"):
        nurbsub.read_mesh(DATA / "curve-cubic-nonuniform.json")


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip_is_bit_exact(tmp_path, fmt):
    m = cube_with_intervals()
    rng = np.random.default_rng(21)
    m["points"] = m["points"] + rng.normal(scale=1e-3, size=m["points"].shape)  # 17 digits needed
    path = tmp_path / f"cube.{fmt}"
    nurbsub.write_mesh(path, m)
    back = nurbsub.read_mesh(path)
    assert back["points"].tobytes() == np.ascontiguousarray(m["points"]).tobytes()
    assert faces_list(back["faces"]) == faces_list(m["faces"])
    assert back["degree"] == 3
    # One row per strip; the strips named by other edges in the input carry the same values.
    got = {frozenset((int(i), int(j))): h for i, j, h in back["intervals"]}
    assert sorted(got.values()) == [0.75, 1.5, 2.25]
    again = tmp_path / f"again.{fmt}"
    nurbsub.write_mesh(again, back)
    assert nurbsub.read_mesh(again)["intervals"].tobytes() == back["intervals"].tobytes()


@pytest.mark.parametrize("fmt", ["obj", "off", "ply"])
def test_points_agree_with_pymeshlab(tmp_path, fmt):
    pymeshlab = pytest.importorskip("pymeshlab")
    m = cube_with_intervals()
    m["points"] = m["points"] * np.pi  # not exact in decimal
    path = tmp_path / f"cube.{fmt}"
    nurbsub.write_mesh(path, m)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(path))
    theirs = ms.current_mesh()
    # pymeshlab splits each quad into two triangles; the points in the same order, as doubles.
    assert theirs.vertex_number() == 8 and theirs.face_number() == 12
    assert np.array_equal(theirs.vertex_matrix(), m["points"])


def test_pymeshlab_mesh_reads_back(tmp_path):
    pymeshlab = pytest.importorskip("pymeshlab")
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(DATA / "cube.obj"))
    ms.save_current_mesh(str(tmp_path / "theirs.ply"), binary=False, save_face_color=False)
    m = nurbsub.read_mesh(tmp_path / "theirs.ply")
    # pymeshlab writes floats: the cube's coordinates are exact in them.
    assert m["points"].tolist() == ms.current_mesh().vertex_matrix().tolist()
    assert len(faces_list(m["faces"])) == ms.current_mesh().face_number()


@pytest.mark.parametrize("fmt", FORMATS)
def test_cli_subdivides_a_written_mesh_as_python_does(tmp_path, fmt):
    m = cube_with_intervals()
    path = tmp_path / f"cube.{fmt}"
    nurbsub.write_mesh(path, m)
    out = tmp_path / f"out.{fmt}"
    run_cli("subdivide", path, "-o", out, "--levels", "2")
    cli = nurbsub.read_mesh(out)
    pts, faces, intervals = nurbsub.subdivide_mesh(m["points"], m["faces"], m["intervals"], degree=3, levels=2)
    assert cli["points"].tobytes() == np.ascontiguousarray(pts).tobytes()
    assert faces_list(cli["faces"]) == faces_list(faces)
    # One row per strip, named by an edge of the mesh (text formats number edges afresh, so
    # each side may name another edge of the same strip).
    assert sorted(cli["intervals"][:, 2]) == sorted(intervals[:, 2])
    edges = {frozenset(e) for f in faces_list(faces) for e in zip(f, f[1:] + f[:1])}
    assert all(frozenset((int(i), int(j))) in edges for i, j, _ in cli["intervals"])


def test_write_mesh_refuses_bad_data_and_leaves_no_file(tmp_path):
    m = cube_with_intervals()
    path = tmp_path / "bad.obj"
    with pytest.raises(ValueError, match="unknown key 'interval'"):
        nurbsub.write_mesh(path, {"points": m["points"], "faces": m["faces"], "interval": m["intervals"]})
    with pytest.raises(ValueError, match="no 'faces'"):
        nurbsub.write_mesh(path, {"points": m["points"]})
    with pytest.raises(ValueError, match="negative"):
        nurbsub.write_mesh(path, dict(m, intervals=[[0, 1, -1.0]]))
    with pytest.raises(ValueError, match="degree 0"):
        nurbsub.write_mesh(path, dict(m, degree=0))
    with pytest.raises(TypeError, match="dict"):
        nurbsub.write_mesh(path, (m["points"], m["faces"]))
    assert list(tmp_path.iterdir()) == []


def test_read_mesh_refuses_what_it_cannot_carry(tmp_path):
    # A grid mesh the CLI wrote with its surface's knot data: read() gives the Surface.
    out = tmp_path / "grid.om"
    run_cli("subdivide", DATA / "plain-grid.obj", "-o", out, "--boundary", "clamped")
    with pytest.raises(ValueError, match="grid surface's knot data.*nurbsub.read"):
        nurbsub.read_mesh(out)
    assert isinstance(nurbsub.read(out), nurbsub.Surface)


@pytest.mark.parametrize("name", ["cup-5.obj", "top-6.obj"])
def test_open_and_closed_meshes_subdivide_as_in_the_cli(tmp_path, name):
    # cup-5: a boundary loop and a pole of valence 5; top-6: closed, valence 6.
    m = nurbsub.read_mesh(DATA / name)
    out = tmp_path / "out.om"
    run_cli("subdivide", DATA / name, "-o", out, "--levels", "2")
    cli = nurbsub.read_mesh(out)
    pts, faces, _ = nurbsub.subdivide_mesh(m["points"], m["faces"], m["intervals"],
                                           degree=m["degree"] or 3, levels=2)
    assert cli["points"].tobytes() == np.ascontiguousarray(pts).tobytes()
    assert faces_list(cli["faces"]) == faces_list(faces)


def test_a_grid_without_knot_data_subdivides_as_in_python(tmp_path):
    nu, nv = 5, 6
    pts = np.array([[i, j, 0.1 * i * j] for i in range(nu) for j in range(nv)], dtype=float)
    faces = [[i * nv + j, (i + 1) * nv + j, (i + 1) * nv + j + 1, i * nv + j + 1]
             for i in range(nu - 1) for j in range(nv - 1)]
    nurbsub.write_mesh(tmp_path / "grid.obj", {"points": pts, "faces": faces})
    run_cli("subdivide", tmp_path / "grid.obj", "-o", tmp_path / "out.json")
    cli = nurbsub.read(tmp_path / "out.json").points.reshape(-1, 3)  # the grid path's Surface
    ours, _, _ = nurbsub.subdivide_mesh(pts, faces)
    key = lambda a: a[np.lexsort(a.T[::-1])]
    assert key(cli).tobytes() == key(np.array(ours)).tobytes()
