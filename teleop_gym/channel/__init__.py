"""The network between the sites: delay, jitter, loss, and the passivity tools.

- ``network``: :class:`Channel`, the ``channel:`` config, its vectors and metrics;
- ``sites``: the two-site tick that wraps any controller's (compiled);
- ``indices``: the index layout of the channel's vectors.

May import: core, model, controllers.
"""

from teleop_gym.channel.network import CHANNEL_DEFAULTS, Channel

__all__ = ["CHANNEL_DEFAULTS", "Channel"]
