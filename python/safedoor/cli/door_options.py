"""The door scripts' command line (open_door.py, close_door.py, door_cycles.py): each option sets a field of
RunOptions, DoorScene or StrategyParams, whose default, unit, meaning and domain it takes (safedoor.params);
bad values end in one line naming the option, exit status 2; the outputs every run writes; and the video of
a run (--video ..., safedoor.video), recorded during it and rendered after it."""
from __future__ import annotations

import argparse
import csv
import json
import os
import re
import shutil
import sys
import tempfile
from dataclasses import fields, replace
from pathlib import Path

from safedoor.cli import exit_status
from safedoor.cli.common import OneLineParser, described, fail
from safedoor.door.door_task import LOG_COLUMNS, RunOptions, RunResult
from safedoor.task.link import SceneRecording
from safedoor.door.scene import DOOR_KEYS, KEY, DoorScene
from safedoor.params import ParameterError, show
from safedoor.door.strategy import LAWS, StrategyParams
from safedoor.paths import ROOT

# Each option and the field it sets: "scene" (DoorScene: every door key, its name with dashes), "params"
# (StrategyParams) or the RunOptions' own.
OPTIONS = [(f"--{k['name'].replace('_', '-')}", "scene", k["name"]) for k in DOOR_KEYS] + [
    ("--v-max", "params", "v_max_mps"), ("--f-brake", "params", "f_brake_n"), ("--f-limit", "params", "f_limit_n"),
    ("--stiffness", "params", "stiffness_n_per_m"), ("--damping", "params", "damping_ns_per_m"),
    ("--period", "params", "period_s"), ("--ramp", "params", "ramp_s"), ("--law", "params", "law"),
    ("--max-time", "run", "max_time_s"), ("--ft-noise", "scene", "ft_noise_std_n"), ("--seed", "run", "seed"),
]
PARTS = {"scene": DoorScene, "params": StrategyParams, "run": RunOptions}
OPTION_OF = {name: option for option, _, name in OPTIONS}
OPTIONS_BY_FLAG = {entry[0]: entry for entry in OPTIONS}


def _field(part: str, name: str):
    return next(f for f in fields(PARTS[part]) if f.name == name)


# The defaults of the strategy's options: the validated recommendation of the K/B study (make study writes it),
# K, B, the ramp and the stop law; --paper selects what the paper published instead (StrategyParams' defaults).
RECOMMENDATION = ROOT / "docs" / "impedance_recommendation.json"
PAPER = {option: _field("params", name).default for option, part, name in OPTIONS if part == "params"}


def recommended_defaults(path: Path = RECOMMENDATION) -> dict:
    """The recommendation's values by option (K, B, ramp, law and the limits it has), the paper's for the rest;
    a one-line ValueError naming the file when it cannot be used."""
    from safedoor.cli.params_file import read_params

    return {**PAPER, **read_params(path)}


def _help(part: str, name: str, default) -> str:
    """An option's help: its meaning, its default with its unit and its valid values (a door key's range from
    the key table, else the field's own)."""
    f = _field(part, name)
    unit = f.metadata["unit"]
    if part == "scene" and name in KEY:
        key = KEY[name]
        zero = f" ({key['zero']})" if key.get("zero") and default == 0 else ""
        shown = show(default) + (f" {unit}" if unit else "")
        return f"{key['doc']} (default: {shown}{zero}; valid: {key['range'].replace('|', ' or ')})"
    return described(f.metadata["doc"], default, unit, f.metadata.get("valid", ""))


