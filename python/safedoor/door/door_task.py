"""One door opening or closing: the strategy (15)-(18) as a task on a Link (safedoor.task.link, safedoor.task.task), in
lockstep (deterministic) or in real time. run_door_opening() is what scripts/open_door.py runs,
run_door_closing() scripts/close_door.py; run_door_phase() runs either on a link that stays open, so that
phases follow one another in one continuous simulation (scripts/door_cycles.py).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable

import numpy as np

from safedoor import interrupts
from safedoor.door.contract import held_force_z
from safedoor.door.held import held_by
from safedoor.task.link import DIAGNOSTICS_LEVELS, Link, RunError, SceneRecording, ToolState, open_link
from safedoor.door.scene import DoorScene
from safedoor.params import check, param
from safedoor.door.strategy import CLOSE, OPEN, DoorOpeningStrategy, StrategyParams, door_normal
from safedoor.task.command import Command
from safedoor.door.summary import EVENTS, DiagnosticsSummary, FriSummary, RunSummary
from safedoor.task.task import PeriodSample, PhaseResult, RunRecorder, StallDetector, Stop, run_task
from safedoor.door.tool import tool_frame

CLOSED_WITHIN_DEG = 1.0  # a closing that ends with the door this near the frame ends "closed"

DRAWER_OPEN_WITHIN_M = 0.02  # an opening of a drawer that ends this near its full travel ends "open"
DRAWER_CLOSED_WITHIN_M = 0.005  # a closing of a drawer that ends this near shut ends "closed"

_DIRECTION_NAMES = {OPEN: "open", CLOSE: "close"}  # summary.json's "direction"

LOG_COLUMNS = ["t_s", "door_angle_deg", "force_x_n", "force_y_n", "force_z_n", "speed_x_mps", "speed_y_mps",
               "speed_z_mps", "cmd_speed_z_mps", "predicate", "drawer_travel_m", "person_force_n"]


@dataclass
class RunOptions:
    scene: DoorScene = field(default_factory=DoorScene)
    params: StrategyParams = field(default_factory=StrategyParams)
    max_time_s: float = param(60.0, "s", "the run ends after this at the latest (stop timeout)", "(0, inf)")
    settle_s: float = param(0.5, "s", "impedance on, no motion, before the motion is ordered (event a)")
    hold_after_s: float = param(0.3, "s", "impedance kept after the stop (event c), for the log")
    stall_s: float = param(2.0, "s", "commanded speed below stall_fraction * v_max this long: a stall")
    stall_fraction: float = param(0.05, "", "of v_max, below which the commanded speed is a standstill")
    realtime: bool = param(False, "", "the emulator in a second process, on the wall clock")
    seed: int = param(0, "", "seeds the emulator's random numbers: the noise of --ft-noise, nothing else (the "
                           "simulation is otherwise deterministic: without --ft-noise the seed changes nothing)",
                           "[-2147483648, 2147483647]")
    # Lockstep only: run door_sim_faults.xml, a UdpFaultProxy between emulator and controller, with these
    # property overrides (safedoor.task.link.LockstepLink).
    faults: dict | None = None
    # Lockstep only: "udp" or "in_process", the datagram link of FRI, LWRSim (and FaultProxy); None: as the
    # deployment file says (door_sim.xml: in_process). Both give the same run, bit for bit.
    link: str | None = None
    # A video's recording (safedoor/video.py): the scene's configuration at the frame rate, in the emulator's
    # deployment; its `seconds` are set to cover max_time_s.
    record_scene: SceneRecording | None = None

    def validate(self) -> "RunOptions":
        self.scene.validate()
        self.params.validate()
        check(self, [
            ("max_time_s", self.max_time_s > 0, "must be > 0"),
            ("settle_s", self.settle_s >= 0, "must be >= 0"),
            ("hold_after_s", self.hold_after_s >= 0, "must be >= 0"),
            ("stall_s", self.stall_s > 0, "must be > 0"),
            ("stall_fraction", 0 < self.stall_fraction < 1, "must be within (0, 1)"),
            ("seed", -2**31 <= self.seed < 2**31,
             f"must be within [{-2**31}, {2**31 - 1}] (the emulator's seed is a 32-bit integer)"),
            ("link", self.link in (None, "udp", "in_process"), "must be 'udp', 'in_process' or None"),
            ("link", self.link is None or not self.realtime,
             "is for lockstep runs (in real time the emulator is another process: UDP)"),
        ])
        return self


@dataclass
class RunResult:
    summary: dict
    log: np.ndarray  # rows of LOG_COLUMNS at the task rate
    events: dict     # "a", "b", "c": times in s, or None
    clock_zero_s: float = 0.0  # t = 0 of the log on the components' clock (a SceneRecorder's time stamps)


class DoorOpeningTask:
    """The paper's task (a safedoor.task.task.Task): hold for settle_s (impedance on, no motion), then the strategy
    until (17) holds or the motion stalls, then hold for hold_after_s. Keeps the events and figures of the
    summary: a (motion ordered), b (the resisting force first above F_0), c (the stop). direction CLOSE
    runs the same strategy pushing the door shut (safedoor.door.strategy); the resisting force is then -F_z."""

    def __init__(self, params: StrategyParams, tool: np.ndarray | None = None, settle_s: float = 0.5,
                 hold_after_s: float = 0.3, stall: StallDetector | None = None, direction: int = OPEN):
        self.params = params.validate()
        self.direction = direction
        self.strategy = DoorOpeningStrategy(self.params, tool=tool_frame() if tool is None else tool,
                                            direction=direction)
        self.settle_s, self.hold_after_s = settle_s, hold_after_s
        self.stall = stall if stall is not None else StallDetector(self.params.v_max_mps)
        self.stop: Stop | None = None    # set hold_after_s after the ending: the phase is over
        self.ending: Stop | None = None  # (17) held, or the motion stalled
        self.events: dict = {"a": None, "b": None, "c": None}
        self.command: Command = self.strategy.hold()  # the last one decided
        self.speed = 0.0  # the commanded speed (18) gives on the last period's force (either law)
        self.predicate = False
        self.peak_force_z_n = -math.inf  # the resisting force's peak at the task rate, while moving
        self.speeds: list[float] = []         # v_z every period
        self.moving_speeds: list[float] = []  # v_z while moving

    def step(self, t: float, tool: ToolState) -> Command:
        p = self.params
        fz = float(tool.wrench[2])
        f = self.strategy.resisting_force(fz)
        force = "F_z" if self.direction == OPEN else "the pushing force -F_z"
        if t < self.settle_s or self.ending is not None:
            command, speed = self.strategy.hold(), 0.0
        else:
            r = self.strategy.step(t, tool.pose, fz)
            command, self.predicate, speed = r.command, r.predicate, r.speed
            if self.events["a"] is None:
                self.events["a"] = t
            if r.predicate:
                self._end(t, r.reason, "door past 90 degrees (N0 . N <= 0)" if r.reason == "angle"
                          else f"{force} {f:.1f} N reached F_l {p.f_limit_n} N")
            self.peak_force_z_n = max(self.peak_force_z_n, f)
            if self.events["b"] is None and f > p.f_brake_n:
                self.events["b"] = t
            self.moving_speeds.append(float(tool.twist[2]))
            if self.stall.update(t, abs(speed)) and self.ending is None:
                self._end(t, "stall", f"stalled: {self.stall.describe()} with {force} {f:.1f} N "
                                      f"({f / p.f_limit_n:.0%} of F_l)")
        if self.ending is not None and t - self.ending.t_s >= self.hold_after_s:
            self.stop = self.ending
        self.speeds.append(float(tool.twist[2]))
        self.command, self.speed = command, speed
        return command

    def _end(self, t: float, reason: str, detail: str) -> None:
        self.ending, self.events["c"] = Stop(reason, detail, t), t

    def log_row(self, s: PeriodSample) -> list[float]:
        """One row of LOG_COLUMNS."""
        return [s.t, s.link.door_angle_deg(), *s.tool.wrench[:3].tolist(), *s.tool.twist[:3].tolist(),
                float(self.speed), float(self.predicate), s.link.drawer_travel_m(), s.link.person_force_n()[0]]


def closed_angle_deg(link: Link, tool: ToolState) -> float:
    """The door's angle to the frame: the emulator's hinge where this process sees it (lockstep), else the
    angle between the tool's z axis and the closed door's normal (the grip is rigid, so the tool turns
    with the door; real time)."""
    angle = link.door_angle_deg()
    if math.isfinite(angle):
        return angle
    cos = float(np.clip(door_normal(tool.pose) @ np.array(DoorScene.CLOSED_NORMAL), -1.0, 1.0))
    return math.degrees(math.acos(cos))


def _shown_angle(s: PeriodSample) -> str:
    """The door's angle for a progress line: the simulator's hinge (lockstep), else from the tool's pose (real
    time: the hinge is the other process's), which is the tool's from the first command on (it carries the
    tool frame); before that, "-"."""
    hinge = s.link.door_angle_deg()
    if math.isfinite(hinge):
        return f"{hinge:6.1f}"
    return f"{closed_angle_deg(s.link, s.tool):6.1f}" if s.k > 0 else "     -"


def _finite(v) -> float | None:
    return float(v) if v is not None and math.isfinite(v) else None


def _count_since(now: dict, then: dict, key: str) -> int | None:
    """An FRI counter's increase since then (its value if then had none)."""
    return int(now.get(key, 0)) - int((then or {}).get(key, 0)) if now else None


