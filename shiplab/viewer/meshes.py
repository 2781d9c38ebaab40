"""Meshes the viewer draws, in the viewer frame (see :mod:`shiplab.viewer.frames`).

* the hull prism: a unit hull in the ship's body frame (bow along ``+X``, port along ``+Y``, up
  ``+Z``), centred on the hull's midpoint and scaled per ship by ``(length, width, height)``.
  Its outline lies inside the rectangle of :func:`shiplab.core.hull.hull_corners` (the true hull
  used for collisions), with the bow shoulders drawn in to a point so the heading shows;
* land: polygons extruded from the water to a height, triangulated with shapely's constrained
  Delaunay triangulation (concave outlines included).

Examples:
    >>> v, f = hull_prism()
    >>> v.shape, f.shape, float(v[:, 0].max()), float(v[:, 0].min())
    ((10, 3), (16, 3), 0.5, -0.5)
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely

from shiplab.core.hull import hull_corners
from shiplab.viewer.frames import to_viewer_geometry, to_viewer_xyz

__all__ = ["BOW_SHOULDER", "extrude_polygons", "hull_centres", "hull_prism"]

BOW_SHOULDER = 0.3
"""Where the drawn hull starts to narrow to the bow, as a fraction of the length ahead of the
hull's midpoint (0.5 is the bow)."""


def _prism(outline: np.ndarray, z0: float, z1: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a convex outline ``(k, 2)`` (counter-clockwise) extruded in z."""
    k = len(outline)
    bottom = np.column_stack([outline, np.full(k, z0)])
    top = np.column_stack([outline, np.full(k, z1)])
    verts = np.vstack([bottom, top])
    faces = []
    for i in range(1, k - 1):  # fans: top up, bottom down
        faces.append([k, k + i, k + i + 1])
        faces.append([0, i + 1, i])
    for i in range(k):  # walls, outward
        j = (i + 1) % k
        faces.append([i, j, k + j])
        faces.append([i, k + j, k + i])
    return verts, np.asarray(faces, dtype=np.uint32)


def hull_prism() -> tuple[np.ndarray, np.ndarray]:
    """``(vertices (10, 3) float32, faces (16, 3) uint32)`` of the unit hull prism.

    Body frame: bow ``+X`` at 0.5, stern at -0.5, port ``+Y`` and starboard at -0.5 / 0.5, keel at
    ``z = 0`` and deck at ``z = 1``.
    """
    outline = np.array(
        [
            [-0.5, -0.5],  # stern, starboard
            [BOW_SHOULDER, -0.5],
            [0.5, 0.0],  # bow
            [BOW_SHOULDER, 0.5],
            [-0.5, 0.5],  # stern, port
        ]
    )
    v, f = _prism(outline, 0.0, 1.0)
    return v.astype(np.float32), f


def hull_centres(
    x: np.ndarray,
    y: np.ndarray,
    psi: np.ndarray,
    length: np.ndarray,
    width: np.ndarray,
    bow: np.ndarray,
) -> np.ndarray:
    """``(n, 2)`` viewer ``(east, north)`` of each hull's midpoint.

    The midpoint is the mean of the four :func:`~shiplab.core.hull.hull_corners` of a ship at
    ``(x, y)`` heading ``psi`` [m, rad].
    """
    mid = hull_corners(x, y, psi, length, width, bow).mean(axis=-2)
    return to_viewer_xyz(mid[..., 0], mid[..., 1])[..., :2]


def extrude_polygons(polygons: Sequence[Any], height: float) -> tuple[np.ndarray, np.ndarray]:
    """One mesh ``(vertices (V, 3) float32, faces (F, 3) uint32)`` of the polygons, extruded.

    The polygons (shapely, holes allowed, or ``(k, 2)`` corners; x north / y east [m]) are
    extruded from ``z = 0`` up to ``height`` [m].

    Polygons that are not valid (self-crossing) are repaired with ``shapely.make_valid``.
    """
    verts: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    base = 0
    for poly in polygons:
        if not hasattr(poly, "geom_type"):
            poly = shapely.Polygon(np.asarray(poly, dtype=np.float64))
        geom = shapely.make_valid(to_viewer_geometry(poly))
        for part in getattr(geom, "geoms", [geom]):
            if part.geom_type != "Polygon" or part.area <= 0.0:
                continue
            tris = shapely.constrained_delaunay_triangles(part)
            for tri in tris.geoms:
                c = np.asarray(tri.exterior.coords)[:3]
                a, b = c[1] - c[0], c[2] - c[0]
                if a[0] * b[1] - a[1] * b[0] < 0:  # counter-clockwise: normal up
                    c = c[::-1]
                verts.append(np.column_stack([c, np.full(3, height)]))
                faces.append(np.array([[base, base + 1, base + 2]]))
                base += 3
            for ring in [part.exterior, *part.interiors]:
                r = np.asarray(ring.coords)
                for a, b in itertools.pairwise(r):
                    quad = np.array([[*a, 0.0], [*b, 0.0], [*b, height], [*a, height]])
                    verts.append(quad)
                    faces.append(np.array([[base, base + 1, base + 2], [base, base + 2, base + 3]]))
                    base += 4
    if not verts:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)
    return np.vstack(verts).astype(np.float32), np.vstack(faces).astype(np.uint32)
