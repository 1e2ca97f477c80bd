"""Benchmarks: scored episodes over suites, and the speed benchmark.

- ``suites``: loading a suite (``configs/bench/``) and expanding its grid;
- ``runner``: ``teleop-gym bench`` (local processes or Ray, resumable);
- ``report``: the summary tables; ``plots``: its figures;
- ``perf``: ``teleop-gym perf`` (paired ratios, and the single timings).

May import: core, model, controllers, world, channel, operators, simulation, envs, scoring,
learning, papers.
"""
