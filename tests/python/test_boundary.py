"""subdivide_mesh's boundary=, creases=, corners= and crease_method= keywords: the CLI's
--boundary (the same decision, boundary_rule_of, and the same path), and sharp features checked
before any work, each error naming its row."""
import numpy as np
import pytest

import nurbsub
from conftest import DATA, run_cli
from test_mesh import grid_mesh


def read_obj_points(path):
    return np.array([[float(x) for x in line.split()[1:4]] for line in path.read_text().splitlines()
                     if line.startswith("v ")])


def write_obj(path, pts, faces):
    path.write_text("".join(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in pts) +
                    "".join("f " + " ".join(str(v + 1) for v in f) + "\n" for f in faces))


@pytest.mark.parametrize("boundary", [None, "clamped", "edge-only", "edge-and-corner"])
def test_open_grid_as_the_cli(tmp_path, boundary):
    # The same arrays through the CLI (a file without knot data) and subdivide_mesh, with the
    # same boundary rule asked for or left to the default: the same points.
    pts, faces = grid_mesh(6, 5)
    src = tmp_path / "grid.obj"
    write_obj(src, pts, faces.tolist())
    out = tmp_path / "out.obj"
    run_cli("subdivide", src, "-o", out, *(["--boundary", boundary] if boundary else []))
    ours, _, _ = nurbsub.subdivide_mesh(pts, faces, boundary=boundary)
    theirs = read_obj_points(out)
    assert ours.shape == theirs.shape
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-12)


def test_boundary_errors_name_the_choices():
    pts, faces = grid_mesh(4, 4)
    with pytest.raises(ValueError, match="boundary: expected one of 'clamped', 'edge-only', 'edge-and-corner'"):
        nurbsub.subdivide_mesh(pts, faces, boundary="edge")
    with pytest.raises(TypeError, match="boundary"):
        nurbsub.subdivide_mesh(pts, faces, boundary=1)
    with pytest.raises(ValueError, match="crease_method: expected one of 'uniform', 'chaikin'"):
        nurbsub.subdivide_mesh(pts, faces, crease_method="smooth")


@pytest.mark.parametrize("kw,words", [
    (dict(creases=[(0, 1, 2.0), (0, 99, 1.0)]), r"creases\[1\]: vertex 99 is not a vertex of the mesh \(0 to 15\)"),
    (dict(creases=[(0, 5, 1.0)]), r"creases\[0\]: vertices 0 and 5 share no edge"),
    (dict(creases=[(0, 1, -1.0)]), r"creases\[0\]: the sharpness must be a finite number 0 or more"),
    (dict(creases=[(0, 1, float("nan"))]), r"creases\[0\]: the sharpness"),
    (dict(creases=[(0, 1)]), r"creases\[0\]: expected \(i, j, sharpness\)"),
    (dict(corners=[(16, 1.0)]), r"corners\[0\]: vertex 16 is not a vertex"),
    (dict(corners=[(0, float("inf"))]), r"corners\[0\]: the sharpness"),
    (dict(corners=[(0, 1.0, 2.0)]), r"corners\[0\]: expected \(vertex, sharpness\)"),
])
def test_sharp_feature_errors_name_the_row(kw, words):
    pts, faces = grid_mesh(4, 4)
    with pytest.raises(ValueError, match=words):
        nurbsub.subdivide_mesh(pts, faces, **kw)


def test_sharp_feature_types():
    pts, faces = grid_mesh(4, 4)
    with pytest.raises(TypeError, match="creases"):
        nurbsub.subdivide_mesh(pts, faces, creases=3)
    with pytest.raises(TypeError, match=r"creases\[0\]: the sharpness must be a number"):
        nurbsub.subdivide_mesh(pts, faces, creases=[(0, 1, "sharp")])


def test_intervals_are_knot_data_hence_clamped():
    # Given intervals are knot data, as a file's: the rule is clamped (boundary_rule_of), so an
    # open grid keeps the grid path and its intervals are the clamped grid's.
    pts, faces = grid_mesh(6, 5)
    rows = [[0, 5, 1.0]]
    with_rows, _, iv = nurbsub.subdivide_mesh(pts, faces, intervals=rows)
    asked, _, iv2 = nurbsub.subdivide_mesh(pts, faces, intervals=rows, boundary="clamped")
    np.testing.assert_array_equal(with_rows, asked)
    np.testing.assert_array_equal(iv, iv2)
    assert 0.0 in set(iv[:, 2])  # the clamped ends' zero strips


def test_creases_on_a_closed_mesh_run():
    # The cube with one crease loop and a corner: the quad-mesh path takes them.
    pts = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=float)
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    new, new_faces, _ = nurbsub.subdivide_mesh(pts, faces, creases=[(0, 1, 10.0), (1, 3, 2.5)],
                                               corners=[(7, 10.0)], crease_method="chaikin")
    assert new.shape == (26, 3) and len(new_faces) == 24


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".om", ".json"])
def test_read_mesh_and_write_mesh_carry_sharp_features(tmp_path, suffix):
    # A file written by the CLI's writers from the dict read_mesh gives, read back: the same
    # rule and sharpness (single precision, as stored), and subdivide_mesh given the same
    # keywords gives the CLI's points for that file.
    pts, faces = grid_mesh(5, 5)
    src = tmp_path / ("grid" + suffix)
    mesh = {"points": pts, "faces": faces, "boundary": "edge-and-corner",
            "creases": [(6, 7, 2.5), (7, 8, 10.0)], "corners": [(12, 1.5)], "crease_method": "chaikin"}
    nurbsub.write_mesh(src, mesh)
    back = nurbsub.read_mesh(src)
    assert back["boundary"] == "edge-and-corner"
    assert back["crease_method"] == "chaikin"
    assert sorted((min(i, j), max(i, j), s) for i, j, s in back["creases"]) == [(6, 7, 2.5), (7, 8, 10.0)]
    assert back["corners"] == [(12, 1.5)]
    out = tmp_path / "out.obj"
    run_cli("subdivide", src, "-o", out, "--levels", "2")
    ours, _, _ = nurbsub.subdivide_mesh(back["points"], back["faces"], levels=2, boundary=back["boundary"],
                                        creases=back["creases"], corners=back["corners"],
                                        crease_method=back["crease_method"])
    theirs = read_obj_points(out)
    assert ours.shape == theirs.shape
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-12)


def test_read_mesh_gives_none_without_sharp_features(tmp_path):
    pts, faces = grid_mesh(3, 3)
    src = tmp_path / "plain.obj"
    write_obj(src, pts, faces.tolist())
    back = nurbsub.read_mesh(src)
    assert back["boundary"] is None and back["creases"] is None and back["corners"] is None
    assert back["crease_method"] is None


def test_write_mesh_refuses_a_bad_boundary(tmp_path):
    pts, faces = grid_mesh(3, 3)
    with pytest.raises(ValueError, match="'boundary' must be None or one of"):
        nurbsub.write_mesh(tmp_path / "x.obj", {"points": pts, "faces": faces, "boundary": "edges"})
    assert not (tmp_path / "x.obj").exists()
