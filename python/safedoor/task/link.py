"""The task layer's link to the arm: a deployment of the controller with the emulated KRC, in lockstep or in
real time, and what a task reads from it and writes to it (docs/task-api.md).

LockstepLink: one process, deployment/door_sim.xml, simulated time advanced by the task (Diagnostics sees
every 1 ms sample in between); deterministic. RealTimeLink: the emulator in a second process
(deployment/lwr_sim.xml through safedoor-deploy), the controller (deployment/lwr_controller.xml) on real
threads in this one, the task on the wall clock, FRI over UDP on loopback. Both keep running between
tasks: several phases (close, then open, ...) run on one link, one continuous simulation.
"""
from __future__ import annotations

import json
import math
import os
import select
import socket
import subprocess
import sys
import tempfile
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, NamedTuple, Protocol

import numpy as np

from safedoor import _core
from safedoor.errors import RunError
from safedoor.paths import DEPLOYMENT
from safedoor.runtime import Deployment
from safedoor.task.command import Command

# The C++ enums' values and labels (fri_types.hpp, diagnostics_record.hpp), value 0 first.
COMMAND_MODE = _core.FRI_COMMAND_STATE        # FRI state COMMAND
COMMANDABLE_QUALITY = _core.FRI_QUALITY_OK    # the lowest FRI quality at which the KRC may be commanded
BEST_QUALITY = len(_core.FRI_QUALITY_NAMES) - 1  # PERFECT
DIAGNOSTICS_LEVELS = _core.DIAGNOSTICS_LEVEL_NAMES  # Diagnostics' level port: OK, WARN, ERROR
DIAGNOSTICS_ERROR = _core.DIAGNOSTICS_ERROR   # the level that ends a run


class PortName(NamedTuple):
    """A port a link reads or writes: the component's name in the deployment, the port's in its C++ declaration."""

    component: str
    port: str


TOOL_POSE = PortName("CartesianImpedance", "toolPose")
TOOL_WRENCH = PortName("CartesianImpedance", "toolWrench")
TOOL_TWIST = PortName("CartesianImpedance", "toolTwist")
TASK_COMMAND = PortName("TrajectoryGenerator", "command")
FRI_STATUS = PortName("FRI", "friStatus")
DIAGNOSTICS_RECORD = PortName("Diagnostics", "record")
CONTROLLER_PORTS = (TOOL_POSE, TOOL_WRENCH, TOOL_TWIST, TASK_COMMAND, FRI_STATUS, DIAGNOSTICS_RECORD)
DOOR_ANGLE = PortName("LWRSim", "truthDoorAngle")
DRAWER_TRAVEL = PortName("LWRSim", "truthDrawerTravel")
SIM_STATUS = PortName("LWRSim", "simStatus")
EMULATOR_PORTS = (DOOR_ANGLE, DRAWER_TRAVEL, SIM_STATUS)  # lockstep: the emulator is in this process


def check_ports(deployment: Deployment, ports: Iterable[PortName]) -> None:
    """Every port in the deployment, under the name its component declares; else a RunError in one line naming
    the file, the component and the port: a port renamed in C++ fails when the link opens, not at its first read."""
    for name in ports:
        if name.component not in deployment:
            raise RunError(f"{deployment.path}: no component {name.component}, whose port {name.port} a link uses")
        have = deployment[name.component].ports
        if name.port not in have:
            raise RunError(f"{deployment.path}: {name.component} has no port {name.port}, which a link uses "
                           f"(its ports: {', '.join(have)})")


class Scene(Protocol):
    """What a link builds its emulator from (safedoor.door.scene.DoorScene is one): LWRSim property overrides."""

    def overrides(self) -> dict: ...


def _scene_overrides(scene: Scene | None) -> dict:
    if scene is None:
        from safedoor.door.scene import DoorScene  # the deployments' scene is the door's

        scene = DoorScene()
    return scene.overrides()


@dataclass
class SceneRecording:
    """A video's recording (safedoor/video.py): a SceneRecorder added to the emulator's deployment samples
    LWRSim.sceneState (the arm's joints, the hinge, the box) every period_s, for up to seconds, and writes
    them to path when the link closes. It runs off the 1 ms path and changes nothing else in the run."""

    path: Path
    period_s: float = 0.04
    seconds: float = 600.0

    def deployment(self, base: Path) -> Path:
        from safedoor.video import recording_deployment

        return recording_deployment(base, self.path, self.period_s, math.ceil(self.seconds / self.period_s) + 1)


