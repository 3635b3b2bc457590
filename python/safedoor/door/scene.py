"""The emulator's door scene as Python sees it: DoorScene, one field per door key of the C++ table
(components/lwr_sim/door_keys.hpp, read through safedoor._core.door_keys()), with the key's default, unit and
meaning, and one validate that the C++ scene builder also runs (safedoor._core.door_problem). The command
lines, the study's [[door]] tables and summary.json's "door" block all take their keys from DOOR_KEYS.
"""
from __future__ import annotations

from dataclasses import make_dataclass

from safedoor import _core
from safedoor.params import ParameterError, check, param

# Every door key, in the table's order: dicts of name, kind ("number" or "choice"), unit, doc, default, range
# (text), and lo, hi, zero (what 0 means when it is outside [lo, hi]) or choices.
DOOR_KEYS: tuple[dict, ...] = tuple(_core.door_keys())
KEY_NAMES: tuple[str, ...] = tuple(k["name"] for k in DOOR_KEYS)
KEY = {k["name"]: k for k in DOOR_KEYS}
HINGES = tuple(KEY["hinge"]["choices"])
KINDS, GRIPS, PERSONS = (tuple(KEY[k]["choices"]) for k in ("kind", "grip", "person"))  # scene_variants.hpp

# The closed door's outward normal in the base frame (door_scene.cpp's layout, either hinge): the tool's z axis
# when the door rests on the frame.
CLOSED_NORMAL: tuple[float, float, float] = tuple(_core.DOOR_CLOSED_NORMAL)


def key_doc(key: dict) -> str:
    """What a key means, with what 0 means where it means something else (for --help and docs)."""
    zero = key.get("zero")
    return key["doc"] + (f"; 0: {zero}" if zero else "")


def key_problem(name: str, value) -> str | None:
    """Why a value does not fit a key on its own (type and range), or None; the rules between keys are
    DoorScene.validate's."""
    return _core.door_key_problem(name, value)


def in_words(scene) -> str:
    """The door in a line: its hinge and width, then every key that differs from today's door, with its unit
    (for report cards and titles): "right 0.4 m; door_mass 8 kg, spring 1 Nm/rad"."""
    said = [f"{k['name']} {getattr(scene, k['name'])}" if k["kind"] == "choice"
            else f"{k['name']} {getattr(scene, k['name']):g}{' ' + k['unit'] if k['unit'] else ''}"
            for k in DOOR_KEYS if k["name"] not in ("hinge", "door_width") and getattr(scene, k["name"]) != k["default"]]
    return f"{scene.hinge} {scene.door_width:g} m" + ("; " + ", ".join(said) if said else "; the default door")


def _validate(self) -> "DoorScene":
    check(self, [("ft_noise_std_n", 0 <= self.ft_noise_std_n <= 100, "must be within [0, 100] N")])
    found = _core.door_problem(self.keys())
    if found:
        raise ParameterError(found[0], getattr(self, found[0]), found[1])
    return self


def _keys(self) -> dict:
    """The door keys and their values (summary.json's "door")."""
    return {name: getattr(self, name) for name in KEY_NAMES}


def _overrides(self) -> dict:
    """The LWRSim properties of this scene: every key (the deployment file's values do not leak in)."""
    o = {"LWRSim.scene": "door", **{f"LWRSim.{k}": v for k, v in self.keys().items()}}
    if self.ft_noise_std_n:
        o["LWRSim.ft_noise_std_n"] = self.ft_noise_std_n
    return o


def _field(key: dict):
    kind = str if key["kind"] == "choice" else float
    return key["name"], kind, param(key["default"], key["unit"], key_doc(key), key["range"])


DoorScene = make_dataclass(
    "DoorScene",
    [_field(k) for k in DOOR_KEYS]
    + [("ft_noise_std_n", float, param(0.0, "N", "the standard deviation of Gaussian noise on the KRC's force "
                                       "estimate, drawn from --seed; 0: none", "[0, 100]"))],
    namespace={"validate": _validate, "keys": _keys, "overrides": _overrides, "CLOSED_NORMAL": CLOSED_NORMAL,
               "blocked": property(lambda self: self.blocked_at > 0),
               "__doc__": "The emulator's door scene: one field per door key (safedoor.door.scene.DOOR_KEYS), "
                          "and the KRC's force noise."},
)
DoorScene.__module__ = __name__

__all__ = ["CLOSED_NORMAL", "DOOR_KEYS", "DoorScene", "GRIPS", "HINGES", "KEY", "KEY_NAMES", "KINDS", "PERSONS",
           "in_words", "key_doc", "key_problem"]
