"""nurbsub.Surface against geomdl (evaluation) and exact tensor-product knot insertion."""
import numpy as np
from geomdl import BSpline

import nurbsub
from conftest import as_float, exact_level

KU = [0, 0, 0, 0, 1, 2.5, 3, 3, 3, 3]
KV = [0, 0, 0, 1, 1.5, 4, 4, 4]


def grid():
    return np.random.default_rng(11).normal(size=(6, 5, 3))


def test_properties():
    s = nurbsub.Surface(3, 2, grid(), knots_u=KU, knots_v=KV)
    assert (s.degree_u, s.degree_v, s.dim) == (3, 2, 3)
    assert s.points.shape == (6, 5, 3) and s.weights is None
    np.testing.assert_array_equal(s.knots_u, KU)
    np.testing.assert_array_equal(s.knots_v, KV)
    np.testing.assert_array_equal(s.intervals_v, np.diff(KV))
    assert s.domain_u == (0.0, 3.0) and s.domain_v == (0.0, 4.0)


def test_evaluate_matches_geomdl():
    P = grid()
    s = nurbsub.Surface(3, 2, P, knots_u=KU, knots_v=KV)
    g = BSpline.Surface(normalize_kv=False)
    g.degree_u, g.degree_v = 3, 2
    g.ctrlpts_size_u, g.ctrlpts_size_v = 6, 5
    g.ctrlpts = P.reshape(-1, 3).tolist()  # u-major, v fastest: as nurbsub stores them
    g.knotvector_u, g.knotvector_v = KU, KV
    u, v = np.meshgrid(np.linspace(0, 3, 7), np.linspace(0, 4, 9), indexing="ij")
    got = s.evaluate(u, v)
    assert got.shape == (7, 9, 3)
    expected = np.array([g.evaluate_single((float(a), float(b))) for a, b in zip(u.ravel(), v.ravel())])
    np.testing.assert_allclose(got.reshape(-1, 3), expected, atol=1e-12)
    # Broadcasting: a scalar u against an array of v.
    np.testing.assert_allclose(s.evaluate(1.25, v[0]), s.evaluate(np.full(9, 1.25), v[0]), atol=0)


def test_subdivide_is_tensor_knot_insertion():
    P = grid()
    s = nurbsub.Surface(3, 2, P, knots_u=KU, knots_v=KV)
    f = s.subdivide()
    # Exact: insert along v in every row, then along u in every column.
    rows = []
    for i in range(6):
        Uv, Pv = exact_level(2, KV, P[i])
        rows.append(Pv)
    cols = []
    for j in range(len(rows[0])):
        Uu, Pu = exact_level(3, KU, [rows[i][j] for i in range(6)])
        cols.append(Pu)
    expected = np.array([[as_float([cols[j][i]])[0] for j in range(len(cols))] for i in range(len(cols[0]))])
    np.testing.assert_array_equal(f.knots_u, [float(x) for x in Uu])
    np.testing.assert_array_equal(f.knots_v, [float(x) for x in Uv])
    np.testing.assert_allclose(f.points, expected, atol=1e-13)
    # Threads give the same result, bit for bit.
    np.testing.assert_array_equal(s.subdivide(levels=2, threads=2).points, s.subdivide(levels=2).points)


def test_rational_periodic_surface_keeps_its_shape():
    P = grid()[:, :4]
    w = np.random.default_rng(5).uniform(0.5, 2, size=(6, 4))
    s = nurbsub.Surface(3, 3, P, knots_u=KU, intervals_v=[1, 2, 1, 1], periodic_v=True, weights=w)
    assert s.rational and s.periodic_v
    np.testing.assert_array_equal(s.weights, w)
    u, v = np.meshgrid(np.linspace(0, 3, 5), np.linspace(0, 5, 6), indexing="ij")
    np.testing.assert_allclose(s.subdivide(levels=2).evaluate(u, v), s.evaluate(u, v), atol=1e-12)
