"""The engine: ``step`` and ``run_steps`` over a batch of ships, and the batch's static world.

``engine`` (:func:`~shiplab.sim.engine.step`: one pure step of every ship; ``run_steps``: many
steps in one compiled call; the compile notice) and ``batch_world``
(:class:`~shiplab.sim.batch_world.BatchWorld`: the land of each scenario, land ranges, seeds and
sensors of a batch, fixed for a run).  The scenario compiler (:mod:`shiplab.scenario.compile`)
makes the initial state.
"""