def resisting_force_1ms(diag: dict, direction: int) -> float | None:
    """The peak of the force that resists the motion over every 1 ms sample Diagnostics saw since its peaks
    were reset: F_z for an opening (the pull), -F_z for a closing (the push); None without a record."""
    if not diag:
        return None
    return _finite(diag.get("peak_force_z_n")) if direction == OPEN else _finite(-diag.get("min_force_z_n", math.nan))


def run_door_phase(link: Link, opts: RunOptions, direction: int = OPEN, progress: Callable[[str], None] | None = None,
                   on_row: Callable[[list[float]], None] | None = None,
                   observers: Iterable[Callable[[PeriodSample], None]] = ()) -> RunResult:
    """One opening (OPEN) or closing (CLOSE) on a link in command mode, which is left open and holding: the
    arm stays impedance-controlled with the spring as the phase left it, and the next phase starts from
    there (D does not jump). The summary's door angle is the emulator's now (NaN in real time: the caller
    has it after link.close()). A closing that ends by force or stall with the door within
    CLOSED_WITHIN_DEG of the frame ends "closed"."""
    p = opts.validate().params
    wall0 = time.monotonic()
    link.reset_diagnostics_peaks()  # the 1 ms peaks of this phase alone, not of the phases before it
    fri0 = link.fri_status()  # its packet counters count from the link's start: this phase's are the difference
    task = DoorOpeningTask(p, settle_s=opts.settle_s, hold_after_s=opts.hold_after_s,
                           stall=StallDetector(p.v_max_mps, opts.stall_fraction, opts.stall_s), direction=direction)
    recorder = RunRecorder(LOG_COLUMNS, task.log_row, on_row)
    link.reset_person_peak()
    last: dict = {}  # the phase's last period
    watchers = [recorder, *observers, lambda s: last.update(sample=s), *_progress_lines(task, progress)]
    phase = run_task(link, task, p.period_s, opts.max_time_s, watchers)
    log = recorder.log()
    stop = _door_stop(link, opts, direction, task, phase.stop, last.get("sample"), log)
    summary = _phase_summary(link, opts, direction, stop, task, phase, log, fri0, wall0)
    return RunResult(summary.as_dict(), log, task.events, clock_zero_s=link.clock_origin_s + phase.t_start)


