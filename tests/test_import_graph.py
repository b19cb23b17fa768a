"""No two modules of gmpc import each other (design guide: no two-file import circles).

The graph counts every import, including the lazy ones inside functions, since a lazy
import hides a circle without removing it (issue 15 found simulator/_machine.py and
_models.py importing each other that way).
"""

from __future__ import annotations

import ast

from ._support import ROOT

PACKAGE = ROOT / "gmpc"

# Circles known when this test was written, in geometry (not this test's concern to
# untangle); the test fails on any other, and on none of these coming back once gone.
KNOWN = {("gmpc.geometry._minzone_circle", "gmpc.geometry._minzone_voronoi"),
         ("gmpc.geometry._minzone_core", "gmpc.geometry._minzone_lp")}


def _modules() -> dict[str, object]:
    out = {}
    for f in PACKAGE.rglob("*.py"):
        parts = f.with_suffix("").relative_to(ROOT).parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = f
    return out


def _edges(mods: dict) -> dict[str, set[str]]:
    edges: dict[str, set[str]] = {m: set() for m in mods}
    for name, f in mods.items():
        is_pkg = f.name == "__init__.py"
        here = name.split(".") if is_pkg else name.split(".")[:-1]
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom):
                base = here[:len(here) - node.level + 1] if node.level else []
                target = ".".join(base + ([node.module] if node.module else [])) \
                    if node.level else node.module
                subs = [f"{target}.{a.name}" for a in node.names]
                found = [s for s in subs if s in mods]
                # "from . import x" imports the module x, not the package
                if not found and target in mods and target != name:
                    edges[name].add(target)
                edges[name].update(s for s in found if s != name)
            elif isinstance(node, ast.Import):
                edges[name].update(a.name for a in node.names if a.name in mods)
    return edges


def test_no_two_modules_import_each_other():
    mods = _modules()
    assert "gmpc.simulator._models" in mods and len(mods) > 50
    edges = _edges(mods)
    circles = {tuple(sorted((a, b))) for a in edges for b in edges[a]
               if a in edges.get(b, set()) and not (a in b or b in a)}
    assert ("gmpc.simulator._machine", "gmpc.simulator._models") not in circles
    assert circles - KNOWN == set()


def test_the_graph_sees_lazy_imports():
    # the reader finds an import inside a function body (the form the old circle took)
    mods = _modules()
    edges = _edges(mods)
    assert "gmpc.simulator._machine" in edges["gmpc.simulator._setup"]
    assert "gmpc.stats" in edges["gmpc.cli._accept"]  # imported inside accept()
