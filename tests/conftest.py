"""Suite-wide test settings.

Under pytest-xdist (``make test`` runs two workers on two cores) each worker uses one
Numba thread: two workers with two threads each would oversubscribe the cores, and the
parallel kernels' barriers make oversubscription very slow. Tests that prove results do
not depend on the thread count set the count themselves.
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")

if os.environ.get("PYTEST_XDIST_WORKER"):
    import numba

    numba.set_num_threads(1)
