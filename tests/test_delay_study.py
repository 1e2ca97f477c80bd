"""`teleop-gym reproduce delay` (docs/delay.md): the delay sweep's tables and figures.

Not a kernel test (the two-site tick's own tests are in test_channel.py, which both of
the README's passes run): as plain Python this sweep alone would cost 12 s."""


def test_reproduce_delay_writes_its_tables_and_figures(tmp_path):
    import json

    from teleop_gym.papers.reproduce import reproduce

    spec = (
        "description: a small delay sweep\n"
        "kind: delay\n"
        "simulation: {initial: {placement: contour}, velocity_field: {gamma: 0.0},\n"
        "  target_system: {start: aligned}, channel: {wave_filter: 20.0},\n"
        "  gains: {umif: {target_input: estimated_forces}}}\n"
        "sweep:\n"
        "  delays: [0.0, 0.05]\n"
        "  controllers: [mif, umif_per_arm, spsd]\n"
        "  variants: {umif_per_arm: {controller: umif, gains: {umif: {observer: per_arm}}}}\n"
        "  passivity: [none, wave, tdpa, tdpa_coupled]\n"
        "  press: {world: {type: wall}, operator: {type: constant, constant: {force: [0, 5]}}}\n"
        "  groove: {world: {type: groove}, operator: {type: human}}\n"
        "  press_seconds: 0.5\n"
        "  groove_seconds: 0.3\n"
        "  zwidth: {delays: [0.0], stiffness: [300.0], damping: [10.0]}\n"
        "  rates: {controllers: [mif, umif_per_arm, spsd], rates: [100.0], delays: [0.05]}\n"
    )
    path = tmp_path / "small.yaml"
    path.write_text(spec)
    metrics = reproduce(str(path), tmp_path / "out")
    folder = tmp_path / "out" / "small"
    # waves and the master's spring need the motion forward and the force back: 4 tools
    # for MIF, 3 for UMIF per arm (no waves: its slave's force is an estimate), 2 for SP-SD+
    assert len(metrics["runs"]) == 18
    assert set(metrics["stability_boundary"]) == {
        "mif/none",
        "mif/wave",
        "mif/tdpa",
        "mif/tdpa_coupled",
        "umif_per_arm/none",
        "umif_per_arm/tdpa",
        "umif_per_arm/tdpa_coupled",
        "spsd/none",
        "spsd/tdpa",
    }
    rows = (folder / "runs.csv").read_text().splitlines()
    assert len(rows) == 19 and rows[1].startswith("mif,none,0,")
    tables = (folder / "tables.md").read_text()
    assert tables.count("| mif / tdpa_coupled |") == 4 and "| spsd / wave |" not in tables
    assert tables.count("| umif_per_arm / tdpa_coupled |") == 4
    assert "| umif_per_arm / wave |" not in tables
    assert "| controller / tool | 0 ms | 50 ms |" in tables
    assert len((folder / "zwidth.csv").read_text().splitlines()) == 2
    # the rate table: tdpa_coupled at 100 Hz for the two with the motion forward
    assert [(e["controller"], e["rate"]) for e in metrics["rates"]] == [
        ("mif", 100.0),
        ("umif_per_arm", 100.0),
    ]
    assert "| umif_per_arm / tdpa_coupled / 100 Hz |" in tables
    saved = json.loads((folder / "metrics.json").read_text())
    run = saved["runs"]["mif/tdpa/0.05"]["press"]["channel"]
    assert run["lowest_channel_energy"] >= -1e-9 and run["packets_sent"] == 1000
    for name in metrics["figures"]:
        assert (folder / name).stat().st_size > 10_000
