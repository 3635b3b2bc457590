"""safedoor: the safe door-opening stack of Winiarski et al. (2013) for Python.

    import safedoor
    safedoor.register_sample_components()  # Counter and Adder (components/samples)
    d = safedoor.Deployment.load("components/samples/sample_counter.xml", overrides={"Counter.step": 2})
    d.apply_auto()              # configure AutoConf components, start AutoStart ones
    d.step(1.0)                 # lockstep: one simulated second
    d["Counter"].ports["count"].read()
"""
from __future__ import annotations

from safedoor.errors import DeploymentError
from safedoor.runtime import (Component, Deployment, Port, Record, component_types, describe_component_types,
                              register_sample_components)

__all__ = ["Component", "Deployment", "DeploymentError", "Port", "Record", "component_types", "describe_component_types",
           "register_sample_components"]
