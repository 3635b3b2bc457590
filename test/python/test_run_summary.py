"""summary.json has every field on every path: a run that ran, one that a signal stopped, one whose link failed
before its first period (safedoor.door.summary.RunSummary, docs/outputs.md)."""
import json
import math

import pytest

from safedoor import interrupts
from safedoor.door.door_task import RunOptions, run_door_opening
from safedoor.door.scene import DoorScene
from safedoor.door.summary import SUMMARY_KEYS
from safedoor.errors import RunError
from safedoor.task.link import LockstepLink

DRAWER_KEYS = ("drawer_travel_m", "max_drawer_travel_m")


class NoCommandMode(LockstepLink):
    """A link whose KRC never enters command mode: the run ends in error before its first period."""

    def wait_for_command_mode(self, timeout_s: float = 3.0, poll_s: float = 0.01) -> None:
        raise RunError("the KRC did not enter command mode (a test's link)")


@pytest.mark.parametrize("scene", [DoorScene(obstacle_mass=0.0), DoorScene(kind="drawer")], ids=["door", "drawer"])
def test_a_run_stopped_or_whose_link_fails_has_every_field_of_a_run_that_ran(scene, monkeypatch):
    opts = RunOptions(scene=scene, max_time_s=0.6)
    ran = run_door_opening(opts).summary

    def signal_at_period_20(s):  # as SIGINT would, under safedoor.interrupts: the phase ends at that period
        if s.k == 20:
            monkeypatch.setitem(interrupts._state, "signal", "SIGINT")

    stopped = run_door_opening(opts, observers=[signal_at_period_20]).summary
    interrupts.reset()
    failed = run_door_opening(opts, link=NoCommandMode(scene)).summary
    expected = [k for k in SUMMARY_KEYS if scene.kind == "drawer" or k not in DRAWER_KEYS]
    assert ran["stop_reason"] == "timeout" and list(ran) == expected
    assert stopped["stop_reason"] == "interrupted" and "SIGINT" in stopped["stop_detail"]
    assert failed["stop_reason"] == "error" and "command mode" in failed["stop_detail"]
    for summary in (stopped, failed):
        assert list(summary) == list(ran)  # the same fields, in the same order
        for block in ("events", "diagnostics", "fri", "limits", "contract"):
            assert list(summary[block]) == list(ran[block]), block
        json.dumps(summary)
    # nothing was measured: no 1 ms peaks, no limit exceeded, the contract failed by the error
    assert failed["peak_force_1ms_n"] is None and failed["peak_speed_z_1ms_mps"] is None
    assert not failed["limits"]["speed_exceeded"] and not failed["limits"]["force_exceeded"]
    assert not failed["contract"]["pass"] and "error" in failed["contract"]["force"]["reason"]
    assert math.isfinite(failed["door_angle_deg"])  # the emulator's last angle, read when the link closed
