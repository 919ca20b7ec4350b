"""nurbsub: non-uniform, general-degree B-spline subdivision (Cashman, Dodgson and Sabin's
refine and smooth) of curves, tensor-product surfaces and quad-grid meshes.

Arrays in and out are numpy float64 arrays in C order. The control points of a Curve or Surface
are views of its own storage (no copy); inputs are converted with numpy.ascontiguousarray, so a
float64 C-contiguous array is read in place and anything else is converted first.

Errors carry the library's messages: ValueError for bad input or options, TypeError for an
argument of the wrong type, OSError for files, MemoryError for a job above the resource limit.
"""
from ._core import (  # noqa: F401
    Curve,
    Surface,
    __version__,
    level_matrix,
    read,
    read_mesh,
    subdivide_mesh,
    write,
    write_mesh,
)

__all__ = ["Curve", "Surface", "level_matrix", "read", "write", "read_mesh", "write_mesh",
           "subdivide_mesh", "__version__"]
