"""Assembly: from a config to a running simulation.

- ``build``: the one schema (``default_config``) and ``build(config)``: arms, plant,
  controller, world, operator and task from their registries;
- ``sim``: ``Simulation`` (named access to the loop's state) and ``RunResult``.

May import: core, model, controllers, world, operators, channel.
"""
