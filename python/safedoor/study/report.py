"""report.md of a study: what was run, the safe set, the recommendation against the paper's K/B."""
from __future__ import annotations

import math


def _f(v, fmt="{:.3f}") -> str:
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)


def _diagnostics_lines(points: list[dict], runs) -> list[str]:
    """How many points saw a Diagnostics ERROR or WARN on some door, and what it said (per point, the first)."""
    out = []
    for level in ("ERROR", "WARN"):
        hit = [p for p in points if p["worst_diagnostics_level"] == level]
        out.append(f"{len(hit)} points had a run whose worst Diagnostics level was {level}" + (":" if hit else "."))
        for p in hit[:20]:
            key = (p["stiffness"], p["damping"], p["ramp"])
            first = next((r for r in runs if (r["stiffness"], r["damping"], r["ramp"]) == key
                          and r["diagnostics_level"] == level), None)
            said = f" ({first['door']}: {first['detail']})" if first and level == "ERROR" else \
                f" ({first['door']})" if first else ""
            out.append(f"- K {p['stiffness']:g}, B {p['damping']:g}, ramp {p['ramp']:g}{said}")
        if len(hit) > 20:
            out.append(f"- ... and {len(hit) - 20} more")
    return out


def write_report(path, *, command: str, grid, doors, lim, points: list[dict], best: dict | None,
                 paper: dict | None, runs_total: int, computed: int, wall_s: float, workers: str,
                 stability_note: str, runs: list[dict] = ()) -> None:
    safe = [p for p in points if p["safe"]]
    out = ["# Choosing K and B: study report", "",
           f"Command: `{command}`", "",
           f"Grid: K = {', '.join(f'{k:g}' for k in grid.stiffness)} N/m; B = {', '.join(f'{b:g}' for b in grid.damping)} "
           f"Ns/m; ramp = {', '.join(f'{r:g}' for r in grid.ramp)} s ({len(points)} points).", "",
           f"Limits: v_max {lim.v_max:g} m/s (+{lim.speed_tolerance:.0%} allowed), F_0 {lim.f_brake:g} N, "
           f"F_l {lim.f_limit:g} N (+{lim.force_tolerance:.0%} allowed where a blocked door stops on force or stall).", "",
           f"Runs: {runs_total} lockstep door openings, {computed} computed now ({runs_total - computed} from an "
           f"earlier sweep), {wall_s:.0f} s wall on {workers}.", "",
           "## Doors", "", "| name | hinge | width (m) | box (kg) | rigid stop (deg) | max time (s) |",
           "| --- | --- | --- | --- | --- | --- |"]
    out += [f"| {d.name} | {d.hinge} | {d.width:g} | {d.obstacle_mass:g} | {_f(d.blocked_at, '{:g}')} | {d.max_time:g} |"
            for d in doors]
    out += ["", "## Safe set", "", f"{len(safe)} of {len(points)} points are safe on every door."]
    if safe:
        out += ["", "| K (N/m) | B (Ns/m) | ramp (s) | worst speed / v_max | worst F_z / F_l | mean opening time (s) |",
                "| --- | --- | --- | --- | --- | --- |"]
        out += [f"| {p['stiffness']:g} | {p['damping']:g} | {p['ramp']:g} | {p['worst_speed_ratio']:.3f} | "
                f"{p['worst_force_ratio']:.3f} | {_f(p['mean_opening_time_s'], '{:.2f}')} |"
                for p in sorted(safe, key=lambda p: p["mean_opening_time_s"])]
    out += ["", "## Stability", "", stability_note, "", "## Diagnostics", ""] + _diagnostics_lines(points, runs)
    out += ["", "## Recommendation", ""]
    if best is None:
        out += ["**No safe point.** What failed, per point (the first three failures):", ""]
        out += [f"- K {p['stiffness']:g}, B {p['damping']:g}, ramp {p['ramp']:g}: "
                + "; ".join(p["failures"].split("; ")[:3]) for p in points]
    else:
        rows = [("peak speed / v_max (worst door, task rate)", "worst_speed_ratio", "{:.3f}"),
                ("peak speed / v_max (worst door, 1 ms)", "worst_speed_ratio_1ms", "{:.3f}"),
                ("peak F_z / F_l (worst door, task rate)", "worst_force_ratio", "{:.3f}"),
                ("peak F_z / F_l (worst door, 1 ms)", "worst_force_ratio_1ms", "{:.3f}"),
                ("force peak at the first contact (N)", "worst_first_contact_force_n", "{:.2f}"),
                ("overshoot beyond F_l at the rigid stop (N)", "worst_stop_overshoot_n", "{:+.2f}"),
                ("mean opening time (s)", "mean_opening_time_s", "{:.2f}"),
                ("safe on every door", "safe", "{}")]
        out += [f"K = {best['stiffness']:g} N/m, B = {best['damping']:g} Ns/m, ramp = {best['ramp']:g} s "
                "(the fastest safe point; `open_door.py --params recommendation.json` uses it).", "",
                "| | recommended | paper (K 4000, B 80, no ramp) |", "| --- | --- | --- |"]
        out += [f"| {name} | {_f(best[key], fmt)} | {_f(paper[key], fmt) if paper else 'n/a'} |" for name, key, fmt in rows]
        if paper and paper["failures"]:
            out += ["", "The paper's K/B on these doors: " + paper["failures"] + "."]
    path.write_text("\n".join(out) + "\n")
