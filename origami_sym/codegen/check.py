"""``generate --check``: every file of a generated directory is accounted for.

A module with a generator header is regenerated from its header and compared byte for byte;
a ``.py`` file without a header (a generated module whose header was stripped, or a foreign
file) and any other entry fail the check, so an edited module cannot pass by hiding its
header. The bundled modules must be present. ``__pycache__`` (the interpreter's) and the
directory's ``README.md`` are the only other entries allowed.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass

from origami_sym.codegen.header import read_header, spec_from_header
from origami_sym.codegen.spec import bundled_specs

IGNORED = ("__pycache__", "README.md")  # the interpreter's cache; the directory's own documentation


@dataclass(frozen=True)
class CheckResult:
    path: pathlib.Path
    status: str  # "ok", "stale", "missing", "no-header", "unexpected"
    diff: str = ""
    module: object = None  # the regenerated GeneratedModule, for the checked modules

    @property
    def ok(self):
        return self.status == "ok"


def _entries(directory, extra_names=()):
    """(header-derived specs by slug, results for entries that are not generated modules)."""
    specs, problems = {}, []
    for path in sorted(directory.iterdir()):
        if path.name in IGNORED or path.name in extra_names:
            continue
        if not (path.is_file() and path.suffix == ".py"):
            problems.append(CheckResult(path, "unexpected"))
            continue
        header = read_header(path)
        if "design" not in header or "slug" not in header or "quantities" not in header:
            problems.append(CheckResult(path, "no-header"))
            continue
        specs[path.stem] = spec_from_header(header)
    return specs, problems


def check_directory(directory, regenerate, compare_sympy_version=False, extra=()) -> list:
    """Results for every entry of ``directory`` and every bundled module.

    ``regenerate(spec)`` returns the :class:`~origami_sym.codegen.spec.GeneratedModule`
    (injected so that this module needs no SymPy and tests can count regenerations).
    The SymPy version recorded in a header is compared only with ``compare_sympy_version``.
    ``extra``: other generated files (:class:`~origami_sym.codegen.spec.GeneratedFile`), compared
    byte for byte.
    """
    directory = pathlib.Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"no generated/ directory to compare with at {directory}")
    extra = list(extra)
    specs, results = _entries(directory, {f.filename for f in extra})
    results += [check_module(f, directory, compare_sympy_version) for f in extra]
    for spec in bundled_specs():
        specs.setdefault(spec.slug, spec)
    for slug in sorted(specs):
        results.append(check_module(regenerate(specs[slug]), directory, compare_sympy_version))
    return sorted(results, key=lambda r: r.path.name)


def check_module(module, directory, compare_sympy_version=False) -> CheckResult:
    """One regenerated module (or GeneratedFile) against its file in ``directory``."""
    from origami_sym.codegen.files import diff

    directory = pathlib.Path(directory)
    d = diff(module, directory, compare_sympy_version)
    path = directory / module.filename
    return CheckResult(path, "ok" if not d else ("missing" if not path.exists() else "stale"), d, module)
