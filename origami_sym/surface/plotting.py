"""Figures of soft modes a reader can use in print.

- The surface y_eff is drawn with equal aspect (true shape) and Lambertian shading, so curvature
  is visible also where the colouring is uniform.
- Colour is the Gauss curvature K (eq:signGC) or, on request, the fold angle theta.
- One colour range per FIGURE, shared by all its panels, so colours compare across panels: a
  diverging map centred at 0 when the values change sign, a sequential map fitted to the data
  range otherwise (a range of +-0.03 around data in -0.038..-0.037 would paint one colour).
  Values constant to 1e-9 relative get a uniform colour and the colour bar says so.
- SVG output is deterministic (no date, fixed hash salt), so regenerated figures do not churn.

Speed (issue 15, benchmarks/SOFT_MODE.md): figures are bare ``matplotlib.figure.Figure``
objects unless the caller already works with pyplot (a notebook shows pyplot's figures), so
``origami-sym soft-mode`` never imports pyplot; :func:`save_figure` finds the tight box once
and gives it to the PNG and the SVG (a tight ``savefig`` lays every format out twice).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

COLOURINGS = {"gauss": "Gauss curvature $K$", "theta": r"fold angle $\theta$"}
_CONSTANT = 1e-9  # relative spread below which a field is drawn as one colour


def gauss_curvature_grid(mode):
    """K = -(p q kappa^2 + tau^2) on the mode's grid (eq:signGC)."""
    f = mode.fields
    c = mode.coeffs.evaluate(f["theta"])
    return -(c.p * c.q * f["kappa"] ** 2 + f["tau"] ** 2)


def colour_field(mode, colouring="gauss"):
    if colouring not in COLOURINGS:
        raise ValueError(f"colouring must be one of {', '.join(COLOURINGS)}, got {colouring!r}")
    return gauss_curvature_grid(mode) if colouring == "gauss" else np.asarray(mode.fields["theta"], dtype=float)


def colour_scale(fields):
    """(Normalize, colormap name, is constant) shared by all ``fields``."""
    from matplotlib import colors

    lo = min(float(np.min(f)) for f in fields)
    hi = max(float(np.max(f)) for f in fields)
    scale = max(abs(lo), abs(hi), np.finfo(float).tiny)
    if hi - lo <= _CONSTANT * scale:
        pad = max(1e-3 * scale, np.finfo(float).tiny)
        return colors.Normalize(lo - pad, hi + pad), ("coolwarm" if lo < 0 < hi else "viridis"), True
    if lo < 0 < hi:
        m = max(-lo, hi)
        return colors.Normalize(-m, m), "coolwarm", False
    return colors.Normalize(lo, hi), ("Blues_r" if hi <= 0 else "Reds"), False


def plot_mode(mode, ax, title=None, colouring="gauss", scale=None):
    """Draw one mode on a 3D axis; ``scale`` from :func:`colour_scale` (default: its own)."""
    from matplotlib import colormaps, colors, ticker

    y = mode.y_eff
    field = colour_field(mode, colouring)
    norm, cmap_name, constant = scale or colour_scale([field])
    cmap = colormaps[cmap_name]
    cells = 0.25 * (field[:-1, :-1] + field[1:, :-1] + field[:-1, 1:] + field[1:, 1:])
    rgba = cmap(norm(cells))
    if constant:
        rgba[...] = cmap(0.6)
    shade = colors.LightSource(azdeg=315, altdeg=45)
    normal = _cell_normals(y)
    light = np.array(shade.direction)
    intensity = 0.55 + 0.45 * np.abs(normal @ light)
    rgba[..., :3] *= intensity[..., None]
    ax.plot_surface(y[..., 0], y[..., 1], y[..., 2], facecolors=rgba, rstride=1, cstride=1, linewidth=0,
                    antialiased=False, shade=False, rasterized=True)
    ext = np.ptp(y.reshape(-1, 3), axis=0)
    ax.set_box_aspect(np.maximum(ext, 1e-3 * ext.max()))  # equal aspect: the true shape
    for axis, name in ((ax.xaxis, "$y_1$"), (ax.yaxis, "$y_2$"), (ax.zaxis, "$y_3$")):
        axis.set_major_locator(ticker.MaxNLocator(3))
        axis.set_major_formatter(ticker.FormatStrFormatter("%.2g"))
        axis.set_tick_params(labelsize=7, pad=0)
        axis.set_label_text(name, fontsize=8)
    ax.zaxis.labelpad = -2
    if title:
        ax.set_title(title, fontsize=9)
    return field


