"""The random controller's wheel commands are drawn from the wanderer's measured mean and
spread in ``maze`` (3.1.4; docs/controllers.md, "The simple controllers")."""

from evbots.controllers.simple import RANDOM_MEAN, RANDOM_SD
from evbots.evaluation.strength import measure_wanderer


def test_random_controller_constants_are_the_wanderers_measured_mean_and_spread():
    mean, sd = measure_wanderer()
    assert (round(mean, 3), round(sd, 3)) == (0.728, 0.265)  # the values the docs state
    assert (round(mean, 2), round(sd, 2)) == (RANDOM_MEAN, RANDOM_SD)
