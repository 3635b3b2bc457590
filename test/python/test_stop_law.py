"""The stop law "bounded" against the paper's (18) at an early rigid stop, in lockstep; the defaults of the door
scripts (docs/impedance_recommendation.json) and --paper (docs/impedance-selection.md)."""
import json
import subprocess
import sys

import pytest

from conftest import OPEN_DOOR, ROOT, figure
from safedoor.cli.door_options import PAPER, door_parser, parse_door_args, recommended_defaults, run_options
from safedoor.door.door_task import RunOptions, run_door_opening
from safedoor.door.scene import DoorScene
from safedoor.door.strategy import StrategyParams

EARLY_STOP = DoorScene(hinge="right", door_width=0.3, obstacle_mass=0.0, blocked_at=15.0)


def opening(scene: DoorScene, max_time_s: float = 8.0, **params) -> dict:
    return run_door_opening(RunOptions(scene=scene, params=StrategyParams(**params), max_time_s=max_time_s)).summary


@pytest.mark.parametrize("stiffness, damping", [(1000.0, 160.0), (2000.0, 320.0)])
def test_the_bounded_law_holds_the_force_bound_at_an_early_rigid_stop_where_the_papers_does_not(stiffness, damping):
    f_l = StrategyParams().f_limit_n
    paper = opening(EARLY_STOP, stiffness_n_per_m=stiffness, damping_ns_per_m=damping, law="paper")
    bounded = opening(EARLY_STOP, stiffness_n_per_m=stiffness, damping_ns_per_m=damping, law="bounded")
    figure(f"K {stiffness:g} B {damping:g}, stop at 15 deg: paper {paper['peak_force_z_n']:.2f} / "
           f"{paper['peak_force_z_1ms_n']:.2f} N, bounded {bounded['peak_force_z_n']:.2f} / "
           f"{bounded['peak_force_z_1ms_n']:.2f} N (task rate / 1 ms)")
    assert paper["limits"]["force_exceeded"]  # the paper's (18) every 10 ms: more than 1.05 F_l
    assert paper["peak_force_z_1ms_n"] > 1.10 * f_l
    for s in (paper, bounded):
        assert s["stop_reason"] in ("force", "stall") and s["max_door_angle_deg"] < 15.5
    assert not bounded["limits"]["force_exceeded"]
    assert bounded["peak_force_z_n"] <= 1.05 * f_l and bounded["peak_force_z_1ms_n"] <= 1.10 * f_l
    assert bounded["diagnostics"]["worst_level"] == "OK"


def test_the_bounded_law_opens_a_door_with_a_box_below_f_l():
    s = opening(DoorScene(hinge="left", door_width=0.45, obstacle_mass=4.0), 40.0, stiffness_n_per_m=2000.0,
                damping_ns_per_m=320.0, law="bounded")
    assert s["stop_reason"] == "angle" and s["peak_force_z_n"] < StrategyParams().f_limit_n


class WithSpeedBound(DoorScene):
    """A scene whose trajectory generator runs the stop law's speed bound at a factor (0: off)."""

    def __init__(self, factor: float, **keys):
        super().__init__(**keys)
        self.factor = factor

    def overrides(self) -> dict:
        return {**super().overrides(), "TrajectoryGenerator.speed_bound_factor": self.factor}


def test_the_speed_bound_holds_a_catchs_release_within_v_max():
    # A catch and a breakaway hold the door while the spring winds up; when they let go, the stored force
    # launches the arm, whatever the damping ratio (docs/impedance-selection.md, "Second pass").
    door = dict(hinge="left", door_width=0.36, obstacle_mass=0.0, door_mass=2.9, hinge_friction=0.74,
                hinge_static_friction=2.3, catch_torque=2.8, catch_width=3.7)
    peak = {}
    for factor in (0.0, 1.0):
        s = opening(WithSpeedBound(factor, **door), 3.0, stiffness_n_per_m=4000.0, damping_ns_per_m=200.0,
                    law="bounded")
        peak[factor] = s["max_speed_z_mps"] / StrategyParams().v_max_mps
    figure(f"catch release, K 4000 B 200: peak speed {peak[0.0]:.3f} v_max without the speed bound, "
           f"{peak[1.0]:.3f} with it")
    assert peak[0.0] > 1.10 and peak[1.0] <= 1.10


def test_the_bounded_law_holds_a_heavy_panel_at_a_stiff_compliant_stop():
    # 7.1 kg into 9500 Nm/rad at 28 deg: the arm is decelerated at 3-4 m/s^2 within 8 ms.
    door = DoorScene(hinge="right", door_width=0.38, obstacle_mass=0.0, door_mass=7.1, blocked_at=28.0,
                     stop_stiffness=9500.0)
    f_l = StrategyParams().f_limit_n
    runs = {law: opening(door, 10.0, stiffness_n_per_m=4000.0, damping_ns_per_m=200.0, law=law)
            for law in ("paper", "bounded")}
    figure("heavy panel, stiff compliant stop: " + ", ".join(
        f"{law} {s['peak_force_z_n']:.2f} / {s['peak_force_z_1ms_n']:.2f} N" for law, s in runs.items()))
    assert runs["paper"]["peak_force_z_1ms_n"] > 1.10 * f_l
    b = runs["bounded"]
    assert b["stop_reason"] in ("force", "stall") and b["max_door_angle_deg"] < 29.0
    assert b["peak_force_z_n"] <= 1.05 * f_l and b["peak_force_z_1ms_n"] <= 1.10 * f_l


