"""The convergence study of Theorem 2.1 (MainTheorem): one soft mode, several cell sizes l,
both ansatzes, fitted orders, and the Markdown table / JSON / log-log plot / FOLD files.

E_eff is the integral of eq:Weff over the mode's domain (the limit of eq:MainLim);
``E_eff_covered`` integrates it over the parallelogram the cells actually tile at that l
(:func:`~origami_sym.recovery.sequence.covered_domain`), which removes the O(l) boundary
margin - irregular in l because the cell count is floor(L / l) - from the comparison.

Result layout (also the ``--json`` output of ``origami-sym recovery``): ``levels`` is a list
with one entry per l; the Theorem 2.1 quantities of the paper's (corrected) construction are
at the top level of each entry and those of the naive ansatz under ``"naive"``; ``orders``
likewise holds the least-squares slopes of log(value) against log(l) over all levels.
"""

from __future__ import annotations

import pathlib

from origami_sym.recovery.sequence import fitted_order, recover

KEYS = ("max_strain", "max_psi", "max_dist", "max_gap", "E_str", "E_bend", "E_fold")
#: what Theorem 2.1 (and Lemmas 4.2-4.4 for the gaps) predicts, as functions of the model
EXPECTED = {
    "corrected": lambda m: {"max_strain": 2, "max_psi": 1, "max_dist": 1, "max_gap": 3,
                            "E_str": 4 + m.alpha_s, "E_fold": f"<= C l^{m.alpha_f:g}"},
    "naive": lambda m: {"max_strain": 1, "max_psi": 1, "max_dist": 1, "max_gap": 2,
                        "E_str": 2 + m.alpha_s, "E_fold": f"<= C l^{m.alpha_f:g}"},
}


def convergence_study(mode, levels, model, ansatzes=("corrected", "naive"), fold_dir=None, auxiliary=None,
                      on_level=None):
    """Run :func:`recover` for l = 2^-k, k in ``levels``; returns the result dictionary.
    ``auxiliary``: the solver of eq:theAuxPDE0 for the corrected ansatz (default: the 1D ODE).
    ``on_level(result)`` is called after each level with the result so far (so a caller can
    write the table as it grows and a killed run keeps what it computed)."""
    E_eff, quad = mode.energy()
    rows = []
    for k in levels:
        rows.append(_level(mode, k, model, ansatzes, fold_dir, auxiliary, E_eff))
        result = _result(mode, rows, model, ansatzes, auxiliary, E_eff, quad)
        if on_level is not None:
            on_level(result)
    return result


def _level(mode, k, model, ansatzes, fold_dir, auxiliary, E_eff):
    entry = {"level": k, "ell": 2.0 ** -k}
    for ansatz in ansatzes:
        r = recover(mode, 2.0 ** -k, model=model, ansatz=ansatz, keep=fold_dir is not None, auxiliary=auxiliary)
        arrays = r.pop("arrays", None)
        r["abs_E_bend_minus_E_eff"] = abs(r["E_bend"] - E_eff)
        r["abs_E_bend_minus_E_eff_covered"] = abs(r["E_bend"] - r["E_eff_covered"])
        if ansatz == ansatzes[0]:
            entry.update(r)
            entry["ansatz"] = ansatz
        else:
            entry[ansatz] = {key: r[key] for key in r if key not in ("cells", "vertices")}
        if arrays is not None and ansatz == ansatzes[0]:
            _write_fold(fold_dir, k, arrays, mode.design.label)
    return entry


def _result(mode, rows, model, ansatzes, auxiliary, E_eff, quad):
    ells = [r["ell"] for r in rows]
    orders = {}
    for ansatz in ansatzes:
        get = (lambda r, key: r[key]) if ansatz == ansatzes[0] else (lambda r, key, a=ansatz: r[a][key])
        keys = KEYS + ("abs_E_bend_minus_E_eff", "abs_E_bend_minus_E_eff_covered")
        o = {key: fitted_order(ells, [get(r, key) for r in rows]) for key in keys} if len(rows) > 1 else {}
        if ansatz == ansatzes[0]:
            orders.update(o)
        else:
            orders[ansatz] = o
    aux_name = "none" if "corrected" not in ansatzes else type(auxiliary).__name__ if auxiliary else "Auxiliary1D"
    return {"design": mode.design.label, "mode": mode.params.get("kind"), "ansatz": ansatzes[0],
            "auxiliary_solver": aux_name,
            "ansatzes": list(ansatzes), "levels": rows, "E_eff": E_eff, "E_eff_quadrature_error": quad,
            "orders": orders, "expected_orders": {a: EXPECTED[a](model) for a in ansatzes},
            "model": {"alpha_s": model.alpha_s, "alpha_b": model.alpha_b, "alpha_f": model.alpha_f}}


