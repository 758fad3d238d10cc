"""Reuse of the pad's set-up across cases: a value-keyed, memory-bounded cache.

The expensive parts of a flexible case that do not depend on the operating point are the
pad's assembled operators (a function of the mesh) and its modal reduction (a function of
the mesh, the instantaneous moduli E0, ν0, the boundary conditions and the mobility k/μ).
Sweeps over the load W, the speed U or the viscosity μ — and a design explorer that changes
them live — keep the same pad, so :class:`SetupCache` keeps these set-ups keyed by the
*values* they depend on (the mesh's node coordinates byte for byte, the moduli, the boundary
conditions), never by object identity:

* ``operators``: key (node coordinates, quadrature order);
* ``factorisation``: the steady and the instantaneous factorisations of the pad (the latter
  serves every step of a k = 0 or dry pad), with their interface matrices; key (node
  coordinates, the whole material, boundary conditions);
* ``modal``: key (node coordinates, E0, ν0, boundary conditions).  The mobility enters the
  reduction only through exact scalings (:meth:`porolube.pad.modal.ModalPieces.with_mobility`),
  so a change of k or μ reuses the eigenbasis: the entry holds the pieces of the first
  mobility seen and serves any other by rescaling them.  The Prony series does not enter the
  reduction (the step's φ does), so it is not part of the key.

A hit returns the very object computed on the miss (for the same mobility), so results are
bit-identical.  Entries are dropped least recently used first when the held bytes exceed
``max_bytes`` (a modal set-up at 80 × 24 holds about 150 MB).  :data:`SETUP_CACHE` is the one
the package uses by default; :func:`clear_setup_cache` empties it.

References
----------
docs/performance.md, "Set-up reuse".
"""
from __future__ import annotations

import dataclasses
import threading
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

__all__ = ["CacheInfo", "SETUP_CACHE", "SetupCache", "clear_setup_cache", "mesh_key"]


def mesh_key(pad_mesh) -> tuple:
    """The values a pad mesh is made of: L, H (m) and the node coordinates, byte for byte."""
    return (float(pad_mesh.length), float(pad_mesh.height),
            np.ascontiguousarray(pad_mesh.x_nodes, dtype=float).tobytes(),
            np.ascontiguousarray(pad_mesh.y_nodes, dtype=float).tobytes())


def _reachable_nbytes(obj, depth: int = 12, seen: set | None = None) -> int:
    """Bytes of the numpy arrays reachable from ``obj`` through attributes and containers
    (the assembled bases hold quadrature data besides the sparse matrices)."""
    seen = set() if seen is None else seen
    if id(obj) in seen or depth < 0:
        return 0
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return int(obj.nbytes) if obj.base is None or id(obj.base) not in seen else 0
    if isinstance(obj, (str, bytes, int, float, complex, bool, type(None))):
        return 0
    if isinstance(obj, dict):
        items = obj.values()
    elif isinstance(obj, (list, tuple, set, frozenset)):
        items = obj
    elif hasattr(obj, "__dict__"):
        items = vars(obj).values()
    else:
        return 0
    return sum(_reachable_nbytes(v, depth - 1, seen) for v in items)


def _superlu_nbytes(entry) -> int:
    """Bytes of a SuperLU factor held by a factorisation entry (its L and U), else 0."""
    lu = getattr(entry, "lu", None)
    nnz = getattr(lu, "nnz", None)
    return 12 * int(nnz) if nnz is not None else 0


@dataclass(frozen=True)
class CacheInfo:
    """Counters of a :class:`SetupCache`.

    Attributes
    ----------
    hits, misses : int — look-ups served from the cache / computed
    entries : int — set-ups held
    nbytes : int — their memory (bytes: the numpy arrays they hold, approximately)
    max_bytes : int — the bound (bytes)
    """

    hits: int
    misses: int
    entries: int
    nbytes: int
    max_bytes: int


