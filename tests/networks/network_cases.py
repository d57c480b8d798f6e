"""Test cases shared by the network tests: small mixed populations."""

from __future__ import annotations

import numpy as np

from evbots.networks import Network, initial_network, random_network, time_delay_network


def mixed_population(seed: int, n_inputs: int = 6) -> list[Network]:
    """Networks of every unit type, with delays, feedback, different sizes, and a 3.2.1 TDNN."""
    rng = np.random.default_rng(seed)
    nets = [random_network(rng, n_inputs, k) for k in (1, 4, 9, 15)]
    nets.append(random_network(rng, n_inputs, 6, type_p=(0, 0, 0, 1), delay_p=1.0))  # radial
    nets.append(random_network(rng, n_inputs, 6, type_p=(0, 0, 1, 0), delay_p=1.0))  # step
    nets.append(initial_network(rng, n_inputs=n_inputs, n_internal=8))
    nets.append(time_delay_network(rng, n_inputs, [3, 2], n_delays=3, recurrence=2).network)
    return nets


def run_reference(nets, robot_net, xs):
    """The reference update of robots ``robot_net`` (their networks' indices into
    ``nets``) over inputs ``xs (T, R, L)``: outputs ``(T, R, 2)`` and each robot's
    history."""
    from evbots.networks import reference as ref

    hist = [ref.new_history(nets[i]) for i in robot_net]
    outs = np.zeros((len(xs), len(robot_net), 2))
    for t, x in enumerate(xs):
        for r, i in enumerate(robot_net):
            outs[t, r] = ref.step(nets[i], x[r], hist[r])
    return outs, hist
