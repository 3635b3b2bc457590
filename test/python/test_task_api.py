"""The public task API (docs/task-api.md): a link, tasks run on it phase after phase, the stall detector,
the run recorder, and the example task written on public names alone."""
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from safedoor.task.link import COMMANDABLE_QUALITY, LockstepLink, open_link
from safedoor.door.scene import DoorScene
from safedoor.door.strategy import StrategyParams
from safedoor.task.command import Command
from safedoor.door.door_task import RunOptions, run_door_opening
from safedoor.task.task import RunRecorder, Sampler, StallDetector, Stop, run_task
from safedoor.door.tool import tool_frame
from safedoor.errors import FileFormatError, RunError

P = StrategyParams()
TOOL = tool_frame()


class Pull:
    """v_z for duration_s, then done."""

    def __init__(self, v_z: float, duration_s: float):
        self.v_z, self.duration_s, self.stop = v_z, duration_s, None

    def step(self, t, tool):
        if t >= self.duration_s:
            self.stop = Stop("done", f"{self.duration_s} s", t)
        return Command.along_z(self.v_z, P.stiffness_n_per_m, P.damping_ns_per_m, TOOL, P.period_s)


@pytest.fixture
def link():
    with LockstepLink(DoorScene(obstacle_mass=0.0)) as link:
        link.wait_for_command_mode()
        yield link


def test_phases_on_one_link_continue_one_simulation(link):
    angles = RunRecorder(["time_s", "door_angle_deg"], lambda s: [s.time_s, s.link.door_angle_deg()])
    hold = run_task(link, Pull(0.0, 0.5), P.period_s, 10.0, [angles])
    angle_after_hold = link.door_angle_deg()
    pull = run_task(link, Pull(0.04, 2.0), P.period_s, 10.0, [angles])
    log = angles.log()
    assert hold.stop.reason == pull.stop.reason == "done"
    assert hold.periods == 51 and pull.periods == 201  # t = 0, 0.01, ... up to the duration
    # a phase ends at its last period; the next one begins at that instant: no gap, no reload
    assert pull.t_start == pytest.approx(hold.t_start + 0.5)
    steps = np.diff(log[:, 0])
    np.testing.assert_allclose(np.delete(steps, 50), P.period_s, atol=1e-9)
    assert steps[50] == 0.0
    assert abs(angle_after_hold) < 0.5
    assert link.door_angle_deg() > angle_after_hold + 5.0  # the second phase moved the door on
    assert hold.min_fri_quality >= COMMANDABLE_QUALITY and pull.min_fri_quality >= COMMANDABLE_QUALITY


def test_a_recorder_samples_at_its_own_interval(link):
    recorder = RunRecorder(["t_s"], lambda s: [s.t])
    frames = recorder.every(0.04, lambda s: s.link.deployment["LWRSim"].ports["truthTcpPose"].read())
    run_task(link, Pull(0.0, 1.0), P.period_s, 10.0, [recorder])
    times = np.array([t for t, _ in frames])
    assert len(recorder.rows) == 101
    assert len(frames) == 26  # 25 per second, the first at the first period
    np.testing.assert_allclose(np.diff(times), 0.04, atol=1e-6)
    assert all(pose.shape == (4, 4) for _, pose in frames)
    with pytest.raises(ValueError, match="interval_s = 0: must be > 0"):
        recorder.every(0.0, lambda s: None)


def test_a_door_opening_takes_extra_observers():
    states = Sampler(0.04, lambda s: s.link.deployment["LWRSim"].ports["truthDoorAngle"].read())
    r = run_door_opening(RunOptions(scene=DoorScene(obstacle_mass=0.0), max_time_s=2.0), observers=[states])
    assert len(states.samples) == 51  # 2 s at 25 per second, the first at t = 0
    assert np.degrees(states.samples[-1][1]) == pytest.approx(r.log[-1, 1])  # the last frame, the last row


