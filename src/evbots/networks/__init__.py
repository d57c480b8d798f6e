"""The evolvable neural network of dissertation 4.5 (docs/networks.md).

Modules: :mod:`~.genome` (the :class:`Network` dataclass, unit types, validation),
:mod:`~.initial` (Table 5.2, Fig 3.3 perceptron, 3.2.1 time-delay nets),
:mod:`~.mutation` (eq 4.10), :mod:`~.reference` (plain NumPy update, eq 4.8),
:mod:`~.packed` and :mod:`~.compiled` (a population for many robots at once, Numba),
:mod:`~.files` (binary population and JSON controller files), :mod:`~.drawing` (4.5.2),
:mod:`~.bench` (reference against compiled speed). See docs/networks.md.
"""

from evbots.networks.genome import (
    BOUNDED,
    INPUT,
    LINEAR,
    RADIAL,
    SIGMOID,
    STEP,
    TAU_MAX,
    UNIT_CODES,
    UNIT_NAMES,
    Network,
    NetworkError,
)
from evbots.networks.initial import (
    initial_network,
    perceptron,
    random_network,
    time_delay_network,
)
from evbots.networks.mutation import MutationRates, mutate
from evbots.networks.packed import PackedPopulation, new_history, pack_population

__all__ = [
    "BOUNDED",
    "INPUT",
    "LINEAR",
    "RADIAL",
    "SIGMOID",
    "STEP",
    "TAU_MAX",
    "UNIT_CODES",
    "UNIT_NAMES",
    "Network",
    "NetworkError",
    "initial_network",
    "perceptron",
    "random_network",
    "time_delay_network",
    "MutationRates",
    "mutate",
    "PackedPopulation",
    "new_history",
    "pack_population",
]
