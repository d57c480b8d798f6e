"""evbots: an evolutionary-robotics test-bed for robot Capture the Flag.

Rebuilds the research platform of A. L. Nelson, *Competitive Relative Performance and
Fitness Selection for Evolutionary Robotics* (2003). Rooms follow the dissertation:
``worlds`` (3, 5.1, 6.1), ``simulation`` (4.3: motion, collisions, sensors),
``networks`` (4.5), ``controllers`` (Table 6.1, 3.1.2), ``game`` (5.1),
``evolution`` (5.2-5.3), ``evaluation`` (6), ``vision`` (4.2, 4.4), ``figures``,
``cli``.
"""

import os as _os

# Numba's OpenMP threads spin-wait between parallel regions by default. The game engine
# opens a few regions per simulated step, and when the cores are shared (a laptop doing
# other work, two pytest workers) spinning threads make every region wait for a
# descheduled peer: a generation took 3.0 s instead of 0.47 s at load 4.5 on 2 cores.
# Passive waiting costs little on a quiet machine. Set before Numba is first imported;
# a value the user exported wins.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

__version__ = "0.1.0"
