"""Figures a reader can use (issue 15): shared, data-fitted colour scales, deterministic SVG,
each study quantity on an axis of its own kind with its predicted slope."""

from __future__ import annotations

import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from origami_sym.recovery.plots import PANELS, _predicted  # noqa: E402
from origami_sym.recovery.study import write_plot  # noqa: E402
from origami_sym.surface.plotting import colour_scale, save_figure  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_colour_scale_is_diverging_only_when_the_sign_changes():
    norm, cmap, constant = colour_scale([np.array([-0.038, -0.037]), np.array([-0.0375])])
    assert (norm.vmin, norm.vmax) == (-0.038, -0.037) and cmap == "Blues_r" and not constant
    norm, cmap, _ = colour_scale([np.array([-0.01, 0.03])])
    assert (norm.vmin, norm.vmax) == (-0.03, 0.03) and cmap == "coolwarm"
    norm, cmap, _ = colour_scale([np.array([0.2, 0.5])])
    assert cmap == "Reds" and norm.vmin == 0.2


def test_constant_fields_are_flagged_and_get_a_nondegenerate_range():
    norm, _, constant = colour_scale([np.full(5, -0.04), np.full(3, -0.04 * (1 + 1e-12))])
    assert constant and norm.vmin < -0.04 < norm.vmax


def test_svg_is_byte_reproducible(tmp_path):
    def draw(stem):
        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        save_figure(fig, stem)
        plt.close(fig)
        return (stem.with_suffix(".svg")).read_bytes()

    a, b = draw(tmp_path / "a"), draw(tmp_path / "b")
    assert a == b and b"dc:date" not in a


def test_predicted_orders_are_read_from_numbers_and_bounds():
    assert _predicted(2) == (2.0, False)
    assert _predicted("<= C l^1") == (1.0, True)
    assert _predicted("<= C l^0.5") == (0.5, True)
    assert _predicted(None) == (None, False)


def test_orders_figure_has_one_panel_per_kind_with_every_table_quantity(tmp_path):
    result = json.loads((ROOT / "docs/recovery/miura_bend/table.json").read_text())

    write_plot(tmp_path, result)
    assert (tmp_path / "orders.png").stat().st_size > 10_000
    plotted = {key for _, _, keys in PANELS for key, _ in keys}
    table_keys = {k for k in result["orders"] if k not in result["ansatzes"] and k != "E_bend"}
    assert table_keys <= plotted  # E_bend itself is shown through |E_bend - E_eff|
