"""A network whose commands overflow to NaN (for the out-of-range tests)."""

from __future__ import annotations

import numpy as np


def nan_network():
    """150 inputs; two linear units that overflow to inf (bias 1e308, self-feedback 10);
    outputs A - B (inf - inf = NaN) and A."""
    from evbots.networks.genome import INPUT, LINEAR, Network

    n_in, n = 150, 154
    types = np.full(n, LINEAR, dtype=np.int8)
    types[:n_in] = INPUT
    mask = np.zeros((n, n + 1), dtype=bool)
    w = np.zeros((n, n + 1))
    for a in (150, 151):
        mask[a, a], w[a, a] = True, 10.0
        mask[a, n], w[a, n] = True, 1e308
    mask[152, 150], w[152, 150] = True, 1.0
    mask[152, 151], w[152, 151] = True, -1.0
    mask[153, 150], w[153, 150] = True, 1.0
    return Network(n_inputs=n_in, types=types, delays=np.zeros(n, np.int8),
                   outputs=np.array([152, 153]), birth=np.zeros(n, np.int32), weights=w,
                   mask=mask, tau_max=5)
