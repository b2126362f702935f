"""The derivation notebooks (derivations/*.py, jupytext percent scripts) open as notebooks in
Jupyter: a complete jupytext header (the YAML block under a ``jupyter:`` key - without that key
jupytext turns the block into a stray raw cell), the ``formats`` pairing, a kernelspec, and a
body that splits into markdown and code cells only, each code cell valid Python.

The percent format is read here by a small reader of its rules (jupytext docs, "The percent
format"), so the test needs no optional package; tests/test_derivations.py runs the scripts.
"""

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "derivations").glob("*.py"))


def _yaml_subset(lines):
    """Nested ``key: value`` mappings by two-space indentation (the subset jupytext headers use)."""
    root, stack = {}, [(-1, None)]
    stack[0] = (-1, root)
    for line in lines:
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip(" "))
        key, sep, value = line.strip().partition(":")
        assert sep, f"not a 'key: value' line: {line!r}"
        while stack[-1][0] >= indent:
            stack.pop()
        parent = stack[-1][1]
        assert isinstance(parent, dict) and key not in parent, f"bad nesting at {line!r}"
        if value.strip():
            parent[key] = value.strip().strip("'\"")
        else:
            parent[key] = {}
            stack.append((indent, parent[key]))
    return root


def read_percent(text):
    """(metadata, cells) of a percent script, following jupytext: a leading ``# ---`` YAML block
    is the notebook metadata when it has a ``jupyter`` key (else it is a raw cell); ``# %%``
    starts a code cell, ``# %% [markdown]`` a markdown cell, ``# %% [raw]`` a raw cell."""
    lines = text.split("\n")
    metadata, cells = {}, []
    start = 0
    if lines[0] == "# ---":
        end = lines.index("# ---", 1)
        body = [line[2:] if line.startswith("# ") else line[1:] for line in lines[1:end]]
        header = _yaml_subset(body)
        if "jupyter" in header:
            metadata = header["jupyter"]
        else:
            cells.append(("raw", "\n".join(body)))
        start = end + 1
    current = None
    for line in lines[start:]:
        if line.startswith("# %%"):
            tag = line[4:].strip()
            kind = {"": "code", "[markdown]": "markdown", "[md]": "markdown", "[raw]": "raw"}.get(tag.split(" ")[0], "code")
            current = [kind, []]
            cells.append(current)
        elif current is None:
            if line.strip():
                cells.append(["code", [line]])  # text before the first marker: a code cell
                current = cells[-1]
        else:
            current[1].append(line)
    return metadata, [(k, src if isinstance(src, str) else "\n".join(src).strip("\n")) for k, src in cells]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_has_a_complete_header_and_no_raw_cell(path):
    metadata, cells = read_percent(path.read_text())
    jt = metadata.get("jupytext", {})
    assert "py:percent" in jt.get("formats", "").split(",") and "ipynb" in jt["formats"].split(","), path.name
    assert jt.get("text_representation", {}).get("extension") == ".py"
    assert jt["text_representation"].get("format_name") == "percent"
    assert metadata.get("kernelspec", {}).get("language") == "python" and metadata["kernelspec"].get("name")
    kinds = [k for k, _ in cells]
    assert "raw" not in kinds and set(kinds) == {"markdown", "code"}
    assert kinds[0] == "markdown"  # the title cell comes first, as in the paper's sections
    for n, (kind, source) in enumerate(cells):
        assert source.strip(), f"{path.name}: empty cell {n}"
        if kind == "markdown":
            assert all(not line or line == "#" or line.startswith("# ") for line in source.split("\n")), (path.name, n)
        else:
            compile(source, f"{path.name}[cell {n}]", "exec")


def test_reader_detects_the_stray_raw_cell_of_a_header_without_jupyter_key():
    text = "# ---\n# jupytext:\n#   text_representation:\n#     extension: .py\n# ---\n\n# %% [markdown]\n# # T\n\n# %%\nx = 1\n"
    metadata, cells = read_percent(text)
    assert metadata == {} and [k for k, _ in cells] == ["raw", "markdown", "code"]
    good = text.replace("# jupytext:\n#   text_representation:\n#     extension: .py",
                        "# jupyter:\n#   jupytext:\n#     text_representation:\n#       extension: .py")
    metadata, cells = read_percent(good)
    assert metadata["jupytext"]["text_representation"]["extension"] == ".py"
    assert [k for k, _ in cells] == ["markdown", "code"]