def test_a_phase_times_out_and_leaves_the_link_running(link):
    phase = run_task(link, Pull(0.0, 100.0), P.period_s, 0.2, [])
    assert phase.stop.reason == "timeout" and "0.2 s reached" in phase.stop.detail
    assert link.fri_status()["state"] == 2  # still in command mode: the next phase may follow


def test_a_phase_ends_with_the_diagnostics_error_when_the_krc_stops(link):
    run_task(link, Pull(0.0, 0.2), P.period_s, 10.0, [])
    link.deployment["LWRSim"].stop()
    phase = run_task(link, Pull(0.0, 100.0), P.period_s, 10.0, [])
    assert phase.stop.reason == "error"
    assert "FRI is in RunTimeError: no FRI measurement" in phase.stop.detail
    assert phase.periods < 50


@pytest.mark.parametrize("speeds, stalled_at", [
    ([0.04] * 2 + [0.001] * 30, 2.25),   # below 5 % of v_max from t = 0.25 s: stalled 2 s later
    ([0.001] * 8 + [0.04] + [0.001] * 30, 3.125),  # one period above the threshold starts the count again
    ([0.04] * 40, None),
])
def test_the_stall_detector_needs_the_speed_low_for_its_whole_hold_time(speeds, stalled_at):
    stall = StallDetector(v_max=0.04, fraction=0.05, hold_s=2.0)
    dt = 0.125  # exact in binary
    assert next((k * dt for k, v in enumerate(speeds) if stall.update(k * dt, v)), None) == stalled_at


def test_faults_are_for_lockstep_links_only():
    with pytest.raises(ValueError, match="lockstep runs only"):
        open_link(realtime=True, faults={"drop_rate": 0.1})


def test_a_port_renamed_in_a_component_fails_when_the_link_opens(monkeypatch):
    """The link names the ports it uses once (safedoor.task.link.PortName) and checks them against the
    deployment at open: a port its component no longer declares is one line naming the file, component and port."""
    from safedoor.task import link as link_module

    renamed = link_module.PortName("CartesianImpedance", "toolPosition")
    monkeypatch.setattr(link_module, "CONTROLLER_PORTS", (renamed, *link_module.CONTROLLER_PORTS[1:]))
    with pytest.raises(RunError) as e:
        LockstepLink()
    message = str(e.value)
    assert "\n" not in message and "door_sim.xml: CartesianImpedance has no port toolPosition" in message
    assert "toolPose" in message  # the ports it has
    monkeypatch.setattr(link_module, "CONTROLLER_PORTS", (link_module.PortName("Cartesian", "toolPose"),))
    with pytest.raises(RunError, match="door_sim.xml: no component Cartesian, whose port toolPose"):
        LockstepLink()


def test_the_example_task_pulls_the_door_to_the_angle_asked():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "pull_to_angle.py"), "--angle", "20"],
                       capture_output=True, text=True, timeout=300)
    print(f"[ figure ] {r.stdout.strip()}")
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("stop: angle (the door normal turned 20.")
    true_angle = float(r.stdout.split("true door angle ")[1].split()[0])
    assert 18.0 < true_angle < 23.0


def test_the_example_task_refuses_a_bad_option_in_one_line():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "pull_to_angle.py"), "--angle", "120"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert "--angle 120: must be within (0, 90] deg" in r.stderr


def test_the_tool_frame_is_the_urdfs_fixed_joints_after_the_flange():
    # models/lwr4plus.urdf: tool_mount (identity), then tcp_offset: 0.10 m along z, turned by pi about x
    np.testing.assert_allclose(tool_frame(), [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0.10], [0, 0, 0, 1]], atol=1e-12)
    np.testing.assert_allclose(tool_frame(wrist="flange", tcp="flange"), np.eye(4), atol=1e-12)
    with pytest.raises(FileFormatError, match="lwr4plus.urdf: no chain of links from 'flange' to 'no_such_link'"):
        tool_frame(tcp="no_such_link")
    with pytest.raises(FileFormatError, match="lwr4plus.urdf: joint 'a7' between 'link6' and 'tcp' is not fixed"):
        tool_frame(wrist="link6")
