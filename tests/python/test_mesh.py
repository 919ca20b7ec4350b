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
    # No knot data, asked for clamped ends (the default at degree 3 is edge-only): uniform
    # intervals of 1 with clamped open sides, the grid path.
    new_pts, new_faces, intervals = nurbsub.subdivide_mesh(pts, faces, boundary="clamped")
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
    with pytest.raises(ValueError, match="nonsense"):
        nurbsub.subdivide_mesh(pts, faces, ev_rule="nonsense")
    # Triangles cut from a grid's quads: not a grid, so the quad-mesh path, which names the fault.
    with pytest.raises(ValueError, match="vertex 4 is not manifold"):
        nurbsub.subdivide_mesh(pts, faces[:, :3])
    with pytest.raises(ValueError, match="out of range"):
        nurbsub.subdivide_mesh(pts, np.vstack([faces, [[0, 1, 2, 99]]]))
    with pytest.raises(ValueError, match="share no edge"):
        nurbsub.subdivide_mesh(pts, faces, intervals=[[0, 5, 1.0]])
    with pytest.raises(ValueError, match="integer"):
        nurbsub.subdivide_mesh(pts, faces.astype(float))
    with pytest.raises(ValueError):  # a hole: not one structured grid, refused under clamped
        nurbsub.subdivide_mesh(pts, np.delete(faces, 4, axis=0), boundary="clamped")


def catmull_clark(points, faces):
    """One level of Catmull-Clark on a closed polygon mesh, written from its rules (the oracle)."""
    P = np.asarray(points, dtype=float)
    edges, edge_faces = {}, {}
    for fi, f in enumerate(faces):
        for a, b in zip(f, f[1:] + f[:1]):
            key = frozenset((a, b))
            edges.setdefault(key, len(edges))
            edge_faces.setdefault(key, []).append(fi)
    F = np.array([P[f].mean(axis=0) for f in faces])
    E = np.zeros((len(edges), 3))
    for key, e in edges.items():
        a, b = tuple(key)
        E[e] = (P[a] + P[b] + F[edge_faces[key][0]] + F[edge_faces[key][1]]) / 4
    V = np.zeros_like(P)
    for v in range(len(P)):
        fs = [fi for fi, f in enumerate(faces) if v in f]
        nbrs = [next(iter(k - {v})) for k in edges if v in k]
        n = len(nbrs)
        R = ((P[v] + P[nbrs]) / 2).mean(axis=0)  # mean of the edge midpoints
        V[v] = (F[fs].mean(axis=0) + 2 * R + (n - 3) * P[v]) / n
    return np.vstack([V, E, F])


def cube():
    pts = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=float)
    pts += np.random.default_rng(5).normal(scale=0.1, size=pts.shape)
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    return pts, faces


def test_cube_takes_the_quad_path_and_is_catmull_clark():
    pts, faces = cube()
    new_pts, new_faces, intervals = nurbsub.subdivide_mesh(pts, np.array(faces))
    assert_same_point_set(new_pts, catmull_clark(pts, faces))
    assert new_faces.shape == (24, 4) and new_faces.dtype == np.int64
    # One row per strip of the refined cube (its 48 edges are in 6 loops of 8). Uniform knots
    # stay uniform and are stored as none (the quad layer's convention), so every strip says 1.
    assert len(intervals) == 6 and set(intervals[:, 2]) == {1.0}
    edges = {frozenset(e) for f in new_faces.tolist() for e in zip(f, f[1:] + f[:1])}
    assert all(frozenset((int(i), int(j))) in edges for i, j, _ in intervals)


def test_polygon_faces_of_any_size_are_catmull_clark_twice():
    # A pentagonal prism: two pentagons and five quads, faces as a ragged list.
    a = 2 * np.pi * np.arange(5) / 5
    pts = np.array([[np.cos(t), np.sin(t), z] for z in (0.0, 1.0) for t in a])
    faces = [[4, 3, 2, 1, 0], [5, 6, 7, 8, 9]] + [[k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k] for k in range(5)]
    once, f1, _ = nurbsub.subdivide_mesh(pts, faces, ev_rule="catmull-clark")
    expected1 = catmull_clark(pts, faces)
    assert_same_point_set(once, expected1)
    twice, _, _ = nurbsub.subdivide_mesh(pts, faces, levels=2)
    assert_same_point_set(twice, catmull_clark(np.asarray(once), f1.tolist()))


def test_strip_intervals_on_a_mesh_with_extraordinary_vertices():
    pts, faces = cube()
    # The strip through edge (0, 2) (four parallel edges around the cube) gets interval 2.
    new_pts, _, intervals = nurbsub.subdivide_mesh(pts, faces, intervals=[[0, 2, 2.0]], degree=3, levels=2)
    assert sorted(set(intervals[:, 2])) == [0.25, 0.5]
    assert len(new_pts) == 98  # 6 * 16 faces: F + 2 vertices
    uniform, _, _ = nurbsub.subdivide_mesh(pts, faces, levels=2)
    assert np.abs(new_pts - uniform).max() > 1e-3  # the intervals do change the points
    with pytest.raises(ValueError, match="already has interval"):
        nurbsub.subdivide_mesh(pts, faces, intervals=[[0, 2, 2.0], [4, 6, 3.0]])


def test_even_degree_on_the_cube_gives_the_dual_mesh():
    pts, faces = cube()
    new_pts, new_faces, _ = nurbsub.subdivide_mesh(pts, faces, degree=2)
    # The dual of the refined cube: a point per refined quad, a face per refined vertex
    # (triangles at the 8 corners, quads elsewhere), given as a list since sizes differ.
    assert len(new_pts) == 24
    assert sorted(len(f) for f in new_faces) == [3] * 8 + [4] * 18


def test_quad_path_errors():
    pts, faces = cube()
    with pytest.raises(ValueError, match="catmull-clark"):
        nurbsub.subdivide_mesh(pts, faces, degree=5, ev_rule="catmull-clark")
    with pytest.raises(ValueError, match="preserve"):
        nurbsub.subdivide_mesh(pts, faces, multiplicity="grow")
    with pytest.raises(ValueError, match="out of range"):
        nurbsub.subdivide_mesh(pts, faces + [[0, 1, 99]])