def _progress_lines(task: DoorOpeningTask, progress: Callable[[str], None] | None) -> list:
    """An observer that gives progress a line every 50 periods (none without progress)."""
    if not progress:
        return []
    return [lambda s: s.k % 50 == 0 and progress(
        f"t {s.t:6.2f} s  door {_shown_angle(s)} deg  F_z {float(s.tool.wrench[2]):6.2f} N  "
        f"v_z {task.speed:.4f} m/s")]


def _door_stop(link: Link, opts: RunOptions, direction: int, task: DoorOpeningTask, stop: Stop,
               last: PeriodSample | None, log: np.ndarray) -> Stop:
    """Why the phase ended, in the door's words: the task's own ending when the time ran out while holding
    after it; "closed" for a closing on the frame; "open" for a drawer at the end of its travel; and what
    held the door when it stopped on force or stall."""
    if stop.reason == "timeout":  # the stop came, but the time ran out while holding after it
        stop = task.ending or Stop("timeout", f"--max-time {opts.max_time_s} s reached")
    if direction == CLOSE and last is not None:
        stop = _closed_on_frame(link, opts.scene, stop, last.tool)
    if direction == OPEN and opts.scene.kind == "drawer":
        stop = drawer_open(stop, link.drawer_travel_m(), opts.scene)
    return _held(link, opts, direction, stop, log)