class SetupCache:
    """Value-keyed, least-recently-used cache of pad set-ups (module docstring).

    Parameters
    ----------
    max_bytes : int — memory bound of the held set-ups (bytes); 0 disables caching
    """

    def __init__(self, max_bytes: int = 1 << 30):
        self.max_bytes = int(max_bytes)
        self._entries: OrderedDict[tuple, tuple[object, int, float]] = OrderedDict()
        self._lock = threading.Lock()
        self._hits = 0
        self._misses = 0

    # ------------------------------------------------------------------ the two kinds
    def operators(self, pad_mesh, intorder: int = 4):
        """The mesh's :class:`porolube.pad.operators.PadOperators`, assembled on a miss."""
        from porolube.pad.operators import assemble_operators

        key = ("operators", mesh_key(pad_mesh), int(intorder))
        hit = self._get(key)
        if hit is not None:
            return hit[0]
        ops = assemble_operators(pad_mesh, intorder)
        self._put(key, ops, _reachable_nbytes(ops), 1.0)
        return ops

    def modal(self, pad, build):
        """The modal pieces of ``pad`` (:func:`porolube.pad.modal.modal_pieces`).

        ``build()`` computes them on a miss; a hit at another mobility k/μ rescales the held
        ones.  Returns (pieces, computed) — computed is True on a miss.
        """
        m = pad.material
        key = ("modal", mesh_key(pad.pad_mesh), float(m.youngs_modulus), float(m.poisson_ratio),
               dataclasses.astuple(pad.bcs), bool(m.saturated))
        hit = self._get(key)
        if hit is not None:
            pieces, mobility = hit
            return pieces.with_mobility(m.mobility / mobility), False
        pieces = build()
        self._put(key, pieces, pieces.nbytes, float(m.mobility))
        return pieces, True

    def factorisation(self, pad, kind: str, build):
        """The pad's steady or instantaneous factorisation (with its interface matrix once solved).

        Key: the mesh, the whole material (with the mobility and the Prony series: the steady
        system uses the relaxed moduli) and the boundary conditions.  ``build()`` factorises on
        a miss.  Returns (entry, computed).
        """
        if kind not in ("steady", "instantaneous"):
            raise ValueError(f"only the steady and instantaneous factorisations are kept, not {kind!r}")
        key = ("factorisation", kind, mesh_key(pad.pad_mesh), dataclasses.astuple(pad.material),
               dataclasses.astuple(pad.bcs))
        hit = self._get(key)
        if hit is not None:
            return hit[0], False
        entry = build()
        self._put(key, entry, _reachable_nbytes(entry) + _superlu_nbytes(entry), 1.0)
        return entry, True

    # ------------------------------------------------------------------ bookkeeping
    def _get(self, key: tuple):
        with self._lock:
            entry = self._entries.get(key)
            if entry is None:
                self._misses += 1
                return None
            self._entries.move_to_end(key)
            self._hits += 1
            return entry[0], entry[2]

    def _put(self, key: tuple, value, nbytes: int, mobility: float) -> None:
        with self._lock:
            if nbytes > self.max_bytes:
                return
            self._entries[key] = (value, int(nbytes), mobility)
            self._entries.move_to_end(key)
            while sum(e[1] for e in self._entries.values()) > self.max_bytes:
                self._entries.popitem(last=False)

    def clear(self) -> None:
        """Drop every entry and reset the counters."""
        with self._lock:
            self._entries.clear()
            self._hits = self._misses = 0

    def info(self) -> CacheInfo:
        """Hits, misses, entries and memory (:class:`CacheInfo`)."""
        with self._lock:
            return CacheInfo(self._hits, self._misses, len(self._entries),
                             sum(e[1] for e in self._entries.values()), self.max_bytes)


#: the cache the package uses by default (PoroviscoelasticPad's ``setup_cache``)
SETUP_CACHE = SetupCache()


def clear_setup_cache() -> None:
    """Empty :data:`SETUP_CACHE` (its memory is released when no pad holds the set-ups)."""
    SETUP_CACHE.clear()
