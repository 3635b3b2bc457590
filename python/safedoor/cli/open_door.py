"""Open a door with the safe strategy of Winiarski et al. (2013) and report what happened.

    python scripts/open_door.py [--hinge right|left] [--door-width M] [--obstacle-mass KG] [--blocked-at DEG]
        [any door key: --door-mass KG, --hinge-friction NM, --spring NM/RAD, --catch-torque NM, ... (--help)]
        [--v-max M/S] [--f-brake N] [--f-limit N] [--stiffness N/M] [--damping NS/M] [--period S]
        [--ramp S] [--max-time S] [--realtime] [--link udp|in_process] [--seed N] [--out DIR]
        [--params recommendation.json]
        [--video FILE.mp4|.gif [--fps 25] [--video-size 960x540] [--camera front|top|side] [--still FILE.png]
         [--still-at a|b|c]]

Lockstep simulation by default; --realtime runs the emulator in a second process. The defaults are the
paper's (--help shows each); --params takes K, B, the ramp and the limits from select_impedance.py's
recommendation.json, an option given here winning. Bad options: one line on stderr, exit status 2; so is a
--stiffness/--damping outside the range where the 1 ms impedance loop is stable (docs/impedance-selection.md).
With --video the run is rendered after it ends (safedoor/video.py).
"""
from __future__ import annotations

import sys

from safedoor import video
from safedoor.cli.common import one_line_interrupts
from safedoor.cli.door_options import door_parser, parse_one_phase, run_one_phase
from safedoor.door.door_task import run_door_opening

PROG = "open_door.py"


def parse(argv):
    p = door_parser(PROG, __doc__.split("\n\n")[0])
    video.add_options(p)
    return parse_one_phase(PROG, p, argv)


@one_line_interrupts(PROG)
def main(argv=None) -> int:
    a, opts, vo = parse(argv)
    return run_one_phase(PROG, a, opts, vo, run_door_opening, "open_door.py: an opening")


if __name__ == "__main__":
    sys.exit(main())
