"""The compiled step: orders, guidance, controllers, actuators, forces, integration, contact.

``bridge`` (orders, the autopilot, the heading and speed controllers, rudder and engine at
their rate limits), ``models`` (the dynamics: thesis, MMG, Nomoto, recorded tracks), ``integrate``
(RK4 sub-steps), ``environment`` (current, wind, gusts and waves at a ship), ``shallow``
(depth corrections, squat, grounding), ``propeller``, ``contact`` (arrival, the broad phase and
hull collisions) and ``kernel`` (the step's one sequence, ``step_into``, and the kernels that
run it once or once a step).  Everything here is a numba function of arrays; the engine
(:mod:`shiplab.sim.engine`) calls it.
"""
