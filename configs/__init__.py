"""The configuration files that ship with teleop_gym (installed as ``teleop_gym.configs``):
``paper/`` (the reproductions), ``worlds/`` (pymunk scenes), ``envs/`` (environment files)."""
