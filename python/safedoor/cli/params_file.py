"""`open_door.py --params FILE`: K, B and the ramp (and the limits, when the file has them) from a
recommendation.json of scripts/select_impedance.py. An option given on the command line wins over the file."""
from __future__ import annotations

import json
import math
from pathlib import Path

# file key -> open_door.py option
REQUIRED = {"stiffness": "--stiffness", "damping": "--damping"}
OPTIONAL = {"ramp": "--ramp", "v_max": "--v-max", "f_brake": "--f-brake", "f_limit": "--f-limit"}
TEXT = {"law": "--law"}  # the stop law's name (safedoor.door.strategy.LAWS); absent: the paper's


def read_params(path: Path) -> dict[str, float | str]:
    """The file's values by option; a one-line ValueError naming the file (and line) or the key at fault."""
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise ValueError(f"--params {path}: cannot read ({e.strerror})") from None
    try:
        data = json.loads(text)
    except ValueError as e:
        raise ValueError(f"--params {path}:{getattr(e, 'lineno', '?')}: not valid JSON ({getattr(e, 'msg', e)})") from None
    if not isinstance(data, dict):
        raise ValueError(f"--params {path}: expected a JSON object (a recommendation.json)")
    out = {}
    for key, option in {**REQUIRED, **OPTIONAL}.items():
        if key not in data:
            if key in REQUIRED:
                raise ValueError(f"--params {path}: '{key}' missing (a recommendation.json has it)")
            continue
        v = data[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"--params {path}: '{key}' = {v!r}: must be a finite number")
        out[option] = float(v)
    for key, option in TEXT.items():
        if key in data:
            from safedoor.door.strategy import LAWS

            if data[key] not in LAWS:
                raise ValueError(f"--params {path}: '{key}' = {data[key]!r}: must be one of {', '.join(LAWS)}")
            out[option] = data[key]
    return out


def params_defaults(path: Path) -> tuple[dict[str, float | str], dict[str, str]]:
    """The file's values by option, for the parser's set_defaults (an option given on the command line wins),
    and where each came from, by option: "--params FILE:LINE: 'key'", for messages about its value."""
    values = read_params(path)
    key_of = {option: key for key, option in {**REQUIRED, **OPTIONAL, **TEXT}.items()}
    return values, {option: f"--params {path}:{key_line(path, key_of[option])}: '{key_of[option]}'" for option in values}


def key_line(path: Path, key: str) -> int:
    """The line of the file where "key" first stands as an object's key (1 if it cannot be told)."""
    for n, line in enumerate(Path(path).read_text().splitlines(), 1):
        if f'"{key}"' in line and line.split(f'"{key}"', 1)[1].lstrip().startswith(":"):
            return n
    return 1
