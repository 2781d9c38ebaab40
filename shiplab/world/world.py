"""The static world: land polygons, one spatial index, and exact distance queries.

A :class:`World` is built once (from a map image, the scenario's ``land:`` obstacles and GeoJSON
files, see :func:`shiplab.scenario.compile.world_from_scenario`) and never changes, like the
state.  It holds

* the land pieces as shapely polygons with a name each (``"land obstacle #1"``, ``"map land #3"``,
  ``"coast.geojson #2"``) and one shapely ``STRtree`` over them, for exact queries by geometry;
* the boundary of their union as straight segments registered on a coarse grid, with a lower-bound
  distance field and an on-land flag per cell, for the compiled kernels of the step and the
  sensors (:mod:`shiplab.world.land_kernels`).  The grid only prunes: every distance it gives
  is exact.

Frames: x north, y east [m].

Examples:
    >>> import numpy as np
    >>> from shiplab.world import World
    >>> w = World.from_polygons([[(0, 0), (0, 100), (100, 100), (100, 0)]])
    >>> hull = np.array([[[150.0, 40.0], [150.0, 60.0], [200.0, 60.0], [200.0, 40.0]]])
    >>> w.hull_distance(hull).round(6).tolist()
    [50.0]
    >>> w.names
    ('land #1',)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely import STRtree

from shiplab.core.layout import C, F
from shiplab.world import land_kernels

__all__ = ["World"]

MAX_CELLS = 512  # cells along the longer side of the grid, at most
BVH_LEAF = 4  # segments per leaf of the bounding-volume hierarchy
MIN_CELL_M = 20.0  # smallest automatic cell side [m]: a hull's box spans few cells
PARALLEL_MIN_HULLS = 128  # queries of this many hulls or more run on all cores (same answers)


def _as_polygon(item: Any) -> Any:
    if isinstance(item, shapely.Geometry):
        return item
    return shapely.Polygon(np.asarray(item, dtype=np.float64))


def _rings(geom: Any) -> list[np.ndarray]:
    """Coordinates ``(k, 2)`` of every boundary line of ``geom`` (rings, lines)."""
    out: list[np.ndarray] = []
    for part in shapely.get_parts(geom):
        if isinstance(part, shapely.Polygon):
            out.append(shapely.get_coordinates(part.exterior))
            out.extend(shapely.get_coordinates(r) for r in part.interiors)
        elif isinstance(part, shapely.LineString | shapely.LinearRing):
            out.append(shapely.get_coordinates(part))
        elif isinstance(part, shapely.GeometryCollection | shapely.MultiLineString):
            out.extend(_rings(part))
    return out


@dataclass(frozen=True, eq=False)
class World:
    """Land of one scenario: polygons, their names, a spatial index and the kernels' grid.

    Attributes:
        polygons: ``(n_land,)`` object array of shapely polygons [m], x north, y east.
        names: name of each land piece (used in collision events and sensor readings).
        extent: ``(x_min, x_max, y_min, y_max)`` of the map [m], or None (unbounded).
        tree: shapely ``STRtree`` over ``polygons``.
        segs: ``(n_seg, 4)`` boundary segments of the land's union ``[x0, y0, x1, y1]`` [m].
        seg_owner: ``(n_seg,)`` index of the land piece each segment belongs to.
        origin: ``(2,)`` lower corner of the grid [m]; ``cell``: side of a grid cell [m].
        cell_start: ``(nx * ny + 1,)`` CSR offsets of the segments registered per cell.
        cell_seg: segment indices, cell by cell.
        lower_bound: ``(nx, ny)`` lower bound [m] of the distance from a cell to the boundary.
        inside: ``(nx, ny)`` whether each cell's reference point lies on land.
    """

    polygons: np.ndarray
    names: tuple[str, ...]
    extent: tuple[float, float, float, float] | None = None
    cell_m: float | None = None
    tree: Any = field(init=False, repr=False)
    union: Any = field(init=False, repr=False)
    segs: np.ndarray = field(init=False, repr=False)
    seg_owner: np.ndarray = field(init=False, repr=False)
    origin: np.ndarray = field(init=False, repr=False)
    cell: float = field(init=False, repr=False)
    cell_start: np.ndarray = field(init=False, repr=False)
    cell_seg: np.ndarray = field(init=False, repr=False)
    lower_bound: np.ndarray = field(init=False, repr=False)
    inside: np.ndarray = field(init=False, repr=False)
    bvh: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = field(init=False, repr=False)
    _kernel_args: land_kernels.Land = field(init=False, repr=False)

    def __post_init__(self) -> None:
        polys = np.array([_as_polygon(p) for p in self.polygons] or [], dtype=object)
        if len(self.names) != len(polys):
            raise ValueError("World needs one name per polygon")
        setattr_ = object.__setattr__
        setattr_(self, "polygons", polys)
        setattr_(self, "names", tuple(self.names))
        setattr_(self, "tree", STRtree(polys))
        valid = np.array(
            [shapely.make_valid(p) if not p.is_valid else p for p in polys] or [], dtype=object
        )
        # boundary segments of every piece, with their owner
        own_segs: list[np.ndarray] = []
        owners: list[np.ndarray] = []
        for k, geom in enumerate(valid):
            for r in _rings(geom):
                if len(r) > 1:
                    own_segs.append(np.hstack([r[:-1], r[1:]]))
                    owners.append(np.full(len(r) - 1, k, dtype=np.int64))
        segs = np.concatenate(own_segs) if own_segs else np.zeros((0, 4))
        owner = np.concatenate(owners) if owners else np.zeros(0, dtype=np.int64)
        pairs = (
            STRtree(valid).query(valid, predicate="intersects") if len(valid) else np.zeros((2, 0))
        )
        overlap = bool(np.any(pairs[0] != pairs[1]))
        if overlap:  # the boundary of the union, each segment owned by the piece it came from
            union = shapely.union_all(valid)
            rings = _rings(union)
            u_segs = np.concatenate([np.hstack([r[:-1], r[1:]]) for r in rings if len(r) > 1])
            lines = shapely.linestrings(segs.reshape(-1, 2, 2))
            mid = shapely.points(0.5 * (u_segs[:, :2] + u_segs[:, 2:]))
            hit = STRtree(lines).query_nearest(mid, all_matches=False)
            u_owner = np.zeros(len(u_segs), dtype=np.int64)
            u_owner[hit[0]] = owner[hit[1]]
            segs, owner = u_segs, u_owner
        elif len(valid) and all(isinstance(g, shapely.Polygon) for g in valid):
            union = shapely.MultiPolygon(list(valid))
        else:
            union = shapely.union_all(valid) if len(valid) else shapely.GeometryCollection()
        setattr_(self, "union", union)
        shapely.prepare(union)
        keep = np.any(segs[:, :2] != segs[:, 2:], axis=1)
        setattr_(self, "segs", np.ascontiguousarray(segs[keep]))
        setattr_(self, "seg_owner", np.ascontiguousarray(owner[keep]))
        self._grid()
        setattr_(
            self, "bvh", land_kernels.build_bvh(segs if len(segs) else np.zeros((0, 4)), BVH_LEAF)
        )
        for name in ("polygons", "segs", "seg_owner", "origin", "cell_start", "cell_seg"):
            getattr(self, name).setflags(write=False)
        self.lower_bound.setflags(write=False)
        self.inside.setflags(write=False)
        setattr_(
            self,
            "_kernel_args",
            land_kernels.Land(
                float(self.origin[0]), float(self.origin[1]), self.cell, self.cell_start,
                self.cell_seg, self.segs, self.lower_bound, self.inside, *self.bvh,
            ),
        )  # fmt: skip

    # -- construction ------------------------------------------------------------------------
    @classmethod
    def from_polygons(
        cls,
        polygons: Iterable[Any],
        names: Sequence[str] | None = None,
        *,
        extent: tuple[float, float, float, float] | None = None,
        cell_m: float | None = None,
    ) -> World:
        """A world of ``polygons`` (shapely polygons or ``[(x, y), ...]`` corner lists [m]).

        Args:
            polygons: the land pieces.
            names: a name per piece; default ``land #1``, ``land #2``...
            extent: the map's ``(x_min, x_max, y_min, y_max)`` [m], if bounded.
            cell_m: side of the pruning grid's cells [m]; default: 1/508 of the land's span,
                at least ``MIN_CELL_M``.
        """
        items = list(polygons)
        labels = (
            tuple(names)
            if names is not None
            else tuple(f"land #{k + 1}" for k in range(len(items)))
        )
        return cls(
            np.array([_as_polygon(p) for p in items] or [], dtype=object), labels, extent, cell_m
        )

    def _grid(self) -> None:
        segs = self.segs
        if len(segs) == 0:
            x0 = y0 = 0.0
            h = 1.0
            nx = ny = 1
        else:
            x0 = float(min(segs[:, 0].min(), segs[:, 2].min()))
            x1 = float(max(segs[:, 0].max(), segs[:, 2].max()))
            y0 = float(min(segs[:, 1].min(), segs[:, 3].min()))
            y1 = float(max(segs[:, 1].max(), segs[:, 3].max()))
            span = max(x1 - x0, y1 - y0, 1.0)
            h = float(self.cell_m) if self.cell_m else max(span / (MAX_CELLS - 4), MIN_CELL_M)
            x0 -= 2 * h
            y0 -= 2 * h
            nx = math.ceil((x1 - x0) / h) + 2
            ny = math.ceil((y1 - y0) / h) + 2
        # register each segment in the cells of its box whose centre is within h sqrt(2)/2 of it
        if len(segs):
            i0 = np.floor((np.minimum(segs[:, 0], segs[:, 2]) - x0) / h).astype(np.int64)
            i1 = np.floor((np.maximum(segs[:, 0], segs[:, 2]) - x0) / h).astype(np.int64)
            j0 = np.floor((np.minimum(segs[:, 1], segs[:, 3]) - y0) / h).astype(np.int64)
            j1 = np.floor((np.maximum(segs[:, 1], segs[:, 3]) - y0) / h).astype(np.int64)
            i0 = np.clip(i0 - 1, 0, nx - 1)
            j0 = np.clip(j0 - 1, 0, ny - 1)
            i1 = np.clip(i1 + 1, 0, nx - 1)
            j1 = np.clip(j1 + 1, 0, ny - 1)
            wi = i1 - i0 + 1
            wj = j1 - j0 + 1
            count = wi * wj
            seg_id = np.repeat(np.arange(len(segs)), count)
            local = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
            ci = i0[seg_id] + local // wj[seg_id]
            cj = j0[seg_id] + local % wj[seg_id]
            px = x0 + (ci + 0.5) * h
            py = y0 + (cj + 0.5) * h
            s = segs[seg_id]
            dx = s[:, 2] - s[:, 0]
            dy = s[:, 3] - s[:, 1]
            t = np.clip(((px - s[:, 0]) * dx + (py - s[:, 1]) * dy) / (dx * dx + dy * dy), 0, 1)
            dist = np.hypot(s[:, 0] + t * dx - px, s[:, 1] + t * dy - py)
            keep = dist <= 0.5 * math.sqrt(2.0) * h * (1.0 + 1e-9)
            cell_id = (ci * ny + cj)[keep]
            seg_id = seg_id[keep]
            order = np.lexsort((seg_id, cell_id))
            cell_seg = seg_id[order].astype(np.int64)
            counts = np.bincount(cell_id, minlength=nx * ny)
        else:
            cell_seg = np.zeros(0, dtype=np.int64)
            counts = np.zeros(nx * ny, dtype=np.int64)
        cell_start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        occupied = (counts > 0).reshape(nx, ny)
        if occupied.any():
            from scipy.ndimage import distance_transform_edt

            cells = np.asarray(distance_transform_edt(~occupied))
            lower = np.maximum(cells - math.sqrt(2.0), 0.0) * h
        else:
            lower = np.full((nx, ny), np.inf)
        cx = x0 + (np.arange(nx) + land_kernels.REF_X) * h
        cy = y0 + (np.arange(ny) + land_kernels.REF_Y) * h
        gx, gy = np.meshgrid(cx, cy, indexing="ij")
        if len(segs):
            inside = np.asarray(shapely.contains_xy(self.union, gx, gy), dtype=np.bool_)
        else:
            inside = np.zeros((nx, ny), dtype=np.bool_)
        set_ = object.__setattr__
        set_(self, "origin", np.array([x0, y0]))
        set_(self, "cell", float(h))
        set_(self, "cell_start", cell_start)
        set_(self, "cell_seg", cell_seg)
        set_(self, "lower_bound", np.ascontiguousarray(lower, dtype=np.float64))
        set_(self, "inside", np.ascontiguousarray(inside))

    # -- queries -----------------------------------------------------------------------------
    @property
    def n_land(self) -> int:
        """Number of land pieces."""
        return len(self.polygons)

    @property
    def empty(self) -> bool:
        """True when the world has no land."""
        return len(self.segs) == 0

    @property
    def kernel_land(self) -> land_kernels.Land:
        """The land as the compiled kernels of :mod:`shiplab.world.land_kernels` take it.

        One named tuple, built once.
        """
        return self._kernel_args

    def hull_distance(
        self, corners: np.ndarray, max_distance: float | np.ndarray = math.inf
    ) -> np.ndarray:
        """``(n,)`` exact distance [m] from each convex hull ``corners`` ``(n, 4, 2)`` to land.

        0 on touch or on land; NaN where the land is farther than ``max_distance`` [m] (a number
        or one per hull) or there is none.  Compiled; the cost of a hull far from land is one
        grid lookup.
        """
        dist, _ = self.hull_nearest(corners, max_distance)
        return dist

    def hull_nearest(
        self, corners: np.ndarray, max_distance: float | np.ndarray = math.inf
    ) -> tuple[np.ndarray, np.ndarray]:
        """Distances as :meth:`hull_distance` and ``(n,)`` the index of the nearest land piece.

        The index is -1 where none is within range.
        """
        q = np.ascontiguousarray(np.asarray(corners, dtype=np.float64).reshape(-1, 4, 2))
        n = q.shape[0]
        if self.empty or n == 0:
            return np.full(n, np.nan), np.full(n, -1, dtype=np.int64)
        limit = np.broadcast_to(np.asarray(max_distance, dtype=np.float64), (n,)).copy()
        kernel = (
            land_kernels.hull_land_distance_parallel
            if n >= PARALLEL_MIN_HULLS
            else land_kernels.hull_land_distance
        )
        dist, seg = kernel(q, limit, self._kernel_args)
        return self._answers(dist, seg, lambda on_land: q[on_land].mean(axis=1))

    def _answers(
        self, dist: np.ndarray, seg: np.ndarray, centres: Any
    ) -> tuple[np.ndarray, np.ndarray]:
        """The kernels' ``(dist, seg)`` as ``(distance with NaN beyond range, land piece)``.

        ``centres(mask)`` gives the centres ``(k, 2)`` of the hulls that lie on land, whose piece
        is the one under the centre.
        """
        owner = np.where(seg >= 0, self.seg_owner[np.maximum(seg, 0)], -1)
        on_land = (dist == 0.0) & (seg < 0)
        if on_land.any():
            centre = np.asarray(centres(on_land))
            pts = shapely.points(centre[:, 0], centre[:, 1])
            hit = self.tree.query_nearest(pts, all_matches=False)
            idx = np.nonzero(on_land)[0]
            owner[idx[hit[0]]] = hit[1]
        return np.where(np.isfinite(dist), dist, np.nan), owner

    def check(
        self,
        d: np.ndarray,
        table: np.ndarray,
        index: np.ndarray,
        threshold: np.ndarray,
        max_distance: float | np.ndarray = -1.0,
        prev: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The step's land check of ships ``index``, in one pass over their hulls.

        Marks COLLIDED and stops (in place on the step's fresh state array ``d`` ``(F.COUNT,
        n)``, with the static ``table`` ``(C.COUNT, n)``) every sailing ship whose hull is within
        ``threshold[i]`` [m] of land (0: on touch), and returns ``(len(index),)`` the exact
        distance [m] from each hull to land up to ``max_distance`` [m] (NaN beyond; the default
        -1 asks for the collisions only) and the index of the nearest land piece (-1: none).

        With ``prev``, the state array before the step, a ship also collides when the area its
        hull swept during the step (the convex hull of its old and new corners) comes within the
        threshold of land: no step, however long, carries a ship over a pier or a rock.
        Fleets of ``PARALLEL_MIN_HULLS`` ships or more are checked on all cores.
        """
        index = np.ascontiguousarray(index, dtype=np.int64)
        m = index.size
        if self.empty or m == 0:
            return np.full(m, np.nan), np.full(m, -1, dtype=np.int64)
        limit = np.broadcast_to(np.asarray(max_distance, dtype=np.float64), (m,)).copy()
        kernel = (
            land_kernels.land_check_parallel if m >= PARALLEL_MIN_HULLS else land_kernels.land_check
        )
        before = d if prev is None else np.ascontiguousarray(prev, dtype=np.float64)
        dist, seg = kernel(d, before, table, index, threshold, limit, self._kernel_args)

        def centres(on_land: np.ndarray) -> np.ndarray:
            from shiplab.core.hull import hull_corners

            i = index[on_land]
            q = hull_corners(
                d[F.X, i], d[F.Y, i], d[F.PSI, i], table[C.LENGTH, i], table[C.WIDTH, i],
                table[C.BOW, i],
            )  # fmt: skip
            return q.mean(axis=1)

        return self._answers(dist, seg, centres)

    def distance(self, geoms: Any, max_distance: float = math.inf) -> np.ndarray:
        """``(n,)`` exact shapely distance [m] from each geometry to the nearest land.

        NaN beyond ``max_distance`` or without land; the reference for the compiled queries.
        """
        arr = np.atleast_1d(np.asarray(geoms, dtype=object))
        out = np.full(arr.shape[0], np.nan)
        if self.n_land == 0 or arr.size == 0:
            return out
        md = None if math.isinf(max_distance) else max_distance
        idx, dist = self.tree.query_nearest(arr, max_distance=md, return_distance=True)
        np.fmin.at(out, idx[0], dist)
        return out

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Whether the points ``(x, y)`` [m] lie on land (vectorised)."""
        return np.asarray(shapely.contains_xy(self.union, x, y), dtype=bool)

    def ray_distance(
        self, x: np.ndarray, y: np.ndarray, angle: np.ndarray, max_range: float | np.ndarray
    ) -> np.ndarray:
        """``(n, k)`` distance [m] along each ray to the first land boundary.

        Ray ``(i, j)`` starts at ``(x[i], y[i])`` with bearing ``angle[i, j]`` [rad, clockwise
        from north]; NaN beyond ``max_range`` [m].
        """
        return self.ray_hits(x, y, angle, max_range)[0]

    def ray_hits(
        self, x: np.ndarray, y: np.ndarray, angle: np.ndarray, max_range: float | np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Ray distances as :meth:`ray_distance` and ``(n, k)`` the land piece each ray meets first.

        The piece is -1 when none is within range.
        """
        ox = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
        oy = np.ascontiguousarray(y, dtype=np.float64).reshape(-1)
        ang = np.ascontiguousarray(np.asarray(angle, dtype=np.float64).reshape(ox.size, -1))
        rng = np.broadcast_to(np.asarray(max_range, dtype=np.float64), ox.shape).copy()
        out, seg = land_kernels.ray_cast(ox, oy, ang, rng, self._kernel_args)
        owner = np.where(seg >= 0, self.seg_owner[np.maximum(seg, 0)], -1)
        return np.where(np.isfinite(out), out, np.nan), owner

    def __reduce__(self) -> tuple[Any, ...]:
        return (World, (self.polygons, self.names, self.extent, self.cell_m))

    def __repr__(self) -> str:
        return f"World(n_land={self.n_land}, n_segments={len(self.segs)}, cell={self.cell:.3g} m)"
