"""heatmaps.png and pareto.png of a study."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from safedoor.study.grid import Grid


def _axis_position(values: tuple[float, ...], x: float) -> float | None:
    """Where x falls on a cell-index axis (cell i spans [i - 0.5, i + 0.5]), interpolated in log between
    positive values; None outside the grid."""
    geometric = min(values) > 0 and x > 0
    v = np.log(values) if geometric else np.asarray(values, dtype=float)
    xx = math.log(x) if geometric else x
    if len(v) == 1:
        return 0.0 if math.isclose(xx, v[0]) else None
    if not (min(v) <= xx <= max(v)):
        return None
    return float(np.interp(xx, v, np.arange(len(v))))


def _matrix(points: list[dict], grid: Grid, ramp: float, key: str) -> np.ndarray:
    m = np.full((len(grid.damping), len(grid.stiffness)), np.nan)
    for p in points:
        if p["ramp"] == ramp:
            m[grid.damping.index(p["damping"]), grid.stiffness.index(p["stiffness"])] = float(p[key])
    return m


def _stability_edges(ax, grid: Grid, edges: list[tuple[float, float, float]], label: bool) -> None:
    """The derived limits B_min(K) and B_max(K) (edges: (K, B_min, B_max)), dashed, where they cross the grid."""
    for edge in (1, 2):
        xs, ys = [], []
        for e in edges:
            k, b = e[0], e[edge]
            x = _axis_position(grid.stiffness, k)
            y = _axis_position(grid.damping, b) if np.isfinite(b) else None
            if x is not None and y is not None:
                xs.append(x)
                ys.append(y)
        if xs:
            ax.plot(xs, ys, "k--", lw=1.6, label="derived stability limit" if label and edge == 1 else None)


def heatmaps(points: list[dict], grid: Grid, path: Path, paper: tuple[float, float], limits,
             stable_damping: callable | None = None) -> None:
    """Per ramp a row: worst speed ratio, worst force ratio, mean opening time over K x B. The safe cells are
    outlined in white, the cells where a run ended in a Diagnostics ERROR hatched, the derived stability limit
    drawn dashed (when given: stable_damping(K) -> (B_min, B_max)), the paper's K/B a star."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("worst_speed_ratio", "peak speed / v_max (worst door)", "RdYlGn_r",
               (1.0 - 0.6, 1.0 + 2 * limits.speed_tolerance + 0.6)),
              ("worst_force_ratio", "peak F_z / F_l (worst door)", "RdYlGn_r", (0.6, 1.4)),
              ("mean_opening_time_s", "mean opening time (s)", "viridis", None)]
    rows = len(grid.ramp)
    fig, axes = plt.subplots(rows, 3, figsize=(16, 4.6 * rows), squeeze=False)
    nk, nb = len(grid.stiffness), len(grid.damping)
    edges = [(k, *stable_damping(k)) for k in np.geomspace(min(grid.stiffness), max(grid.stiffness), 60)] \
        if stable_damping is not None else []
    ranges = {k: stable_damping(k) for k in grid.stiffness} if stable_damping is not None else {}
    predicted_unstable = [(ki, bi) for ki, k in enumerate(grid.stiffness) for bi, b in enumerate(grid.damping)
                          if k in ranges and not (ranges[k][0] < b < ranges[k][1])]
    for i, ramp in enumerate(grid.ramp):
        safe = _matrix(points, grid, ramp, "safe")
        errors = _matrix([{**p, "error": p["worst_diagnostics_level"] == "ERROR"} for p in points], grid, ramp, "error")
        for j, (key, title, cmap, lim) in enumerate(panels):
            ax = axes[i][j]
            m = _matrix(points, grid, ramp, key)
            kw = {"vmin": lim[0], "vmax": lim[1]} if lim else {}
            im = ax.imshow(np.ma.masked_invalid(m), origin="lower", cmap=cmap, aspect="auto", **kw)
            fig.colorbar(im, ax=ax, shrink=0.85)
            for (bi, ki), v in np.ndenumerate(m):
                if np.isfinite(v):
                    ax.text(ki, bi, f"{v:.2f}" if key != "mean_opening_time_s" else f"{v:.1f}", ha="center",
                            va="center", fontsize=6.5, color="black")
            for (bi, ki), u in np.ndenumerate(errors):
                if u == 1:
                    ax.add_patch(plt.Rectangle((ki - 0.5, bi - 0.5), 1, 1, fill=True, facecolor="0.35",
                                               hatch="xx", edgecolor="white", lw=0))
            for ki, bi in predicted_unstable:
                ax.add_patch(plt.Rectangle((ki - 0.5, bi - 0.5), 1, 1, fill=False, hatch="//", edgecolor="0.25", lw=0))
            for (bi, ki), s in np.ndenumerate(safe):
                if s == 1:
                    ax.add_patch(plt.Rectangle((ki - 0.5, bi - 0.5), 1, 1, fill=False, edgecolor="white", lw=2.2))
            _stability_edges(ax, grid, edges, label=(i == 0 and j == 0))
            px = _axis_position(grid.stiffness, paper[0])
            py = _axis_position(grid.damping, paper[1])
            if px is not None and py is not None:
                ax.plot(px, py, marker="*", ms=16, color="magenta", mec="black", label="paper K=4000, B=80")
            ax.set_xticks(range(nk), [f"{k:g}" for k in grid.stiffness], rotation=45, fontsize=7)
            ax.set_yticks(range(nb), [f"{b:g}" for b in grid.damping], fontsize=7)
            ax.set_xlim(-0.5, nk - 0.5)
            ax.set_ylim(-0.5, nb - 0.5)
            ax.set_xlabel("stiffness K (N/m)")
            ax.set_ylabel("damping B (Ns/m)")
            ax.set_title(f"{title}, ramp {ramp:g} s", fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    if handles:  # below the panels, where it hides no cell
        fig.legend(handles, labels, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.suptitle("White outline: safe (every door within the limits).  Grey, cross-hatched: a run ended in a "
                 "Diagnostics ERROR.  Hatched //: outside the derived stable range (docs/impedance-selection.md).",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.05 / rows, 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)


def pareto(points: list[dict], path: Path, best: dict | None, paper: dict | None, limits) -> None:
    """Opening time against the worst speed ratio and the worst force ratio; safe points filled."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    finite = [p for p in points if np.isfinite(p["mean_opening_time_s"])]
    for ax, key, name, bound in ((axes[0], "worst_speed_ratio", "worst peak speed / v_max", 1 + limits.speed_tolerance),
                                 (axes[1], "worst_force_ratio", "worst peak F_z / F_l", 1 + limits.force_tolerance)):
        for safe, style in ((False, {"facecolors": "none", "edgecolors": "tab:red", "label": "not safe"}),
                            (True, {"color": "tab:green", "label": "safe"})):
            sel = [p for p in finite if p["safe"] == safe]
            ax.scatter([p[key] for p in sel], [p["mean_opening_time_s"] for p in sel], s=22, **style)
        # the front: no other point both faster and lower on this ratio
        front = sorted((p for p in finite if not any(q[key] <= p[key] and q["mean_opening_time_s"] <
                                                      p["mean_opening_time_s"] for q in finite)), key=lambda p: p[key])
        ax.plot([p[key] for p in front], [p["mean_opening_time_s"] for p in front], "k-", lw=1, label="Pareto front")
        ax.axvline(bound, color="0.4", ls=":", label="limit")
        for p, label, marker in ((best, "recommended", "D"), (paper, "paper K=4000, B=80", "*")):
            if p is not None and np.isfinite(p["mean_opening_time_s"]):
                ax.plot(p[key], p["mean_opening_time_s"], marker=marker, ms=12, color="magenta", mec="black",
                        ls="none", label=f"{label} ({p['stiffness']:g}, {p['damping']:g})")
        ax.set_xlabel(name)
        ax.set_ylabel("mean opening time (s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
