"""The trajectory plot of a scenario placed on the Earth: a labelled lat/lon graticule."""

from __future__ import annotations

import matplotlib.pyplot as plt

import shiplab
from shiplab.plots.trajectory import REPLAY_COLOUR, plot_trajectory
from tests.helpers import on_the_earth


def test_trajectory_plot_labels_the_graticule_and_greys_replay_ships():
    sc = (
        shiplab.ScenarioBuilder("ny")
        .ship("own", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=8)
        .build()
    )
    geo = on_the_earth(sc, replay_at=(0.0, 400.0))
    fig = plot_trajectory(shiplab.simulate(geo, steps=120))
    fig.canvas.draw()
    ax = fig.axes[0]
    labels = [
        t.get_text() for a in ax.child_axes for t in a.get_xticklabels() + a.get_yticklabels()
    ]
    # 0.9 km of track: the origin's parallel 40°42'N and meridian 074°00'W, in decimal minutes
    assert any(t.startswith("40°42") and t.endswith("N") for t in labels), labels
    assert any(t.startswith("074°00") and t.endswith("W") for t in labels), labels
    tracks = {line.get_label(): line.get_color() for line in ax.get_lines()}
    assert tracks["366999001"] == REPLAY_COLOUR and tracks["own"] != REPLAY_COLOUR
    plain = plot_trajectory(shiplab.simulate(sc, steps=10))
    assert plain.axes[0].child_axes == []
    plt.close("all")
