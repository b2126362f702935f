"""Find and import generated modules (``generated/<slug>.py``) without importing SymPy.

The generated modules live in the repository's top-level ``generated/`` directory (the
project layout), which is not a package of ``origami_sym``. ``load(slug)`` imports
``<dir>/<slug>.py`` by path from the first directory of :func:`search_path` that has it:

1. ``directory=`` if given;
2. the entries of ``$ORIGAMI_SYM_GENERATED`` (``os.pathsep``-separated);
3. ``<repo>/generated`` next to the ``origami_sym`` package (a checkout, or an editable
   install);
4. ``<prefix>/share/origami-sym/generated`` for the install schemes of this interpreter (a
   wheel ships the committed modules there: ``[tool.setuptools.data-files]`` in
   pyproject.toml).

Modules are cached by path (``reload=True`` re-executes the file).
"""

from __future__ import annotations

import importlib.util
import os
import pathlib
import re
import sys
import sysconfig

_SLUG = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_LOADED = {}


def repo_generated_dir() -> pathlib.Path:
    """``generated/`` of the checkout this package was imported from (may not exist)."""
    return pathlib.Path(__file__).resolve().parent.parent.parent / "generated"


def search_path(directory=None) -> list:
    dirs = []
    if directory is not None:
        dirs.append(pathlib.Path(directory))
    env = os.environ.get("ORIGAMI_SYM_GENERATED")
    if env:
        dirs += [pathlib.Path(p) for p in env.split(os.pathsep) if p]
    dirs.append(repo_generated_dir())
    for scheme in dict.fromkeys([sysconfig.get_default_scheme(), f"{os.name}_user"]):
        try:
            data = sysconfig.get_path("data", scheme)
        except KeyError:
            continue
        dirs.append(pathlib.Path(data) / "share" / "origami-sym" / "generated")
    dirs.append(pathlib.Path(sys.prefix) / "share" / "origami-sym" / "generated")
    return list(dict.fromkeys(dirs))


def find(slug, directory=None) -> pathlib.Path:
    if not isinstance(slug, str) or not _SLUG.fullmatch(slug):
        raise ValueError(f"generated module name must be a Python identifier, got {slug!r}")
    searched = search_path(directory)
    for d in searched:
        path = d / f"{slug}.py"
        if path.is_file():
            return path
    raise FileNotFoundError(
        f"no generated module {slug!r}.py in {', '.join(str(d) for d in searched)}; "
        f"create it with `origami-sym generate DESIGN --name {slug}` (bundled: miura, eggbox, generic) "
        "or point $ORIGAMI_SYM_GENERATED at the directory that holds it")


def load(slug, directory=None, reload=False):
    """Import the generated module ``<slug>.py`` (see the module docstring for where)."""
    path = find(slug, directory)
    key = str(path.resolve())
    if not reload and key in _LOADED:
        return _LOADED[key]
    name = f"origami_sym_generated_{slug}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    _LOADED[key] = module
    return module


def available(directory=None) -> list:
    """Slugs of the generated modules found on the search path."""
    out = []
    for d in search_path(directory):
        if d.is_dir():
            out += [p.stem for p in sorted(d.glob("*.py")) if _SLUG.fullmatch(p.stem)]
    return list(dict.fromkeys(out))
