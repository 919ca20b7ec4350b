"""nurbsub.Curve and nurbsub.level_matrix against independent oracles: geomdl for evaluation,
exact knot insertion in fractions (conftest.exact_level) for subdivision and the level matrix."""
from fractions import Fraction

import numpy as np
import pytest
from geomdl import BSpline, NURBS

import nurbsub
from conftest import as_float, exact_level

KNOTS = [0, 0, 0, 0, 1, 1.5, 3, 4, 4, 4, 4]
POINTS = [[0, 0], [1, 2], [2, -1], [4, 3], [5, 0], [6, 2], [8, 1]]


def geomdl_curve(degree, knots, points, weights=None):
    c = NURBS.Curve(normalize_kv=False) if weights is not None else BSpline.Curve(normalize_kv=False)
    c.degree = degree
    if weights is None:
        c.ctrlpts = [list(map(float, p)) for p in points]
    else:
        c.ctrlptsw = [[float(x) * w for x in p] + [float(w)] for p, w in zip(points, weights)]
    c.knotvector = list(map(float, knots))
    return c


def test_properties_and_knots():
    c = nurbsub.Curve(3, POINTS, knots=KNOTS)
    assert c.degree == 3 and c.dim == 2 and not c.periodic and not c.rational
    assert c.weights is None
    np.testing.assert_array_equal(c.knots, KNOTS)
    np.testing.assert_array_equal(c.intervals, np.diff(KNOTS))
    assert c.domain == (0.0, 4.0)
    np.testing.assert_array_equal(c.points, POINTS)
    # Intervals give the same curve as the knots they are the differences of.
    d = nurbsub.Curve(3, POINTS, intervals=np.diff(KNOTS))
    np.testing.assert_array_equal(d.knots, KNOTS)


def test_default_knots_are_uniform_and_clamped():
    c = nurbsub.Curve(2, POINTS)
    np.testing.assert_array_equal(c.knots, [0, 0, 0, 1, 2, 3, 4, 5, 5, 5])


@pytest.mark.parametrize("degree,knots", [
    (3, KNOTS),
    (2, [0, 0, 0, 0.5, 2, 2.25, 3, 5, 5, 5]),
    (3, [0, 1, 2, 3.5, 4, 5, 6.5, 7, 8, 9, 10]),  # unclamped
    (5, [0, 0, 0, 0, 0, 0, 1, 3, 3, 3, 3, 3, 3]),
])
def test_evaluate_matches_geomdl(degree, knots):
    n = len(knots) - degree - 1
    rng = np.random.default_rng(degree)
    pts = rng.normal(size=(n, 3))
    c = nurbsub.Curve(degree, pts, knots=knots)
    a, b = c.domain
    ts = np.linspace(a, b, 41)
    g = geomdl_curve(degree, knots, pts)
    expected = np.array([g.evaluate_single(float(t)) for t in ts])
    np.testing.assert_allclose(c.evaluate(ts), expected, atol=1e-12)
    # A scalar gives one point; an array of shape S gives S + (dim,).
    np.testing.assert_allclose(c.evaluate(ts[3]), expected[3], atol=1e-12)
    assert c.evaluate(ts.reshape(41, 1)).shape == (41, 1, 3)


def test_rational_evaluate_matches_geomdl():
    w = [1, 0.5, 2, 1, 0.75, 1.5, 1]
    c = nurbsub.Curve(3, POINTS, knots=KNOTS, weights=w)
    assert c.rational
    np.testing.assert_array_equal(c.weights, w)
    g = geomdl_curve(3, KNOTS, POINTS, w)
    ts = np.linspace(0, 4, 33)
    np.testing.assert_allclose(c.evaluate(ts), [g.evaluate_single(float(t)) for t in ts], atol=1e-12)


@pytest.mark.parametrize("variant", ["three-point", "two-point", "in-place", "two-stage"])
def test_subdivide_is_exact_knot_insertion(variant):
    c = nurbsub.Curve(3, POINTS, knots=KNOTS)
    f = c.subdivide(levels=2, variant=variant)
    U, P = exact_level(3, KNOTS, POINTS)
    U, P = exact_level(3, U, P)
    np.testing.assert_array_equal(f.knots, [float(u) for u in U])  # dyadic: exact
    np.testing.assert_allclose(f.points, as_float(P), atol=1e-14)
    assert f.degree == 3 and f.points.shape == (19, 2)


