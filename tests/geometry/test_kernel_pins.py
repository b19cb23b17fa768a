"""Kernel modules pin the helper modules they compile against.

numba's disk cache keys a kernel by its own source file's stamp only: a kernel that
calls a helper from another module keeps its cached machine code when only the helper
changes. Each kernel module that imports helpers therefore names their source hash in
`_PINNED`, so that an edit of a helper must be followed by an edit of every module
built on it (which invalidates those caches too). This test keeps the pins true.
"""

from __future__ import annotations

import ast
import hashlib
from pathlib import Path

import pytest

GEOMETRY = Path(__file__).resolve().parents[2] / "gmpc" / "geometry"
KERNEL_MODULES = sorted(p for p in GEOMETRY.glob("_*kernel*.py"))


def _digest(module: str) -> str:
    return hashlib.sha256((GEOMETRY / f"{module}.py").read_bytes()).hexdigest()[:12]


def _kernel_imports(path: Path) -> set[str]:
    """The sibling kernel modules `path` imports names from."""
    tree = ast.parse(path.read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
            if (GEOMETRY / f"{node.module}.py") in KERNEL_MODULES:
                found.add(node.module)
    return found


def _pins(path: Path) -> dict[str, str]:
    tree = ast.parse(path.read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "_PINNED" for t in node.targets):
            return ast.literal_eval(node.value)
    return {}


def test_there_are_kernel_modules_to_check():
    assert len(KERNEL_MODULES) >= 5


@pytest.mark.parametrize("path", KERNEL_MODULES, ids=lambda p: p.stem)
def test_every_imported_kernel_module_is_pinned_to_its_current_source(path):
    imported = _kernel_imports(path)
    pins = _pins(path)
    assert set(pins) == imported, (
        f"{path.name} imports kernels from {sorted(imported)} but pins {sorted(pins)}")
    for module, digest in pins.items():
        assert digest == _digest(module), (
            f"{path.name}: {module}.py changed; set its pin to {_digest(module)!r}")
