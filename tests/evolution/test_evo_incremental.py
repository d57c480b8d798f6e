"""Environmental-incremental evolution (dissertation 5.3.1)."""

from __future__ import annotations

import pytest

from evbots.evolution.incremental import Schedule, WorldState, advance

WORLDS = tuple(f"train{i}" for i in range(1, 8))


def run(schedule, wins_seq, state=None):
    state = state or WorldState()
    trace = []
    for w in wins_seq:
        world = schedule.worlds[state.index]
        state, rolling, moved = advance(schedule, state, w)
        trace.append((world, rolling, moved))
    return state, trace


def test_no_move_before_the_minimum_stay_even_with_many_wins():
    state, trace = run(Schedule(WORLDS), [80] * 4)
    assert [m for _, _, m in trace] == [False] * 4
    assert state.index == 0 and state.generations_in_world == 4


def test_moves_on_the_fifth_generation_when_the_rolling_mean_reaches_18():
    state, trace = run(Schedule(WORLDS), [18, 18, 18, 18, 18])
    assert [m for _, _, m in trace] == [False] * 4 + [True]
    assert trace[-1][1] == 18.0
    assert state.index == 1 and state.generations_in_world == 0 and state.recent_wins == ()


def test_rolling_mean_just_below_threshold_stays():
    state, trace = run(Schedule(WORLDS), [18, 18, 18, 18, 17.9])
    assert not trace[-1][2] and state.index == 0


def test_rolling_mean_covers_the_last_five_generations_only():
    _, trace = run(Schedule(WORLDS), [0, 0, 0, 0, 0, 30, 30, 30, 30])
    assert [r for _, r, _ in trace][5:8] == [6.0, 12.0, 18.0]  # old zeros drop out
    assert [m for _, _, m in trace] == [False] * 7 + [True, False]
    assert trace[8] == ("train2", 30.0, False)


def test_rolling_mean_restarts_in_each_new_world():
    state, trace = run(Schedule(WORLDS), [20] * 5 + [2])
    assert trace[5] == ("train2", 2.0, False)  # train1's 20s are not averaged in
    assert state.recent_wins == (2.0,)


def test_after_train7_the_sequence_starts_again_at_train1():
    state, trace = run(Schedule(WORLDS), [40] * 35 + [0])
    worlds = [w for w, _, _ in trace]
    assert worlds[::5] == list(WORLDS) + ["train1"]
    assert state.index == 0 and state.cycles == 1


def test_disabled_schedule_never_moves_but_still_reports_the_rolling_mean():
    state, trace = run(Schedule(("train7",), enabled=False), [80] * 10)
    assert not any(m for _, _, m in trace)
    assert trace[-1][1] == 80.0 and state.index == 0


def test_threshold_window_and_stay_are_parameters():
    state, trace = run(Schedule(WORLDS, threshold=2, window=2, min_stay=3), [2, 2, 2])
    assert [m for _, _, m in trace] == [False, False, True]


def test_state_round_trips_through_json():
    state, _ = run(Schedule(WORLDS), [3, 7.5, 1])
    assert WorldState.from_json(state.to_json()) == state


def test_bad_schedules_are_refused():
    with pytest.raises(ValueError, match="empty"):
        Schedule(())
    with pytest.raises(ValueError, match="window"):
        Schedule(WORLDS, window=0)
