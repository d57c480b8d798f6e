"""The 4.5.2 layout: inputs in a column, neurons placed by their highest input."""

from __future__ import annotations

import numpy as np

from evbots.networks import LINEAR, SIGMOID, Network, random_network
from evbots.networks.drawing import draw_network, network_layout


def test_layout_places_neurons_by_their_highest_numbered_input():
    # inputs 0, 1; neuron 2 <- 0, 1; neuron 3 <- 1; neuron 4 <- 2, 3; neuron 5 <- 1
    mask = np.zeros((6, 7), dtype=bool)
    for n, j in [(2, 0), (2, 1), (3, 1), (4, 2), (4, 3), (5, 1), (5, 5)]:
        mask[n, j] = True
    net = Network(
        n_inputs=2,
        types=[0, 0, SIGMOID, SIGMOID, LINEAR, LINEAR],
        delays=[0] * 6,
        outputs=[4, 5],
        birth=[0] * 6,
        weights=np.where(mask, 0.5, 0.0),
        mask=mask,
    )
    pos, h = network_layout(net)
    assert h.tolist()[2:] == [1, 1, 3, 5]
    assert np.all(pos[:2, 0] == 0.0)  # the input column
    # 2, 3 share the column of input 1 and are stacked bottom to top, offset right
    assert pos[2, 1] < pos[3, 1] and pos[2, 0] < pos[3, 0] < pos[2, 0] + 0.5
    assert pos[3, 0] < pos[4, 0] < pos[5, 0]  # higher highest input: further right


def test_drawing_renders_every_unit_type_and_delays(tmp_path):
    net = random_network(np.random.default_rng(0), 12, 10)
    fig = draw_network(net, tmp_path / "mixed.png", title="mixed")
    assert (tmp_path / "mixed.png").stat().st_size > 10_000
    assert fig.axes[0].get_title().startswith("mixed")
