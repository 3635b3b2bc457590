"""The force at a rigid stop (docs/impedance-selection.md, "The force at a rigid stop"): a lockstep opening
traced every 1 ms, what its trace says about the impact, and the formula that predicts the peaks.

While the tool moves at v the spring holds F_s = K (D - x) = F_door + B v + F_arm (the door's resistance, the
damper's share and the arm's own joint friction). At the stop the tool's velocity falls as the stop and the
grip decelerate it, x_dot = v phi(t) with phi = (1 + w t) e^(-w t) (w: the stop's rate, identified from the
trace), and the force the tool exerts is

    F(t) = F_door + (F_s - F_door) (1 - phi) + m v w^2 t e^(-w t) + K (dD(t) - dx(t))

the damper's (and the friction's) share passing to the spring as the tool stops, the arm's effective mass m
decelerated through the grip, and the spring's lead growing by what D advances, dD, less what the tool still
travels, dx = v (2 / w - (t + 2 / w) e^(-w t)). D advances at the speed in force until the task's next period
(the paper's law) and then at (18) of the force sampled there, zero once it is at F_l; under the stop law
"bounded" the trajectory generator evaluates (18) every 1 ms and gives up the force above F_l.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from safedoor.door.scene import DoorScene
from safedoor.task.link import LockstepLink

TRACE_COLUMNS = ["t_s", "force_z_n", "speed_z_mps", "door_angle_deg", "spring_z_n"]


class TracingLink(LockstepLink):
    """A lockstep link that keeps, every 1 ms cycle, the tool's F_z and v_z, the door's angle and the spring's
    force K (D - x) along z (the set-point D seen from the measured tool pose, times K)."""

    def __init__(self, scene: DoorScene | None = None, seed: int = 0):
        super().__init__(scene, seed)
        self.rows: list[list[float]] = []

    def advance(self, dt: float) -> None:
        for _ in range(max(1, int(round(dt / 0.001)))):
            self.deployment.step(0.001)
            tool = self.tool_state()
            sp = self._port("TrajectoryGenerator", "setpoint").read()
            lead = (np.linalg.inv(tool.pose) @ np.asarray(sp["desired"]))[2, 3] if sp else math.nan
            k = float(np.asarray(sp["stiffness"]).ravel()[2]) if sp else math.nan
            self.rows.append([self.now(), float(tool.wrench[2]), float(tool.twist[2]), self.door_angle_deg(), k * lead])

    def trace(self) -> np.ndarray:
        return np.array(self.rows).reshape(-1, len(TRACE_COLUMNS))


@dataclass
class Impact:
    """What a 1 ms trace says about the stop: the state just before it and the peaks after it."""

    t_s: float            # the first cycle of the impact (the force's jump)
    speed_mps: float      # v, the tool's speed just before
    door_force_n: float   # F_door, F_z just before
    spring_force_n: float  # F_s = K (D - x) just before
    peak_1ms_n: float     # the largest F_z within 0.2 s after it
    decay_rate_per_s: float  # w, fitted to the tool's speed after it: v (1 + w t) e^(-w t)


def find_impact(trace: np.ndarray, window_s: float = 0.2) -> Impact | None:
    """The impact in a trace (TRACE_COLUMNS): the first cycle whose force jumps by more than 2 N (a stop
    decelerates the arm within one cycle); None without one."""
    t, f, v = trace[:, 0], trace[:, 1], trace[:, 2]
    jumps = np.nonzero(np.diff(f) > 2.0)[0]
    if not len(jumps):
        return None
    i = int(jumps[0])  # the last cycle before the impact
    after = (t > t[i]) & (t <= t[i] + window_s)
    return Impact(float(t[i + 1]), float(v[i]), float(f[i]), float(trace[i, 4]), float(f[after].max()),
                  fit_decay(t[i:] - t[i], v[i:] / v[i]))


def fit_decay(t: np.ndarray, phi: np.ndarray) -> float:
    """w of phi = (1 + w t) e^(-w t) fitted (least squares, over the speed's fall to 10 %)."""
    n = int(np.argmax(phi < 0.1)) or len(phi)
    rates = np.linspace(20.0, 600.0, 581)
    err = [float(np.sum(((1 + w * t[:n]) * np.exp(-w * t[:n]) - phi[:n]) ** 2)) for w in rates]
    return float(rates[int(np.argmin(err))])


def identified_mass(trace: np.ndarray, impact: Impact, damping: float, cycles: int = 15) -> float:
    """The mass the grip decelerates, from the trace: (F_z - (K (D - x) - B v)) / -a over the impact's first
    cycles (the force the tool exerts beyond what the controller pulls, over the deceleration), median."""
    t, f, v, spring = trace[:, 0], trace[:, 1], trace[:, 2], trace[:, 4]
    i = int(np.argmax(t >= impact.t_s - 1e-9))
    masses = []
    for j in range(i + 1, min(i + cycles, len(t) - 1)):
        a = (v[j + 1] - v[j - 1]) / (t[j + 1] - t[j - 1])
        if a < -0.3:  # decelerating clearly
            masses.append((f[j] - (spring[j] - damping * v[j])) / -a)
    return float(np.median(masses)) if masses else math.nan


@dataclass
class Prediction:
    peak_1ms_n: float   # F(t)'s largest value at the 1 ms cycles (F_l when it stays below: (18) gets there)
    peak_task_n: float  # its largest value at the task's periods (the first one phase_s after the impact)
    held_n: float       # what the spring holds 0.4 s after the impact


def predict(stiffness: float, damping: float, speed: float, door_force: float, spring_force: float, mass: float,
            rate: float, period: float, phase: float, v_max: float = 0.04, f_brake: float = 10.0,
            f_limit: float = 20.0, law: str = "paper", speed_commanded: float | None = None) -> Prediction:
    """The peaks of F(t) above. speed_commanded: D's speed at the impact (default (18) of door_force)."""
    beta = lambda f: 1.0 if f <= f_brake else max(0.0, (f_limit - f) / (f_limit - f_brake))  # (18)
    w, v = rate, speed
    v_d = v_max * beta(door_force) if speed_commanded is None else speed_commanded
    dt, d_advance, peak1, peak_task, next_task = 1e-3, 0.0, -math.inf, -math.inf, phase
    relief, stopped = 0.0, False  # "bounded": the force the generator has given up; (17) held
    f = door_force
    for k in range(1, 400):
        t = k * dt
        d_advance += v_d * dt
        phi = (1 + w * t) * math.exp(-w * t)
        dx = v * (2 / w - (t + 2 / w) * math.exp(-w * t))
        f = (door_force + (spring_force - door_force) * (1 - phi) + mass * v * w * w * t * math.exp(-w * t)
             + stiffness * (d_advance - dx) - relief)
        if law == "bounded":
            if f > f_limit:  # given up at once here (the generator: the excess 2 ms ahead, each cycle)
                relief += f - f_limit
                f = f_limit
            v_d = 0.0 if stopped else v_max * beta(f)
        peak1 = max(peak1, f)
        if t >= next_task - 1e-9:
            peak_task = max(peak_task, f)
            stopped = stopped or f >= f_limit  # (17): the task holds from here on
            if law == "paper":
                v_d = 0.0 if stopped else v_max * beta(f)
            next_task += period
    if not stopped:  # the transient stayed below F_l: (18) then brings the force up to F_l from below
        peak1, peak_task = max(peak1, f_limit), max(peak_task, f_limit)
    return Prediction(peak1, peak_task, f)
