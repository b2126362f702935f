"""Atlas figures of a sweep table: heat maps with colour bars over two free parameters.

``DIR/atlas.png`` (and ``.svg``): six panels at the first requested theta: the Poisson ratio nu
(diverging colour scale centred at 0, the auxetic/non-auxetic boundary nu = 0 drawn), the
validity mask with the violated condition by colour, the width theta+ - theta- of the
mechanism interval, the sign of the Gauss curvature of pure bend (eq:signGC), and log10 of the
larger eigenvalues of K_u0 and K_v0. The axes are the first two free parameters that take more
than one value; further ones are sliced at their first value (the slice is in the title). A grid gives heat maps,
random samples give scatter plots. Invalid designs are grey in every panel.
"""

from __future__ import annotations

import numpy as np

_GREY = (0.82, 0.82, 0.82, 1.0)


def _slice(table, spec):
    first = table[table["theta_index"] == 0]
    free = [n for n in spec.free if first[n].nunique() > 1]  # single-valued parameters are not axes
    title = []
    for name in free[2:]:
        v0 = first[name].iloc[0]
        first = first[first[name] == v0]
        title.append(f"{name} = {v0:.4g}")
    return first, free[:2], title


def _panel(ax, fig, x, y, z, grid, label, cmap, norm=None, boundary=None):
    import matplotlib.pyplot as plt

    cmap = plt.get_cmap(cmap).copy()
    cmap.set_bad(_GREY)
    if grid is not None:
        xs, ys = grid
        Z = np.ma.masked_invalid(z.reshape(len(xs), len(ys)).T)
        im = ax.pcolormesh(xs, ys, Z, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        if boundary is not None and len(xs) > 1 and len(ys) > 1:
            B = boundary.reshape(len(xs), len(ys)).T
            if np.nanmin(B) < 0 < np.nanmax(B):
                ax.contour(xs, ys, np.ma.masked_invalid(B), levels=[0.0], colors="k", linewidths=1.2)
    else:
        ax.scatter(x[~np.isfinite(z)], y[~np.isfinite(z)], c=[_GREY], s=8)
        im = ax.scatter(x[np.isfinite(z)], y[np.isfinite(z)], c=z[np.isfinite(z)], cmap=cmap, norm=norm, s=8)
    fig.colorbar(im, ax=ax, label=label)
    return im


def atlas_figures(table, spec, out) -> list:
    """Write DIR/atlas.png and DIR/atlas.svg; [] when the sweep has fewer than two free parameters."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import colors

    first, axes, extra = _slice(table, spec)
    if len(axes) < 2 or first.empty:
        return []
    xname, yname = axes
    first = first.sort_values([xname, yname], kind="stable")
    x, y = first[xname].to_numpy(float), first[yname].to_numpy(float)
    xs, ys = np.unique(x), np.unique(y)
    grid = (xs, ys) if len(xs) * len(ys) == len(first) else None
    valid = first["valid"].to_numpy(bool)
    col = lambda name: np.where(valid, first[name].to_numpy(float), np.nan)  # noqa: E731
    theta_label = (f"theta = {first['theta'].iloc[0]:.4g}" if np.isnan(first["theta_fraction"].iloc[0])
                   else f"theta at fraction {first['theta_fraction'].iloc[0]:.3g} of (theta-, theta+)")
    fig, axs = plt.subplots(2, 3, figsize=(16, 9.2), constrained_layout=True)
    nu = col("nu")
    finite = nu[np.isfinite(nu)]
    # nu blows up where V_234 V_412 -> 0: the scale is the 2-98 % range (values beyond are clipped)
    lo, hi = (np.percentile(finite, [2, 98]) if finite.size else (0.0, 1.0))
    if finite.size and finite.min() < 0 < finite.max():
        lim = max(abs(lo), abs(hi), 1e-12)
        lo, hi, norm, cmap = -lim, lim, colors.TwoSlopeNorm(0.0, -lim, lim), "RdBu_r"
    else:
        hi = hi if hi > lo else lo + 1e-12
        norm, cmap = colors.Normalize(lo, hi), ("Blues_r" if hi <= 0 else "Reds")
    _panel(axs[0, 0], fig, x, y, np.clip(nu, lo, hi), grid, "nu (Poisson ratio, 2-98 % range); black: nu = 0",
           cmap, norm, boundary=nu)
    axs[0, 0].set_title("Poisson ratio: auxetic (nu < 0, blue) vs not (red)")
    # validity: 0 = valid, k = k-th distinct reason
    reasons = first["reason"].to_numpy(str)
    kinds = sorted({r for r in reasons if r})
    code = np.array([0 if not r else 1 + kinds.index(r) for r in reasons], dtype=float)
    palette = [plt.get_cmap("tab10")(i) for i in (0, 1, 3, 4, 5, 6, 8, 9)]  # no green: green is "valid"
    vcmap = colors.ListedColormap([(0.35, 0.7, 0.4)] + [palette[i % len(palette)] for i in range(len(kinds))])
    vnorm = colors.BoundaryNorm(np.arange(-0.5, len(kinds) + 1.5), vcmap.N)
    ax = axs[0, 1]
    if grid is not None:
        ax.pcolormesh(xs, ys, code.reshape(len(xs), len(ys)).T, cmap=vcmap, norm=vnorm, shading="nearest",
                      rasterized=True)
    else:
        ax.scatter(x, y, c=code, cmap=vcmap, norm=vnorm, s=8)
    handles = [matplotlib.patches.Patch(color=vcmap(0), label=f"valid ({int(valid.sum())})")]
    handles += [matplotlib.patches.Patch(color=vcmap(i + 1), label=_short(k) + f" ({int((reasons == k).sum())})")
                for i, k in enumerate(kinds)]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=7, ncol=1, frameon=False)
    ax.set_title("validity (the violated condition)")
    width = col("theta_plus") - col("theta_minus")
    _panel(axs[0, 2], fig, x, y, width, grid, "theta+ - theta- (rad)", "magma")
    axs[0, 2].set_title("width of the mechanism interval")
    gsign = col("gauss_sign_bend")
    _panel(axs[1, 0], fig, x, y, gsign, grid, "sign K (pure bend)", "coolwarm", colors.Normalize(-1, 1))
    axs[1, 0].set_title("sign of K, pure bend (eq:signGC): -1 saddle, +1 dome")
    for ax, name in ((axs[1, 1], "K_u0_eig_max"), (axs[1, 2], "K_v0_eig_max")):
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.log10(col(name))
        _panel(ax, fig, x, y, z, grid, f"log10 {name}", "cividis")
        ax.set_title(f"bending stiffness: largest eigenvalue of {name[:4]}")
    for ax in axs.ravel():
        ax.set_xlabel(xname)
        ax.set_ylabel(yname)
    fig.suptitle(f"{spec.text}: {theta_label}" + (f"; slice {', '.join(extra)}" if extra else ""), fontsize=12)
    import os
    import tempfile

    paths = []
    for ext in ("png", "svg"):
        path = out / f"atlas.{ext}"
        kwargs = {"dpi": 110} if ext == "png" else {"metadata": {"Date": None}}
        fd, tmp = tempfile.mkstemp(prefix=".atlas.", suffix=f".{ext}", dir=out)
        os.close(fd)
        fig.savefig(tmp, format=ext, **kwargs)  # then renamed: never a half-written figure
        os.replace(tmp, path)
        paths.append(path)
    plt.close(fig)
    return paths


def _short(reason, n=70):
    return reason if len(reason) <= n else reason[: n - 3] + "..."
