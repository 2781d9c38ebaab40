"""The viser viewer: a top-down 3D scene of a run, served to a browser, with a playback panel.

Imported on its own (``import shiplab.viewer``; the ``[viewer]`` extra), never by ``import
shiplab``. :func:`serve` returns a :class:`ViewerHandle` at once; :func:`export_html` writes a
replay as one HTML file that opens without Python. Frames: :mod:`shiplab.viewer.frames` is the one
place that converts shiplab's (x north, y east, heading clockwise from north) to the viewer's.
"""

from shiplab.viewer.export import export_html
from shiplab.viewer.frames import heading_wxyz, heading_yaw, to_viewer_xyz
from shiplab.viewer.server import SPEEDS, ViewerHandle, serve

__all__ = [
    "SPEEDS",
    "ViewerHandle",
    "export_html",
    "heading_wxyz",
    "heading_yaw",
    "serve",
    "to_viewer_xyz",
]
