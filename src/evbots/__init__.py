"""evbots: an evolutionary-robotics test-bed for robot Capture the Flag.

Rebuilds the research platform of A. L. Nelson, *Competitive Relative Performance and
Fitness Selection for Evolutionary Robotics* (2003). Rooms follow the dissertation:
``worlds`` (3, 5.1, 6.1), ``simulation`` (4.3: motion, collisions, sensors),
``networks`` (4.5), ``controllers`` (Table 6.1, 3.1.2), ``game`` (5.1),
``evolution`` (5.2-5.3), ``evaluation`` (6), ``vision`` (4.2, 4.4), ``figures``,
``cli``.
"""

__version__ = "0.1.0"
