"""The zero-copy claims and the error mapping of the binding."""
import numpy as np
import pytest

import nurbsub

KNOTS = [0, 0, 0, 0, 1, 1.5, 3, 4, 4, 4, 4]
POINTS = [[0, 0], [1, 2], [2, -1], [4, 3], [5, 0], [6, 2], [8, 1]]


def test_points_are_views_of_the_curves_storage():
    c = nurbsub.Curve(3, POINTS, knots=KNOTS, weights=np.ones(7))
    a, b = c.points, c.points
    assert np.shares_memory(a, b)  # both views of one C++ array, no copy per access
    assert a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable
    a[1, 1] = 7.0  # writes through to the curve
    assert c.points[1, 1] == 7.0
    assert c.evaluate(0.5)[1] != nurbsub.Curve(3, POINTS, knots=KNOTS).evaluate(0.5)[1]
    assert np.shares_memory(c.weights, c.weights)
    # Intervals are a read-only view; knots a new array (computed from the intervals).
    assert np.shares_memory(c.intervals, c.intervals) and not c.intervals.flags.writeable
    assert not np.shares_memory(c.knots, c.knots)


def test_views_keep_their_owner_alive():
    v = nurbsub.Curve(3, POINTS, knots=KNOTS).subdivide().points
    import gc
    gc.collect()
    assert v.shape == (11, 2) and np.isfinite(v).all() and v[0, 0] == 0.0 and v[-1, 0] == 8.0


def test_surface_points_are_views():
    s = nurbsub.Surface(1, 1, np.zeros((2, 3, 3)))
    p = s.points
    assert np.shares_memory(p, s.points) and p.shape == (2, 3, 3)
    p[1, 2, 0] = 5
    assert s.points[1, 2, 0] == 5


def test_inputs_convert_other_layouts_and_types():
    pts = np.asfortranarray(np.array(POINTS, dtype=np.int32))
    c = nurbsub.Curve(3, pts, knots=KNOTS)
    np.testing.assert_array_equal(c.points, POINTS)
    assert not np.shares_memory(c.points, pts)  # the curve owns its copy


def test_errors_are_value_errors_with_the_librarys_message():
    with pytest.raises(ValueError, match="knot"):
        nurbsub.Curve(3, POINTS, knots=[0, 0, 0, 0, 2, 1, 3, 4, 4, 4, 4])
    with pytest.raises(ValueError):
        nurbsub.Curve(3, POINTS, knots=KNOTS[:-1])  # wrong count
    with pytest.raises(ValueError, match="degree"):
        nurbsub.Curve(0, POINTS)
    with pytest.raises(ValueError, match="not both"):
        nurbsub.Curve(3, POINTS, knots=KNOTS, intervals=np.diff(KNOTS))
    with pytest.raises(ValueError, match="weight"):
        nurbsub.Curve(3, POINTS, knots=KNOTS, weights=[1, 1, -1, 1, 1, 1, 1])
    with pytest.raises(ValueError, match="2-dimensional"):
        nurbsub.Curve(3, [1, 2, 3, 4])
    c = nurbsub.Curve(3, POINTS, knots=KNOTS)
    with pytest.raises(ValueError, match="unknown multiplicity policy 'keep'"):
        c.subdivide(multiplicity="keep")
    with pytest.raises(ValueError, match="unknown variant"):
        c.subdivide(variant="four-point")
    with pytest.raises(ValueError, match="ratio"):
        c.subdivide(ratio=1.5)
    with pytest.raises(ValueError, match="outside the domain"):
        c.evaluate(4.5)
    with pytest.raises(ValueError, match="required"):
        nurbsub.level_matrix(3)


def test_version_is_the_projects():
    assert nurbsub.__version__.count(".") == 2
