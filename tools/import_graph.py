"""The import graph of ``src/evbots`` and its layers (docs/architecture.md).

Every ``import evbots...`` and ``from evbots... import ...`` of every module, at its top
level or inside a function, read from the source with ``ast`` (nothing is imported), is
an edge from the importing module to the module it names (``from evbots.x import y``
names ``evbots.x.y`` when that is a module, else ``evbots.x``). Each module lies in one
layer of :data:`LAYERS` (the longest prefix that names it decides); a module may import
its own layer and those below, never one above, and no chain of imports may come back to
where it started. ``tests/test_architecture.py`` holds the package to both rules.

``python tools/import_graph.py`` prints the layer diagram of docs/architecture.md (a
Mermaid block computed from the graph); ``--check FILE`` exits 1 when FILE's diagram
is not the one the code gives."""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "src"

#: The layers, lowest first: (name, module prefixes, what lies there). A prefix names a
#: package (all its modules) or one module.
LAYERS: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("foundation", ("evbots", "evbots._numba", "evbots.limits", "evbots.numbers",
                    "evbots.fileio", "evbots.user_errors", "evbots.progress",
                    "evbots.sqlitedb"),
     "Numba flags, size limits, number checks, safe file reads, which errors are the user's, "
     "the progress-bar builder, SQLite connections"),
    # the robot and goal sizes and the disc-against-walls test are what random placement
    # (worlds/placement.py) shares with the simulation, and the gathered test what the
    # flocking start (worlds/flock.py) shares with it; none imports anything above
    ("worlds, networks", ("evbots.worlds", "evbots.networks", "evbots.simulation.params",
                          "evbots.simulation.geometry", "evbots.simulation.gathering"),
     "grid worlds and placement; the evolvable network; the physical constants"),
    ("simulation, controllers, tasks", ("evbots.simulation", "evbots.motion",
                                         "evbots.controllers", "evbots.tasks"),
     "motion, collisions, sensors; the named controllers; the tasks (7.3.3)"),
    ("game", ("evbots.game",), "Capture the Flag over batches of games: the engine"),
    ("evolution", ("evbots.evolution",), "tournaments, bimodal fitness, GA, runs"),
    ("evaluation, envs", ("evbots.evaluation", "evbots.envs"),
     "controller specs, best individuals, tournaments; PettingZoo and Gymnasium envs"),
    ("studies", ("evbots.studies",), "multi-seed studies and their statistics"),
    ("figures", ("evbots.figures",), "the dissertation's figures from runs and studies"),
    ("experiments, vision, league", ("evbots.experiments", "evbots.vision", "evbots.league"),
     "chapter 3; the camera pipeline; the rating league"),
    ("web", ("evbots.web",), "the browser app"),
    ("cli, bench", ("evbots.cli", "evbots.bench"),
     "the evbots command; the benchmarks"),
)

Graph = dict[str, set[str]]


def module_name(path: Path, src: Path = SRC) -> str:
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _named(node: ast.Import | ast.ImportFrom, module: str, is_package: bool) -> list[str]:
    """The dotted names an import statement names (``from a import b``: ``a.b`` and ``a``)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if node.level:
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[:len(base) - (node.level - 1)]
        stem = ".".join(base + ([node.module] if node.module else []))
    else:
        stem = node.module or ""
    return [f"{stem}.{a.name}" for a in node.names] + [stem]


def _target(name: str, modules: set[str]) -> str | None:
    """The module a dotted name lies in (``evbots.x.f`` -> ``evbots.x``), if one of ours."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def imports_of(tree: ast.AST, module: str, is_package: bool, modules: set[str]) -> set[str]:
    """The package's modules that ``module`` imports anywhere in its source."""
    found = set()
    for node in ast.walk(tree):
        if not isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        names = _named(node, module, is_package)
        if isinstance(node, ast.ImportFrom) and len(names) > 1:
            # ``from a import b``: a.b when b is a module, else a itself
            names = [n if n in modules else names[-1] for n in names[:-1]]
        found |= {t for t in (_target(n, modules) for n in names) if t and t != module}
    return found


def import_graph(src: Path = SRC, package: str = "evbots") -> Graph:
    """module -> the package's modules it imports."""
    paths = {module_name(p, src): p for p in sorted((src / package).rglob("*.py"))}
    modules = set(paths)
    return {m: imports_of(ast.parse(p.read_text()), m, p.name == "__init__.py", modules)
            for m, p in paths.items()}


PACKAGE = "evbots"


