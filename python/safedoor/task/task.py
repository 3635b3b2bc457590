"""A task on a Link: the loop that runs it one task period at a time, a stall detector and a run recorder
(docs/task-api.md). run_task() runs one phase; call it again on the same link for the next phase."""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from safedoor import interrupts
from safedoor.task.link import BEST_QUALITY, DIAGNOSTICS_ERROR, Link, RunError, ToolState
from safedoor.task.command import Command


@dataclass
class Stop:
    """Why a phase ended: "timeout", "error" (the link broke, Diagnostics reported an error), "interrupted"
    (SIGINT or SIGTERM, safedoor.interrupts), or the task's own reason ("angle", "force", "stall", ...), with
    what a reader needs to know."""

    reason: str
    detail: str
    t_s: float | None = None  # phase time of the stop, if the task knows it


class Task(Protocol):
    """What run_task drives. step() decides one period's command (None: send nothing this period);
    once the task is done it sets ``stop``, and the phase ends after that period."""

    stop: Stop | None

    def step(self, t: float, tool: ToolState) -> Command | None: ...


@dataclass
class PeriodSample:
    """One task period as the observers of run_task see it, after the command went out."""

    k: int                   # period index in this phase
    t: float                 # s since the phase began
    time_s: float            # the link's clock (continuous over phases)
    tool: ToolState          # what the task read
    command: Command | None  # what it sent
    link: Link


@dataclass
class PhaseResult:
    stop: Stop
    t_start: float        # the link's clock at the phase's first period
    periods: int
    min_fri_quality: int  # the lowest FRI link quality seen: 0 UNACCEPTABLE .. 3 PERFECT
    worst_diagnostics: tuple[int, str] = (0, "OK")  # Diagnostics' worst level seen (0 OK, 1 WARN, 2 ERROR), its first message


def run_task(link: Link, task: Task, period_s: float, max_time_s: float,
             observers: Iterable[Callable[[PeriodSample], None]] = ()) -> PhaseResult:
    """Every period_s: read the tool, task.step(), send, tell the observers; until the task stops, the
    link breaks or Diagnostics reports an error (reason "error"), a signal asks to stop ("interrupted",
    safedoor.interrupts), or max_time_s has passed ("timeout"); Diagnostics' worst level on the way is kept
    (a WARN does not stop the phase). The phase ends at its last period, without advancing: the link is left
    as it is, in command mode, holding what was last sent, and the next phase's first period is at that same
    instant."""
    observers = list(observers)
    t_start = link.now()
    with interrupts.deferred():  # a signal ends the phase at a period's end
        return _run_periods(link, task, period_s, max_time_s, observers, t_start)


def _run_periods(link: Link, task: Task, period_s: float, max_time_s: float,
                 observers: list[Callable[[PeriodSample], None]], t_start: float) -> PhaseResult:
    min_quality, k = BEST_QUALITY, 0
    worst = (0, "OK")
    try:
        while True:
            t = link.now() - t_start
            tool = link.tool_state()
            command = task.step(t, tool)
            if command is not None:
                link.send(command)
            sample = PeriodSample(k, t, link.now(), tool, command, link)
            for observe in observers:
                observe(sample)
            quality = link.fri_quality()
            min_quality = min(min_quality, int(quality)) if quality is not None else min_quality
            level, message = link.diagnostics_finding()
            if level > worst[0]:
                worst = (level, message)
            if level >= DIAGNOSTICS_ERROR:
                stop = Stop("error", message, t)
                break
            if task.stop is not None:
                stop = task.stop
                break
            if interrupts.requested():  # SIGINT or SIGTERM (safedoor.interrupts): end here, the records whole
                stop = Stop("interrupted", f"{interrupts.requested()} received", t)
                break
            if t >= max_time_s:
                stop = Stop("timeout", f"max_time_s {max_time_s} s reached", t)
                break
            link.advance(period_s)
            k += 1
    except RunError as e:
        stop = Stop("error", str(e))
    return PhaseResult(stop, t_start, k + 1, min_quality, worst)


class StallDetector:
    """A motion that has come to a standstill: the commanded speed below fraction * v_max for hold_s.
    (18) against an immovable obstacle approaches F_l only exponentially, so (17) alone never ends it."""

    def __init__(self, v_max: float, fraction: float = 0.05, hold_s: float = 2.0):
        self.v_max, self.fraction, self.hold_s = v_max, fraction, hold_s
        self.since: float | None = None

    def update(self, t: float, commanded_speed: float) -> bool:
        """True once the speed has been below the threshold for hold_s (up to and including t)."""
        if commanded_speed < self.fraction * self.v_max:
            self.since = t if self.since is None else self.since
            return t - self.since >= self.hold_s
        self.since = None
        return False

    def describe(self) -> str:
        return f"commanded speed below {self.fraction:.0%} of v_max for {self.hold_s} s"


class Sampler:
    """An observer of run_task: sample(s) at the first period, then at the first period of each further
    interval_s of the link's clock (a video's frames, say); ``samples`` fills with (time_s, value)."""

    def __init__(self, interval_s: float, sample: Callable[[PeriodSample], Any]):
        if not interval_s > 0:
            raise ValueError(f"interval_s = {interval_s:g}: must be > 0")
        self.interval_s, self._sample = interval_s, sample
        self.samples: list[tuple[float, Any]] = []
        self._due: float | None = None

    def __call__(self, s: PeriodSample) -> None:
        if self._due is not None and s.time_s < self._due - 1e-9:
            return
        self.samples.append((s.time_s, self._sample(s)))
        self._due = s.time_s if self._due is None else self._due
        while self._due <= s.time_s + 1e-9:  # the next due time after this one (a late period skips)
            self._due += self.interval_s


class RunRecorder:
    """An observer of run_task: one row of ``columns`` per period from row(sample), passed to on_row as it
    is taken; every() adds samples at an interval of their own. One recorder may observe several phases:
    the rows go on."""

    def __init__(self, columns: Sequence[str], row: Callable[[PeriodSample], Sequence[float]],
                 on_row: Callable[[list[float]], None] | None = None):
        self.columns, self._row, self._on_row = list(columns), row, on_row
        self.rows: list[list[float]] = []
        self._samplers: list[Sampler] = []

    def every(self, interval_s: float, sample: Callable[[PeriodSample], Any]) -> list[tuple[float, Any]]:
        """A Sampler taken along with the rows; returns its list of (time_s, value)."""
        self._samplers.append(Sampler(interval_s, sample))
        return self._samplers[-1].samples

    def __call__(self, s: PeriodSample) -> None:
        row = [float(v) for v in self._row(s)]
        if len(row) != len(self.columns):
            raise ValueError(f"RunRecorder: a row of {len(row)} values for {len(self.columns)} columns")
        self.rows.append(row)
        if self._on_row:
            self._on_row(row)
        for sampler in self._samplers:
            sampler(s)

    def log(self) -> np.ndarray:
        """The rows so far, one per period (shape: periods x columns)."""
        return np.array(self.rows) if self.rows else np.zeros((0, len(self.columns)))