@dataclass
class ToolState:
    """What the controller measures at the tool E (CartesianImpedance's ports): one task period's input."""

    pose: np.ndarray    # 0_E T: the tool pose in the base, 4x4
    wrench: np.ndarray  # fx fy fz tx ty tz (N, Nm) the tool exerts at E, in E: F_z > 0 when the door resists
    twist: np.ndarray   # vx vy vz wx wy wz (m/s, rad/s): E's measured velocity, in E (11)


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Link(ABC):
    """A running controller with its KRC. A task connects (the constructor), waits for command mode, then
    every task period reads tool_state(), sends a Command and advances; close() ends the link."""

    deployment: Deployment  # the controller's deployment (in lockstep also the emulator's)
    clock_origin_s: float = 0.0  # now() = 0 on the components' clock (simulated; CLOCK_MONOTONIC in real time)

    @abstractmethod
    def now(self) -> float:
        """The link's clock in s: simulated time in lockstep, wall time since the start in real time."""

    @abstractmethod
    def advance(self, dt: float) -> None:
        """Let dt seconds pass: step the simulation, or sleep. Raises RunError when the link broke."""

    @abstractmethod
    def close(self) -> None:
        """Stop and clean up everything the link started."""

    @abstractmethod
    def door_angle_deg(self) -> float:
        """The emulator's true door angle, or NaN where this process cannot see it (real time, running)."""

    @abstractmethod
    def final_door_angle_deg(self) -> float:
        """After close(): the emulator's last door angle (NaN if it did not say)."""

    def person_force_n(self) -> tuple[float, float]:
        """The person's contact force (components/lwr_sim/person_contact.hpp): its peak over the last 1 ms cycle
        and its peak since reset_person_peak(), N; NaN where this process cannot see the emulator."""
        return float("nan"), float("nan")

    def reset_person_peak(self) -> None:
        """The person's peak force from 0 again (a phase's start); nothing where the emulator is not seen."""

    def drawer_travel_m(self) -> float:
        """A drawer's slide out of the cabinet (m); NaN without a drawer, or where the emulator is not seen."""
        return float("nan")

    def _port(self, component: str, port: str):
        """A port's handle, looked up once: the task loop reads and writes the same ones every period."""
        try:
            return self._ports[component, port]
        except (AttributeError, KeyError):
            handle = self.__dict__.setdefault("_ports", {})[component, port] = self.deployment[component].ports[port]
            return handle

    def tool_state(self) -> ToolState:
        pose = self._port(*TOOL_POSE).read()
        wrench = self._port(*TOOL_WRENCH).read()
        twist = self._port(*TOOL_TWIST).read()
        if pose is None or wrench is None or twist is None:
            raise RunError("the controller published no tool pose, wrench or twist")
        return ToolState(pose, wrench, twist)

    def send(self, command: Command) -> None:
        """One command to the trajectory generator (its watchdog stops the motion if they cease)."""
        self._port(*TASK_COMMAND).write(command)  # a CartesianCommand by field name

    def fri_status(self) -> dict:
        """FRIComponent's friStatus, a Record by field name ({} before the first measurement)."""
        return self._port(*FRI_STATUS).read() or {}

    def diagnostics(self) -> dict:
        """Diagnostics' record by field name ({} before its first cycle)."""
        return self._port(*DIAGNOSTICS_RECORD).read() or {}

    def reset_diagnostics_peaks(self) -> None:
        """Diagnostics' peak trackers (1 ms force and speed, lowest FRI quality) start again: from here its
        record's peaks are those of what follows (a phase of its own), from its next cycle on."""
        self.deployment["Diagnostics"].call("reset_peaks")

    def quality_name(self, quality: int) -> str:
        """The name of an FRI quality value (0 UNACCEPTABLE ... 3 PERFECT), from the C++ enum's labels."""
        labels = self._port(*FRI_STATUS).fields["quality"]["labels"]
        return labels[quality] if 0 <= quality < len(labels) else str(quality)

    def fri_quality(self) -> int | None:
        """friStatus' quality alone (0 UNACCEPTABLE .. 3 PERFECT; None before the first measurement): read
        every task period)."""
        return self._port(*FRI_STATUS).read_field("quality")

    def diagnostics_finding(self) -> tuple[int, str]:
        """Diagnostics' level this cycle (0 OK, 1 WARN, 2 ERROR; 0 before its first cycle) and its message
        ("OK" at level 0)."""
        level = self._port(*DIAGNOSTICS_RECORD).read_field("level")
        if level is None or level < 1:
            return 0, "OK"
        return int(level), self.deployment["Diagnostics"].call("message")

    def fault(self) -> str | None:
        """Diagnostics' message when it reports an error (level 2), else None."""
        level, message = self.diagnostics_finding()
        return message if level >= DIAGNOSTICS_ERROR else None

    def wait_for_command_mode(self, timeout_s: float = 3.0, poll_s: float = 0.01) -> None:
        """Ask the KRC for command mode once the link quality is OK, again if a handshake is refused;
        raises RunError if it is not in command mode within timeout_s."""
        t_end = self.now() + timeout_s
        requested = False
        fri = self.deployment["FRI"]
        while self.now() < t_end:
            st = self.fri_status()
            if st and st["state"] == COMMAND_MODE:
                return
            if st and st["quality"] >= COMMANDABLE_QUALITY and not requested:
                requested = bool(fri.call("request_command_mode"))
            elif requested and fri.call("handshake_outcome") == "refused":
                requested = False
            self.advance(poll_s)
        st = self.fri_status()
        q = st.label("quality") if st else "no measurement"
        raise RunError(f"the KRC did not enter command mode within {timeout_s} s (FRI quality {q})")

    def __enter__(self) -> "Link":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


