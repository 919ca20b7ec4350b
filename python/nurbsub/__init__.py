"""nurbsub: non-uniform, general-degree B-spline subdivision (Cashman, Dodgson and Sabin's
refine and smooth) of curves, tensor-product surfaces and quad-grid meshes.

Arrays in and out are numpy float64 arrays in C order. The control points of a Curve or Surface
are views of its own storage (no copy); inputs are converted with numpy.ascontiguousarray, so a
float64 C-contiguous array is read in place and anything else is converted first.

Errors carry the library's messages: ValueError for bad input or options, OSError for files.
"""
from ._core import (  # noqa: F401
    Curve,
    Surface,
    __version__,
    level_matrix,
    read,
    subdivide_mesh,
    write,
)

__all__ = ["Curve", "Surface", "level_matrix", "read", "write", "subdivide_mesh", "__version__"]
