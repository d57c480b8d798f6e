"""Compare two run directories (docs/speed.md): every ``run.sqlite`` table and column but
the wall-clock ``seconds``, and the bytes of every other file (checkpoint, snapshots,
config; the lock and temporaries left out). ``python tools/compare_runs.py RUN_A RUN_B``;
exit 1 if anything differs."""

import sqlite3
import sys
from pathlib import Path

from evbots.evolution.rundb import DB_NAME, TIMING_COLUMNS


def tables(run: Path) -> dict[str, list]:
    con = sqlite3.connect(f"file:{run / DB_NAME}?mode=ro", uri=True)
    out = {}
    names = [r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")]
    for t in sorted(names):
        cols = [r[1] for r in con.execute(f"PRAGMA table_info({t})")
                if r[1] not in TIMING_COLUMNS]
        out[t] = con.execute(f"SELECT {', '.join(cols)} FROM {t} ORDER BY 1, 2"
                             if len(cols) > 1 else f"SELECT * FROM {t}").fetchall()
    con.close()
    return out


def files(run: Path) -> set[Path]:
    return {p.relative_to(run) for p in run.rglob("*") if p.is_file()
            and not p.name.startswith(DB_NAME) and not p.name.startswith(".")}


a, b = Path(sys.argv[1]), Path(sys.argv[2])
ta, tb = tables(a), tables(b)
same = True
for t in sorted(set(ta) | set(tb)):
    ok = ta.get(t) == tb.get(t)
    same &= ok
    print(f"table {t}: {len(ta.get(t, []))} rows, {'identical' if ok else 'DIFFERENT'}")
for f in sorted(files(a) | files(b)):
    ok = (a / f).is_file() and (b / f).is_file() and (a / f).read_bytes() == (b / f).read_bytes()
    same &= ok
    print(f"file {f}: {'identical' if ok else 'DIFFERENT'}")
print("identical" if same else "DIFFERENT")
sys.exit(0 if same else 1)
