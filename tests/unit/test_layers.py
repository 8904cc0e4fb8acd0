"""The package's layers import downward only (docs/ARCHITECTURE.md): no
module imports a layer above its own, at the top of the file or inside a
function, so the data path through them runs one way."""

from __future__ import annotations

import ast
from pathlib import Path

import morphwing

PACKAGE = Path(morphwing.__file__).parent

#: Layers from the bottom up; a module may import its own layer and those below.
LAYERS = (
    ("_core", "errors", "_validate", "_background"),
    ("description",),
    ("io",),
    ("aero",),
    ("flight",),
    ("integrate",),
    ("simulation",),
    ("sweep", "sizing", "structure"),
    ("plotting", "figure_workers", "_figure_preload"),
    ("cli",),
)
RANK = {name: k for k, names in enumerate(LAYERS) for name in names}

#: Documented exceptions: (importing module, imported layer).
ALLOWED = {
    ("flight.stability", "plotting"),  # ModesAlong.plot(), imported when called
    ("sizing", "plotting"),  # ServoSizing.plot(), imported when called
    ("description.aircraft", "io"),  # Aircraft.to_avl(), imported when called
}


def _module(path: Path) -> str:
    rel = path.relative_to(PACKAGE).with_suffix("")
    parts = [p for p in rel.parts if p != "__init__"]
    return ".".join(parts)


def _imports(path: Path, module: str) -> set[str]:
    """The morphwing modules ``path`` imports (dotted names below morphwing),
    relative or absolute, at the top or inside functions; ``from X import
    a, b`` counts ``X.a`` and ``X.b`` (a name may be a submodule)."""
    tree = ast.parse(path.read_text())
    package = module.split(".")[:-1] if path.name != "__init__.py" else module.split(".")
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("morphwing."):
                    out.add(alias.name.removeprefix("morphwing."))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
            elif node.module == "morphwing" or (node.module or "").startswith("morphwing."):
                base = []
                node_module = (node.module or "").removeprefix("morphwing").removeprefix(".")
                target = node_module.split(".") if node_module else []
                out.update(".".join([*target, a.name]) for a in node.names)
                if target:
                    out.add(".".join(target))
                continue
            else:
                continue
            target = [*base, *(node.module.split(".") if node.module else [])]
            if node.module:
                out.add(".".join(target))
            out.update(".".join([*target, a.name]) for a in node.names)
    return out


def test_no_module_imports_a_layer_above_its_own():
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = _module(path)
        if not module:
            continue  # morphwing/__init__.py re-exports every layer
        own = RANK[module.split(".")[0]]
        for target in _imports(path, module):
            layer = target.split(".")[0]
            if layer in RANK and RANK[layer] > own and (module, layer) not in ALLOWED:
                wrong.append(f"{module} imports {target}")
    assert not wrong, wrong


def test_every_module_belongs_to_a_layer():
    names = {_module(p).split(".")[0] for p in PACKAGE.rglob("*.py") if _module(p)}
    assert names <= set(RANK), names - set(RANK)
