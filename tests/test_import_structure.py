"""Imports point one way across every module of every package.

Fails on: an import cycle (module level, and also counting imports inside functions);
``slung_env`` importing ``agents`` (the library never imports the training code); the safety
layer importing a controller module; a module using another module's private name; an
import inside a function that is not of an optional dependency (``OPTIONAL_DEPENDENCIES``,
or an own module whose import needs one that the importing module does not).

The graph is built from the source with ``ast`` (nothing is imported): one node per module
of ``slung_env`` and ``agents`` and all their subpackages (a package is its ``__init__``),
one edge per module-level import. ``from pkg import name`` is an edge to ``pkg.name`` when
that is a module, otherwise to ``pkg``; ``import a.b.c`` is an edge to ``a.b.c``. The import
of a submodule also runs its parent packages' ``__init__``; those implied edges are left out
(every submodule would otherwise close a circle with a package that re-exports it). Imports
under ``if TYPE_CHECKING:`` do not run and are not edges.

Run ``python tests/test_import_structure.py`` for the counts (function-local imports, cycles).
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("slung_env", "agents")

#: Modules a function may import (everything else is imported at module level): module ->
#: (the extra or feature that needs it, why it must stay out of a plain import).
OPTIONAL_DEPENDENCIES = {
    "ray": ("rllib", "the rllib extra; evaluating an exported RLlib policy must not need it"),
    "torch": ("train", "the train extra; evaluating registered controllers must not need it"),
    "stable_baselines3": ("train", "the train extra (SB3 PPO)"),
    "supersuit": ("train", "the train extra (PettingZoo -> SB3 vector env)"),
    "tensorboard": ("train", "the train extra (training logs)"),
    "tqdm": ("train", "the train extra (progress bar)"),
    "rich": ("train", "the train extra (progress bar)"),
    "imageio": ("video", "the video extra (rendered episodes)"),
    "matplotlib": ("plots", "plots only; importing the env must not load a plotting backend"),
    "mujoco.viewer": ("viewer", "the interactive viewer (GLFW, a display): render_mode='human'"),
}


def _optional(target: str) -> bool:
    """``target`` is (a submodule of) an optional dependency."""
    return any(target == d or target.startswith(d + ".") for d in OPTIONAL_DEPENDENCIES)


#: Package ``__getattr__`` (PEP 562) that import a submodule on first use, with the reason.
LAZY_PACKAGE_ATTRIBUTES = {
    ("slung_env", "__getattr__"):
        "parallel_env: `import slung_env` (Gymnasium registration) takes ~0.2 s, the "
        "PettingZoo env module (MuJoCo, numba kernels) ~1.1 s more",
    ("slung_env.vector", "__getattr__"):
        "the re-exported classes: SB3VecEnv needs the train extra, and a submodule "
        "(slung_env.vector.kernels) must not load every vector env",
}


@dataclass(frozen=True)
class Import:
    """One import statement's target as seen in module ``source``."""

    source: str       # importing module, dotted
    target: str       # imported module, dotted (resolved, absolute)
    names: tuple      # names taken by ``from target import ...`` (empty for ``import``)
    line: int
    in_function: bool
    function: str | None  # the outermost function it is in (None: module level)
    type_checking: bool


def module_files() -> dict[str, Path]:
    """Dotted module name -> source file, for every module of ``PACKAGES``."""
    out = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = path.relative_to(ROOT).with_suffix("").parts
            if not all((ROOT.joinpath(*parts[:i]) / "__init__.py").exists()
                       for i in range(1, len(parts))):
                continue  # a directory that is not a package (data, pretrained policies)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = path
    return out


MODULES = module_files()


