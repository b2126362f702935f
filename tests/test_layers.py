"""The house (issue 10 item 2): imports point down the documented layer order, no cycles.

The walk is over the syntax tree of every module of the package, imports inside functions
included, so a lazy import cannot hide a climb. The order is the one documented in
``origami_sym/__init__.py`` and ``docs/architecture.md``.
"""

from __future__ import annotations

import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "origami_sym"

# bottom to top; a unit may import only units at or below its own place
LAYERS = ("version", "errors", "outputs", "progress", "algebra", "designs", "kinematics", "tensors", "identities", "codegen",
          "surface", "barhinge", "recovery", "equilibrium", "plate", "atlas", "testing", "api", "scenes", "cli",
          "__main__", "__init__")
RANK = {name: i for i, name in enumerate(LAYERS)}


def _module_name(path):
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.parts[-1] == "__init__" else rel.parts
    return ".".join(parts)


def _unit(module):
    parts = module.split(".")
    return "__init__" if len(parts) == 1 else parts[1]


def _is_module(name):
    base = PACKAGE.parent / name.replace(".", "/")
    return base.with_suffix(".py").exists() or (base / "__init__.py").exists()


def _imports(path, module):
    """Absolute names of every origami_sym module ``path`` imports (relative ones resolved)."""
    is_package = path.name == "__init__.py"
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".")
                base = base[:len(base) - node.level + (1 if is_package else 0)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            # from origami_sym.x import y: y may itself be a module; a name that is not a module
            # is taken from origami_sym.x itself
            for a in node.names:
                sub = f"{target}.{a.name}"
                if _is_module(sub):
                    out.add(sub)
                    if target != "origami_sym":  # importing a subpackage runs its __init__ too
                        out.add(target)
                else:
                    out.add(target)
    return {n for n in out if n == "origami_sym" or n.startswith("origami_sym.")}


def _graph():
    graph = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        module = _module_name(path)
        graph[module] = _imports(path, module) - {module}
    return graph


def test_every_unit_has_a_place():
    units = {_unit(m) for m in _graph()}
    assert units <= set(LAYERS), f"units without a place in LAYERS: {sorted(units - set(LAYERS))}"


def test_imports_point_down_only():
    climbs = []
    for module, targets in _graph().items():
        src = _unit(module)
        for target in targets:
            dst = _unit(target)
            if target == "origami_sym" and src != "__init__":
                climbs.append(f"{module} -> origami_sym (the front door)")
            elif RANK.get(dst, -1) > RANK[src]:
                climbs.append(f"{module} ({src}) -> {target} ({dst})")
    assert not climbs, "imports that climb the layer order:\n" + "\n".join(sorted(climbs))


def test_no_module_imports_the_cli_from_below():
    offenders = [m for m, targets in _graph().items() if _unit(m) not in ("cli", "__main__")
                 and any(_unit(t) == "cli" for t in targets)]
    assert not offenders


def test_no_import_cycles_between_modules():
    # A package's __init__ re-exporting its own modules, and a module importing its own package
    # (which runs that __init__), are not cycles of logic: drop those edges, keep every other one, so
    # two sibling modules importing each other are found even inside a re-exporting package.
    keys = _graph_keys()

    def own(a, b):
        return a.startswith(b + ".") or b.startswith(a + ".")

    graph = {m: {t for t in ts if t in keys and not own(m, t)} for m, ts in _graph().items()}
    index, low, stack, on, cycles = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def _graph_keys():
    return {_module_name(p) for p in PACKAGE.rglob("*.py")}


def test_documented_order_matches():
    doc = (PACKAGE / "__init__.py").read_text(encoding="utf-8")
    block = doc.split("Layers, bottom to top", 1)[1].split("::", 1)[1].split('"""', 1)[0]
    documented = [w.strip() for w in block.replace("\n", " ").split("<")]
    assert documented == list(LAYERS[:-2]), "origami_sym/__init__.py documents another layer order"
