"""safedoor: the safe door-opening stack of Winiarski et al. (2013) for Python.

The public task API (docs/task-api.md):

    import safedoor
    with safedoor.open_link(safedoor.DoorScene(), seed=0) as link:   # lockstep emulator, in process
        result = safedoor.run_task(link, my_task, period_s=0.01, max_time_s=5.0)   # my_task: a safedoor.Task

The runtime (docs/runtime.md):

    d = safedoor.Deployment.load("components/samples/sample_counter.xml", overrides={"Counter.step": 2})
    d.apply_auto()              # configure AutoConf components, start AutoStart ones
    d.step(1.0)                 # lockstep: one simulated second
    d["Counter"].ports["count"].read()
"""
from __future__ import annotations

from safedoor.errors import (ConfigError, DeploymentError, Error, FileFormatError, ParameterError, RefusedError,
                             RunError)
from safedoor.runtime import Component, Deployment, Port, Record, component_types, describe_component_types
from safedoor.task.command import Command
from safedoor.task.link import Link, SceneRecording, ToolState, open_link
from safedoor.door.scene import DoorScene
from safedoor.task.task import PeriodSample, PhaseResult, RunRecorder, Sampler, Stop, Task, run_task

__all__ = ["Command", "Component", "ConfigError", "Deployment", "DeploymentError", "DoorScene", "Error", "FileFormatError",
           "Link", "ParameterError", "PeriodSample", "PhaseResult", "Port", "Record", "RefusedError", "RunError",
           "RunRecorder", "Sampler", "SceneRecording", "Stop", "Task", "ToolState", "component_types",
           "describe_component_types", "open_link", "run_task"]
