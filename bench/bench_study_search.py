"""The K/B study's search: runs and wall time to the recommendation with the full grid, the full grid pruned (a
point stops at its first failure) and adaptive refinement (pruned too), on the same doors and the same grid.

Each search starts from an empty output folder on one warmed-up local cluster (the study's engine), so that no
run is read back; the figures are the runs computed (pruned runs are not computed) and the wall time of the whole
study (the paper's K/B beside it included). Goal: the same recommendation in at most a third of the full grid's runs.

    python bench/bench_study_search.py [--stiffness RANGE] [--damping RANGE] [--sample N] [--workers N]
        [--json FILE]
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import tempfile
import time
from pathlib import Path

from common import write_json

from safedoor.door.strategy import LAWS
from safedoor.study import engine
from safedoor.study.evaluate import Limits
from safedoor.study.families import DEFAULT_FAMILY, sample_doors
from safedoor.study.grid import parse_grid
from safedoor.study.scenarios import DEFAULT_DOORS
from safedoor.study.selection import StudyConfig, run_study

MODES = (("full grid", False, False), ("full grid, pruned", True, False), ("adaptive, pruned", True, True))


def _rows(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


def one(client, grid, doors, prune: bool, adaptive: bool, workers: int, law: str) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        cfg = StudyConfig(grid=grid, doors=doors, limits=Limits(0.04, 10.0, 20.0, 0.10, 0.05), out=Path(tmp),
                          workers=workers, quiet=True, prune=prune, adaptive=adaptive, laws=(law,))
        t0 = time.monotonic()
        with contextlib.redirect_stdout(io.StringIO()):
            status = run_study(cfg, client=client)
        wall = time.monotonic() - t0
        rec = json.loads((Path(tmp) / "recommendation.json").read_text()) if status == 0 else None
        computed = len(_rows(Path(tmp) / "timings.csv"))  # every run that ran (the folder was empty)
        points = len(_rows(Path(tmp) / "points.csv"))
        # Every task (each evaluated point and the paper's K/B, on every door) ran or was pruned; runs.csv does
        # not hold the paper's, so the pruned ones are counted as what did not run.
        pruned = (points + 1) * len(doors) - computed
    return {"computed": computed, "pruned": pruned, "points": points, "wall_s": wall,
            "recommendation": None if rec is None else [rec["stiffness"], rec["damping"]]}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stiffness", default="250,500,1000,2000,4000")
    p.add_argument("--damping", default="80,160,240,320,480")
    p.add_argument("--sample", type=int, default=0, help="doors drawn from the default family, besides the 8 named")
    p.add_argument("--workers", type=int, default=engine.default_workers())
    p.add_argument("--law", choices=LAWS, default="bounded")
    p.add_argument("--json", default=None)
    a = p.parse_args()
    grid = parse_grid(a.stiffness, a.damping, "0")
    doors = list(DEFAULT_DOORS) + sample_doors([DEFAULT_FAMILY], a.sample, 1)
    load = os.getloadavg()[0]
    client = engine.connect(None, a.workers)
    try:
        results = {name: one(client, grid, doors, prune, adaptive, a.workers, a.law) for name, prune, adaptive in MODES}
    finally:
        engine.close(client)
    full = results["full grid"]
    print(f"{len(grid.points())} points x {len(doors)} doors on {a.workers} workers (load average before {load:.2f})")
    for name, r in results.items():
        print(f"{name:18s}: {r['computed']:4d} runs computed ({r['computed'] / full['computed']:.2f} of the full grid's), "
              f"{r['points']} points, {r['wall_s']:6.0f} s wall, recommendation K, B = {r['recommendation']}")
    import sys

    command = "python bench/bench_study_search.py " + " ".join(sys.argv[1:])
    note = (f"{len(DEFAULT_DOORS)} default doors" + (f" and {a.sample} drawn from the default family (seed 1)"
                                                    if a.sample else "") + f", the {a.law} law, the paper's limits.")
    write_json(a.json, {"command": command.strip(), "note": note, "grid": [list(grid.stiffness), list(grid.damping)],
                        "doors": len(doors), "workers": a.workers, "load_before": load, "nproc": os.cpu_count(),
                        "results": results})


if __name__ == "__main__":
    main()
