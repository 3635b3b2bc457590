"""The benchmarks keep working: each runs very briefly and prints its figures. No timing is asserted (the
figures are in docs/benchmarks.md, measured by `make bench`); a benchmark whose prerequisite is not built
is skipped, saying which."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import safedoor
from conftest import ROOT

BIN_DIR = Path(os.environ.get("SAFEDOOR_BENCH_BIN_DIR", ROOT / "build" / "bench"))
ENV = dict(os.environ, SAFEDOOR_SOURCE_DIR=str(ROOT), SAFEDOOR_BENCH_BIN_DIR=str(BIN_DIR))


def binary(name: str) -> Path:
    path = BIN_DIR / name
    if not path.exists():
        pytest.skip(f"{path} is not built (bench/CMakeLists.txt)")
    return path


def needs_emulator() -> None:
    if "LWRSim" not in safedoor.component_types():
        pytest.skip("the emulator component LWRSim is not built into safedoor._core")


def run(argv: list, tmp_path: Path, timeout_s: float = 120) -> tuple[str, dict]:
    out = tmp_path / "figures.json"
    r = subprocess.run([str(a) for a in argv] + ["--json", str(out)], cwd=ROOT, env=ENV, capture_output=True,
                       text=True, timeout=timeout_s)
    assert r.returncode == 0, r.stdout + r.stderr
    print(r.stdout)
    return r.stdout, json.loads(out.read_text())


def python_bench(script: str, *args: str) -> list:
    binary("bench_bare_mujoco")  # bench_lockstep runs it; bench_realtime runs bench_wakeup beside it
    needs_emulator()
    return [sys.executable, ROOT / "bench" / script, *args]


# Each benchmark, briefly: its name in run_all.py (and the report) -> the command.
BRIEF = {
    "controller": lambda: [binary("bench_controller_cycle"), "--cycles", "300"],
    "scaling": lambda: [binary("bench_scaling"), "--cycles", "200", "--load-sizes", "100,200"],
    "bare": lambda: [binary("bench_bare_mujoco"), "--seconds", "0.05"],
    "lockstep": lambda: python_bench("bench_lockstep.py", "--max-time", "1", "--repeat", "1"),
    # About 3 s: start-up, the KRC's 100-cycle quality warm-up, 1 s in command mode; no busy-core run.
    "realtime": lambda: python_bench("bench_realtime.py", "--seconds", "1", "--no-stress"),
    "video": lambda: python_bench("bench_video.py", "--repeat", "1", "--max-time", "0.5", "--video-size", "64x36"),
}


@pytest.fixture(scope="module")
def runs() -> dict:
    """name -> (command, printed text, figures) of the brief runs so far in this module."""
    return {}


def brief(name: str, runs: dict, tmp_path: Path) -> tuple[str, dict]:
    if name not in runs:
        argv = BRIEF[name]()
        runs[name] = (" ".join(map(str, argv)), *run(argv, tmp_path, timeout_s=60 if name == "realtime" else 120))
    return runs[name][1:]


def test_controller_cycle_benchmark_prints_cycle_time_and_allocations(tmp_path, runs):
    text, fig = brief("controller", runs, tmp_path)
    assert "cycle time" in text and "heap allocations" in text
    assert fig["right_answers"] == fig["total_cycles"]


def test_scaling_benchmark_prints_cost_per_component_and_per_connection(tmp_path, runs):
    text, fig = brief("scaling", runs, tmp_path)
    assert "per component-cycle" in text and "per connection-write" in text
    assert len(fig["chain_ns"]) == len(fig["sizes"]) == 7


def test_bare_mujoco_benchmark_prints_the_floor_and_the_model_profile(tmp_path, runs):
    text, fig = brief("bare", runs, tmp_path)
    assert "per step" in text and "stage timers" in text and "model variants" in text
    assert fig["steps"] == 100 and fig["variants"]


def test_wakeup_benchmark_prints_the_platform_latency(tmp_path):
    text, _ = run([binary("bench_wakeup"), "--seconds", "0.2"], tmp_path)
    assert "wake-up latency" in text


def test_lockstep_benchmark_compares_the_stack_with_bare_physics(tmp_path, runs):
    text, fig = brief("lockstep", runs, tmp_path)
    assert "real-time factor" in text and "stack / bare" in text
    assert fig["sim_s"] > 1.0


def test_realtime_benchmark_reports_the_link_statistics(tmp_path, runs):
    text, fig = brief("realtime", runs, tmp_path)
    assert "quality min" in text and "miss_counter" in text
    assert fig["idle"]["received"] > 0


def test_video_benchmark_prints_ms_per_frame_and_the_run_times(tmp_path, runs):
    text, fig = brief("video", runs, tmp_path)
    assert "ms a frame" in text and "without --video" in text
    assert fig["frames"] > 0 and fig["ms_per_frame"] > 0


def test_the_report_is_written_from_the_figures(tmp_path, runs):
    sys.path.insert(0, str(ROOT / "bench"))
    from report import targets, write_report
    from run_all import machine

    figures = {name: brief(name, runs, tmp_path) for name in BRIEF}
    results = {name: fig for name, (_, fig) in figures.items()}
    md = write_report(machine(), {name: runs[name][0] for name in BRIEF}, {n: t for n, (t, _) in figures.items()},
                      results)
    (tmp_path / "benchmarks.md").write_text(md)
    print(md)
    for name, measured, target, ok in targets(results):
        assert f"| {name} | {measured} | {target} | {'met' if ok else '**missed**'} |" in md
    c = results["controller"]
    assert f"allocated {c['allocations']:.0f} times in {c['total_cycles']:.0f} cycles" in md


def test_the_reports_readings_follow_the_figures():
    sys.path.insert(0, str(ROOT / "bench"))
    from report import busy_reading, settings_reading

    as_built_cheapest = {"solver PGS": 272, "solver CG": 68, "elliptic friction cones": 23, "no floor plane": 0}
    assert settings_reading(as_built_cheapest) == ("Newton is cheaper than PGS and CG, pyramidal cones cheaper than "
                                                    "elliptic ones. No variant is cheaper than the model as built by "
                                                    "more than the noise.")
    pgs_wins = {"solver PGS": -12, "solver CG": 3, "elliptic friction cones": -8}
    assert settings_reading(pgs_wins) == ("Newton is not cheaper than PGS or CG here, elliptic cones cost -8 % "
                                           "(within the noise or cheaper). Cheaper than the model as built: solver PGS "
                                           "(-12 %), elliptic friction cones (-8 %).")
    idle = {"miss_counter": 3, "steal_s": 0.1, "wakeup": {"over_500us": 2}}
    assert busy_reading(idle, dict(idle), True) == "The busy loop added no misses."
    worse = {"miss_counter": 30, "steal_s": 0.5, "wakeup": {"over_500us": 20}}
    assert busy_reading(idle, worse, True).endswith("the busy core costs this virtual machine CPU time at the host.")
    assert busy_reading(idle, worse, False) == "The busy loop added misses."


def test_the_floor_and_lockstep_readings_follow_the_figures():
    sys.path.insert(0, str(ROOT / "bench"))
    from report import floor_reading, lockstep_reading

    b = {"us_per_step": 10.0, "variants": [{"name": "every pair tested (the scene before 15)", "us_per_step": 12.5}]}
    assert floor_reading(b) == "As built it costs 10.00 µs per step, the old scene 12.50 µs: 20 % less."
    assert floor_reading({"us_per_step": 10.0, "variants": []}).startswith("The old scene was not measured")
    over = {"bare": {"us_per_step": 10.0}, "loop_us_per_cycle": 26.0,
            "per_cycle_us": {"LWRSim": 22.0, "FRI": 3.0, "Diagnostics": 0.1}}
    head, missed = lockstep_reading(over).split("\n\n")
    assert head == (
        "The stack spends 6.0 µs per cycle beyond the floor's 20.0 µs: the emulator's own work 2.0 µs, the controller "
        "3.0 µs, the executor and the Python task loop 0.9 µs. A ratio of 1.15 leaves 3.0 µs for all of it: the "
        "controller alone (the paper's trajectory generator and Cartesian impedance law, section 1) takes 100% of that.")
    # 26 us a cycle: a real-time factor of 38.5 meets 28; stack / bare 1.30 misses 1.15, its cause and remedies follow
    # from bench/instruction_counts.json.
    assert missed.startswith("Missed: stack / bare 1.30 misses 1.15 by 3.0 µs per cycle. By instructions")
    assert "the external-wrench estimate" in missed and "What would remove more:" in missed and "real-time" not in missed
    slow = dict(over, loop_us_per_cycle=40.0, ratio=2.0, rtf_loop=25.0)
    assert lockstep_reading(slow).split("\n\n")[1].startswith(
        "Missed: the real-time factor 25.0 misses 28 by 4.3 µs per cycle and stack / bare 2.00 misses 1.15")
    within = dict(over, loop_us_per_cycle=22.5, per_cycle_us={"LWRSim": 21.0, "FRI": 1.0})
    assert lockstep_reading(within).endswith("That is within the 3.0 µs that a ratio of 1.15 leaves.")
