"""Close a door with the same safe strategy (15)-(18) reversed: push it shut at v_max, brake on the pushing
force from F_0, stop when it reaches F_l (the frame holds the door) or on a stall.

    python scripts/close_door.py [--start-angle DEG] [--hinge right|left] [--door-width M] [--obstacle-mass KG]
        [--obstacle-side opening|closing] [any door key: --door-mass KG, --spring NM/RAD, ... (--help)]
        [--v-max M/S] [--f-brake N] [--f-limit N] [--stiffness N/M] [--damping NS/M] [--period S] [--ramp S]
        [--max-time S] [--realtime] [--seed N] [--out DIR]
        [--video FILE.mp4|.gif [--fps 25] [--video-size 960x540] [--camera front|top|side] [--still FILE.png]
         [--still-at a|b|c]]

The door starts open at --start-angle (default 90 deg); a drawer (--kind drawer) at --start-travel.
--obstacle-mass puts a box behind the door, in the closing sweep (met at --obstacle-at, 45 deg; none by
default). Every door key is an option (docs/doors.md). stop_reason is "closed" when the motion ends with the
door within 1 deg of the frame (a drawer: within 5 mm of shut), else "force", "stall", "timeout" or "error". With --out: summary.json, log.csv
and forces_velocities.png. With --video the run is rendered after it ends (safedoor/video.py), as by
open_door.py; the still's events are the closing's (b: the push passes F_0). Bad options: one line on stderr,
exit status 2.
"""
from __future__ import annotations

import sys

from safedoor import video
from safedoor.cli.common import one_line_interrupts
from safedoor.cli.door_options import door_parser, parse_one_phase, run_one_phase
from safedoor.door.door_task import run_door_closing

PROG = "close_door.py"


def parse(argv):
    p = door_parser(PROG, __doc__.split("\n\n")[0],
                    defaults={"--start-angle": 90.0, "--obstacle-mass": 0.0, "--obstacle-side": "closing"})
    video.add_options(p, still_of="the closing")
    return parse_one_phase(PROG, p, argv)


@one_line_interrupts(PROG)
def main(argv=None) -> int:
    a, opts, vo = parse(argv)
    title = (f"closing a drawer from {a.start_travel:g} m out" if a.kind == "drawer" else
             f"closing from {a.start_angle:g} deg: {a.hinge} hinge, {a.door_width} m door, box {a.obstacle_mass} kg "
             "behind it")
    return run_one_phase(PROG, a, opts, vo, run_door_closing, title)


if __name__ == "__main__":
    sys.exit(main())
