"""The chapter-3 experiments (docs/chapter3.md; dissertation 3.1, 3.2).

* :mod:`~.single_robot` -- non-interacting robots in a world (walls only) and their paths.
* :mod:`~.wanderers` -- the laser and whisker sensors of single robots, the rule-based
  wanderer and random controller of 3.1.2-3.1.4, networks as controllers.
* :mod:`~.imitation` -- imitation learning (3.1): record, train (eq 3.5-3.7), test (Fig 3.4).
* :mod:`~.tactile` -- tactile maze wandering (3.2): eq 3.11, 3.13-3.16.
* :mod:`~.figures` -- the figures of both (Fig 3.4, 3.8-3.10, curves, paths).

See docs/chapter3.md.
"""
