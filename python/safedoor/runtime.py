"""Pythonic views over the C++ runtime (safedoor._core): deployments, components, properties, ports, operations."""
from __future__ import annotations

import dataclasses
import functools
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from safedoor import _core


def component_types() -> list[str]:
    """Names of every registered component type."""
    return list(_core.component_types())


def describe_component_types() -> str:
    """Every registered type with its properties (type, default, unit, description), ports and operations."""
    return _core.describe_component_types()


class Record(dict):
    """A sample of a record type (FriStatus, SimStatus, DiagnosticsRecord, CartesianCommand, ...): field name
    -> value, in the order the C++ struct declares them (the one schema, components/*/*.hpp). A number is a
    float, int or bool as declared, an enum an int (``label(name)`` names it), a vector or frame an array."""

    def __init__(self, values: dict, fields: dict):
        super().__init__(values)
        self.fields = fields

    def label(self, name: str) -> str:
        """The name of an enum field's value, e.g. ``status.label("quality")`` -> "PERFECT"."""
        labels, value = self.fields[name]["labels"], int(self[name])
        return labels[value] if 0 <= value < len(labels) else str(value)


class Port:
    """A component's port. Output ports are read (latest sample); input ports no component writes can be written.

    A port of a record type reads as a Record and is written with a mapping (or a dataclass) holding every field."""

    def __init__(self, handle: _core.Port):
        self._h = handle
        self._fields: dict | None = None

    name = property(lambda self: self._h.name)
    full_name = property(lambda self: self._h.full_name)
    type = property(lambda self: self._h.type)
    is_input = property(lambda self: self._h.is_input)
    connected = property(lambda self: self._h.connected)
    description = property(lambda self: self._h.description)

    @property
    def fields(self) -> dict[str, dict]:
        """A record type's fields in order: name -> {"shape", "kind" (double, int, bool, enum), "labels", "unit", "doc"}; else {}."""
        if self._fields is None:
            self._fields = {f["name"]: f for f in self._h.fields}
        return self._fields

    def read(self) -> Any:
        """The latest sample (float, 1-D or 2-D numpy array, or a Record), or None before the first."""
        return self.read_status()[0]

    def read_status(self) -> tuple[Any, str]:
        """(sample, "NoData" | "OldData" | "NewData")."""
        value, status = self._h.read_status()
        return (Record(value, self.fields) if isinstance(value, dict) else value), status

    def read_field(self, name: str) -> Any:
        """One field of a record port's latest sample (None before the first), without converting the others;
        ValueError naming the fields for an unknown one."""
        return self._h.read_field(name)

    def write(self, value: Any) -> None:
        """Write one sample: a number, anything numpy turns into the port's vector or matrix, or for a record
        a mapping or dataclass with every field by name."""
        if self.fields:
            if dataclasses.is_dataclass(value) and not isinstance(value, type):
                value = {name: getattr(value, name) for name in _field_names(type(value))}
            if not isinstance(value, Mapping):
                raise TypeError(f"port {self.full_name} takes a {self.type} record: a mapping or a dataclass with "
                                f"the fields {', '.join(self.fields)}")
            self._h.write({k: _plain(v) for k, v in value.items()})
        else:
            self._h.write(_plain(value))

    def __repr__(self) -> str:
        return f"<Port {self.full_name} {'in' if self.is_input else 'out'} {self.type}>"


@functools.cache
def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls))


def _plain(value: Any) -> Any:
    return value if isinstance(value, (bool, int, float)) else np.asarray(value, dtype=float)


class _Properties(Mapping):
    def __init__(self, handle: _core.Component):
        self._h = handle

    def __getitem__(self, name: str) -> Any:
        return self._h.get_property(name)

    def __setitem__(self, name: str, value: Any) -> None:
        if isinstance(value, (list, tuple)):
            value = np.asarray(value, dtype=float)
        self._h.set_property(name, value)

    def __iter__(self) -> Iterator[str]:
        return iter(self._h.property_names)

    def __len__(self) -> int:
        return len(self._h.property_names)

    def info(self, name: str) -> dict:
        """type, unit, description, default, range and value of one property."""
        return self._h.property_info(name)


