"""Pad meshes refined geometrically toward the outlet corner (x = L, y = 0).

On a soft or heavily loaded pad the film closes to h_o at the glued outlet corner, where
the pad's surface displacement has an elastic corner singularity (u_y ~ r^λ, λ < 1).
The outlet pressure then falls to ambient over a zone that can be well under a micrometre
wide.  A tensor-product mesh can only resolve that zone with thin cells along the whole
top and the whole wall (aspect ratios of 10⁴–10⁵ and a dense modal basis far larger than
needed).  This mesh instead keeps a graded tensor mesh away from the corner and replaces
its q × q cells next to the corner by a *corner patch*: square rings whose sides shrink
geometrically by a ratio r down to a core of q × q cells a few nanometres wide.  Every
ring has the same 2q + 1 nodes on its outer boundary, scaled, so the patch is conforming
(no hanging nodes), its quadrilaterals have aspect ratios near one, and it adds only
(2q + 1) vertices per ring.  The film, whose nodes are the pad's top vertices, gets the
ring radii as nodes: a geometric film grid toward the outlet.

The family is set by the cell counts (nx, ny) of the outer mesh: doubling them halves
every cell (wall cells, ring ratio r → √r, q → 2q, core cell), which is the refinement
the error estimates use (docs/theory.md, "Corner-refined pad mesh").

References
----------
docs/theory.md, "Corner-refined pad mesh"; docs/validation.md, "Mesh convergence across
the design space".  The geometric corner refinement follows I. Babuška and B. Guo,
"The h, p and h-p version of the finite element method", Comput. Mech. 1 (1986) 21–41.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from skfem import MeshQuad

from porolube.pad.mesh import PadMesh

__all__ = ["CornerPatch", "CornerMeshSpec", "density_nodes", "corner_spec", "corner_top_nodes", "corner_mesh",
           "corner_vertices", "smallest_wall_cell", "outer_growth",
           "REFERENCE_NX", "REFERENCE_NY"]

#: The outer cell counts at which the corner patch has q = 2 cells a side and ring ratio 1.5.
REFERENCE_NX = 80
REFERENCE_NY = 24
#: Ring ratio at the reference counts; at nx cells it is RING_RATIO ** (REFERENCE_NX / nx).
RING_RATIO = 1.5
#: Largest ring ratio (the coarsest meshes; below nx = 40 the family stops halving the rings).
MAX_RING_RATIO = 2.25
#: Largest ratio of neighbouring outer cells a default wall cell may cause.
MAX_GROWTH = 2.0
#: Largest outer cell as a multiple of the uniform cell (length / n): the rest goes to the grading.
CAP_FACTOR = 3.0
#: Wall cell per pad length at the reference nx (2.5 µm for L = 25 mm); scales as 1/nx.
WALL_CELL_PER_LENGTH = 1e-4
#: Core cell per pad length at the reference nx (2.5 nm for L = 25 mm); scales as 1/nx.
CORNER_CELL_PER_LENGTH = 1e-7


@dataclass(frozen=True)
class CornerPatch:
    """The refined square at the outlet corner.

    Attributes
    ----------
    size : float — side S of the patch (m); its outer boundary meets the tensor mesh
    cells : int — q, cells along each outer edge of every ring (and of the core)
    ring_ratio : float — r, side of a ring over the side of the next inner one (> 1)
    rings : int — number of rings N
    core : float — side of the innermost square, meshed as q × q cells (m)
    """

    size: float
    cells: int
    ring_ratio: float
    rings: int
    core: float

    @property
    def sides(self) -> np.ndarray:
        """Sides of the ring boundaries from the outside in: S, S/r, …, core (m), N + 1 values."""
        return self.size * self.ring_ratio ** -np.arange(self.rings + 1.0)


@dataclass(frozen=True)
class CornerMeshSpec:
    """Everything that defines a corner-refined pad mesh (frozen, hashable).

    Attributes
    ----------
    length, height : float — pad length L and height H (m)
    nx, ny : int — cells of the outer mesh along x and through y (the patch replaces q × q of them)
    wall_cell : float — cell at the inlet wall x = 0 and next to the patch (m)
    corner_cell : float — cell of the patch's core (m)
    cells : int — q
    ring_ratio : float — the target ring ratio r (the exact one fits the rings to S/core)
    """

    length: float
    height: float
    nx: int
    ny: int
    wall_cell: float
    corner_cell: float
    cells: int
    ring_ratio: float

    def patch(self) -> CornerPatch:
        size = self.cells * self.wall_cell
        core = self.cells * self.corner_cell
        if not core < size:
            return CornerPatch(size=size, cells=self.cells, ring_ratio=1.0, rings=0, core=size)
        rings = max(1, math.ceil(math.log(size / core) / math.log(self.ring_ratio) - 1e-9))
        ratio = (size / core) ** (1.0 / rings)
        return CornerPatch(size=size, cells=self.cells, ring_ratio=ratio, rings=rings, core=size / ratio**rings)


def corner_spec(length: float, height: float, nx: int, ny: int, *, wall_cell: float | None = None,
                corner_cell: float | None = None) -> CornerMeshSpec:
    """The corner mesh of ``nx`` × ``ny`` outer cells with the family's defaults.

    Parameters
    ----------
    length, height : float — pad length L and height H (m)
    nx, ny : int — outer cells along x and through y
    wall_cell : float, optional — default 1e-4 L · 80/nx (2.5 µm at L = 25 mm, nx = 80)
    corner_cell : float, optional — default 1e-7 L · 80/nx (2.5 nm)

    Returns
    -------
    CornerMeshSpec — q = max(1, round(2 nx/80)) and ring ratio 1.5^(80/nx), so that doubling
    nx and ny halves every cell of the mesh.
    """
    scale = REFERENCE_NX / nx
    q = max(1, min(int(round(2.0 / scale)), ny - 2, nx - 2))
    if wall_cell is None:
        # the family's wall cell, but never so small that the outer cells must grow by more
        # than MAX_GROWTH per cell to span the pad with nx and ny cells (coarse meshes)
        wall_cell = max(WALL_CELL_PER_LENGTH * length * scale, smallest_wall_cell(length, height, nx, ny, q))
        # and the patch (q wall cells a side) at most a quarter of the pad's smaller side
        wall_cell = min(wall_cell, min(length, height) / (4.0 * q))
    return CornerMeshSpec(
        length=float(length), height=float(height), nx=int(nx), ny=int(ny), wall_cell=float(wall_cell),
        corner_cell=float(CORNER_CELL_PER_LENGTH * length * scale if corner_cell is None else corner_cell),
        cells=q, ring_ratio=float(min(RING_RATIO ** scale, MAX_RING_RATIO)),
    )


def smallest_wall_cell(length: float, height: float, nx: int, ny: int, q: int) -> float:
    """The smallest wall cell for which the outer cells grow by at most MAX_GROWTH (m):
    along x two ramps of (nx − q)/2 cells each reach the cap, through y one ramp of ny − q."""
    def first_at(span: float, n: float) -> float:
        if n <= 1:
            return span
        r = MAX_GROWTH
        return span * (r - 1.0) / (r**n - 1.0)
    return max(first_at(length / 2.0, (nx - q) / 2.0), first_at(height, ny - q))


# --------------------------------------------------------------------------- graded outer nodes


def _ramp_integral(x: float, first: float, g: float) -> float:
    """∫₀ˣ dξ / (first + g ξ): cells that grow linearly with the distance from an end."""
    return math.log1p(g * x / first) / g


def _breaks(length: float, first_a: float | None, first_b: float | None, g: float, cap: float):
    """Where the start and stop ramps reach the cap (or meet below it)."""
    xa = (cap - first_a) / g if first_a is not None else 0.0
    xb = length - (cap - first_b) / g if first_b is not None else length
    if xa > xb:
        if first_a is not None and first_b is not None:
            xa = xb = (first_b + g * length - first_a) / (2.0 * g)
        else:
            xa = xb = 0.0 if first_a is None else length
    return min(max(xa, 0.0), length), min(max(xb, 0.0), length)


def _cells(length: float, first_a, first_b, g: float, cap: float) -> float:
    xa, xb = _breaks(length, first_a, first_b, g, cap)
    s = (xb - xa) / cap
    if first_a is not None:
        s += _ramp_integral(xa, first_a, g)
    if first_b is not None:
        s += _ramp_integral(length - xb, first_b, g)
    return s


def density_nodes(length: float, n: int, first_start: float | None, first_stop: float | None,
                  cap_factor: float = CAP_FACTOR) -> np.ndarray:
    """``n`` cells on [0, length] graded toward either or both ends, equidistributed.

    The cell size follows h(x) = min(cap, first_start + g x, first_stop + g (length − x)) with
    cap = cap_factor · length/n (so growth by 1 + g per cell from each refined end, then
    uniform), and g is solved so that ∫ dx/h = n; the nodes are where that integral is an
    integer.  Doubling n at fixed ``first_*``·n halves every cell.

    Parameters
    ----------
    length : float — the interval (m)
    n : int — cells, ≥ 1
    first_start, first_stop : float or None — smallest cell at x = 0 and at x = length (m), None for
        no refinement there
    cap_factor : float — the largest cell over length/n

    Returns
    -------
    ndarray — n + 1 increasing nodes, exactly 0 and ``length`` at the ends
    """
    if n < 1 or not length > 0:
        raise ValueError("density_nodes needs n ≥ 1 and a positive length")
    cap = cap_factor * length / n
    firsts = [f for f in (first_start, first_stop) if f is not None]
    if not firsts or min(firsts) >= length / n:
        return np.linspace(0.0, length, n + 1)
    g = brentq(lambda g_: _cells(length, first_start, first_stop, g_, cap) - n, 1e-10, 1e3, xtol=1e-14, rtol=1e-14)
    xa, xb = _breaks(length, first_start, first_stop, g, cap)
    sa = _ramp_integral(xa, first_start, g) if first_start is not None else 0.0
    smid = sa + (xb - xa) / cap
    send = smid + (_ramp_integral(length - xb, first_stop, g) if first_stop is not None else 0.0)
    j = np.arange(n + 1, dtype=float) * (send / n)
    x = np.empty(n + 1)
    a, m, b = j <= sa, (j > sa) & (j <= smid), j > smid
    if first_start is not None:
        x[a] = first_start * np.expm1(g * j[a]) / g
    x[m] = xa + (j[m] - sa) * cap
    if first_stop is not None:
        left = _ramp_integral(length - xb, first_stop, g) - (j[b] - smid)
        x[b] = length - first_stop * np.expm1(g * np.maximum(left, 0.0)) / g
    x[0], x[-1] = 0.0, length
    if np.any(np.diff(x) <= 0):
        raise ValueError("density_nodes: cells too small for double precision on this interval")
    return x


def _outer_nodes(spec: CornerMeshSpec, patch: CornerPatch) -> tuple[np.ndarray, np.ndarray]:
    """The tensor mesh's x nodes on [0, L] and y nodes on [−H, 0], with q cells of S/q at the corner."""
    q, S, h = patch.cells, patch.size, patch.size / patch.cells
    L, H = spec.length, spec.height
    x = density_nodes(L - S, spec.nx - q, spec.wall_cell, h)
    x = np.concatenate([x, (L - S) + h * np.arange(1, q + 1)])
    x[-1] = L
    y = density_nodes(H - S, spec.ny - q, None, h) - H
    y = np.concatenate([y, -S + h * np.arange(1, q + 1)])
    y[-1] = 0.0
    return x, y


