"""Controllers (docs/controllers.md): what turns a robot's 150 inputs into two wheel commands.

Modules: :mod:`~.knowledge_based` (``kb``, the strong hand-coded opponent of Table 6.1),
:mod:`~.knowledge_table_competent` (``kb-table``, Table 6.1's nine rules read as a robot
that means to find the goal), :mod:`~.knowledge_table` (``kb-table-literal``, the first,
literal reading),
:mod:`~.simple` (the wanderer of 3.1.2, the random controller of 3.1.4, idle),
:mod:`~.registry` (the named controllers and their kind codes, as the game engine uses
them), :mod:`~.user` (user controllers from a Python file). Neural controllers live in
:mod:`evbots.networks`; the controller specs of the command line, which also name genome
files and run directories, in :mod:`evbots.evaluation.controller_spec`. See
docs/controllers.md.
"""

from evbots.controllers.errors import ControllerError
from evbots.controllers.knowledge_based import (
    MEMORY_SIZE,
    kb_act,
    kb_act_batch,
    kb_act_reference,
)
from evbots.controllers.registry import (
    CONTROLLERS,
    KIND_IDLE,
    KIND_KB,
    KIND_KB_TABLE,
    KIND_KB_TABLE_LITERAL,
    KIND_NEURAL,
    KIND_PYTHON,
    KIND_RANDOM,
    KIND_WANDERER,
    NamedController,
    get_controller,
)
from evbots.controllers.user import Controller, load_user_controller

__all__ = [
    "CONTROLLERS",
    "KIND_IDLE",
    "KIND_KB",
    "KIND_KB_TABLE",
    "KIND_KB_TABLE_LITERAL",
    "KIND_NEURAL",
    "KIND_PYTHON",
    "KIND_RANDOM",
    "KIND_WANDERER",
    "MEMORY_SIZE",
    "Controller",
    "ControllerError",
    "NamedController",
    "get_controller",
    "kb_act",
    "kb_act_batch",
    "kb_act_reference",
    "load_user_controller",
]
