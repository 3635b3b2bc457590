import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from safedoor import _core
from safedoor.door.door_task import DoorOpeningTask
from safedoor.door.scene import DoorScene
from safedoor.door.strategy import StrategyParams

ROOT = Path(os.environ.get("SAFEDOOR_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BIN = Path(sys.executable).parent
DEPLOYMENT = ROOT / "deployment"
OPEN_DOOR = ROOT / "scripts" / "open_door.py"

F_LIMIT = StrategyParams().f_limit_n
NO_BOX = DoorScene(obstacle_mass=0.0)
COMMAND = _core.FRI_COMMAND_STATE  # FRI state COMMAND


@pytest.fixture
def root() -> Path:
    return ROOT


SAMPLE = ROOT / "components" / "samples" / "sample_counter.xml"


@pytest.fixture
def sample() -> Path:
    """The sample deployment of Counter and Adder (components/samples); it Imports their module."""
    return SAMPLE


def figure(text: str) -> None:
    """A measured figure, printed as "[ figure ] ..." (pytest -s shows it); no test asserts a wall-clock timing."""
    print(f"[ figure ] {text}")


def fri_status(d) -> dict:
    return d["FRI"].ports["friStatus"].read()


def sim_status(d) -> dict:
    return d["LWRSim"].ports["simStatus"].read()


def proxy_stats(d) -> dict:
    p = d["FaultProxy"]
    return dict(zip(p.call("stat_names"), np.asarray(p.ports["stats"].read(), dtype=float).ravel()))


class Task:
    """The door task by hand, for tests that step 1 ms at a time to look inside a run: waits for command
    mode, then tick(k) at millisecond k sends what the door task decides, once a task period (10 ms)."""

    def __init__(self, link, settle_s: float = 0.5):
        link.wait_for_command_mode()
        self.link, self.task, self.t0 = link, DoorOpeningTask(StrategyParams(), settle_s=settle_s), link.now()

    def tick(self, k: int) -> None:
        if k % 10 == 0:
            self.link.send(self.task.step(self.link.now() - self.t0, self.link.tool_state()))


def one_line_error(cmd: list[str], message: str) -> None:
    """cmd fails with exit status 2 and one line on stderr containing message, no traceback."""
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, (cmd, r.returncode, r.stderr)
    assert r.stderr.count("\n") == 1, r.stderr
    assert message in r.stderr, (message, r.stderr)
    assert "Traceback" not in r.stderr