def _ring_path(L: float, side: float, q: int) -> list[tuple[float, float]]:
    """The 2q + 1 boundary nodes of the corner square of ``side``: down its left edge from the
    top, then along its bottom edge to the wall."""
    left = [(L - side, -k * side / q) for k in range(q + 1)]
    bottom = [(L - side + k * side / q, -side) for k in range(1, q)] + [(L, -side)]
    return left + bottom


def outer_growth(spec: CornerMeshSpec) -> tuple[float, float]:
    """The largest ratio of neighbouring cells of the outer mesh along x and through y."""
    patch = spec.patch()
    x, y = _outer_nodes(spec, patch)
    out = []
    for nodes in (x, y):
        d = np.diff(nodes)
        out.append(float(max(np.max(d[1:] / d[:-1]), np.max(d[:-1] / d[1:]))) if d.size > 1 else 1.0)
    return out[0], out[1]


def corner_vertices(spec: CornerMeshSpec) -> int:
    """Vertices of the mesh ``spec`` describes, without building it."""
    p = spec.patch()
    return (spec.nx + 1) * (spec.ny + 1) + (2 * p.cells + 1) * p.rings


def corner_top_nodes(spec: CornerMeshSpec) -> np.ndarray:
    """The film's nodes (the mesh's top vertices, m) without building the mesh."""
    patch = spec.patch()
    x, _ = _outer_nodes(spec, patch)
    sides = patch.sides[1:]
    core = spec.length - patch.core + patch.core / patch.cells * np.arange(1, patch.cells)
    nodes = np.concatenate([x[: x.size - patch.cells], spec.length - sides, core, [spec.length]])
    return np.unique(nodes)


