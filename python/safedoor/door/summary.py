"""summary.json of a run (docs/outputs.md), declared once: RunSummary lists every field with its type, in the
file's order, and every path that ends a run (it ran, it stopped short, its link failed) builds one, so that
each has every field. as_dict() is the file's JSON object, all but "params" (the options of the run)."""
from __future__ import annotations

import math
from dataclasses import InitVar, asdict, dataclass, field, fields

from safedoor.door.contract import run_contract, run_limits

EVENTS = ("a", "b", "c")  # the events' names: a (motion ordered), b (the force above F_0), c (the stop)


@dataclass
class DiagnosticsSummary:
    worst_level: str | None     # OK, WARN or ERROR: the worst level Diagnostics reported (None: no record)
    worst_message: str | None   # its first message at that level


@dataclass
class FriSummary:
    min_quality: str              # the lowest FRI quality seen (UNACCEPTABLE .. PERFECT; "?" without one)
    missed_packets: int | None    # counted during the phase
    rejected_packets: int | None


@dataclass
class RunSummary:
    """One run's summary: every field of summary.json, on every path. limits and contract are derived from
    the others (safedoor.door.contract) with v_max_mps and f_limit_n; the drawer's two fields are in the
    file for a drawer only (None otherwise)."""

    direction: str                      # open or close
    stop_reason: str
    stop_detail: str
    door_angle_deg: float               # NaN where the emulator's hinge is not seen
    max_door_angle_deg: float
    min_door_angle_deg: float
    peak_force_z_n: float               # the resisting force at the task rate, while moving
    peak_force_z_1ms_n: float | None    # at 1 ms (Diagnostics; None without a record)
    peak_force_1ms_n: float | None      # |F| at 1 ms
    max_speed_z_mps: float
    mean_speed_z_mps: float
    peak_speed_z_1ms_mps: float | None
    duration_s: float
    wall_s: float
    held_force_z_n: float | None
    events: dict[str, float | None]
    door: dict                          # the door keys (DoorScene.keys())
    diagnostics: DiagnosticsSummary
    fri: FriSummary
    drawer_travel_m: float | None       # a drawer's travel at the end, and its largest in the log
    max_drawer_travel_m: float | None
    person: dict | None                 # safedoor.door.person.person_block; None without a person
    v_max_mps: InitVar[float]
    f_limit_n: InitVar[float]
    limits: dict = field(init=False)
    contract: dict = field(init=False)

    def __post_init__(self, v_max_mps: float, f_limit_n: float) -> None:
        measured = self._measured()
        self.limits = run_limits(measured, v_max_mps, f_limit_n)
        self.contract = run_contract(measured, v_max_mps, f_limit_n)

    def _measured(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("limits", "contract")}

    def as_dict(self) -> dict:
        """summary.json's object: every field in order, the nested records as objects, the drawer's fields
        only for a drawer."""
        out = asdict(self)
        if self.drawer_travel_m is None and self.max_drawer_travel_m is None:
            del out["drawer_travel_m"], out["max_drawer_travel_m"]
        return out

    @classmethod
    def failed(cls, direction: str, detail: str, door: dict, drawer: bool, v_max_mps: float,
               f_limit_n: float) -> "RunSummary":
        """A run whose link failed before its first period: stop "error", nothing measured (the task-rate
        figures 0, the 1 ms ones and the events None, the angles NaN until the emulator's last is known)."""
        nan, drawer_nan = math.nan, (math.nan if drawer else None)
        return cls(direction=direction, stop_reason="error", stop_detail=detail,
                   door_angle_deg=nan, max_door_angle_deg=nan, min_door_angle_deg=nan,
                   peak_force_z_n=0.0, peak_force_z_1ms_n=None, peak_force_1ms_n=None,
                   max_speed_z_mps=0.0, mean_speed_z_mps=0.0, peak_speed_z_1ms_mps=None,
                   duration_s=0.0, wall_s=0.0, held_force_z_n=None, events=dict.fromkeys(EVENTS), door=door,
                   diagnostics=DiagnosticsSummary(None, None), fri=FriSummary("?", None, None),
                   drawer_travel_m=drawer_nan, max_drawer_travel_m=drawer_nan, person=None,
                   v_max_mps=v_max_mps, f_limit_n=f_limit_n)

SUMMARY_KEYS = tuple(f.name for f in fields(RunSummary))  # summary.json's fields (a drawer's run has them all)
