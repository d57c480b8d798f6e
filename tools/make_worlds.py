"""Regenerate the built-in world files in src/evbots/worlds/builtin/ (run once; the text
files are the source of truth and are committed).

Coordinates here are in map characters (4 inches each, ``scale: 4``), rows counted from the
top as in the files. ``H(r, c0, c1)`` is a horizontal wall on row r, ``V(c, r0, r1)`` a
vertical one; ``B(r0, c0, r1, c1)`` a filled block.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "src" / "evbots" / "worlds" / "builtin"
SCALE = 4


def make(n: int, walls: list[tuple]) -> np.ndarray:
    g = np.zeros((n, n), dtype=bool)
    g[0, :] = g[-1, :] = g[:, 0] = g[:, -1] = True
    for w in walls:
        kind, *a = w
        if kind == "H":
            r, c0, c1 = a
            g[r, c0 : c1 + 1] = True
        elif kind == "V":
            c, r0, r1 = a
            g[r0 : r1 + 1, c] = True
        else:
            r0, c0, r1, c1 = a
            g[r0 : r1 + 1, c0 : c1 + 1] = True
    return g


def H(r, c0, c1):
    return ("H", r, c0, c1)


def V(c, r0, r1):
    return ("V", c, r0, r1)


def B(r0, c0, r1, c1):
    return ("B", r0, c0, r1, c1)


def huge() -> np.ndarray:
    """432 x 432 in: a 6 x 6 lattice of rooms joined by 6-character doorways."""
    n, room = 108, 18
    walls = []
    for k in range(1, 6):
        p = k * room
        for s in range(6):
            lo, hi = s * room + 1, (s + 1) * room - 1
            door = lo + 5 + ((k * 7 + s * 3) % 6)
            if (k + s) % 3 != 2:  # some walls missing entirely: open halls
                walls.append(V(p, lo - 1, door - 1))
                walls.append(V(p, door + 6, hi + 1))
            door2 = lo + 4 + ((k * 5 + s * 11) % 7)
            if (k * s) % 4 != 3:
                walls.append(H(p, lo - 1, door2 - 1))
                walls.append(H(p, door2 + 6, hi + 1))
    for k in range(6):
        for s in range(6):
            if (k + 2 * s) % 5 == 0:  # a pillar in some rooms
                r, c = k * room + 8, s * room + 8
                walls.append(B(r, c, r + 2, c + 2))
    return make(n, walls)


WORLDS: dict[str, tuple[str, np.ndarray]] = {
    "train1": ("Environmental-incremental world 1 (Fig 5.1): 72 x 72 in, no dividing walls.",
               make(18, [])),
    "train2": ("World 2 (Fig 5.1): 84 x 84 in, one short central wall.",
               make(21, [H(10, 6, 14)])),
    "train3": ("World 3 (Fig 5.1): 96 x 96 in, two offset walls.",
               make(24, [V(8, 1, 13), V(15, 11, 22)])),
    "train4": ("World 4 (Fig 5.1): 108 x 108 in, three walls.",
               make(27, [H(9, 1, 14), H(17, 12, 25), V(19, 1, 8)])),
    "train5": ("World 5 (Fig 5.1): 120 x 120 in, walls forming two bays.",
               make(30, [H(7, 6, 23), V(7, 13, 28), V(22, 13, 28), H(20, 12, 17)])),
    "train6": ("World 6 (Fig 5.1): 132 x 132 in, corridors.",
               make(33, [V(8, 1, 20), V(16, 8, 31), V(24, 1, 22), H(26, 1, 10),
                         H(27, 21, 27)])),
    "train7": ("World 7 (Fig 5.1): 144 x 144 in, many walls and corridors; "
               "the all-in-one world.",
               make(36, [V(6, 6, 22), H(6, 6, 16), V(16, 11, 24), H(12, 21, 34),
                         V(26, 1, 7), V(26, 17, 29), H(29, 6, 21), H(24, 26, 30),
                         V(11, 29, 34), H(18, 21, 26)])),
    "test1": ("Testing world 1 (Fig 6.1): 144 x 144 in, empty.", make(36, [])),
    "test2": ("Testing world 2 (Fig 6.1): 144 x 144 in, a few walls.",
              make(36, [H(12, 1, 14), H(23, 21, 34), V(18, 16, 19)])),
    "test3": ("Testing world 3 (Fig 6.1): 144 x 144 in, hard: many walls and corridors, "
              "different from train7.",
              make(36, [H(7, 1, 10), V(15, 1, 12), H(12, 15, 25), V(25, 6, 12),
                        V(8, 12, 24), H(18, 8, 20), V(21, 18, 29), H(29, 1, 16),
                        H(24, 26, 34), V(30, 12, 18), B(30, 27, 30, 27)])),
    "huge": ("Generalisation world (Fig 5.7): 432 x 432 in, 36 rooms joined by doorways.",
             huge()),
    "maze": ("Chapter-3 maze (Fig 3.2): 120 x 120 in, linear walls forming a maze.",
             make(30, [H(6, 1, 19), V(19, 6, 13), H(13, 6, 19), V(6, 13, 23),
                       H(23, 6, 24), V(24, 5, 18), H(18, 11, 19)])),
    "aggregate": ("Chapter-3 aggregate world (Fig 3.2): 120 x 120 in, clusters of matter.",
                  make(30, [B(5, 5, 8, 8), B(5, 9, 6, 10), B(20, 5, 24, 8), B(23, 9, 24, 10),
                            B(12, 13, 16, 17), B(11, 18, 12, 19), B(5, 21, 8, 24),
                            B(21, 20, 24, 24), B(14, 25, 15, 28)])),
    "empty": ("Chapter-3 empty world (Fig 3.2): 120 x 120 in, nothing but space.",
              make(30, [])),
}


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, (doc, g) in WORLDS.items():
        rows = ["".join("#" if w else "." for w in row) for row in g]
        text = "\n".join([f"# {doc}", f"name: {name}", "cell_size: 1.0", f"scale: {SCALE}",
                          "---", *rows]) + "\n"
        (OUT / f"{name}.txt").write_text(text)
        print(f"{name}: {g.shape[1] * SCALE} x {g.shape[0] * SCALE} in")


if __name__ == "__main__":
    main()