def _ours(target: str) -> bool:
    return target.split(".")[0] in PACKAGES


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _absolute(module: str, node: ast.ImportFrom) -> str:
    """The absolute name of ``from <node.module> import ...`` written in ``module``."""
    if node.level == 0:
        return node.module
    package = module.split(".")
    if MODULES[module].name != "__init__.py":
        package = package[:-1]
    base = package[: len(package) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports_of(module: str) -> list[Import]:
    """Every import statement of ``module`` (any depth), targets resolved."""
    out = []

    def visit(node, function, type_checking):
        in_function = function is not None
        if isinstance(node, ast.Import):
            for alias in node.names:
                out.append(Import(module, alias.name, (), node.lineno, in_function, function,
                                  type_checking))
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(module, node)
            names = tuple(a.name for a in node.names)
            submodules = [n for n in names if f"{base}.{n}" in MODULES
                          or (not _ours(base) and _optional(f"{base}.{n}"))]
            for name in submodules:
                out.append(Import(module, f"{base}.{name}", (), node.lineno, in_function,
                                  function, type_checking))
            rest = tuple(n for n in names if n not in submodules)
            if rest or not submodules:
                out.append(Import(module, base, rest, node.lineno, in_function, function,
                                  type_checking))
        if function is None and isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            function = node.name
        elif function is None and isinstance(node, ast.Lambda):
            function = "<lambda>"
        for child in ast.iter_child_nodes(node):
            visit(child, function,
                  type_checking or (isinstance(node, ast.If) and _is_type_checking(node.test)
                                    and child in node.body))

    visit(ast.parse(MODULES[module].read_text()), None, False)
    return out


IMPORTS = {m: imports_of(m) for m in MODULES}


def runtime_graph(with_functions: bool = False) -> dict[str, set[str]]:
    """Module -> modules of ``PACKAGES`` it imports when it is imported (module level), and
    with ``with_functions`` also those its functions import when they run."""
    return {m: {i.target for i in imports if _ours(i.target) and not i.type_checking
                and (with_functions or not i.in_function)} - {m}
            for m, imports in IMPORTS.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), sorted."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def strongconnect(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                strongconnect(w)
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
                out.append(sorted(component))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10 * len(graph)))
    for v in sorted(graph):
        if v not in index:
            strongconnect(v)
    return sorted(out)


def one_cycle(graph: dict[str, set[str]], component: list[str]) -> list[str]:
    """A closed path through the first module of ``component`` (for the failure message)."""
    start, members = component[0], set(component)
    parents, frontier = {start: None}, [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & members):
                if w == start:
                    path = [v]
                    while parents[path[-1]] is not None:
                        path.append(parents[path[-1]])
                    return [*reversed(path), start]
                if w not in parents:
                    parents[w] = v
                    nxt.append(w)
        frontier = nxt
    return component


def _optional_names(target: str) -> set[str]:
    """The extras (``OPTIONAL_DEPENDENCIES`` groups) that importing ``target`` needs."""
    return {group for d, (group, _) in OPTIONAL_DEPENDENCIES.items()
            if target == d or target.startswith(d + ".")}


def optional_dependencies_at_import() -> dict[str, set[str]]:
    """Module -> the extras its import needs (module level, transitively)."""
    graph = runtime_graph()
    out = {m: set().union(*(_optional_names(i.target) for i in imports
                            if not i.in_function and not i.type_checking))
           for m, imports in IMPORTS.items()}
    changed = True
    while changed:
        changed = False
        for m, deps in graph.items():
            more = set().union(*(out[d] for d in deps)) - out[m]
            if more:
                out[m] |= more
                changed = True
    return out


def allowed_in_a_function(i: Import, at_import: dict[str, set[str]]) -> bool:
    """An import a function may make: it needs an extra that importing its module does not
    (``agents.ppo`` needs stable-baselines3, so the evaluation CLI imports it only when it
    trains), or it is a lazy package attribute."""
    if (i.source, i.function) in LAZY_PACKAGE_ATTRIBUTES:
        return True
    loads = _optional_names(i.target) or at_import.get(i.target, set())
    return bool(loads - at_import[i.source])


def function_local_imports() -> list[Import]:
    """Every import statement inside a function or lambda, in any module."""
    return [i for imports in IMPORTS.values() for i in imports if i.in_function]


def private_name_uses() -> list[str]:
    """``from x import _name`` and ``module._name`` where ``x``/``module`` is another module."""
    out = []
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text())
        bound = {}  # local name -> dotted module it is bound to
        for i in IMPORTS[module]:
            for name in i.names:
                if name.startswith("_") and not name.startswith("__"):
                    out.append(f"{module}:{i.line} from {i.target} import {name}")
            if not i.names and i.target.split(".")[-1].startswith("_") and \
                    not i.target.split(".")[-1].startswith("__") and _ours(i.target):
                out.append(f"{module}:{i.line} import of private module {i.target}")
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.asname:
                        bound[a.asname] = a.name
                    else:
                        bound[a.name.split(".")[0]] = a.name.split(".")[0]
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(module, node)
                for a in node.names:
                    if f"{base}.{a.name}" in MODULES:
                        bound[a.asname or a.name] = f"{base}.{a.name}"
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Attribute) and node.attr.startswith("_")
                    and not node.attr.startswith("__")):
                continue
            chain, value = [], node.value
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if isinstance(value, ast.Name) and value.id in bound:
                owner = ".".join([bound[value.id], *reversed(chain)])
                if owner != module:
                    out.append(f"{module}:{node.lineno} {owner}.{node.attr}")
    return out


# --------------------------------------------------------------------------------- tests


