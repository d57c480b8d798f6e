"""The flocking task's end condition (dissertation 7.3.3; docs/tasks.md): a team is gathered
when every one of its robots lies within the radius of the team's centroid; the compiled
check and its plain twin agree; the other team's robots do not count."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.simulation.gathering import team_gathered, team_gathered_reference


def _poses(red, green):
    """Poses in the move order red0, green0, red1, green1, ... from two lists of (x, y)."""
    out = np.zeros((2 * len(red), 3))
    out[0::2, :2] = red
    out[1::2, :2] = green
    return out


def test_a_team_within_the_radius_of_its_centroid_is_gathered_and_the_boundary_counts():
    # red's centroid is (10, 10); its robots lie 4 in from it
    poses = _poses([(6, 10), (14, 10), (10, 6), (10, 14)], [(50, 50), (90, 90), (50, 90),
                                                              (90, 50)])
    for check in (team_gathered, team_gathered_reference):
        assert check(poses, 0, 4.0)  # exactly on the radius: gathered (<=)
        assert not check(poses, 0, 3.999)
        assert not check(poses, 1, 28.0)  # green lies 28.28 in from its centroid
        assert check(poses, 1, 28.3)


def test_only_the_teams_own_robots_count():
    # green0 sits far away; red is gathered regardless of it
    poses = _poses([(10, 10), (12, 10)], [(200, 200), (11, 10)])
    assert team_gathered(poses, 0, 1.0) and team_gathered_reference(poses, 0, 1.0)
    assert not team_gathered(poses, 1, 50.0)


@pytest.mark.parametrize("robots", [2, 6, 8, 16])
def test_the_compiled_check_equals_its_plain_twin_on_random_teams(robots):
    rng = np.random.default_rng(robots)
    for _ in range(200):
        poses = rng.uniform(0.0, 40.0, size=(robots, 3))
        radius = float(rng.uniform(1.0, 30.0))
        for team in (0, 1):
            assert team_gathered(poses, team, radius) == \
                team_gathered_reference(poses, team, radius)