def lazy_api(src: Path = SRC, package: str = PACKAGE) -> dict[str, str]:
    """The root's lazy names (its ``_LAZY`` table: name -> home module), read with ``ast``.

    They are names, not imports: the root imports a name's module only when the name is
    first used (PEP 562), never when ``import evbots...`` runs it, so they are not edges
    of :func:`import_graph` (the root stays in the lowest layer, below all it names).
    ``tests/test_architecture.py`` checks them apart: each names a module of the package."""
    tree = ast.parse((src / package / "__init__.py").read_text())
    for node in ast.walk(tree):
        if (isinstance(node, ast.AnnAssign | ast.Assign) and isinstance(node.value, ast.Dict)
                and "_LAZY" in [t.id for t in getattr(node, "targets", [node.target])
                                if isinstance(t, ast.Name)]):
            return {ast.literal_eval(k): ast.literal_eval(v)
                    for k, v in zip(node.value.keys, node.value.values, strict=True)}
    return {}


def _claims(prefix: str, module: str) -> bool:
    """Whether a prefix of :data:`LAYERS` names ``module`` (the package's own
    ``__init__`` only by its exact name, so that a new module must be placed)."""
    return module == prefix or (prefix != PACKAGE and module.startswith(prefix + "."))


def unit_of(module: str) -> str | None:
    """The longest prefix of :data:`LAYERS` that names ``module``."""
    named = [p for _, prefixes, _ in LAYERS for p in prefixes if _claims(p, module)]
    return max(named, key=len) if named else None


def layer_of(module: str) -> int | None:
    """The index in :data:`LAYERS` of the layer ``module`` lies in (None: in none)."""
    unit = unit_of(module)
    return next((i for i, (_, prefixes, _) in enumerate(LAYERS) if unit in prefixes), None)


def upward(graph: Graph) -> list[tuple[str, str]]:
    """Edges from a module to one in a higher layer."""
    return sorted((a, b) for a, targets in graph.items() for b in targets
                  if (layer_of(b) or 0) > (layer_of(a) or 0))


def cycles(graph: Graph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def _short(module: str) -> str:
    return module if module == PACKAGE else module.removeprefix(PACKAGE + ".")


def unit_edges(graph: Graph) -> set[tuple[str, str]]:
    """(importing unit, imported unit) for every edge between two units of :data:`LAYERS`."""
    pairs = {(unit_of(a), unit_of(b)) for a, targets in graph.items() for b in targets}
    return {(a, b) for a, b in pairs if a and b and a != b}


def reduced(edges: set[tuple[str, str]]) -> set[tuple[str, str]]:
    """The edges not implied by a longer path (the transitive reduction of a DAG): the
    diagram draws a unit's arrow to one below only when no other arrow leads there."""
    succ: dict[str, set[str]] = {}
    for a, b in edges:
        succ.setdefault(a, set()).add(b)

    def reaches(start: str, goal: str, skip: tuple[str, str]) -> bool:
        seen, todo = set(), [start]
        while todo:
            v = todo.pop()
            for w in succ.get(v, ()):
                if (v, w) == skip or w in seen:
                    continue
                if w == goal:
                    return True
                seen.add(w)
                todo.append(w)
        return False

    return {(a, b) for a, b in edges if not reaches(a, b, (a, b))}


def _node(unit: str) -> str:
    return _short(unit).replace(".", "_")


def mermaid(graph: Graph) -> str:
    """The layer diagram: one box per layer (highest first) holding its units, and an
    arrow from a unit to each unit it imports that no other of its arrows leads to."""
    used = {unit_of(m) for m in graph}
    lines = ["```mermaid", "flowchart TB"]
    for i in reversed(range(len(LAYERS))):
        name, prefixes, _ = LAYERS[i]
        lines.append(f'    subgraph L{i}["{i}: {name}"]')
        lines += [f'        {_node(p)}["{_short(p)}"]' for p in prefixes if p in used]
        lines.append("    end")
    lines += [f"    {_node(a)} --> {_node(b)}" for a, b in sorted(reduced(unit_edges(graph)))]
    lines.append("```")
    return "\n".join(lines) + "\n"


def layer_table() -> str:
    """The layers as a Markdown table (lowest last, as in the diagram)."""
    rows = ["| layer | modules | what |", "| --- | --- | --- |"]
    for i in reversed(range(len(LAYERS))):
        name, prefixes, what = LAYERS[i]
        mods = ", ".join(f"`{_short(p)}`" for p in prefixes)
        rows.append(f"| {i}: {name} | {mods} | {what} |")
    return "\n".join(rows) + "\n"


def diagram(graph: Graph) -> str:
    return mermaid(graph) + "\n" + layer_table()


BEGIN, END = "<!-- import-graph: begin -->\n", "<!-- import-graph: end -->\n"


def embedded(text: str) -> str:
    """The part of a page between the two markers."""
    return text.split(BEGIN, 1)[1].split(END, 1)[0]


def main(argv: Iterable[str]) -> int:
    args = list(argv)
    text = diagram(import_graph())
    if args[:1] == ["--check"]:
        page = Path(args[1]).read_text()
        if embedded(page) != text:
            print(f"{args[1]}: the layer diagram is not the code's; regenerate it with "
                  "python tools/import_graph.py", file=sys.stderr)
            return 1
        return 0
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