class _Ports(Mapping):
    def __init__(self, handle: _core.Component):
        self._h = handle

    def __getitem__(self, name: str) -> Port:
        return Port(self._h.port(name))

    def __iter__(self) -> Iterator[str]:
        return iter(self._h.port_names)

    def __len__(self) -> int:
        return len(self._h.port_names)


class _Operations(Mapping):
    def __init__(self, handle: _core.Component):
        self._h = handle

    def __getitem__(self, name: str):
        if name not in self._h.operation_names:
            raise KeyError(f"{self._h.name} has no operation '{name}'")
        return lambda *args: self._h.call(name, *args)

    def __iter__(self) -> Iterator[str]:
        return iter(self._h.operation_names)

    def __len__(self) -> int:
        return len(self._h.operation_names)


class _Lifecycle:
    """configure, start, stop and cleanup of a component or of a whole deployment (``_h``, its handle), each a
    RefusedError when the transition cannot be made."""

    _h: Any

    def configure(self) -> None:
        self._h.configure()

    def start(self) -> None:
        self._h.start()

    def stop(self) -> None:
        self._h.stop()

    def cleanup(self) -> None:
        self._h.cleanup()


class Component(_Lifecycle):
    """One component instance of a deployment: state, lifecycle, properties, ports, operations."""

    def __init__(self, handle: _core.Component):
        self._h = handle
        self.properties = _Properties(handle)
        self.ports = _Ports(handle)
        self.operations = _Operations(handle)

    name = property(lambda self: self._h.name)
    type = property(lambda self: self._h.type)
    state = property(lambda self: self._h.state, doc="PreOperational, Stopped, Running, RunTimeError or Exception")
    message = property(lambda self: self._h.message, doc="why it is in RunTimeError or Exception")
    activity_stats = property(lambda self: self._h.activity_stats, doc="cycles, overruns, last/mean/max cycle time")
    activity_kind = property(lambda self: self._h.activity_kind)

    def recover(self) -> None:
        self._h.recover()

    def call(self, operation: str, *args: Any) -> Any:
        return self._h.call(operation, *args)

    def __repr__(self) -> str:
        return f"<Component {self.name} ({self.type}) {self.state}>"


class Deployment(_Lifecycle):
    """A deployment file loaded, validated and built. Lockstep (simulated time, deterministic) by default."""

    def __init__(self, core: _core.Deployment):
        self._h = core

    @classmethod
    def load(cls, path: str | Path, overrides: dict[str, Any] | None = None, lockstep: bool = True) -> "Deployment":
        """Read and validate ``path``; ``overrides`` maps "Instance.property" to a value.

        Raises DeploymentError listing every problem (file:line: element: message)."""
        return cls(_core.Deployment.load(str(path), dict(overrides or {}), lockstep))

    def apply_auto(self) -> None:
        """Configure the AutoConf components and start the AutoStart ones, as safedoor-deploy does."""
        self._h.apply_auto()

    def step(self, seconds: float) -> None:
        """Lockstep only: advance simulated time by ``seconds`` (the GIL is released meanwhile)."""
        self._h.step(float(seconds))

    @property
    def time(self) -> float:
        return self._h.time

    @property
    def path(self) -> str:
        return self._h.path

    @property
    def lockstep(self) -> bool:
        return self._h.lockstep

    @property
    def components(self) -> list[str]:
        return list(self._h.component_names)

    @property
    def connections(self) -> list[dict]:
        """Each connection: name, policy (DATA, BUFFER, CIRCULAR_BUFFER), size, writer, readers."""
        return list(self._h.connections)

    def __contains__(self, name: str) -> bool:
        return name in self._h

    def __getitem__(self, name: str) -> Component:
        return Component(self._h[name])

    def __enter__(self) -> "Deployment":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Stop and clean up every component (reverse order)."""
        try:
            self._h.stop()
        finally:
            self._h.cleanup()
