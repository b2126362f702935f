"""The on-disk cache (issue 11, Security 2): data only, refuses unsafe directories, never fatal,
rejects damaged or foreign entries, and makes a warm `verify` fast with the same verdicts."""

import ast
import hashlib
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

import origami_sym
from origami_sym.identities import verify
from origami_sym.tensors import NODES, DerivationGraph, serial
from origami_sym.tensors import cache as disk
from origami_sym.tensors.evaluate import node_value
from origami_sym.tensors.graph import Stiffness

PACKAGE = pathlib.Path(origami_sym.__file__).parent


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    root = tmp_path / "cache"
    monkeypatch.setenv("ORIGAMI_SYM_CACHE", str(root))
    disk._warned.clear()
    return root


def _node_file(design, name):
    return disk.cache_dir() / disk.design_key(design, None) / f"node-{name}.json"


def _same(a, b):
    """Deep equality of node values (canonical tower forms compared exactly)."""
    if isinstance(a, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if hasattr(a, "terms") and hasattr(a, "moduli"):
        return _same(a.terms, b.terms) and _same(a.moduli, b.moduli)
    if isinstance(a, sp.Basic):
        return a == b
    return a.tower is not None and (a - b).is_zero() and a.k == b.k


def test_every_node_round_trips_through_the_data_format(paper_eggbox):
    g = DerivationGraph(paper_eggbox)
    tower = g["mechanism"].tower
    for name in NODES:
        if name in ("mechanism", "KK"):  # the mechanism is rebuilt, never stored; KK is slow to derive
            continue
        value = g[name]
        back = serial.decode(json.loads(json.dumps(serial.encode(value))), tower, Stiffness)
        assert _same(value, back), name


def test_second_process_reads_cache(paper_eggbox, cache_dir):
    g = DerivationGraph(paper_eggbox, cache=True)
    g.get("K_v0")
    assert "K_v0" in g.derived
    code = ("from origami_sym.designs import eggbox\nfrom origami_sym.tensors import DerivationGraph\n"
            "g = DerivationGraph(eggbox(), cache=True)\ng.get('K_v0')\nprint(sorted(g.loaded), g.derived)")
    out = subprocess.run([sys.executable, "-c", code], env=dict(os.environ), capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "['K_v0', 'b'] ['mechanism']"  # only the (cheap) mechanism is rebuilt


def test_tampered_entry_is_rejected_and_rewritten(paper_eggbox, cache_dir):
    DerivationGraph(paper_eggbox, cache=True).get("Gamma")
    path = _node_file(paper_eggbox, "Gamma")
    doc = json.loads(path.read_text())
    text = json.dumps(doc["payload"])
    doc["payload"] = json.loads(text.replace('"1"]', '"3"]', 1))  # change one coefficient, keep the checksum
    assert doc["payload"] != json.loads(text)
    path.write_text(json.dumps(doc))
    g2 = DerivationGraph(paper_eggbox, cache=True)
    ref = node_value(DerivationGraph(paper_eggbox), "Gamma", [0.2])
    assert np.array_equal(node_value(g2, "Gamma", [0.2]), ref)
    assert "Gamma" in g2.derived and "Gamma" not in g2.loaded
    assert json.loads(path.read_text())["payload"] == json.loads(text)  # rewritten with the right value


def test_non_canonical_entry_is_rejected_even_with_a_valid_checksum(paper_eggbox, cache_dir):
    DerivationGraph(paper_eggbox, cache=True).get("A")
    path = _node_file(paper_eggbox, "A")
    doc = json.loads(path.read_text())
    # a hand-made entry: 2/2 is not in lowest terms with a monic denominator
    doc["payload"] = ["Q", [["2", "1"]], [["2", "1"]]]
    doc["sha256"] = hashlib.sha256(disk._canonical(doc["payload"])).hexdigest()
    path.write_text(json.dumps(doc))
    g = DerivationGraph(paper_eggbox, cache=True)
    g.get("A")
    assert g.loaded == [] and g.derived == ["mechanism", "A"]


def test_entry_of_another_design_is_refused(paper_eggbox, paper_miura, cache_dir):
    DerivationGraph(paper_eggbox, cache=True).get("A")
    DerivationGraph(paper_miura, cache=True).get("mechanism")
    target = _node_file(paper_miura, "A")
    target.parent.mkdir(exist_ok=True)
    target.write_text(_node_file(paper_eggbox, "A").read_text())  # a well-formed entry under the wrong key
    g = DerivationGraph(paper_miura, cache=True)
    g.get("A")
    assert g.loaded == [] and "A" in g.derived


def test_code_in_a_stored_number_is_not_run(tmp_path):
    marker = tmp_path / "PWNED"
    for text in (f"__import__('os').system('touch {marker}')", "Integer(2).__class__", "Symbol('x')",
                 "Add(Integer(1), lambda: 0)", "Integer(1.5)", "Integer(" + "9" * 5000 + ")"):
        with pytest.raises(serial.SerialError):
            serial.parse_srepr(text)
    assert not marker.exists()
    for value in (sp.sqrt(3) / 2, sp.Rational(-7, 3), 2 * sp.sqrt(2) + sp.sqrt(6) / 5, sp.pi):
        assert serial.parse_srepr(sp.srepr(value)) == value


def test_no_pickle_in_the_package():
    """No module can load code from data: no pickle/marshal/shelve/dill import anywhere (AST walk,
    function-local imports included), no eval/exec call, no __import__ of a computed name."""
    banned = {"pickle", "cPickle", "marshal", "shelve", "dill", "cloudpickle", "joblib"}
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("eval", "exec"):
                found.append((path.name, node.func.id))
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "__import__":
                arg = node.args[0] if node.args else None
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                    names = [arg.value]  # a fixed module name: checked against the banned list
                else:
                    found.append((path.name, "__import__ of a computed name"))
            found += [(path.name, n) for n in names if n.split(".")[0] in banned]
    assert found == []


def test_group_writable_dir_is_refused_and_the_run_goes_on(paper_miura, cache_dir, capsys):
    cache_dir.mkdir(mode=0o700)
    os.chmod(cache_dir, 0o775)
    g = DerivationGraph(paper_miura, cache=True)
    assert g.get("nu") is not None and g._disk is None
    assert list(cache_dir.iterdir()) == []
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "group/world-writable" in err[0] and "running uncached" in err[0]


def test_foreign_owned_dir_is_refused(paper_miura, cache_dir, capsys, monkeypatch):
    cache_dir.mkdir(mode=0o700)
    owner = cache_dir.stat().st_uid
    monkeypatch.setattr(disk.os, "getuid", lambda: owner + 4242)  # the directory now belongs to someone else
    results = verify(paper_miura, keys=["lattice-angle"], cache=True)
    assert [r.status for r in results] == ["proved"] and list(cache_dir.iterdir()) == []
    err = capsys.readouterr().err
    assert f"owned by uid {owner}, not by you" in err and err.count("\n") == 1


def test_unwritable_cache_does_not_fail_the_run(paper_miura, tmp_path, monkeypatch, capsys):
    """A cache location that cannot be written (under /proc; and a key directory blocked by a
    file, which is what a read-only or full disk looks like to the writer) costs speed only."""
    from origami_sym import cli

    for root in (pathlib.Path("/proc/origami-sym-cache"), tmp_path / "blocked"):
        monkeypatch.setenv("ORIGAMI_SYM_CACHE", str(root))
        disk._warned.clear()
        if root.parent == tmp_path:
            root.mkdir(mode=0o700)
            (root / disk.design_key(paper_miura, None)).write_text("not a directory")
        code = cli.main(["verify", "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)", "--json"])
        out, err = capsys.readouterr()
        assert code == 0 and all(r["status"] == "proved" for r in json.loads(out)["results"])
        assert 1 <= len(err.strip().splitlines()) <= 2 and "warning: " in err and "Traceback" not in err


def test_warm_verify_reads_verdicts_and_reports_the_same(paper_miura, cache_dir):
    keys = ["lattice-angle", "lemma3.1-compat", "prop3.3-equivalence", "gauss-curvature"]
    cold = verify(paper_miura, keys=keys, cache=True)
    warm = verify(paper_miura, keys=keys, cache=True)
    strip = lambda rs: [{k: v for k, v in r.as_dict().items() if k != "seconds"} for r in rs]
    assert strip(cold) == strip(warm) == strip(verify(paper_miura, keys=keys))
    assert not any(r.cached for r in cold) and all(r.cached for r in warm)
    assert "cached" not in warm[0].as_dict()  # the report (verify --json) is unchanged


def test_tampered_verdict_is_not_used(paper_miura, cache_dir):
    verify(paper_miura, keys=["lattice-angle"], cache=True)
    path = disk.cache_dir() / disk.design_key(paper_miura, None) / "verify.json"
    doc = json.loads(path.read_text())
    doc["payload"]["lattice-angle"]["statement"] = "something else"
    doc["sha256"] = hashlib.sha256(disk._canonical(doc["payload"])).hexdigest()
    path.write_text(json.dumps(doc))
    (res,) = verify(paper_miura, keys=["lattice-angle"], cache=True)
    assert res.status == "proved" and not res.cached  # re-proved, not taken from the file


def test_cli_no_cache_writes_nothing(cache_dir, capsys):
    from origami_sym import cli

    assert cli.main(["verify", "eggbox(l=1, w=1, alpha=2*pi/3)", "--no-cache"]) == 0
    assert not cache_dir.exists() or list(cache_dir.iterdir()) == []
    assert cli.main(["verify", "eggbox(l=1, w=1, alpha=2*pi/3)"]) == 0
    assert cli.main(["verify", "eggbox(l=1, w=1, alpha=2*pi/3)"]) == 0
    out = capsys.readouterr().out
    assert "exact-tier verdicts read from the cache" in out.splitlines()[-1]


def test_structural_verdicts_are_shared_by_all_designs(paper_miura, paper_eggbox, cache_dir):
    """Structural identities do not depend on the design: proved once per engine, then read for any design."""
    keys = ["lemma3.1-taylor", "step3-cofactor"]
    first = verify(paper_miura, keys=keys, cache=True)
    other = verify(paper_eggbox, keys=keys, cache=True)
    assert [r.status for r in first] == [r.status for r in other] == ["proved", "proved"]
    assert not any(r.cached for r in first) and all(r.cached for r in other)
    assert (disk.cache_dir() / disk.engine_key() / "verify-structural.json").is_file()
