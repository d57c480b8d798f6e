"""Helpers of the figure tests: tournament records with scipy's Wilson intervals, the
figure data inside matplotlib objects, PNG headers."""

from __future__ import annotations

import json
import struct
from pathlib import Path

from matplotlib.container import BarContainer
from scipy.stats import binomtest

GENERATIONS = (50, 150, 250, 350)
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def record(wins: int, losses: int, games: int = 240) -> dict:
    """A tournament record as the evaluation writes it, intervals from scipy (Wilson)."""
    draws = games - wins - losses

    def ci(k: int) -> list[float]:
        lo, hi = binomtest(k, games).proportion_ci(method="wilson")
        return [float(lo), float(hi)]

    return {"games": games, "wins": wins, "losses": losses, "draws": draws,
            "wins_ci95": ci(wins), "losses_ci95": ci(losses), "draws_ci95": ci(draws)}


def write_json(path: Path, data: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data))
    return path


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) in pixels of a PNG file; AssertionError if it is not a PNG."""
    head = Path(path).read_bytes()[:24]
    assert head[:8] == PNG_MAGIC, f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def bars(ax) -> list[tuple[float, float, float]]:
    """(height, error-bar low, error-bar high) of every bar of ``ax``, in drawing order."""
    out = []
    for c in ax.containers:
        if not isinstance(c, BarContainer):
            continue
        for patch, seg in zip(c.patches, c.errorbar.lines[2][0].get_segments(), strict=True):
            out.append((patch.get_height(), float(seg[0][1]), float(seg[1][1])))
    return out