_BOTH_DIRECTIONS = ("drop_rate", "corrupt_rate", "delay_rate", "reorder_rate", "duplicate_rate")


def _fault_overrides(faults: dict) -> dict:
    out = {}
    for k, v in faults.items():
        for name in ([f"msr_{k}", f"cmd_{k}"] if k in _BOTH_DIRECTIONS else [k]):
            out[f"FaultProxy.{name}"] = v
    return out


class LockstepLink(Link):
    """door_sim.xml in one process; the FRI component binds an ephemeral port, the emulator sends there.

    faults: door_sim_faults.xml instead, a UdpFaultProxy between emulator and controller, with these property
    overrides, e.g. {"drop_rate": 0.01, "faults_from_s": 3.0}. A rate named without its direction (drop_rate,
    corrupt_rate, delay_rate, reorder_rate, duplicate_rate) sets both msr_ and cmd_.

    link: "udp" or "in_process", the FRI datagram link of FRI, LWRSim (and FaultProxy); None: the deployment
    file's (in_process). Both give the same run, bit for bit (test_datagram_links.py)."""

    def __init__(self, scene: Scene | None = None, seed: int = 0, faults: dict | None = None,
                 link: str | None = None, record: SceneRecording | None = None):
        if link not in (None, "udp", "in_process"):
            raise ValueError(f"link {link!r}: 'udp' or 'in_process'")
        self._final_angle_deg = float("nan")
        o = _scene_overrides(scene)
        o.update({"FRI.local_port": 0, "LWRSim.seed": seed})
        faulty = faults is not None
        if faulty:
            o.update({"FaultProxy.krc_side_port": 0, **_fault_overrides(faults)})
        if link is not None:
            o.update({f"{c}.link": link for c in ("FRI", "LWRSim") + (("FaultProxy",) if faulty else ())})
        file = DEPLOYMENT / ("door_sim_faults.xml" if faulty else "door_sim.xml")
        d = Deployment.load(record.deployment(file) if record else file, overrides=o)
        check_ports(d, CONTROLLER_PORTS + EMULATOR_PORTS)
        self.deployment = d
        d["FRI"].configure()
        krc_sends_to = int(d["FRI"].call("bound_port"))
        if faulty:
            d["FaultProxy"].properties["remote_port"] = krc_sends_to
            d["FaultProxy"].configure()
            krc_sends_to = int(d["FaultProxy"].call("bound_port"))
        d["LWRSim"].properties["remote_port"] = krc_sends_to
        d.apply_auto()

    def advance(self, dt: float) -> None:
        self.deployment.step(dt)

    def now(self) -> float:
        return self.deployment.time

    def close(self) -> None:
        self._final_angle_deg = self.door_angle_deg()
        self.deployment.close()

    def door_angle_deg(self) -> float:
        return math.degrees(self._port(*DOOR_ANGLE).read() or 0.0)

    def final_door_angle_deg(self) -> float:
        return self._final_angle_deg

    def person_force_n(self) -> tuple[float, float]:
        st = self._port(*SIM_STATUS).read()
        return (float(st["person_force_n"]), float(st["person_peak_force_n"])) if st else (0.0, 0.0)

    def reset_person_peak(self) -> None:
        self.deployment["LWRSim"].call("reset_person_peak")

    def drawer_travel_m(self) -> float:
        v = self._port(*DRAWER_TRAVEL).read()
        return float("nan") if v is None else float(v)


