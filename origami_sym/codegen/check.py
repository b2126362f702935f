"""``generate --check``: every file of a generated directory is accounted for.

A module with a generator header is regenerated from its header and compared byte for byte;
a ``.py`` file without a header (a generated module whose header was stripped, or a foreign
file) and any other entry fail the check, so an edited module cannot pass by hiding its
header. The bundled modules must be present. ``__pycache__`` is the interpreter's, not ours.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass

from origami_sym.codegen.header import read_header, spec_from_header
from origami_sym.codegen.spec import bundled_specs

IGNORED = ("__pycache__",)


@dataclass(frozen=True)
class CheckResult:
    path: pathlib.Path
    status: str  # "ok", "stale", "missing", "no-header", "unexpected"
    diff: str = ""

    @property
    def ok(self):
        return self.status == "ok"


def _entries(directory):
    """(header-derived specs by slug, results for entries that are not generated modules)."""
    specs, problems = {}, []
    for path in sorted(directory.iterdir()):
        if path.name in IGNORED:
            continue
        if not (path.is_file() and path.suffix == ".py"):
            problems.append(CheckResult(path, "unexpected"))
            continue
        if path.name.startswith("parametric_"):  # parametric kernels: origami_sym.codegen.parametric
            from origami_sym.codegen.parametric import check_file

            problems.append(CheckResult(path, *check_file(path)))
            continue
        header = read_header(path)
        if "design" not in header or "slug" not in header or "quantities" not in header:
            problems.append(CheckResult(path, "no-header"))
            continue
        specs[path.stem] = spec_from_header(header)
    return specs, problems


def check_directory(directory, regenerate) -> list:
    """Results for every entry of ``directory`` and every bundled module.

    ``regenerate(spec)`` returns the :class:`~origami_sym.codegen.spec.GeneratedModule`
    (injected so that this module needs no SymPy and tests can count regenerations).
    """
    from origami_sym.codegen.files import diff

    directory = pathlib.Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"no generated/ directory to compare with at {directory}")
    specs, results = _entries(directory)
    for spec in bundled_specs():
        specs.setdefault(spec.slug, spec)
    for slug in sorted(specs):
        module = regenerate(specs[slug])
        d = diff(module, directory)
        path = directory / module.filename
        results.append(CheckResult(path, "ok" if not d else ("missing" if not path.exists() else "stale"), d))
    return sorted(results, key=lambda r: r.path.name)
