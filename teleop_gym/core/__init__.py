"""The ground floor: what every room uses and nothing of the model.

- ``jit``: the numba switch (``kernel``, its disk cache, the compile notice);
- ``config``: ``ConfigError``, YAML loading, the deep merge that checks keys and types;
- ``resources``: where the installed ``configs/`` are;
- ``progress``: the progress line of the long commands.

May import: nothing of teleop_gym.
"""
