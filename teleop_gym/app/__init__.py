"""The application: the ``teleop-gym`` command and what only it runs.

- ``cli``: every subcommand, one-line errors;
- ``play``: a person at the mouse in a pygame window;
- ``warmup``: ``teleop-gym compile``, every kernel compiled ahead of use.

May import: every room.
"""