def corner_mesh(spec: CornerMeshSpec) -> PadMesh:
    """Build the corner-refined pad mesh (module docstring).

    Parameters
    ----------
    spec : CornerMeshSpec — from :func:`corner_spec`

    Returns
    -------
    PadMesh — with boundaries top, bottom, left and right, ``x_nodes`` its top vertices
    (the film grid), ``y_nodes`` the outer mesh's y nodes and ``patch`` the corner patch;
    vertices numbered by x, then y (a banded ordering)
    """
    L, H = spec.length, spec.height
    patch = spec.patch()
    q = patch.cells
    if spec.nx - q < 2 or spec.ny - q < 1:
        raise ValueError(f"a corner mesh needs nx ≥ {q + 2} and ny ≥ {q + 1} for a patch of {q} cells a side")
    xo, yo = _outer_nodes(spec, patch)
    nxo, nyo = xo.size, yo.size
    points = [(float(a), float(b)) for a in xo for b in yo]
    ids = np.arange(nxo * nyo).reshape(nxo, nyo)
    quads = [(ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1])
             for i in range(nxo - 1) for j in range(nyo - 1)
             if not (i >= nxo - 1 - q and j >= nyo - 1 - q)]
    # the patch's outer boundary is made of tensor vertices
    prev = [ids[nxo - 1 - q, nyo - 1 - k] for k in range(q + 1)] + [ids[nxo - 1 - q + k, nyo - 1 - q]
                                                                       for k in range(1, q + 1)]
    for side in patch.sides[1:]:
        cur = list(range(len(points), len(points) + 2 * q + 1))
        points.extend(_ring_path(L, side, q))
        quads.extend((prev[k], prev[k + 1], cur[k + 1], cur[k]) for k in range(2 * q))
        prev = cur
    # the core: q × q cells; its left and bottom edges are the innermost ring's path
    c = patch.core / q
    core = np.empty((q + 1, q + 1), dtype=int)
    for i in range(q + 1):
        for j in range(q + 1):  # j counts down from the top (j = 0 at y = 0)
            if i == 0:
                core[i, j] = prev[j]
            elif j == q:
                core[i, j] = prev[q + i]
            else:
                core[i, j] = len(points)
                points.append((L if i == q else L - patch.core + i * c, -j * c))
    quads.extend((core[i, j], core[i, j + 1], core[i + 1, j + 1], core[i + 1, j]) for i in range(q) for j in range(q))
    p = np.array(points, dtype=float).T
    t = np.array(quads, dtype=np.int64).T
    p, t = _orient_and_number(p, t)
    tol = 1e-12
    mesh = MeshQuad(p, t).with_boundaries({
        "top": lambda m: np.abs(m[1]) <= tol * H,
        "bottom": lambda m: np.abs(m[1] + H) <= tol * H,
        "left": lambda m: np.abs(m[0]) <= tol * L,
        "right": lambda m: np.abs(m[0] - L) <= tol * L,
    })
    top = np.flatnonzero(p[1] == 0.0)
    x_top = np.sort(p[0, top])
    return PadMesh(mesh=mesh, x_nodes=x_top, y_nodes=yo, length=L, height=H, patch=patch)


def _orient_and_number(p: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Counter-clockwise quads, vertices renumbered by x then y, unused vertices dropped."""
    used = np.unique(t)
    remap = np.full(p.shape[1], -1, dtype=np.int64)
    remap[used] = np.arange(used.size)
    p, t = p[:, used], remap[t]
    order = np.lexsort((p[1], p[0]))
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    p, t = p[:, order], rank[t]
    x, y = p[0, t], p[1, t]
    area = 0.5 * sum(x[k] * y[(k + 1) % 4] - x[(k + 1) % 4] * y[k] for k in range(4))
    if np.any(area == 0.0):
        raise ValueError("corner mesh: a degenerate cell")
    flip = area < 0
    t[:, flip] = t[::-1, flip]
    return np.ascontiguousarray(p), np.ascontiguousarray(t)
