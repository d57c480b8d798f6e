"""The order a batch's games are played in: a network's robots together (docs/speed.md).

The fused kernel (:mod:`evbots.game.fused`) cuts a batch into work items of
``ITEM_GAMES`` consecutive games, and within an item runs the robots of one network side
by side in history blocks of ``LANES = 8`` lanes (:mod:`evbots.networks.packed`). A block
costs about the same whatever number of its lanes hold a robot (``tools/speed_network.py``:
7.84 µs per 8-lane block-step, 6.41 µs per 4-lane one), so a layout with fewer blocks is
faster. A tournament (5.3.2) lays its games out focal-major, individual i's reciprocal pair
as games ``2i`` and ``2i + 1`` against opponents drawn at random: an item of 4 games then
holds two focal networks with 4 robots each and four opponents with 2 each, six blocks for
16 robots. :func:`game_order` permutes the games so that the games of an item share their
networks; the engine plays them in that order and hands the results back in the caller's
(:func:`evbots.game.engine.play_matches`). Every game is a pure function of its own
networks, world, placement, steps, seed and options, never of the other games or their
order (tests/game/test_fused.py, tests/game/test_game_order.py), so the results are the
same numbers.
"""

from __future__ import annotations

import numpy as np

__all__ = ["game_order", "layout_blocks"]

_LANES = 8  # evbots.networks.lane_ir.LANES (not imported: that pulls in Numba)
#: Remaining games of each network of an item weighed for the next place (the lowest
#: ones): bounds the cost where one network plays every game (``constant`` opponents).
_CANDIDATES = 8


def game_order(red: np.ndarray, green: np.ndarray, neural: np.ndarray,
               item_games: int) -> np.ndarray:
    """A permutation of the games (``order[k]`` is the game played k-th) that fills the
    fused kernel's history blocks: items of ``item_games`` games are filled one at a time,
    each game added being the one, among the remaining games that share a network with the
    item, that opens the fewest new 8-lane blocks (ties: the lowest game index); an item
    with no such game takes the lowest remaining game. Greedy, deterministic, and
    ``O(games x networks of an item x games of a network)``.

    Args:
        red, green: int ``(G,)`` each game's controller indices (two robots each).
        neural: bool per controller: whether it is a network (others take no lanes).
        item_games: games per work item (:data:`evbots.game.fused.ITEM_GAMES`).
    """
    red = np.asarray(red, dtype=np.int64)
    green = np.asarray(green, dtype=np.int64)
    n = red.size
    k = max(1, int(item_games))
    nets = [[int(c) for c in (red[g], green[g]) if neural[c]] for g in range(n)]
    games_of: dict[int, list[int]] = {}
    for g, cs in enumerate(nets):
        for c in set(cs):
            games_of.setdefault(c, []).append(g)
    left = np.ones(n, dtype=bool)
    first = dict.fromkeys(games_of, 0)  # no game of c before games_of[c][first[c]] is left
    order: list[int] = []
    fresh = 0  # no game below it is left
    while len(order) < n:
        count: dict[int, int] = {}
        for _ in range(k):
            best, best_new = -1, 3
            for c in count:
                mine = games_of[c]
                while first[c] < len(mine) and not left[mine[first[c]]]:
                    first[c] += 1
                seen = 0
                for g in mine[first[c]:]:
                    if seen == _CANDIDATES:
                        break
                    if not left[g]:
                        continue
                    seen += 1
                    new = _new_blocks(count, nets[g])
                    if new < best_new or (new == best_new and g < best):
                        best, best_new = g, new
            if best < 0:
                while fresh < n and not left[fresh]:
                    fresh += 1
                if fresh == n:
                    break
                best = fresh
            left[best] = False
            order.append(best)
            for c in nets[best]:
                count[c] = count.get(c, 0) + 2
    return np.array(order, dtype=np.int64)


def _new_blocks(count: dict[int, int], nets: list[int]) -> int:
    """The blocks a game with these networks' teams (two robots each) adds to an item."""
    new = 0
    seen: dict[int, int] = {}
    for c in nets:
        seen[c] = seen.get(c, 0) + 2
    for c, r in seen.items():
        have = count.get(c, 0)
        new += -(-(have + r) // _LANES) - -(-have // _LANES)
    return new


def layout_blocks(red: np.ndarray, green: np.ndarray, neural: np.ndarray,
                  item_games: int) -> int:
    """The history blocks the fused kernel's layout gives these games in this order
    (``sum over items and networks of ceil(robots / 8)``), to measure an order by."""
    red = np.asarray(red, dtype=np.int64)
    green = np.asarray(green, dtype=np.int64)
    item = np.arange(red.size) // max(1, int(item_games))
    team = np.concatenate([red, green])
    of_item = np.concatenate([item, item])
    keep = np.asarray(neural, dtype=bool)[team]
    _, robots = np.unique(np.stack([of_item[keep], team[keep]]), axis=1,
                              return_counts=True)
    return int((-(-2 * robots // _LANES)).sum())
