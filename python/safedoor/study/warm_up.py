"""What a fresh process pays once before its first door opening, paid before the first task: the imports
(safedoor._core and its components) and MuJoCo's and the kinematics' first use, through one short run (the
settling phase only). A distributed WorkerPlugin does it on each worker as it starts."""
from __future__ import annotations

from distributed.diagnostics.plugin import WorkerPlugin

from safedoor.study.runs import make_task, run_task
from safedoor.study.scenarios import Door


def warm_up() -> None:
    run_task(make_task(2000.0, 300.0, 0.0, Door("warm-up", "right", 0.3, 0.0, max_time=0.05), 0.04, 10.0, 20.0))


class WarmUp(WorkerPlugin):
    """warm_up() on each worker as it starts. A run that fails here fails in the tasks too, which report it
    (as error rows)."""

    def setup(self, worker) -> None:
        warm_up()
