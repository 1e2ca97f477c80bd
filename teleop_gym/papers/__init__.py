"""The papers reproduced: ``teleop-gym reproduce NAME``.

- ``reproduce``: the runs of ``configs/paper/``, their metrics, CSVs and figures;
- ``tracking``: the single-arm tracking experiment of [ZAS] section V;
- ``figures``: the papers' kind of figure (matplotlib, imported lazily).

May import: core, model, controllers, world, channel, operators, simulation, scoring.
"""
