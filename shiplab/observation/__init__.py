"""What a learning ship sees, and how its actions become orders.

``config`` (:class:`~shiplab.observation.config.EnvConfig`: the settings of an environment's
observation, action and reward), ``vector`` (the observation vector of a ship, its names and
size), ``spaces`` (Gymnasium spaces and the decoding of actions into packed orders),
``kernels`` (the compiled task kernels: actions to orders, state to observation and reward),
``sensing`` (the sensor part of the observations), ``sea`` (the local current and apparent
wind, opt-in).  The environments (:mod:`shiplab.envs`) and the agent
loop build on it.
"""
