"""The one palette of every view and plot (player, viewer, figures, SVG snapshots).

Colours are plain hex strings, so that this module needs no drawing library.
"""

from __future__ import annotations

__all__ = ["LAND_COLOUR", "SHIP_COLOUR", "TRACK_COLOURS", "WATER_COLOUR"]

SHIP_COLOUR = "#fa8072"  # salmon, as in the thesis's window (4.7.2)
LAND_COLOUR = "#c8b88a"
WATER_COLOUR = "#dbe9f6"
TRACK_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