def test_every_package_directory_is_walked():
    packages = {m for m, p in MODULES.items() if p.name == "__init__.py"}
    assert {"slung_env", "agents", "agents.rllib", "slung_env.safety",
            "slung_env.control", "slung_env.vector"} <= packages
    # an import of an own module that is not in the graph would be a hole in the walk
    unknown = sorted({i.target for imports in IMPORTS.values() for i in imports
                      if _ours(i.target) and i.target not in MODULES})
    assert not unknown, f"imports of modules the walk does not know: {unknown}"


def test_no_import_cycles():
    graph = runtime_graph()
    found = [" -> ".join(one_cycle(graph, c)) for c in cycles(graph)]
    assert not found, "import cycles:\n" + "\n".join(found)


def test_no_import_cycles_through_imports_inside_functions_either():
    """A lazy import of an optional module must not close a circle that an eager one would."""
    graph = runtime_graph(with_functions=True)
    found = [" -> ".join(one_cycle(graph, c)) for c in cycles(graph)]
    assert not found, "import cycles (counting imports inside functions):\n" + "\n".join(found)


def test_the_library_never_imports_the_training_package():
    bad = [f"{i.source}:{i.line} imports {i.target}" for imports in IMPORTS.values()
           for i in imports if i.source.startswith("slung_env")
           and i.target.split(".")[0] == "agents"]
    assert not bad, "\n".join(bad)


def test_the_safety_layer_imports_no_controller():
    graph = runtime_graph()
    direct = [f"{i.source}:{i.line} imports {i.target}" for imports in IMPORTS.values()
              for i in imports if i.source.startswith("slung_env.safety")
              and i.target.startswith("slung_env.control")]
    assert not direct, "\n".join(direct)
    reached, frontier = set(), [m for m in graph if m.startswith("slung_env.safety")]
    while frontier:
        frontier = [w for v in frontier for w in graph[v] if w not in reached]
        reached |= set(frontier)
    assert not {m for m in reached if m.startswith("slung_env.control")}


def test_no_module_uses_another_modules_private_names():
    found = private_name_uses()
    assert not found, "private names used across modules:\n" + "\n".join(found)


def test_imports_inside_functions_are_optional_dependencies_only():
    at_import = optional_dependencies_at_import()
    bad = [f"{i.source}:{i.line} {i.target}" for i in function_local_imports()
           if not allowed_in_a_function(i, at_import)]
    assert not bad, "imports inside functions (move them to module level):\n" + "\n".join(bad)


def test_algorithms_share_the_loop_and_not_each_other():
    graph = {m: {i.target for i in IMPORTS[m] if _ours(i.target)} for m in MODULES}
    assert "agents.marl" not in graph["agents.ppo"] and "agents.ppo" not in graph["agents.marl"]
    assert "agents.training" in graph["agents.ppo"] and "agents.training" in graph["agents.marl"]
    # the loop knows no algorithm, the CLI is the only module that picks one; RLlib's
    # multi-agent env creator builds the SB3 MARL trainer's env (agents.marl.make_parallel_env)
    assert not graph["agents.training"] & {"agents.ppo", "agents.marl", "agents.cli"}
    assert {m for m, deps in graph.items() if deps & {"agents.ppo", "agents.marl"}} \
        == {"agents.cli", "agents.rllib.envs"}


if __name__ == "__main__":
    local = function_local_imports()
    at_import = optional_dependencies_at_import()
    optional = [i for i in local if allowed_in_a_function(i, at_import)]
    print(f"modules: {len(MODULES)}")
    for package in PACKAGES:
        n = len({(i.source, i.line) for i in local if i.source.split(".")[0] == package})
        print(f"function-local import statements in {package}: {n}")
    print(f"function-local import statements: {len({(i.source, i.line) for i in local})} "
          f"({len({(i.source, i.line) for i in optional})} allowed: optional dependencies, "
          f"modules needing one, lazy package attributes)")
    for i in local:
        if i not in optional:
            print(f"  {i.source}:{i.line} {i.target}")
    graph = runtime_graph()
    components = cycles(graph)
    print(f"import cycles (strongly connected components): {len(components)}")
    for c in components:
        print(f"  {len(c)} modules: {' '.join(c)}")
        print(f"    e.g. {' -> '.join(one_cycle(graph, c))}")
    everything = runtime_graph(with_functions=True)
    components = cycles(everything)
    print(f"cycles counting imports inside functions too: {len(components)}")
    for c in components:
        print(f"  {len(c)} modules: {' '.join(c)}")
        print(f"    e.g. {' -> '.join(one_cycle(everything, c))}")
    private = private_name_uses()
    print(f"private names used across modules: {len(private)}")
    for p in private:
        print(f"  {p}")
