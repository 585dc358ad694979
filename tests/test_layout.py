"""The tree shows the layers (docs/architecture.md): walked with ``ast``, every import of
``src/feint`` goes down the layers or stays in its own, no two modules import each other in a
ring, no module is over 600 lines and no function over 100 (a numba kernel over 150), no
submodule shares its public name with a function of its package, and only the one clock reads
the machine's time."""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx
import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "feint"

#: the layers, bottom up: each may import itself and what is listed
ALLOWED: dict[str, set[str]] = {
    "core": set(),
    "_kernels": {"core"},
    "evaluation": {"core", "_kernels"},
    "planning": {"core", "_kernels", "evaluation"},
    "study": {"core", "_kernels", "evaluation", "planning"},
    "readwrite": {"core", "_kernels", "evaluation"},
    "drawing": {"core", "_kernels", "evaluation"},
    "cli": {"core", "_kernels", "evaluation", "planning", "study", "readwrite", "drawing", ""},
    "": {"core", "_kernels", "evaluation", "planning", "study", "readwrite", "drawing"},
    "__main__": {"cli"},
}
MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 100
MAX_KERNEL_LINES = 150

#: modules and functions still over the limits, each to be split (the test below fails when an
#: entry no longer needs to be here, so the list only shrinks)
OVERSIZE: set[str] = set()
#: import rings still to be broken (the same rule: the list only shrinks)
KNOWN_CYCLES: list[set[str]] = []


def module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _type_checking(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def imports(path: Path) -> set[str]:
    """The feint modules ``path`` imports, at any depth but under ``if TYPE_CHECKING``."""
    tree = ast.parse(path.read_text())
    skip = {id(n) for t in ast.walk(tree) if _type_checking(t) for n in ast.walk(t)}
    found: set[str] = set()
    pkg = module_name(path)
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                if path.name != "__init__.py" or node.level > 1:
                    base = base[: len(base) - node.level + (path.name == "__init__.py")]
                mod = ".".join([*base, node.module] if node.module else base)
            else:
                mod = node.module or ""
            if mod.startswith("feint"):
                found.add(mod)
                found |= {f"{mod}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("feint")}
    return found


def _modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(SRC.rglob("*.py"))}


MODULES = _modules()


def import_graph() -> nx.DiGraph:
    g = nx.DiGraph()
    for mod, path in MODULES.items():
        g.add_node(mod)
        for dep in imports(path):
            if dep in MODULES and dep != mod:
                g.add_edge(mod, dep)
    return g


def test_every_subpackage_states_its_one_job() -> None:
    for mod, path in MODULES.items():
        if path.name == "__init__.py":
            doc = ast.get_docstring(ast.parse(path.read_text()))
            assert doc, f"{mod} has no docstring saying what it is for"


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_imports_go_down_the_layers(mod: str) -> None:
    own = layer(mod)
    allowed = ALLOWED[own] | {own}
    wrong = sorted(d for d in imports(MODULES[mod]) if d in MODULES and layer(d) not in allowed)
    assert not wrong, f"{mod} ({own or 'feint'}) imports from above: {wrong}"


def test_no_import_cycles() -> None:
    """No ring of modules importing each other (lazy imports inside functions count too; a
    package's ``__init__`` importing its own submodules does not)."""
    g = import_graph()
    g.remove_edges_from(
        [(a, b) for a, b in g.edges if MODULES[a].name == "__init__.py" and b.startswith(a + ".")]
    )
    cycles = [set(c) for c in nx.simple_cycles(g)]
    new = [c for c in cycles if c not in KNOWN_CYCLES]
    assert not new, f"import cycles: {new[:5]}"
    gone = [c for c in KNOWN_CYCLES if c not in cycles]
    assert not gone, f"broken now, drop from KNOWN_CYCLES: {gone}"


def _is_kernel(fn: ast.FunctionDef) -> bool:
    return any("njit" in ast.unparse(d) or "jit" in ast.unparse(d) for d in fn.decorator_list)


def oversize() -> set[str]:
    """Modules over 600 lines, and functions over 100 lines (kernels over 150)."""
    found: set[str] = set()
    for mod, path in MODULES.items():
        text = path.read_text()
        if len(text.splitlines()) > MAX_MODULE_LINES:
            found.add(mod)
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                size = (node.end_lineno or node.lineno) - node.lineno + 1
                limit = MAX_KERNEL_LINES if _is_kernel(node) else MAX_FUNCTION_LINES  # type: ignore[arg-type]
                if size > limit:
                    found.add(f"{mod}:{node.name}")
    return found


def test_no_module_or_function_is_too_long() -> None:
    found = oversize()
    assert found <= OVERSIZE, f"over the size limits: {sorted(found - OVERSIZE)}"
    assert found >= OVERSIZE, f"within the limits now, drop from OVERSIZE: {OVERSIZE - found}"


def test_no_submodule_shares_a_public_name_with_a_function() -> None:
    """``import feint.x.y as m`` gives the module: no package binds a function to the name of
    one of its submodules."""
    clashes = []
    for mod, path in MODULES.items():
        if path.name != "__init__.py":
            continue
        subs = {m.rsplit(".", 1)[1] for m in MODULES if "." in m and m.rsplit(".", 1)[0] == mod}
        tree = ast.parse(path.read_text())
        names = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
        for node in tree.body:
            if isinstance(node, ast.ImportFrom):
                names |= {a.asname or a.name for a in node.names}
        for node in tree.body:  # the lazy exports (feint.core.lazy)
            target = node.target if isinstance(node, ast.AnnAssign) else None
            if isinstance(target, ast.Name) and target.id == "_EXPORTS":
                assert isinstance(node.value, ast.Dict)  # type: ignore[union-attr]
                names |= {k.value for k in node.value.keys if isinstance(k, ast.Constant)}  # type: ignore[union-attr]
        clashes += [f"{mod}.{n}" for n in sorted(subs & names) if not n.startswith("_")]
    assert not clashes, f"a function hides a submodule: {clashes}"


def test_only_the_clock_reads_the_time() -> None:
    """Budgets read :func:`feint.core.clock.now`, so that tests can inject a clock."""
    readers = []
    for mod, path in MODULES.items():
        if mod == "feint.core.clock":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Attribute)
                and node.attr in ("perf_counter", "monotonic", "time")
                and isinstance(node.value, ast.Name)
                and node.value.id == "time"
            ):
                readers.append(f"{mod}:{node.lineno}")
    assert not readers, f"reads the machine's clock directly: {readers}"