def _closed_on_frame(link: Link, scene: DoorScene, stop: Stop, tool: ToolState) -> Stop:
    """A closing that stopped on force or stall on the frame (the door within CLOSED_WITHIN_DEG, a drawer
    within DRAWER_CLOSED_WITHIN_M of shut) ends "closed"."""
    if stop.reason not in ("force", "stall"):
        return stop
    if scene.kind == "drawer":
        out = link.drawer_travel_m()
        if abs(out) <= DRAWER_CLOSED_WITHIN_M:
            return Stop("closed", f"drawer {1e3 * out:.1f} mm out, on the frame: {stop.detail}", stop.t_s)
        return stop
    angle = closed_angle_deg(link, tool)
    if abs(angle) <= CLOSED_WITHIN_DEG:
        return Stop("closed", f"door at {angle:.2f} deg, on the frame: {stop.detail}", stop.t_s)
    return stop


def _held(link: Link, opts: RunOptions, direction: int, stop: Stop, log: np.ndarray) -> Stop:
    """A stop on force or stall says what held the door: a person pressing on it first, else on an opening
    door what safedoor.door.held.held_by finds (a stop, a catch, ...)."""
    if stop.reason not in ("force", "stall"):
        return stop
    on_person = link.person_force_n()[0] if opts.scene.person != "none" else 0.0
    if on_person > 0:
        return Stop(stop.reason, f"{stop.detail}; held by the {opts.scene.person} ({on_person:.1f} N on it)", stop.t_s)
    if direction == OPEN and opts.scene.kind != "drawer":
        reached = float(np.nanmax(log[:, 1])) if len(log) and np.isfinite(log[:, 1]).any() else None
        holder = held_by(opts.scene, opts.params.f_limit_n, reached)
        if holder:
            return Stop(stop.reason, f"{stop.detail}; held by {holder}", stop.t_s)
    return stop


def _phase_summary(link: Link, opts: RunOptions, direction: int, stop: Stop, task: DoorOpeningTask,
                   phase: PhaseResult, log: np.ndarray, fri0: dict, wall0: float) -> RunSummary:
    """The phase's RunSummary: its stop, the angles and the task-rate figures of its log, the 1 ms peaks of
    Diagnostics, the FRI counters since fri0 and the drawer's and person's figures."""
    diag, fri = link.diagnostics(), link.fri_status()
    final_angle = link.door_angle_deg()
    angles = log[:, 1] if len(log) else np.array([final_angle])
    seen = np.isfinite(angles).any()
    speeds, moving = task.speeds, task.moving_speeds
    travel, max_travel = _drawer_travel(link, opts.scene, log)
    return RunSummary(
        direction=_DIRECTION_NAMES[direction], stop_reason=stop.reason, stop_detail=stop.detail,
        door_angle_deg=final_angle,
        max_door_angle_deg=float(np.nanmax(angles)) if seen else final_angle,
        min_door_angle_deg=float(np.nanmin(angles)) if seen else final_angle,
        peak_force_z_n=task.peak_force_z_n if task.peak_force_z_n > -math.inf else 0.0,
        peak_force_z_1ms_n=resisting_force_1ms(diag, direction),
        peak_force_1ms_n=_finite(diag.get("peak_force_n")),  # |F| at 1 ms
        max_speed_z_mps=float(np.max(np.abs(speeds))) if speeds else 0.0,
        mean_speed_z_mps=float(np.mean(moving)) if moving else 0.0,
        peak_speed_z_1ms_mps=_finite(diag.get("peak_speed_z_mps")),
        duration_s=link.now() - phase.t_start, wall_s=time.monotonic() - wall0,
        held_force_z_n=held_force_z(log, LOG_COLUMNS, task.events["c"]), events=task.events,
        door=opts.scene.keys(),
        diagnostics=DiagnosticsSummary(DIAGNOSTICS_LEVELS[phase.worst_diagnostics[0]], phase.worst_diagnostics[1]),
        fri=FriSummary(link.quality_name(phase.min_fri_quality), _count_since(fri, fri0, "missed"),
                       _count_since(fri, fri0, "rejected")),
        drawer_travel_m=travel, max_drawer_travel_m=max_travel, person=_person(link, opts.scene, log),
        v_max_mps=opts.params.v_max_mps, f_limit_n=opts.params.f_limit_n)


