"""The rules of the road as geometry: COLREG sectors and encounter classes, CPA and TCPA.

``colreg`` (the encounter of two ships from relative bearings: Rules 13, 14 and 15) and
``cpa`` (closest point of approach and its time, for ships on straight tracks).  Pure functions
of positions and velocities; the agents, the analysis and the benchmark build on them.
"""