def _write_fold(directory, k, arrays, label):
    """reference_<k>.fold and deformed_<k>.fold (one state each), frames_<k>.fold (both states as
    frames of one file, after the flat crease pattern for developable designs) and, for those,
    crease_pattern_<k>.fold; all with the same vertex order (docs/fold.md)."""
    from origami_sym.barhinge.fold import write_crease_pattern, write_fold, write_fold_frames

    d = pathlib.Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    pattern = arrays["pattern"]
    states = [(f"{label} reference, l = 2^-{k}", arrays["x"]), (f"{label} deformed, l = 2^-{k}", arrays["y"])]
    write_fold(d / f"reference_{k}.fold", pattern, states[0][1], title=states[0][0])  # warns once if too big
    write_fold(d / f"deformed_{k}.fold", pattern, states[1][1], title=states[1][0], warn=False)
    write_fold_frames(d / f"frames_{k}.fold", pattern, states, title=f"{label}, l = 2^-{k}", warn=False)
    write_crease_pattern(d / f"crease_pattern_{k}.fold", pattern, title=f"{label} crease pattern, l = 2^-{k}",
                         warn=False)


def _series(result, ansatz):
    """The per-level dictionaries of one ansatz."""
    first = result["ansatzes"][0]
    return [r if ansatz == first else {**r[ansatz], "ell": r["ell"], "level": r["level"], "vertices": r["vertices"]}
            for r in result["levels"]]


def _orders(result, ansatz):
    o = result["orders"]
    return {k: v for k, v in o.items() if k not in result["ansatzes"]} if ansatz == result["ansatzes"][0] \
        else o.get(ansatz, {})


def markdown_table(result):
    m = result["model"]
    lines = [f"# Recovery study: {result['design']} {result['mode']} mode",
             "", f"E_eff (integral of eq:Weff) = {result['E_eff']:.10g}; alpha_s = {m['alpha_s']:g}, "
             f"alpha_b = {m['alpha_b']:g}, alpha_f = {m['alpha_f']:g}"]
    for ansatz in result["ansatzes"]:
        lines += ["", f"## {ansatz} ansatz", "",
                  "| l | vertices | max strain | max psi | max dist | max gap | E_str | E_bend | E_fold "
                  "| abs(E_bend - E_eff) | abs(E_bend - E_eff on the cells) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in _series(result, ansatz):
            lines.append(f"| 2^-{r['level']} | {r['vertices']} | {r['max_strain']:.3e} | {r['max_psi']:.3e} | "
                         f"{r['max_dist']:.3e} | {r['max_gap']:.3e} | {r['E_str']:.4g} | {r['E_bend']:.8g} | "
                         f"{r['E_fold']:.4g} | {r['abs_E_bend_minus_E_eff']:.3e} | {r['abs_E_bend_minus_E_eff_covered']:.3e} |")
        o = _orders(result, ansatz)
        if o:
            exp = result["expected_orders"][ansatz]
            lines += ["", "| quantity | fitted order | expected |", "|---|---|---|"]
            lines += [f"| {k} | {v:.2f} | {exp.get(k, '')} |" for k, v in o.items()]
    return "\n".join(lines)


def write_tables(out, result):
    """table.json (non-finite values as null) and table.md into directory ``out``, each atomically."""
    from origami_sym.outputs import atomic_write_text, json_dumps

    out = pathlib.Path(out)
    atomic_write_text(out / "table.json", json_dumps(result))
    atomic_write_text(out / "table.md", markdown_table(result) + "\n")


def write_plot(out, result):
    """orders.png (:func:`origami_sym.recovery.plots.orders_figure`) into directory ``out``, atomically."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from origami_sym.outputs import atomic_write_bytes
    from origami_sym.recovery.plots import orders_figure

    fig = orders_figure(result, _series)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    atomic_write_bytes(pathlib.Path(out) / "orders.png", buffer.getvalue())
