"""The bottom layer: the state, its row layout, orders, units, angles and what all layers share.

``state`` (:class:`~shiplab.core.state.SimState`, :class:`~shiplab.core.state.ShipParams`: frozen
struct-of-arrays), ``layout`` (the packed rows of the state, the table and the orders),
``controls`` (:class:`~shiplab.core.controls.Controls` and their merging), ``angles`` (the one
angle wrap), ``units``, ``hull`` (hull outlines from arrays), ``registry`` (models and agents by
name), ``palette`` and ``symbols`` (the one palette and ship symbol), ``svg`` (snapshots for
``_repr_html_``), ``cache`` (numba's cache folder), ``derived`` (values derived from frozen
objects, held beside them).  It imports no other part of shiplab.
"""
