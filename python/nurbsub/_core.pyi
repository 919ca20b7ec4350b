# Type hints for nurbsub._core (the compiled module); nurbsub re-exports all of it.
from os import PathLike
from typing import List, Literal, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt
import scipy.sparse

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Path = Union[str, PathLike]

__version__: str

class Curve:
    """A B-spline or NURBS curve: control points with knot data."""
    def __init__(self, degree: int, points: ArrayLike, knots: Optional[ArrayLike] = None,
                 intervals: Optional[ArrayLike] = None, weights: Optional[ArrayLike] = None,
                 periodic: bool = False) -> None: ...
    @property
    def degree(self) -> int: ...
    @property
    def periodic(self) -> bool: ...
    @property
    def dim(self) -> int: ...
    @property
    def rational(self) -> bool: ...
    @property
    def points(self) -> FloatArray:
        """(n, dim), a writable view of the curve's storage."""
    @property
    def weights(self) -> Optional[FloatArray]: ...
    @property
    def intervals(self) -> FloatArray:
        """Read-only view of the knot intervals."""
    @property
    def knots(self) -> FloatArray: ...
    @property
    def domain(self) -> Tuple[float, float]: ...
    def subdivide(self, levels: int = 1, ratio: float = 0.5, multiplicity: str = "preserve",
                  variant: str = "three-point", *, max_points: Optional[float] = None) -> "Curve":
        """MemoryError, before any work, when the result would exceed max_points control points
        (None: what fits in the available memory, as the CLI's default)."""
    def evaluate(self, params: ArrayLike) -> FloatArray:
        """Shape params.shape + (dim,)."""

class Surface:
    """A tensor-product B-spline or NURBS surface on a grid of control points."""
    def __init__(self, degree_u: int, degree_v: int, points: ArrayLike,
                 knots_u: Optional[ArrayLike] = None, knots_v: Optional[ArrayLike] = None,
                 intervals_u: Optional[ArrayLike] = None, intervals_v: Optional[ArrayLike] = None,
                 weights: Optional[ArrayLike] = None, periodic_u: bool = False,
                 periodic_v: bool = False) -> None: ...
    @property
    def degree_u(self) -> int: ...
    @property
    def degree_v(self) -> int: ...
    @property
    def periodic_u(self) -> bool: ...
    @property
    def periodic_v(self) -> bool: ...
    @property
    def dim(self) -> int: ...
    @property
    def rational(self) -> bool: ...
    @property
    def points(self) -> FloatArray:
        """(nu, nv, dim), a writable view of the surface's storage."""
    @property
    def weights(self) -> Optional[FloatArray]: ...
    @property
    def knots_u(self) -> FloatArray: ...
    @property
    def knots_v(self) -> FloatArray: ...
    @property
    def intervals_u(self) -> FloatArray: ...
    @property
    def intervals_v(self) -> FloatArray: ...
    @property
    def domain_u(self) -> Tuple[float, float]: ...
    @property
    def domain_v(self) -> Tuple[float, float]: ...
    def subdivide(self, levels: int = 1, ratio: float = 0.5, multiplicity: str = "preserve",
                  variant: str = "three-point", threads: int = 1, *,
                  max_points: Optional[float] = None) -> "Surface": ...
    def evaluate(self, u: ArrayLike, v: ArrayLike) -> FloatArray:
        """u and v broadcast together to shape S; returns S + (dim,)."""

def level_matrix(degree: int, knots: Optional[ArrayLike] = None, ratio: float = 0.5,
                 multiplicity: str = "preserve", *, intervals: Optional[ArrayLike] = None,
                 periodic: bool = False) -> scipy.sparse.csr_matrix: ...

def read(path: Path, degree: int = 3, *, degree_u: Optional[int] = None,
         degree_v: Optional[int] = None) -> Union[Curve, Surface]: ...

def write(model: Union[Curve, Surface], path: Path, *, freeform: Optional[bool] = None,
          levels: Sequence[Curve] = ...) -> None: ...

def subdivide_mesh(points: ArrayLike, faces: Union[ArrayLike, Sequence[Sequence[int]]],
                   intervals: Optional[ArrayLike] = None,
                   degree: int = 3, levels: int = 1, ev_rule: Optional[str] = None, *,
                   ratio: float = 0.5, multiplicity: str = "preserve",
                   max_points: Optional[float] = None,
                   boundary: Optional[Literal["clamped", "edge-only", "edge-and-corner"]] = None,
                   creases: Optional[Sequence[Tuple[int, int, float]]] = None,
                   corners: Optional[Sequence[Tuple[int, float]]] = None,
                   crease_method: Optional[Literal["uniform", "chaikin"]] = None
                   ) -> Tuple[FloatArray, Union[npt.NDArray[np.int64], List[npt.NDArray[np.int64]]], FloatArray]:
    """Returns (points (N, 3) read-only view, faces ((M, 4) int64, or a list of index arrays when
    not every face is a quad), intervals (K, 3) rows (i, j, h), one per strip). boundary: the
    CLI's --boundary (None: edge-only at an odd degree without intervals, else clamped); creases
    (i, j, sharpness) and corners (vertex, sharpness) with OpenSubdiv's meaning."""

IntArray = npt.NDArray[np.int64]

class MeshData(TypedDict):
    """A polygon mesh with its knot data, as read_mesh returns and write_mesh takes it."""
    points: FloatArray                        # (n, 3)
    faces: Union[IntArray, List[IntArray]]    # (m, k), or one index array per face
    intervals: Optional[FloatArray]           # (K, 3) rows (i, j, h), one per strip; None: none stored
    degree: Optional[int]                     # None: none stored

def read_mesh(path: Path) -> MeshData: ...

def write_mesh(path: Path, mesh: MeshData) -> None:
    """points and faces required; intervals and degree optional."""
