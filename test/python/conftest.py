import os
import sys
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("SAFEDOOR_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BIN = Path(sys.executable).parent


@pytest.fixture
def root() -> Path:
    return ROOT


@pytest.fixture
def sample() -> Path:
    return ROOT / "deployment" / "sample_counter.xml"
