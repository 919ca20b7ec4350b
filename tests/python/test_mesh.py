"""nurbsub.subdivide_mesh against exact tensor-product knot insertion on the grid's knots."""
import numpy as np
import pytest

import nurbsub
from conftest import as_float, exact_level


def grid_mesh(nu, nv):
    """An open nu x nv grid: vertex i * nv + j at (i, j, z), quads (i,j), (i+1,j), (i+1,j+1), (i,j+1)."""
    rng = np.random.default_rng(2)
    pts = np.array([[i, j, rng.normal()] for i in range(nu) for j in range(nv)], dtype=float)
    faces = [[i * nv + j, (i + 1) * nv + j, (i + 1) * nv + j + 1, i * nv + j + 1]
             for i in range(nu - 1) for j in range(nv - 1)]
    return pts, np.array(faces)


def exact_grid(P, ku, kv, d):
    """One level on a grid, exactly: along v in every row, then along u in every column."""
    rows = [exact_level(d, kv, P[i])[1] for i in range(P.shape[0])]
    Uv = exact_level(d, kv, P[0])[0]
    cols = [exact_level(d, ku, [r[j] for r in rows]) for j in range(len(rows[0]))]
    Uu = cols[0][0]
    return np.array([[as_float([c[1][i]])[0] for c in cols] for i in range(len(cols[0][1]))]), Uu, Uv


def assert_same_point_set(got, expected, tol=1e-12):
    assert got.shape == expected.shape
    dist = np.linalg.norm(got[:, None, :] - expected[None, :, :], axis=2)
    assert dist.min(axis=1).max() < tol and dist.min(axis=0).max() < tol


def test_uniform_grid_is_exact_insertion():
    nu, nv, d = 6, 5, 3
    pts, faces = grid_mesh(nu, nv)
    new_pts, new_faces, intervals = nurbsub.subdivide_mesh(pts, faces)
    # No knot data: uniform intervals of 1 with clamped open sides.
    ku = [0] * 4 + list(range(1, nu - 3)) + [nu - 3] * 4
    kv = [0] * 4 + list(range(1, nv - 3)) + [nv - 3] * 4
    expected, Uu, Uv = exact_grid(pts.reshape(nu, nv, 3), ku, kv, d)
    assert_same_point_set(new_pts, expected.reshape(-1, 3))
    assert new_faces.shape == ((expected.shape[0] - 1) * (expected.shape[1] - 1), 4)
    assert new_faces.dtype == np.int64 and new_faces.min() == 0 and new_faces.max() == len(new_pts) - 1
    # One row per strip, each an edge of the new mesh; intervals halved.
    edges = {frozenset(e) for f in new_faces.tolist() for e in zip(f, f[1:] + f[:1])}
    assert all(frozenset((int(i), int(j))) in edges for i, j, _ in intervals)
    assert len(intervals) == (expected.shape[0] - 1) + (expected.shape[1] - 1)
    assert sorted(set(intervals[:, 2])) == [0.0, 0.5]


def test_intervals_set_whole_strips():
    nu, nv, d = 6, 5, 3
    pts, faces = grid_mesh(nu, nv)
    # Edge (2*nv, 3*nv) runs along u from node (2, 0) to (3, 0): the strip of u interval 3 + 1
    # (full vector, cubic: edge a carries a + 2). Edge (1, 2) runs along v: v interval 1 + 2.
    new_pts, _, intervals = nurbsub.subdivide_mesh(pts, faces, intervals=[[2 * nv, 3 * nv, 2.0], [1, 2, 0.5]],
                                                   levels=2)
    ku = np.cumsum([0, 0, 0, 0, 1, 2, 1, 0, 0, 0]).tolist()  # intervals 0 0 0 1 2 1 0 0 0
    kv = np.cumsum([0, 0, 0, 0, 0.5, 1, 0, 0, 0]).tolist()   # intervals 0 0 0 0.5 1 0 0 0
    P = pts.reshape(nu, nv, 3)
    e1, u1, v1 = exact_grid(P, ku, kv, d)
    e2, _, _ = exact_grid(e1, u1, v1, d)
    assert_same_point_set(new_pts, e2.reshape(-1, 3))
    assert sorted(set(intervals[:, 2])) == [0.0, 0.125, 0.25, 0.5]


def test_points_are_a_read_only_view_of_the_new_mesh():
    pts, faces = grid_mesh(5, 5)
    new_pts, new_faces, _ = nurbsub.subdivide_mesh(pts, faces, levels=1)
    assert not new_pts.flags.writeable and new_pts.flags.c_contiguous and new_pts.dtype == np.float64
    assert new_pts.base is not None  # the mesh's own storage, kept alive by the array
    assert new_faces.flags.writeable


def test_errors():
    pts, faces = grid_mesh(5, 4)
    with pytest.raises(ValueError, match="ev_rule"):
        nurbsub.subdivide_mesh(pts, faces, ev_rule="catmull-clark")
    with pytest.raises(ValueError, match="expected shape \\(m, 4\\)"):
        nurbsub.subdivide_mesh(pts, faces[:, :3])
    with pytest.raises(ValueError, match="out of range"):
        nurbsub.subdivide_mesh(pts, np.vstack([faces, [[0, 1, 2, 99]]]))
    with pytest.raises(ValueError, match="share no edge"):
        nurbsub.subdivide_mesh(pts, faces, intervals=[[0, 5, 1.0]])
    with pytest.raises(ValueError, match="integer"):
        nurbsub.subdivide_mesh(pts, faces.astype(float))
    with pytest.raises(ValueError):  # a hole: not one structured grid
        nurbsub.subdivide_mesh(pts, np.delete(faces, 4, axis=0))
