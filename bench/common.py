"""What the Python benchmarks share: where the repository and the C++ benchmark binaries are."""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path

ROOT = Path(os.environ.get("SAFEDOOR_SOURCE_DIR", Path(__file__).resolve().parents[1]))
BIN_DIR = Path(os.environ.get("SAFEDOOR_BENCH_BIN_DIR", ROOT / "build" / "bench"))
DEPLOY = Path(sys.executable).parent / "safedoor-deploy"


def bench_binary(name: str) -> Path:
    """A C++ benchmark built by bench/CMakeLists.txt; exits with a message when it is not built."""
    path = BIN_DIR / name
    if not path.exists():
        sys.exit(f"{path} is not built (cmake --build build --target {name}, or set SAFEDOOR_BENCH_BIN_DIR)")
    return path


def write_json(path: str | None, figures: dict) -> None:
    if path:
        Path(path).write_text(json.dumps(figures, indent=1) + "\n")