def door_parser(prog: str, description: str, defaults: dict | None = None) -> argparse.ArgumentParser:
    """A parser with the options of OPTIONS, each with its field's default (the strategy's:
    the recommendation's, recommended_defaults(); or the one in defaults, by option), unit, meaning and valid
    values (a door key's range), and --paper, --realtime, --out; the exit statuses in its epilog."""
    p = OneLineParser(prog=prog, description=description, epilog=exit_status.epilog())
    try:
        recommended = recommended_defaults()
    except ValueError as e:
        fail(prog, str(e))
    for option, part, name in OPTIONS:
        f = _field(part, name)
        unit, default = f.metadata["unit"], {**recommended, **(defaults or {})}.get(option, f.default)
        choices = (KEY[name]["choices"] if part == "scene" and name in KEY and KEY[name]["kind"] == "choice"
                   else LAWS if name == "law" else None)
        kind = str if choices else {"seed": int}.get(name, float)
        metavar = "|".join(choices) if choices else {"seed": "N"}.get(name, unit.upper() or "X")
        p.add_argument(option, type=kind, default=default, metavar=metavar, choices=choices,
                       help=_help(part, name, default))
    p.add_argument("--realtime", action="store_true",
                   help="the emulator in a second process, real time over UDP (default: off, lockstep simulation)")
    p.add_argument("--link", choices=["udp", "in_process"], default=None,
                   help="lockstep: how FRI datagrams travel, the same run either way (default: deployment/"
                        "door_sim.xml's, in_process; valid: udp or in_process, not with --realtime)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="write summary.json, log.csv and forces_velocities.png there, creating it (default: none, "
                        "nothing written; valid: a writable folder; docs/outputs.md describes every field)")
    p.add_argument("--params", type=Path, default=None, metavar="FILE",
                   help="K, B, ramp, law (and limits) from select_impedance.py's recommendation.json; options given "
                        "win (default: none; valid: a JSON file with those keys, not with --paper)")
    p.add_argument("--paper", action="store_true",
                   help="exactly what the paper published: K 4000 N/m, B 80 Ns/m, law (18) every 10 ms, no ramp "
                        f"(default: off, {RECOMMENDATION.relative_to(ROOT)}, the validated recommendation)")
    return p


def _dest(option: str) -> str:
    return option[2:].replace("-", "_")


def _pre_parser(prog: str) -> argparse.ArgumentParser:
    """The options that decide other options' defaults: --paper, --params FILE and --kind (a drawer's start)."""
    pre = OneLineParser(prog=prog, add_help=False)
    pre.add_argument("--params", type=Path, default=None)
    pre.add_argument("--paper", action="store_true")
    pre.add_argument("--kind", default=None)
    return pre


def parse_door_args(prog: str, parser: argparse.ArgumentParser, argv: list[str] | None
                    ) -> tuple[argparse.Namespace, dict[str, str]]:
    """The command line parsed, after setting the parser's defaults from --paper (what the paper published),
    --params FILE (its values) and --kind drawer (--start-angle 0: a script's door left open is a drawer shut),
    so that an option given on the command line wins. Also returns where each value of the file came from, by
    option ("--params FILE:LINE: 'key'", for messages about it); a bad file fails in one line."""
    first, _ = _pre_parser(prog).parse_known_args(argv)
    if first.paper and first.params is not None:
        fail(prog, f"--paper and --params {first.params}: choose one")
    defaults, from_file = dict(PAPER) if first.paper else {}, {}
    if first.params is not None:
        from safedoor.cli.params_file import params_defaults

        try:
            values, from_file = params_defaults(first.params)
        except ValueError as e:
            fail(prog, str(e))
        defaults.update(values)
    if first.kind == "drawer":
        defaults["--start-angle"] = 0.0
    parser.set_defaults(**{_dest(option): value for option, value in defaults.items()})
    return parser.parse_args(argv), from_file


def parse_one_phase(prog: str, parser: argparse.ArgumentParser, argv: list[str] | None):
    """A single opening's or closing's command line: the options (parse_door_args), the run's RunOptions
    validated, --out created and the --video options checked (safedoor.video.VideoOptions, None without)."""
    a, from_file = parse_door_args(prog, parser, argv)
    opts = run_options(prog, a, argv, from_file)
    prepare_out(prog, a.out)
    return a, opts, video_options(prog, a)


def run_options(prog: str, a: argparse.Namespace, argv: list[str] | None, from_file: dict[str, str] | None = None,
                **scene) -> RunOptions:
    """RunOptions from the parsed options (argv: the command line, to name the options it gives in messages;
    from_file: where a --params file's values came from, parse_door_args; scene: DoorScene fields the script
    sets itself), validated (StrategyParams.validate: K and B within the stable range of the 1 ms impedance
    loop too); a bad value fails in one line naming its option, or the file's line and key."""
    argv = sys.argv[1:] if argv is None else argv
    from_file = from_file or {}
    values = {part: {name: getattr(a, _dest(option)) for option, q, name in OPTIONS if q == part} for part in PARTS}
    if a.link is not None and a.realtime:
        fail(prog, f"--link {a.link}: lockstep only (with --realtime the emulator is another process: UDP)")
    opts = RunOptions(scene=DoorScene(**{**values["scene"], **scene}), params=StrategyParams(**values["params"]),
                      realtime=a.realtime, link=a.link, **values["run"])
    opts = checked(prog, opts, given=given_options(argv), from_file=from_file)
    from safedoor.door.impedance_stability import instability

    unstable = instability(opts.params.stiffness_n_per_m, opts.params.damping_ns_per_m)
    if unstable:
        fail(prog, in_file_words(unstable, from_file, given_options(argv)))
    return opts


def in_file_words(message: str, from_file: dict[str, str], given: set[str] = frozenset()) -> str:
    """A message about --stiffness/--damping, where a file gave them (from_file: by option, "where: key", as
    "--params FILE:LINE: 'stiffness'" or "FILE:LINE: cycle 2: stiffness"): "--params FILE:LINE: 'stiffness'
    1e+09: ..." (the file and line of the first one the message names)."""
    named = sorted((o for o in ("--stiffness", "--damping") if o in message and o in from_file and o not in given),
                   key=message.index)
    if not named:
        return message
    for o in named:
        message = message.replace(o, from_file[o].rsplit(": ", 1)[1])
    return f"{from_file[named[0]].rsplit(': ', 1)[0]}: {message}"


def given_options(argv: list[str]) -> set[str]:
    """The options argv gives ("--f-brake 30" and "--f-brake=30" alike)."""
    return {tok.split("=", 1)[0] for tok in argv if tok.startswith("--")}


# A rule between two options, as it reads when the user gave the second one and not the first: the message
# then names the option the user changed.
CONVERSES = {("--f-limit", "--f-brake"): "must be below --f-limit ({value})"}


def checked(prog: str, opts: RunOptions, where: str = "", given: set[str] = frozenset(),
            from_file: dict[str, str] | None = None) -> RunOptions:
    """opts validated, or a one-line error in the options' words (where: a prefix, as "cycle 2: "); given:
    the options on the command line, from_file: those a file set (a --params file, a campaign's table), each with
    where, as in_file_words takes it."""
    try:
        return opts.validate()
    except ParameterError as e:
        fail(prog, where + _message(e, given, from_file or {}, opts))


def _message(e: ParameterError, given: set[str], from_file: dict[str, str], opts: RunOptions) -> str:
    option = OPTION_OF.get(e.name, e.name)
    # "must be above f_brake_n (10)" -> "must be above --f-brake (10)"
    why = re.sub(r"\b[a-z]+_\w+\b", lambda m: OPTION_OF.get(m.group(0), m.group(0)), e.why)
    for (checked_option, other), converse in CONVERSES.items():
        if option == checked_option and other in why and (other in given or other in from_file) \
                and option not in given:
            value = getattr(_part_of(opts, OPTIONS_BY_FLAG[other]), OPTIONS_BY_FLAG[other][2])
            option, why, e = other, converse.format(value=show(e.value)), ParameterError(e.name, value, e.why)
    if option in from_file and option not in given:  # "--params FILE:LINE: 'key' = -5: ..."
        return f"{from_file[option]} = {show(e.value)}: {why}"
    return f"{option} {show(e.value)}: {why}"


def _part_of(opts: RunOptions, entry: tuple[str, str, str]):
    return {"scene": opts.scene, "params": opts.params, "run": opts}[entry[1]]


def option_message(e: ParameterError) -> str:
    """A ParameterError in the options' words: "--f-limit 5: must be above --f-brake (10)" (the field names in
    its reason, as "must be above f_brake_n (10)", become options too)."""
    why = re.sub(r"\b[a-z]+_\w+\b", lambda m: OPTION_OF.get(m.group(0), m.group(0)), e.why)
    return f"{OPTION_OF.get(e.name, e.name)} {show(e.value)}: {why}"


def with_params(opts: RunOptions, **params) -> RunOptions:
    """opts with some strategy parameters replaced (StrategyParams field names)."""
    return replace(opts, params=replace(opts.params, **params))


def prepare_out(prog: str, out: Path | None) -> None:
    """Creates an output folder before the run (its results must have somewhere to go), or fails."""
    if out is None:
        return
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        fail(prog, f"--out {out}: cannot create the folder ({e.strerror})")
    if not os.access(out, os.W_OK):
        fail(prog, f"--out {out}: the folder is not writable")


class LogFile:
    """log.csv written as the run goes, one whole line at a time (line-buffered): a run that dies or is killed
    leaves a log that is complete up to its last task period. on_row is None without a folder."""

    def __init__(self, out: Path | None):
        self.f = open(out / "log.csv", "w", buffering=1, newline="") if out else None
        if self.f:
            writer = csv.writer(self.f, lineterminator="\n")
            writer.writerow(LOG_COLUMNS)
        self.on_row = (lambda row: writer.writerow([f"{v:.6g}" for v in row])) if self.f else None

    def close(self) -> None:
        if self.f:
            self.f.close()


def write_outputs(out: Path | None, result: RunResult, params: dict, title: str, strategy: StrategyParams | None = None,
                  scene: DoorScene | None = None) -> None:
    """summary.json (with every option's value) and forces_velocities.png in out (log.csv: LogFile); strategy
    and scene: the run's, for the plot's reference lines and title."""
    s = result.summary
    s["params"] = {k: (str(v) if isinstance(v, Path) else v) for k, v in params.items()}
    if out:
        write_atomically(out / "summary.json", json.dumps(s, indent=2) + "\n")
        from safedoor.door.plots import plot_forces_velocities

        plot_forces_velocities(result.log, result.events, out / "forces_velocities.png", title=title,
                               closing=s.get("direction") == "close", params=strategy, scene=scene,
                               stop=f"{s['stop_reason']} ({s['stop_detail']})")


def write_atomically(path: Path, text: str) -> None:
    """path holds the old text or the new, never half of it (a temporary file renamed over it)."""
    tmp = path.with_name(f".{path.name}.partial")
    tmp.write_text(text)
    os.replace(tmp, path)


def print_summary(s: dict, out: Path | None) -> None:
    from safedoor.door.contract import limits_line

    print(f"stop: {s['stop_reason']} ({s['stop_detail']})")
    if s.get("limits") and limits_line(s["limits"]):
        print(limits_line(s["limits"]))
    opening = s.get("direction", "open") == "open"
    one_ms = f"{s['peak_force_z_1ms_n']:.2f}" if s.get("peak_force_z_1ms_n") is not None else "-"
    speed_1ms = f"{s['peak_speed_z_1ms_mps']:.4f}" if s.get("peak_speed_z_1ms_mps") is not None else "-"
    force = "peak F_z" if opening else "peak pushing force -F_z"
    where = (f"drawer {s['drawer_travel_m']:.3f} m (max {s['max_drawer_travel_m']:.3f})" if "drawer_travel_m" in s
             else f"door {s['door_angle_deg']:.1f} deg (max {s['max_door_angle_deg']:.1f})")
    print(f"{where}, {force} {s['peak_force_z_n']:.2f} N "
          f"(1 ms: {one_ms} N), speed z max {s['max_speed_z_mps']:.4f} (1 ms: {speed_1ms}) mean "
          f"{s['mean_speed_z_mps']:.4f} m/s, {s['duration_s']:.1f} s simulated in {s['wall_s']:.1f} s")
    if s.get("person"):
        p = s["person"]
        print(f"person ({p['region']}): peak {p['peak_force_n']:.1f} N (transient limit {p['limit_transient_n']:g} N), "
              f"held {p['held_force_n']:.1f} N (quasi-static limit {p['limit_quasi_static_n']:g} N): "
              f"{'ok' if p['ok'] else 'NOT OK'}")
    if out:
        print(f"wrote {out / 'summary.json'}, {out / 'log.csv'}, {out / 'forces_velocities.png'}")


def video_options(prog: str, a: argparse.Namespace):
    """The --video options (safedoor.video.add_options) as VideoOptions, checked before the run (None without
    --video), or a one-line error."""
    from safedoor import video

    try:
        return video.options_from(a)
    except video.VideoError as e:
        fail(prog, str(e))


def run_params(a: argparse.Namespace) -> dict:
    """The options of the run, for summary.json: how it is viewed (--video ...) is not part of it, so that
    a run's files are the same with and without a video."""
    from safedoor.video import VIDEO_ARGS

    return {k: v for k, v in vars(a).items() if k not in VIDEO_ARGS}


def scene_recording(vo, seconds: float | None = None) -> SceneRecording | None:
    """A recording of the scene at vo's frame rate into a temporary folder (None without a video); seconds:
    how long it may last, when the run is not one phase (run_door sizes it then)."""
    if vo is None:
        return None
    states = Path(tempfile.mkdtemp(prefix="safedoor_video_")) / "scene_states.csv"
    return SceneRecording(states, 1.0 / vo.fps) if seconds is None else SceneRecording(states, 1.0 / vo.fps, seconds)


def write_video(prog: str, vo, scene: DoorScene, recording: SceneRecording, segments: list, still_segment: int = -1
                ) -> bool:
    """Renders the recording (safedoor.video.render_segments) and says so in a line, or prints the error;
    removes the recording. False on an error."""
    from safedoor import video

    try:
        r = video.render_segments(vo, scene, recording.path, segments, still_segment)
    except video.VideoError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return False
    finally:
        shutil.rmtree(recording.path.parent, ignore_errors=True)
    still = ""
    if vo.still:
        label = segments[still_segment].label
        still = f"; {vo.still} at t {r.still_time_s:.2f} s" + (f" of {label}" if label else "") + (
            "" if r.still_at_event else f" (the last frame: no event {vo.still_at})")
    print(f"wrote {vo.path}: {r.frames} frames {vo.width}x{vo.height} at {vo.fps:g} fps, {r.ms_per_frame:.1f} ms "
          f"a frame ({r.cpu_ms_per_frame:.1f} ms CPU), {r.total_s:.1f} s with encoding{still}")
    return True


def run_one_phase(prog: str, a: argparse.Namespace, opts: RunOptions, vo, run, title: str) -> int:
    """A script's single opening or closing: run(opts, progress=, on_row=) with the scene recorded for the
    video, log.csv as it goes, then summary.json, the figure, the console lines and the video. Returns the
    exit status (safedoor.cli.exit_status): the stop reason's, ERROR when the video failed, INTERRUPTED after
    SIGINT or SIGTERM (one line; the outputs written as far as the run went, no video)."""
    from safedoor import interrupts

    interrupts.install()  # (again: a library caller may not have)
    try:
        return _one_phase(prog, a, opts, vo, run, title)
    except interrupts.Interrupted as e:  # outside the run (writing, rendering): what was written stays
        return interrupted(prog, e.signal_name, a.out)


def _one_phase(prog: str, a: argparse.Namespace, opts: RunOptions, vo, run, title: str) -> int:
    from safedoor import video

    opts.record_scene = scene_recording(vo)
    log = LogFile(a.out)
    try:
        result = run(opts, progress=lambda line: print(line, file=sys.stderr, flush=True), on_row=log.on_row)
    finally:
        log.close()
    s = result.summary
    write_outputs(a.out, result, run_params(a), title, opts.params, opts.scene)
    if s["stop_reason"] == "interrupted":
        if opts.record_scene:
            shutil.rmtree(opts.record_scene.path.parent, ignore_errors=True)
        from safedoor import interrupts

        return interrupted(prog, interrupts.requested() or "a signal", a.out, s["duration_s"])
    print_summary(s, a.out)
    status = exit_status.of_stop(s["stop_reason"])
    if vo and not write_video(prog, vo, opts.scene, opts.record_scene, [video.Segment.of(result, opts.params)]):
        status = exit_status.worst([status, exit_status.ERROR])
    return status


def interrupted(prog: str, signal_name: str, out: Path | None, t_s: float | None = None) -> int:
    """The one line a SIGINT or SIGTERM ends a script with; exit_status.INTERRUPTED."""
    at = f" at t {t_s:.2f} s" if t_s is not None else ""
    wrote = f"; {out}/ has what was written (summary.json: stop interrupted)" if out else ""
    print(f"{prog}: interrupted by {signal_name}{at}{wrote}", file=sys.stderr)
    return exit_status.INTERRUPTED