class RealTimeLink(Link):
    """lwr_sim.xml in a second process, lwr_controller.xml here on real threads."""

    def __init__(self, scene: Scene | None = None, seed: int = 0, port: int | None = None,
                 start_timeout_s: float = 20.0, record: SceneRecording | None = None):
        port = free_udp_port() if port is None else port
        sets = [f"LWRSim.remote_port={port}", f"LWRSim.seed={seed}"]
        sets += [f"{k}={v}" for k, v in _scene_overrides(scene).items()]
        self.final = Path(tempfile.mkdtemp(prefix="safedoor_rt_")) / "emulator.json"
        emulator = record.deployment(DEPLOYMENT / "lwr_sim.xml") if record else DEPLOYMENT / "lwr_sim.xml"
        cmd = [str(Path(sys.executable).parent / "safedoor-deploy"), str(emulator),
               "--final-json", str(self.final)]
        for s in sets:
            cmd += ["--set", s]
        self.deployment = Deployment.load(DEPLOYMENT / "lwr_controller.xml", overrides={"FRI.local_port": port},
                                          lockstep=False)
        check_ports(self.deployment, CONTROLLER_PORTS)  # the emulator's are in its process
        self.deployment.configure()  # binds the FRI port before the emulator sends to it
        ready_r, ready_w = os.pipe()  # safedoor-deploy --ready-fd: a line 'ready' once its components run
        try:
            self.sim = subprocess.Popen(cmd + ["--ready-fd", str(ready_w)], stdout=subprocess.DEVNULL,
                                        stderr=subprocess.PIPE, text=True, pass_fds=(ready_w,))
        finally:
            os.close(ready_w)
        self._wait_until_ready(ready_r, start_timeout_s)
        self.deployment.apply_auto()  # starts the components: FRI's timeout counts from here
        self.t0 = self.clock_origin_s = time.monotonic()

    def _wait_until_ready(self, ready_fd: int, timeout_s: float) -> None:
        """Until the emulator's readiness line; the pipe ends without one when the process ends first."""
        deadline = time.monotonic() + timeout_s
        said = b""
        try:
            while time.monotonic() < deadline and b"\n" not in said:
                readable, _, _ = select.select([ready_fd], [], [], 0.1)
                chunk = os.read(ready_fd, 64) if readable else None
                if chunk == b"":
                    break  # closed: the process ended (or closed it) without saying it was ready
                said += chunk or b""
        finally:
            os.close(ready_fd)
        if said.strip() == b"ready":
            return
        self.close()
        raise RunError(f"the emulator process did not start within {timeout_s} s "
                       f"(status {self.sim.poll()}): {self.sim.stderr.read().strip() if self.sim.stderr else ''}")

    def advance(self, dt: float) -> None:
        time.sleep(dt)
        if self.sim.poll() is not None:
            raise RunError(self._emulator_ended())

    def _emulator_ended(self) -> str:
        # A real KRC that dies says nothing: the FRI timeout is what notices. Give it the time to, so that
        # the error names what the controller saw first, then what the process said.
        fri = self.deployment["FRI"]
        deadline = time.monotonic() + float(fri.properties["timeout_s"]) + 1.0
        while fri.state == "Running" and time.monotonic() < deadline:
            time.sleep(0.005)
        lines = (self.sim.stderr.read() if self.sim.stderr else "").strip().splitlines()
        what = f"the emulator process ended (status {self.sim.returncode})" + (f": {lines[-1]}" if lines else "")
        return f"FRI is in {fri.state}: {fri.message}; {what}" if fri.state != "Running" else what

    def now(self) -> float:
        return time.monotonic() - self.t0

    def close(self) -> None:
        try:
            self.deployment.close()
        finally:
            if self.sim.poll() is None:
                self.sim.terminate()  # safedoor-deploy stops cleanly on SIGTERM and writes --final-json
                self.sim.wait(timeout=10)

    def door_angle_deg(self) -> float:
        return float("nan")  # the simulator's truth lives in the other process: final_door_angle_deg()

    def final_door_angle_deg(self) -> float:
        try:
            v = json.loads(self.final.read_text())["components"][DOOR_ANGLE.component]["ports"][DOOR_ANGLE.port]
        except (OSError, KeyError, ValueError):
            return float("nan")
        return math.degrees(v) if v is not None else float("nan")


def open_link(scene: Scene | None = None, seed: int = 0, realtime: bool = False,
              faults: dict | None = None, link: str | None = None, record: SceneRecording | None = None) -> Link:
    """A LockstepLink (default) or a RealTimeLink on the door scene; seed seeds the emulator's F/T noise;
    link picks the lockstep run's FRI datagram link (LockstepLink); record adds a SceneRecorder (a video's
    frames)."""
    if faults is not None and realtime:
        raise ValueError("faults: the fault proxy is in lockstep runs only (deployment/door_sim_faults.xml)")
    if link is not None and realtime:
        raise ValueError(f"link {link!r}: lockstep only (in real time the emulator is another process: UDP)")
    return RealTimeLink(scene, seed, record=record) if realtime else LockstepLink(scene, seed, faults, link, record)