def drawer_open(stop: Stop, travel_m: float, scene: DoorScene) -> Stop:
    """What "open" means for a drawer: the pull (17) ended by force or stall with the drawer within
    DRAWER_OPEN_WITHIN_M of its full travel, at its end, gives stop_reason "open"; short of it (a stop at
    blocked_at_m, a drawer too stiff to pull) the reason stays "force" or "stall", with where it was held."""
    if stop.reason not in ("force", "stall") or not math.isfinite(travel_m):
        return stop
    if travel_m >= scene.travel - DRAWER_OPEN_WITHIN_M:
        return Stop("open", f"drawer {travel_m:.3f} m out of its {scene.travel:g} m travel, at its end: "
                            f"{stop.detail}", stop.t_s)
    return Stop(stop.reason, f"drawer held {travel_m:.3f} m out of its {scene.travel:g} m travel: {stop.detail}",
                stop.t_s)


def _drawer_travel(link: Link, scene: DoorScene, log: np.ndarray) -> tuple[float | None, float | None]:
    """A drawer's travel at the end and its largest in the log (None, None: not a drawer)."""
    if scene.kind != "drawer":
        return None, None
    travel = log[:, LOG_COLUMNS.index("drawer_travel_m")] if len(log) else np.array([link.drawer_travel_m()])
    return link.drawer_travel_m(), float(np.nanmax(travel)) if np.isfinite(travel).any() else float("nan")


def _person(link: Link, scene: DoorScene, log: np.ndarray) -> dict | None:
    """The summary's person block (safedoor.door.person.person_block; None without a person)."""
    from safedoor.door.person import person_block

    if scene.person == "none":
        return None
    t = log[:, 0] if len(log) else np.zeros(0)
    force = log[:, LOG_COLUMNS.index("person_force_n")] if len(log) else np.zeros(0)
    return person_block(scene.person, link.person_force_n()[1], t, force)


def run_door(opts: RunOptions, direction: int = OPEN, progress: Callable[[str], None] | None = None,
             on_row: Callable[[list[float]], None] | None = None, link: Link | None = None,
             observers: Iterable[Callable[[PeriodSample], None]] = ()) -> RunResult:
    """Open or close the door once on a link of its own (or on ``link``), which is closed at the end; returns
    the summary (the fields of the command-line contract), the log and events.

    ``on_row`` gets each log row (LOG_COLUMNS) as it is taken, so that a log can be written as the run goes;
    ``progress`` a line every 50 periods; ``observers`` (a Sampler, say) each period as run_task gives it.
    ``link``: run on this link instead of opening one for opts (opts.scene, seed, realtime and faults are
    then the link's business)."""
    opts.validate()
    with interrupts.deferred():  # a signal during the set-up ends the run at its first period
        result = _run_door(opts, direction, progress, on_row, link, observers)
    return result


def _run_door(opts: RunOptions, direction: int, progress, on_row, link: Link | None, observers) -> RunResult:
    wall0 = time.monotonic()
    if link is None:
        record = opts.record_scene
        if record is not None:  # the run, the set-up before it and a margin
            record = SceneRecording(record.path, record.period_s, seconds=opts.max_time_s + 120.0)
        link = open_link(opts.scene, opts.seed, opts.realtime, opts.faults, opts.link, record)
    try:
        link.wait_for_command_mode()
        result = run_door_phase(link, opts, direction, progress, on_row, observers)
    except RunError as e:
        summary = RunSummary.failed(_DIRECTION_NAMES[direction], str(e), opts.scene.keys(), opts.scene.kind == "drawer",
                                    opts.params.v_max_mps, opts.params.f_limit_n)
        result = RunResult(summary.as_dict(), np.zeros((0, len(LOG_COLUMNS))), dict.fromkeys(EVENTS))
    finally:
        link.close()
    s = result.summary
    s["door_angle_deg"] = link.final_door_angle_deg()
    if not np.isfinite(s["max_door_angle_deg"]):
        s["max_door_angle_deg"] = s["min_door_angle_deg"] = s["door_angle_deg"]
    s["wall_s"] = time.monotonic() - wall0
    return result


def run_door_opening(opts: RunOptions, progress: Callable[[str], None] | None = None,
                     on_row: Callable[[list[float]], None] | None = None, link: Link | None = None,
                     observers: Iterable[Callable[[PeriodSample], None]] = ()) -> RunResult:
    """Open the door once (run_door with OPEN)."""
    return run_door(opts, OPEN, progress, on_row, link, observers)


def run_door_closing(opts: RunOptions, progress: Callable[[str], None] | None = None,
                     on_row: Callable[[list[float]], None] | None = None, link: Link | None = None,
                     observers: Iterable[Callable[[PeriodSample], None]] = ()) -> RunResult:
    """Close the door once (run_door with CLOSE): from opts.scene.start_angle to the frame."""
    return run_door(opts, CLOSE, progress, on_row, link, observers)
