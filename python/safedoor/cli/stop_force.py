"""The force at a rigid stop, predicted against measured (docs/impedance-selection.md, "The force at a rigid stop").

    python scripts/stop_force.py [--law paper|bounded] [--points right:0.3:20:1000:160,...]

Each point (hinge:width:stop_deg:K:B) is a lockstep opening of a door without a box against a rigid stop,
traced every 1 ms (safedoor/door/stop_force.py); the table gives what the trace says just before the impact
(v, F_door, F_s), the arm's mass along z computed at the stop (the tool held by the stopped door: the arm
alone along z) beside the mass identified from the trace, the stop's rate w, the phase of the impact in the
task period, and the 1 ms and task-rate peaks, predicted and measured. Bad options: one line, exit status 2.
"""
from __future__ import annotations

import math
from pathlib import Path

from safedoor.cli.common import OneLineParser, fail
from safedoor.door.strategy import LAWS

PROG = "stop_force.py"
POINTS = ("right:0.3:20:1000:160,right:0.3:20:1000:40,right:0.3:20:1000:320,right:0.3:20:250:160,"
          "right:0.3:20:2000:160,left:0.3:10:1000:160,right:0.4:30:4000:80,left:0.5:10:2000:320,"
          "right:0.5:40:1000:160,left:0.4:60:2000:400,right:0.35:15:4000:320,left:0.45:25:1000:240,"
          "right:0.3:50:2000:400")


def point(text: str) -> tuple[str, float, float, float, float]:
    try:
        hinge, width, stop, k, b = text.split(":")
        return hinge, float(width), float(stop), float(k), float(b)
    except ValueError:
        fail(PROG, f"--points {text}: expected hinge:width:stop_deg:K:B, e.g. right:0.3:20:1000:160")


def measure(hinge: str, width: float, stop: float, k: float, b: float, law: str) -> str:
    from safedoor.door.stop_force import TracingLink, find_impact, identified_mass, predict
    from safedoor.door.door_task import RunOptions, run_door_opening
    from safedoor.door.scene import DoorScene
    from safedoor.door.strategy import StrategyParams
    from safedoor.door.tool_axis_mass import axis_mass

    scene = DoorScene(hinge=hinge, door_width=width, obstacle_mass=0.0, blocked_at=stop)
    params = StrategyParams(stiffness_n_per_m=k, damping_ns_per_m=b, law=law)
    link = TracingLink(scene)
    r = run_door_opening(RunOptions(scene=scene, params=params, max_time_s=30.0), link=link)
    trace, s = link.trace(), r.summary
    imp = find_impact(trace)
    if imp is None:
        return f"| {hinge} {width:g} m, {stop:g}° | {k:g} | {b:g} | no impact found ({s['stop_reason']}) |"
    task_times = r.log[:, 0] + r.clock_zero_s
    phase = float(task_times[task_times >= imp.t_s - 1e-9][0] - imp.t_s)
    m = axis_mass(hinge, width, math.radians(stop)).arm_locked_pure_z
    p = predict(k, b, imp.speed_mps, imp.door_force_n, imp.spring_force_n, m, imp.decay_rate_per_s,
                params.period_s, phase, law=law)
    return (f"| {hinge} {width:g} m, {stop:g}° | {k:g} | {b:g} | {imp.speed_mps:.4f} | {imp.door_force_n:.1f} | "
            f"{imp.spring_force_n:.1f} | {m:.1f} / {identified_mass(trace, imp, b):.1f} | {imp.decay_rate_per_s:.0f} | "
            f"{phase * 1000:.0f} | {p.peak_1ms_n:.1f} / {s['peak_force_z_1ms_n']:.1f} | "
            f"{p.peak_task_n:.1f} / {s['peak_force_z_n']:.1f} |")


def main(argv=None) -> int:
    p = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("--law", choices=LAWS, default="paper")
    p.add_argument("--points", default=POINTS, metavar="H:W:STOP:K:B,...")
    a = p.parse_args(argv)
    points = [point(t) for t in a.points.split(",")]
    print("| door, stop | K (N/m) | B (Ns/m) | v (m/s) | F_door (N) | F_s (N) | m computed / identified (kg) | "
          "w (1/s) | phase (ms) | 1 ms peak predicted / measured (N) | task-rate peak predicted / measured (N) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for pt in points:
        print(measure(*pt, a.law), flush=True)
    return 0

