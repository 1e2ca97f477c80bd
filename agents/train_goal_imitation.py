"""An exploratory learner for AssistedGoal-v0: imitation of the oracle from the goal
filter's belief (DAgger, Ross, Gordon and Bagnell 2011; a privileged teacher as in
"learning by cheating", Chen et al. 2020). Not a shipped policy: its numbers are in
docs/scoring.md ("AssistedGoal").

    python agents/train_goal_imitation.py --seed 0 --out runs/goal_dagger/seed_0.json

The student sees what ``wrapper: goal_belief`` gives a learner (the observation and the
filter's belief: :class:`teleop_gym.learning.goal_belief.GoalBelief`, 42 entries) and
puts out the four levers itself (an MLP 42-256-256-4, tanh, the output clipped to the
action box). The teacher is ``oracle_assist`` (it reads the hidden goal); its action
at every visited state is the label. Round 0 visits the states of goal inference
acting, every later round those of the student acting, and the student is refit on
all the data so far (mean squared error, Adam). After each round the student is
evaluated on 10 episodes (seeds 100000..); at the end on the reference seeds 0..49,
normalised against the cell's references. Written atomically as JSON.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

GOAL = "TeleopGym/AssistedGoal-v0"
SIZES = (42, 256, 256, 4)


def _network(state=None):
    import torch

    layers = []
    for i, (a, b) in enumerate(zip(SIZES[:-1], SIZES[1:], strict=True)):
        layers.append(torch.nn.Linear(a, b))
        if i < len(SIZES) - 2:
            layers.append(torch.nn.Tanh())
    net = torch.nn.Sequential(*layers)
    if state is not None:
        net.load_state_dict(state)
    return net


def _episodes(job):
    """Run episodes: (features, teacher labels, returns); the student acts unless None."""
    warnings.simplefilter("ignore")
    import gymnasium as gym
    import torch

    import teleop_gym  # noqa: F401
    from teleop_gym.learning.evaluation import OracleAssist
    from teleop_gym.learning.goal_belief import GoalBelief
    from teleop_gym.learning.references import oracle_for

    torch.set_num_threads(1)
    state, seeds, config = job
    env = gym.make(GOAL, config=config)
    plain = env.unwrapped
    teacher = OracleAssist(plain, **oracle_for(GOAL, plain))
    student = _network(state) if state is not None else None
    features, labels, returns = [], [], []
    for seed in seeds:
        belief = GoalBelief(plain)
        observation, _ = env.reset(seed=seed)
        total = 0.0
        for k in range(plain.max_steps):
            seen, levers = belief.observe(observation, start=k == 0)
            seen = np.clip(seen, -1.0, 1.0)
            label, _ = teacher.predict(observation)
            features.append(seen)
            labels.append(label)
            if student is None:
                action = levers
            else:
                with torch.no_grad():
                    out = student(torch.as_tensor(seen[None])).numpy()[0]
                action = np.clip(out, -1.0, 1.0).astype(np.float32)
            observation, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        returns.append(total)
    return np.array(features), np.array(labels), returns


def _fit(features, labels, seed: int, epochs: int = 15):
    import torch

    torch.manual_seed(seed)
    net = _network()
    optimizer = torch.optim.Adam(net.parameters(), 1e-3)
    x = torch.as_tensor(features, dtype=torch.float32)
    y = torch.as_tensor(labels, dtype=torch.float32)
    for _ in range(epochs):
        order = torch.randperm(len(x))
        for i in range(0, len(x), 512):
            batch = order[i : i + 512]
            loss = ((net(x[batch]) - y[batch]) ** 2).mean()
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    return {k: v.clone() for k, v in net.state_dict().items()}, float(loss.item())


def main() -> None:
    import teleop_gym  # noqa: F401
    from teleop_gym.learning.evaluation import mean_ci
    from teleop_gym.learning.references import normalised, reference
    from teleop_gym.learning.training import write_json_atomically

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=40, help="collected per round")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    import gymnasium as gym

    ref = reference(GOAL, gym.make(GOAL).unwrapped.config)
    started = time.perf_counter()
    report = {"env_id": GOAL, "seed": args.seed, "rounds": [], "reference": ref}
    features = labels = None
    state = None
    steps = 0
    with ProcessPoolExecutor(args.jobs) as pool:

        def run(state, seeds):
            parts = [seeds[j :: args.jobs] for j in range(args.jobs)]
            out = list(pool.map(_episodes, [(state, p, {}) for p in parts if p]))
            return (
                np.concatenate([o[0] for o in out]),
                np.concatenate([o[1] for o in out]),
                [r for o in out for r in o[2]],
            )

        for rnd in range(args.rounds):
            first = 200_000 + 10_000 * args.seed + 1_000 * rnd  # apart from every evaluation
            x, y, acting = run(state, list(range(first, first + args.episodes)))
            steps += len(x)
            features = x if features is None else np.concatenate([features, x])
            labels = y if labels is None else np.concatenate([labels, y])
            state, loss = _fit(features, labels, args.seed * 100 + rnd)
            _, _, evaluation = run(state, list(range(100_000, 100_010)))
            score = [normalised(r, ref) for r in evaluation]
            row = {
                "round": rnd,
                "env_steps": steps,
                "acting_return": float(np.mean(acting)),
                "loss": loss,
                "normalised": mean_ci(score),
                "wall_time_s": time.perf_counter() - started,
            }
            report["rounds"].append(row)
            print(json.dumps(row), flush=True)
        _, _, final = run(state, list(range(50)))
    score = [normalised(r, ref) for r in final]
    report["final"] = {
        "seeds": "0..49",
        "return": mean_ci(final),
        "normalised": mean_ci(score),
        "episodes": score,
    }
    report["wall_time_s"] = time.perf_counter() - started
    print(json.dumps({k: v for k, v in report["final"].items() if k != "episodes"}))
    write_json_atomically(args.out, report)


if __name__ == "__main__":
    main()