def parsed(*argv: str):
    a, from_file = parse_door_args("open_door.py", door_parser("open_door.py", ""), list(argv))
    return run_options("open_door.py", a, list(argv), from_file)


def test_paper_selects_exactly_what_the_paper_published():
    p = parsed("--paper").params
    assert p == StrategyParams()  # the dataclass' defaults are the paper's
    assert (p.stiffness_n_per_m, p.damping_ns_per_m, p.law, p.period_s, p.ramp_s) == (4000.0, 80.0, "paper", 0.01, 0.0)
    assert (p.v_max_mps, p.f_brake_n, p.f_limit_n) == (0.04, 10.0, 20.0)
    assert parsed("--paper", "--damping", "300").params.damping_ns_per_m == 300.0  # an option given wins
    assert set(PAPER) == {"--v-max", "--f-brake", "--f-limit", "--stiffness", "--damping", "--period", "--ramp", "--law"}


def test_the_defaults_are_the_recommendation():
    rec = json.loads((ROOT / "docs" / "impedance_recommendation.json").read_text())
    p = parsed().params
    assert (p.stiffness_n_per_m, p.damping_ns_per_m, p.ramp_s, p.law) == (
        rec["stiffness"], rec["damping"], rec.get("ramp", 0.0), rec.get("law", "paper"))
    assert recommended_defaults()["--stiffness"] == rec["stiffness"]


def test_a_params_file_sets_the_defaults_and_an_option_given_wins(tmp_path):
    f = tmp_path / "rec.json"
    f.write_text('{"stiffness": 3000, "damping": 300, "ramp": 0.2, "law": "paper"}')
    p = parsed("--params", str(f)).params
    assert (p.stiffness_n_per_m, p.damping_ns_per_m, p.ramp_s, p.law) == (3000.0, 300.0, 0.2, "paper")
    p = parsed("--damping", "250", "--params", str(f), "--law=bounded").params  # given before or after: it wins
    assert (p.stiffness_n_per_m, p.damping_ns_per_m, p.ramp_s, p.law) == (3000.0, 250.0, 0.2, "bounded")
    assert parsed("--kind", "drawer").scene.start_angle == 0.0


def test_paper_and_params_together_are_refused(tmp_path):
    r = subprocess.run([sys.executable, str(OPEN_DOOR), "--paper", "--params",
                        str(ROOT / "docs" / "impedance_recommendation.json")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--paper and --params" in r.stderr


# A door outside the default set (no file of the study names it): narrow, hinged left, a rigid stop early.
@pytest.mark.parametrize("door", [["--hinge", "left", "--door-width", "0.34", "--obstacle-mass", "0", "--blocked-at", "17"]])
def test_the_defaults_keep_the_contract_on_a_door_outside_the_default_set(tmp_path, door):
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, str(OPEN_DOOR), *door, "--max-time", "10", "--out", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 3, r.stderr  # exit_status: stopped safely short of the goal (the stop holds it)
    assert "limits exceeded" not in r.stdout
    s = json.loads((out / "summary.json").read_text())
    f_l = s["params"]["f_limit"]
    figure(f"defaults on {' '.join(door)}: {s['stop_reason']}, peak F_z {s['peak_force_z_n']:.2f} N "
           f"(1 ms {s['peak_force_z_1ms_n']:.2f}), speed {s['max_speed_z_mps'] / s['params']['v_max']:.3f} v_max")
    assert s["stop_reason"] in ("force", "stall")
    assert s["peak_force_z_n"] <= 1.05 * f_l and s["peak_force_z_1ms_n"] <= 1.10 * f_l
    assert s["max_speed_z_mps"] <= 1.10 * s["params"]["v_max"]


def test_the_papers_law_sends_what_it_always_sent_and_bounded_adds_the_limits():
    import numpy as np

    from safedoor.door.strategy import CLOSE, DoorOpeningStrategy, braking_velocity

    pose = np.eye(4)
    paper = DoorOpeningStrategy(StrategyParams())
    bounded = DoorOpeningStrategy(StrategyParams(law="bounded"))
    closing = DoorOpeningStrategy(StrategyParams(law="bounded"), direction=CLOSE)
    for f in (0.0, 12.5, 19.0):
        p, b = paper.step(1.0, pose, f), bounded.step(1.0, pose, f)
        assert p.command.velocity[2] == braking_velocity(f, StrategyParams()) == p.speed  # (18) here, as published
        assert not p.command.force_limit.any() and not p.command.force_brake.any()
        assert b.command.velocity[2] == 0.04 and b.speed == p.speed  # (18) in the generator; logged the same
        assert b.command.force_limit[2] == 20.0 and b.command.force_brake[2] == 10.0
    c = closing.step(1.0, pose, -12.5)
    assert c.command.velocity[2] == -0.04 and c.command.force_limit[2] == -20.0 and c.speed == -0.03
