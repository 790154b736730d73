"""agents/ has no import cycles (counting imports inside functions too), and the algorithm
modules do not import each other (STYLE 14)."""

import ast
from pathlib import Path

AGENTS = Path(__file__).resolve().parents[2] / "agents"


def _imports(path):
    """agents.* modules imported anywhere in ``path``."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        out |= {n.split(".")[1] for n in names if n.startswith("agents.")}
    return out


GRAPH = {p.stem: _imports(p) - {p.stem} for p in AGENTS.glob("*.py") if p.stem != "__init__"}


def test_no_import_cycles():
    def visit(node, stack):
        assert node not in stack, f"import cycle: {' -> '.join([*stack, node])}"
        for dep in GRAPH.get(node, ()):
            visit(dep, [*stack, node])
    for module in GRAPH:
        visit(module, [])


def test_algorithms_share_the_loop_and_not_each_other():
    assert "marl" not in GRAPH["ppo"] and "ppo" not in GRAPH["marl"]
    assert "training" in GRAPH["ppo"] and "training" in GRAPH["marl"]
    # the loop knows no algorithm, the CLI is the only module that picks one
    assert not GRAPH["training"] & {"ppo", "marl", "cli"}
    assert {m for m, deps in GRAPH.items() if deps & {"ppo", "marl"}} == {"cli"}
