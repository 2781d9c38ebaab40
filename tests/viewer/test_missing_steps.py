"""Every view handles a ship that misses steps in its records (issue 32: the viewer's export
once failed on 'cannot convert float NaN to integer')."""

from __future__ import annotations

from pathlib import Path

import matplotlib

import shiplab

matplotlib.use("Agg")


def _gappy(tmp_path: Path) -> Path:
    sc = (
        shiplab.ScenarioBuilder("r")
        .ship("a", preset="lifeboat", position=(0, 0), speed_kn=5)
        .ship("b", preset="lifeboat", position=(0, 200), speed_kn=5)
        .build()
    )
    df = shiplab.simulate(sc, 20).to_dataframe()
    df = df[~((df["ship"] == "b") & df["step"].between(5, 9))]  # ship b misses five steps
    path = tmp_path / "gappy.csv"
    shiplab.save_records(df, path)
    return path


def test_the_viewer_exports_records_with_missing_steps(tmp_path: Path) -> None:
    from shiplab.viewer import export_html

    out = export_html(_gappy(tmp_path), tmp_path / "replay.html", max_frames=12)
    assert out.stat().st_size > 10_000


def test_the_player_and_the_plots_take_them_too(tmp_path: Path) -> None:
    from shiplab import plots
    from shiplab.widgets import Player

    path = _gappy(tmp_path)
    Player(path)
    df = shiplab.load_records(path)
    for draw in (plots.plot_tracks, plots.plot_series, plots.plot_distances):
        ax = draw(df)
        assert ax is not None
    plots.plot_cpa(df, "a", "b")