def _cell_normals(y):
    a = y[1:, 1:] - y[:-1, :-1]
    b = y[:-1, 1:] - y[1:, :-1]
    n = np.cross(a, b)
    return n / np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), np.finfo(float).tiny)


def colour_bar(fig, scale, colouring="gauss"):
    """One colour bar in its own strip at the right edge (never over a panel's labels)."""
    from matplotlib import cm, colormaps

    norm, cmap_name, constant = scale
    sm = cm.ScalarMappable(norm=norm, cmap=colormaps[cmap_name])
    label = COLOURINGS[colouring]
    if constant:
        label += f" (constant, {0.5 * (norm.vmin + norm.vmax):.4g})"
    fig.subplots_adjust(right=0.86)
    bar = fig.colorbar(sm, cax=fig.add_axes((0.915, 0.2, 0.013, 0.6)), label=label)
    bar.ax.tick_params(labelsize=8)
    return bar


def new_figure(figsize, pyplot=None):
    """A figure managed by pyplot when ``pyplot`` (default: when the caller has imported pyplot,
    so a notebook shows it), else a bare Figure that no backend holds on to."""
    if pyplot is None:
        pyplot = "matplotlib.pyplot" in sys.modules
    if pyplot:
        import matplotlib.pyplot as plt

        return plt.figure(figsize=figsize)
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


def modes_figure(panels, colouring="gauss", ncols=3, pyplot=None):
    """One figure of several modes with one shared colour scale; ``panels``: (mode, title) pairs;
    ``pyplot`` as in :func:`new_figure`."""
    nrows = -(-len(panels) // ncols)
    fig = new_figure((4.6 * ncols + 1.2, 4.0 * nrows), pyplot)
    fields = [colour_field(m, colouring) for m, _ in panels]
    scale = colour_scale(fields)
    for k, (mode, title) in enumerate(panels):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d")
        plot_mode(mode, ax, title=title, colouring=colouring, scale=scale)
    colour_bar(fig, scale, colouring)
    return fig


def design_caption(design):
    """The builder call for presets; the four reference creases for a raw-vector design."""
    params = {k: v for k, v in getattr(design, "parameters", {}).items() if k != "frame"}
    if design.label != "vectors" and params:
        return f"{design.label}(" + ", ".join(f"{k}={v}" for k, v in params.items()) + ")"
    rows = ["(" + ", ".join(f"{x:.3g}" for x in t) + ")" for t in design.floats]
    return "creases " + ", ".join(f"t{i + 1}r={r}" for i, r in enumerate(rows))


def mode_figure(mode, kind, energy, colouring="gauss", pyplot=None):
    """The single-mode figure: names the design parameters, the mode and its energy."""
    fig = modes_figure([(mode, f"{design_caption(mode.design)}\n{kind} mode, "
                               rf"$E_{{\mathrm{{eff}}}}$ = {energy:.6g}")], colouring=colouring, ncols=1,
                       pyplot=pyplot)
    fig.set_size_inches(7.0, 5.4)
    return fig


def save_figure(fig, stem, dpi=150):
    """``stem``.png (``dpi``) and ``stem``.svg, both cut to the figure's tight box (as
    ``bbox_inches="tight"``) and written atomically; the SVG is byte-reproducible (no date,
    fixed hash salt). Returns both paths.

    The tight box is found once, by a draw without rendering at the PNG's dpi, and given to
    both formats (a tight ``savefig`` lays the figure out again for every format)."""
    import io

    import matplotlib

    from origami_sym.outputs import atomic_write_bytes

    stem = Path(stem)
    with matplotlib.rc_context({"svg.hashsalt": "origami-sym"}):
        figure_dpi = fig.dpi
        try:
            fig.dpi = dpi
            fig.draw_without_rendering()
            box = fig.get_tightbbox().padded(matplotlib.rcParams["savefig.pad_inches"])
        finally:
            fig.dpi = figure_dpi
        paths = []
        for suffix, options in ((".png", {"dpi": dpi, "metadata": {"Software": None}}),
                                (".svg", {"metadata": {"Date": None, "Creator": None}})):
            buffer = io.BytesIO()
            fig.savefig(buffer, format=suffix[1:], bbox_inches=box, **options)
            paths.append(str(atomic_write_bytes(stem.with_suffix(suffix), buffer.getvalue())))
    return paths
