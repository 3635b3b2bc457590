"""The paper's Fig. 3: measured forces and velocities in x, y, z over time, with the events a, b, c."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_forces_velocities(log: np.ndarray, events: dict, path: str | Path, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = log[:, 0]
    fig, (ax_f, ax_v) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for i, axis in enumerate("xyz"):
        ax_f.plot(t, log[:, 2 + i], label=f"F_{axis}")
        ax_v.plot(t, log[:, 5 + i], label=f"v_{axis}")
    ax_v.plot(t, log[:, 8], "k--", linewidth=0.8, label="commanded v_z")
    labels = {"a": "a: motion ordered", "b": "b: obstacle met (F_z > F_0)", "c": "c: motion stopped"}
    for key, when in events.items():
        if when is None:
            continue
        for ax in (ax_f, ax_v):
            ax.axvline(when, color="grey", linestyle=":", linewidth=1)
        ax_f.annotate(key, (when, 1.0), xycoords=("data", "axes fraction"), ha="left", va="top")
    ax_f.set_ylabel("force [N]")
    ax_v.set_ylabel("velocity [m/s]")
    ax_v.set_xlabel("time [s]")
    ax_f.legend(loc="upper left", fontsize="small")
    ax_v.legend(loc="upper left", fontsize="small")
    ax_f.grid(alpha=0.3)
    ax_v.grid(alpha=0.3)
    present = [labels[k] for k, v in events.items() if v is not None]
    fig.suptitle((title + "\n" if title else "") + ", ".join(present), fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
