"""safedoor-deploy: run a deployment file, in real time (default) or lockstep, or list component types."""
from __future__ import annotations

import math
import signal
import sys
import time

from safedoor.cli.common import OneLineParser, fail

PROG = "safedoor-deploy"


def _parse_set(text: str) -> tuple[str, str]:
    key, sep, value = text.partition("=")
    if not sep or "." not in key or not key.split(".", 1)[0] or not key.split(".", 1)[1]:
        fail(PROG, f"--set {text}: expected Instance.property=value")
    return key, value


def _summary(d, wall_s: float) -> int:
    mode = "lockstep" if d.lockstep else "real time"
    print(f"{d.path}: ran {mode}" + (f", {d.time:.3f} s simulated" if d.lockstep else "") + f" in {wall_s:.3f} s wall")
    status = 0
    for name in d.components:
        c = d[name]
        line = f"  {name} ({c.type}): {c.state}"
        stats = c.activity_stats
        if stats:
            line += (f", {c.activity_kind} {stats['cycles']} cycles, mean {stats['mean_s'] * 1e6:.1f} us,"
                     f" max {stats['max_s'] * 1e6:.1f} us, {stats['overruns']} overruns")
        if c.state in ("RunTimeError", "Exception"):
            line += f": {c.message}"
            status = 1
        print(line)
    return status


def _final_state(d) -> dict:
    """Every component's state and every output port's last sample (NaN as null), for --final-json."""
    import numpy as np

    def plain(v):
        if v is None:
            return None
        if isinstance(v, dict):  # a record: its fields by name
            return {k: plain(x) for k, x in v.items()}
        a = np.asarray(v, dtype=float)
        return [None if not math.isfinite(x) else x for x in a.ravel().tolist()] if a.ndim else (
            float(a) if math.isfinite(float(a)) else None)

    out = {"time": d.time, "components": {}}
    for name in d.components:
        c = d[name]
        ports = {p: plain(c.ports[p].read()) for p in c.ports if not c.ports[p].is_input}
        out["components"][name] = {"type": c.type, "state": c.state, "message": c.message,
                                   "activity": c.activity_stats, "ports": ports}
    return out


def _parser() -> OneLineParser:
    p = OneLineParser(prog=PROG, description="Run a safedoor deployment file (Orocos cpf format).")
    p.add_argument("file", nargs="?", help="deployment XML file (default: none, required unless --list)")
    p.add_argument("--set", action="append", default=[], metavar="INSTANCE.PROPERTY=VALUE",
                   help="override a property, repeatable (default: none; valid: a property the component has, "
                        "a value of its type within its range; --list shows them)")
    p.add_argument("--lockstep", action="store_true",
                   help="simulated time, as fast as possible, needs --duration (default: off, real time)")
    p.add_argument("--duration", type=float, metavar="S",
                   help="run for S seconds, simulated with --lockstep (default: none, until SIGINT or SIGTERM; "
                        "valid: (0, inf) s)")
    p.add_argument("--list", action="store_true",
                   help="list every component type with its interface and exit (default: off)")
    p.add_argument("--final-json", metavar="FILE",
                   help="at the end, write every component's state and output ports' last values to FILE "
                        "(default: none; valid: a writable path)")
    p.add_argument("--ready-fd", type=int, metavar="FD",
                   help="once every component is started, write the line 'ready' to this inherited file descriptor "
                        "and close it (how a parent process waits for the deployment; default: none; valid: an open, inherited file descriptor number)")
    return p


def _check(args) -> None:
    """The options that argparse cannot check alone; one line and exit status 2 for the first at fault."""
    if not args.file:
        fail(PROG, "a deployment file is required (or --list)")
    if args.duration is not None and not (args.duration > 0 and math.isfinite(args.duration)):
        fail(PROG, f"--duration {args.duration}: must be a finite number > 0")
    if args.lockstep and args.duration is None:
        fail(PROG, "--lockstep needs --duration S")


def _load(safedoor, args):
    """The deployment, or None once its problems are printed (one a line)."""
    overrides = dict(_parse_set(s) for s in args.set)
    try:
        return safedoor.Deployment.load(args.file, overrides=overrides, lockstep=args.lockstep)
    except safedoor.DeploymentError as e:
        for line in e.problems:
            print(line, file=sys.stderr)
        return None


def _stop_on_signals() -> dict:
    stop = {"requested": False}

    def on_signal(signum, _frame):
        stop["requested"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    return stop


def _say_ready(args) -> None:
    mode = "lockstep" if args.lockstep else "real time"
    print(f"{PROG}: {args.file} running ({mode}); SIGINT or SIGTERM stops it", file=sys.stderr, flush=True)
    if args.ready_fd is not None:
        with open(args.ready_fd, "w", closefd=True) as ready:
            ready.write("ready\n")


def _run(d, args, stop: dict, t0: float) -> None:
    """Start the deployment, then step it (lockstep) or wait (real time) until the duration or a signal."""
    d.apply_auto()
    _say_ready(args)
    if args.lockstep:
        remaining = args.duration
        while remaining > 1e-12 and not stop["requested"]:
            chunk = min(remaining, 0.1)
            d.step(chunk)
            remaining -= chunk
    else:
        deadline = None if args.duration is None else t0 + args.duration
        while not stop["requested"] and (deadline is None or time.monotonic() < deadline):
            time.sleep(0.01)


def _finish(d, args, wall_s: float) -> int:
    d.stop()
    status = _summary(d, wall_s)
    if args.final_json:
        import json

        with open(args.final_json, "w") as f:
            json.dump(_final_state(d), f, indent=1)
    d.cleanup()
    return status


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    import safedoor  # after parsing, so that --help works even without the extension

    if args.list:
        print(safedoor.describe_component_types(), end="")
        return 0
    _check(args)
    d = _load(safedoor, args)
    if d is None:
        return 2
    stop = _stop_on_signals()
    t0 = time.monotonic()
    try:
        _run(d, args, stop, t0)
    except (safedoor.Error, RuntimeError) as e:  # a refusal, or a C++ error the binding did not type
        print(f"{PROG}: error: {e}", file=sys.stderr)
        d.close()
        return 2
    return _finish(d, args, time.monotonic() - t0)


if __name__ == "__main__":
    sys.exit(main())
