"""The door scripts' exit statuses (safedoor/cli/exit_status.py, docs/outputs.md) and what SIGINT and SIGTERM
leave behind: one line, status 130, summary.json with stop "interrupted", log.csv complete to the last
period, and no video under its final name unless it is whole. Short lockstep runs only."""
import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import ROOT
from safedoor.cli import exit_status
from safedoor.cli.door_options import run_one_phase
from safedoor.door.door_task import LOG_COLUMNS, RunOptions, RunResult
from safedoor.door.summary import RunSummary

OPEN_DOOR = ROOT / "scripts" / "open_door.py"


def open_door(*args):
    return subprocess.run([sys.executable, str(OPEN_DOOR), *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def test_each_stop_reason_has_its_status():
    assert [exit_status.of_stop(r) for r in ("angle", "closed", "force", "stall", "timeout", "error",
                                             "interrupted", "something new")] == [0, 0, 3, 3, 4, 1, 130, 1]
    assert exit_status.worst([0, 3, 4]) == 4 and exit_status.worst([0, 0]) == 0
    assert exit_status.worst([4, 1, 3]) == 1 and exit_status.worst([1, 130]) == 130
    assert len({s for s, _ in exit_status.TABLE}) == len(exit_status.TABLE) == 6


def test_a_run_that_times_out_is_not_a_success():
    r = open_door("--max-time", 0.6)
    assert r.returncode == exit_status.TIMEOUT, r.stderr
    assert "stop: timeout" in r.stdout


def test_a_blocked_door_stops_safely_short():
    r = open_door("--blocked-at", 8, "--obstacle-mass", 0)
    assert r.returncode == exit_status.STOPPED_SHORT, r.stdout + r.stderr
    assert "stop: stall" in r.stdout or "stop: force" in r.stdout


def test_a_run_that_ends_in_error_exits_1(capsys):
    """The status a run's error gives, through the scripts' own path (a run that reports an error)."""
    def failing_run(opts, progress, on_row):
        summary = RunSummary.failed("open", "the KRC left command mode", opts.scene.keys(), False,
                                    opts.params.v_max_mps, opts.params.f_limit_n)
        return RunResult(summary.as_dict(), np.zeros((0, len(LOG_COLUMNS))), {})

    class Args:
        out, params = None, None

    assert run_one_phase("open_door.py", Args(), RunOptions(), None, failing_run, "x") == exit_status.ERROR
    assert "stop: error (the KRC left command mode)" in capsys.readouterr().out


def start(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(OPEN_DOOR), *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_the_run_ends_it_in_one_line_with_its_records_whole(tmp_path, sig):
    out = tmp_path / "run"
    p = start("--out", out)
    for _ in range(3):  # progress lines at t 0, 0.5 and 1 s: the run is under way
        line = p.stderr.readline()
        assert line.startswith("t "), line
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == exit_status.INTERRUPTED, stderr
    assert "Traceback" not in stderr and stdout == ""
    last = stderr.strip().splitlines()[-1]
    assert last.startswith(f"open_door.py: interrupted by {sig.name} at t "), stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["stop_reason"] == "interrupted" and s["stop_detail"] == f"{sig.name} received"
    log = np.loadtxt(out / "log.csv", delimiter=",", skiprows=1, ndmin=2)
    period = s["params"]["period"]
    assert log[-1, 0] == pytest.approx(s["duration_s"], abs=1e-9)  # to the last period
    assert len(log) == round(s["duration_s"] / period) + 1
    assert np.allclose(np.diff(log[:, 0]), period)
    assert 1.0 <= s["duration_s"] < 20.0  # it stopped on the signal, not at the door's 90 deg


def test_a_signal_while_rendering_leaves_no_video_under_its_name(tmp_path):
    video = tmp_path / "door.mp4"
    partial = tmp_path / ".door.partial.mp4"
    p = start("--max-time", 4, "--out", tmp_path / "run", "--video", video, "--video-size", "320x180",
              "--still", tmp_path / "door.png")
    t_end = time.monotonic() + 120
    while not partial.exists():  # ffmpeg has begun writing it: the rendering is under way
        assert p.poll() is None and time.monotonic() < t_end, p.stderr.read() if p.poll() is not None else ""
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == exit_status.INTERRUPTED, stderr
    assert stderr.strip().splitlines()[-1].startswith("open_door.py: interrupted by SIGINT"), stderr
    assert "Traceback" not in stderr
    assert not video.exists() and not partial.exists() and not (tmp_path / "door.png").exists()
    assert sorted(f.name for f in tmp_path.iterdir()) == ["run"]
    # the run itself had ended (by its --max-time) and its records were written before the rendering
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["stop_reason"] == "timeout"