def _functions() -> list[tuple[str, ast.FunctionDef | ast.AsyncFunctionDef]]:
    return [
        (mod, node)
        for mod, path in MODULES.items()
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
    ]


def test_the_graph_is_called_graph_after_the_scenario_and_the_plan() -> None:
    """One vocabulary: no parameter is called ``g``, and a function that takes the scenario,
    a plan and the graph takes them in the order (scenario, plan, graph)."""
    wrong = []
    for mod, fn in _functions():
        names = [a.arg for a in (*fn.args.posonlyargs, *fn.args.args, *fn.args.kwonlyargs)]
        if "g" in names:
            wrong.append(f"{mod}:{fn.name} has a parameter g")
        order = [n for n in names if n in ("scenario", "plan", "graph")]
        if order != sorted(order, key=("scenario", "plan", "graph").index):
            wrong.append(f"{mod}:{fn.name} takes {order}")
    assert not wrong, wrong


def test_no_clock_is_read_but_the_one() -> None:
    """Nor through ``from time import …`` or ``datetime.now``."""
    readers = []
    for mod, path in MODULES.items():
        if mod == "feint.core.clock":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module == "time":
                clocks = {"perf_counter", "monotonic", "time", "time_ns", "perf_counter_ns"}
                if clocks & {a.name for a in node.names}:
                    readers.append(f"{mod}:{node.lineno}")
            if (
                isinstance(node, ast.Attribute)
                and node.attr in ("now", "utcnow", "time_ns")
                and ast.unparse(node.value) in ("datetime", "datetime.datetime", "time")
            ):
                readers.append(f"{mod}:{node.lineno}")
    assert not readers, f"reads the machine's clock directly: {readers}"