@pytest.mark.parametrize("degree", [1, 2, 4, 7])
def test_subdivide_any_degree_and_ratio(degree):
    knots = [0] * (degree + 1) + [1, 2.5, 3, 4.5] + [6] * (degree + 1)
    n = len(knots) - degree - 1
    pts = np.random.default_rng(7).normal(size=(n, 2))
    f = nurbsub.Curve(degree, pts, knots=knots).subdivide(ratio=0.25)
    U, P = exact_level(degree, knots, pts, ratio=Fraction(1, 4))
    np.testing.assert_allclose(f.knots, [float(u) for u in U], rtol=0, atol=1e-14)
    np.testing.assert_allclose(f.points, as_float(P), atol=1e-13)


def test_subdivide_keeps_an_unclamped_curve():
    knots = [0, 1, 2, 3.5, 4, 5, 6.5, 7, 8, 9, 10]
    pts = np.random.default_rng(3).normal(size=(7, 2))
    c = nurbsub.Curve(3, pts, knots=knots)
    f = c.subdivide(levels=3)
    ts = np.linspace(*c.domain, 57)
    g = geomdl_curve(3, knots, pts)
    np.testing.assert_allclose(f.evaluate(ts), [g.evaluate_single(float(t)) for t in ts], atol=1e-12)


def test_periodic_curve_keeps_its_shape():
    # A periodic cubic: evaluation wraps, and subdivision keeps the curve.
    pts = np.array([[1, 0], [0, 1], [-1, 0], [0, -1.5], [0.5, -0.5]])
    c = nurbsub.Curve(3, pts, intervals=[1, 2, 1, 0.5, 1], periodic=True)
    assert c.periodic and c.domain == (0.0, 5.5)
    np.testing.assert_array_equal(c.knots, [0, 1, 3, 4, 4.5, 5.5])
    ts = np.linspace(0, 5.5, 23)
    np.testing.assert_allclose(c.evaluate(ts + 5.5), c.evaluate(ts), atol=1e-13)
    np.testing.assert_allclose(c.subdivide(levels=2).evaluate(ts), c.evaluate(ts), atol=1e-13)
    # Against geomdl on the same curve unwrapped: the knots extended by the intervals cyclically
    # (odd degree: parameter 0 is the knot centred on point 0) and points repeated.
    h = [1, 2, 1, 0.5, 1]
    ext = [-h[-1] - h[-2] - h[-3], -h[-1] - h[-2], -h[-1]]
    knots = ext + [0, 1, 3, 4, 4.5, 5.5] + [5.5 + h[0], 5.5 + h[0] + h[1], 5.5 + h[0] + h[1] + h[2]]
    ctrl = np.vstack([pts[-1:], pts, pts[:2]])
    # 12 knots, 8 points: degree 3; the domain [knots[3], knots[8]] = [0, 5.5].
    g = geomdl_curve(3, [k - knots[0] for k in knots], ctrl)
    np.testing.assert_allclose(c.evaluate(ts), [g.evaluate_single(float(t - knots[0])) for t in ts],
                               atol=1e-12)


def test_level_matrix_is_the_exact_insertion_matrix():
    M = nurbsub.level_matrix(3, KNOTS)
    import scipy.sparse
    assert isinstance(M, scipy.sparse.csr_matrix) and M.shape == (11, 7)
    # Knot insertion applied to the identity's columns gives the matrix itself.
    U, P = exact_level(3, KNOTS, np.eye(7))
    np.testing.assert_allclose(M.toarray(), as_float(P), atol=1e-15)
    # It is the level Curve.subdivide runs.
    c = nurbsub.Curve(3, POINTS, knots=KNOTS)
    np.testing.assert_allclose(M @ c.points, c.subdivide().points, atol=1e-14)
    # Periodic, by intervals: every row sums to 1 (an affine combination), rows = columns * 2.
    Mp = nurbsub.level_matrix(3, intervals=[1, 1, 2, 1], periodic=True, ratio=0.3)
    assert Mp.shape == (8, 4)
    np.testing.assert_allclose(Mp.sum(axis=1), 1, atol=1e-15)


def test_level_matrix_multiplicity_policies():
    knots = [0, 0, 0, 0, 1, 1, 2, 2, 2, 2]  # a double knot at 1
    keep = nurbsub.level_matrix(3, knots)  # preserve: no knot in the empty interval
    grow = nurbsub.level_matrix(3, knots, multiplicity="grow")
    assert keep.shape == (8, 6)
    assert grow.shape[0] > keep.shape[0]
