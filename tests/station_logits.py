"""A helper of the ensemble tests (tests/test_imitation.py, tests/test_finetune.py): the
logits of a station model and of its members at random inputs."""

from __future__ import annotations

import numpy as np


def ensemble_and_member_logits(ensemble_zip, member_zips, count: int = 100, seed: int = 3):
    """(the ensemble's logits, [each member's logits]) at ``count`` random inputs in
    [-1, 1] of the station students' 55 entries."""
    import torch

    from teleop_gym.learning.models import load_model

    one = load_model(ensemble_zip).policy
    members = [load_model(p).policy for p in member_zips]
    x = np.random.default_rng(seed).uniform(-1, 1, (count, 55))
    x = torch.as_tensor(x, dtype=torch.float32)
    with torch.no_grad():
        ours = one.action_net(one.mlp_extractor.forward_actor(x))
        logits = [m.action_net(m.mlp_extractor.forward_actor(x)) for m in members]
    return ours, logits
