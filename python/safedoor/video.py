"""Videos and stills of a door run, rendered after it, never during it.

During the run a SceneRecorder (components/video/scene_recorder.hpp) in the emulator's deployment samples
LWRSim's sceneState (the arm's joints, the hinge, the box) at the frame rate, in lockstep and in real time;
the task loop and the 1 ms path are untouched. After the run, safedoor._render (MuJoCo 2.2's renderer in
an OSMesa context, no display) builds the same scene, sets each recorded qpos, draws the overlay (time,
door angle, F_z, v_z, phase, events a/b/c, an arrow on the tool's z axis), and ffmpeg encodes the frames:
.mp4 as H.264, .gif as an animated GIF. A still is a PNG of the frame at an event. A campaign of phases
(door_cycles.py) is one video: its Segments in turn, each frame showing its own phase's time and events.
"""
from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from safedoor import cpf
from safedoor.errors import ConfigError

FORMATS = (".mp4", ".gif")
CAMERAS = ("front", "top", "side")  # components/video/scene_renderer.cpp
LOG_T, LOG_FZ, LOG_VZ, LOG_CMD_VZ = 0, 4, 7, 8  # columns of door_task.LOG_COLUMNS
LOG_DRAWER, LOG_PERSON = 10, 11


class VideoError(ConfigError):
    """A video option that cannot work (format, path, a missing program or library); one line saying why."""


@dataclass
class VideoOptions:
    path: Path
    fps: float = 25.0
    width: int = 960
    height: int = 540
    camera: str = "front"
    still: Path | None = None     # a PNG of the frame at still_at
    still_at: str = "b"           # event a, b or c


def parse_size(text: str) -> tuple[int, int]:
    """'960x540' -> (960, 960); VideoError naming the fault otherwise."""
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit():
        raise VideoError(f"--video-size {text}: expected WIDTHxHEIGHT in pixels, e.g. 960x540")
    size = int(w), int(h)
    if not all(16 <= v <= 4096 for v in size):
        raise VideoError(f"--video-size {text}: each side must be within [16, 4096] pixels")
    if any(v % 2 for v in size):
        raise VideoError(f"--video-size {text}: width and height must be even (H.264 and its 4:2:0 colour)")
    return size


def _writable(path: Path, option: str) -> None:
    folder = path.parent if str(path.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise VideoError(f"{option} {path}: cannot create the folder {folder} ({e.strerror})") from None
    if path.is_dir():
        raise VideoError(f"{option} {path}: is a folder, not a file")
    if not os.access(folder, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise VideoError(f"{option} {path}: not writable")


def check(opts: VideoOptions) -> None:
    """Everything a video needs, before the run: the format, the paths, ffmpeg and the renderer."""
    if opts.path.suffix.lower() not in FORMATS:
        raise VideoError(f"--video {opts.path}: unknown extension '{opts.path.suffix}' (use .mp4 or .gif)")
    if not (math.isfinite(opts.fps) and 1 <= opts.fps <= 120):
        raise VideoError(f"--fps {opts.fps:g}: must be within [1, 120] frames per second")
    if opts.camera not in CAMERAS:
        raise VideoError(f"--camera {opts.camera}: unknown (one of {', '.join(CAMERAS)})")
    if opts.still_at not in ("a", "b", "c"):
        raise VideoError(f"--still-at {opts.still_at}: must be the event a, b or c")
    _writable(opts.path, "--video")
    if opts.still is not None:
        if opts.still.suffix.lower() != ".png":
            raise VideoError(f"--still {opts.still}: must end in .png")
        _writable(opts.still, "--still")
    if shutil.which("ffmpeg") is None:
        raise VideoError("--video: ffmpeg not found on PATH; install the Debian package ffmpeg (apt-get install ffmpeg)")
    problem = renderer_module().osmesa_problem()
    if problem:
        raise VideoError(f"--video: {problem}; install the Debian package libosmesa6-dev (apt-get install libosmesa6-dev)")


def renderer_module():
    """safedoor._render, or VideoError naming what to install."""
    try:
        from safedoor import _render
    except ImportError as e:
        if "OSMesa" in str(e):
            raise VideoError(f"--video: Mesa's OSMesa library is missing ({e}); install the Debian package "
                             "libosmesa6-dev (apt-get install libosmesa6-dev)") from None
        raise VideoError(f"--video: the renderer safedoor._render is not built ({e}); install the Debian package "
                         "libosmesa6-dev and run make build") from None
    return _render


def recording_deployment(base: Path, states: Path, period_s: float, capacity: int) -> Path:
    """A deployment file next to `states`: `base` and a SceneRecorder writing LWRSim.sceneState to `states`."""
    recorder = cpf.component("SceneRecorder", "SceneRecorder", "PeriodicActivity",
                             {"Period": float(period_s), "Priority": 0, "Scheduler": "ORO_SCHED_OTHER"},
                             {"path": str(states.resolve()), "capacity": int(capacity)}, {"sceneState": "scene_state"})
    xml = cpf.properties_file(cpf.simple("Include", str(base.resolve())), recorder,
                              comment=f"Written by safedoor.video: {base.name} and a recorder of the scene's "
                                      "configuration, for a video.")
    out = states.with_name(states.stem + "_deployment.xml")
    out.write_text(xml)
    return out


def read_states(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """The recorder's file: sample times (recorder clock) and qpos rows."""
    with open(path, newline="") as f:
        rows = [row for row in csv.reader(f) if row and not row[0].startswith("#")]
    if not rows or not rows[0][0].startswith("t_s"):
        raise VideoError(f"{path}: not a SceneRecorder file (no t_s header)")
    data = np.array([[float(v) for v in row] for row in rows[1:]]).reshape(len(rows) - 1, -1)
    return data[:, 0], data[:, 1:]


_STOPS = {"angle": "door past 90 deg", "force": "F_z reached F_l", "stall": "stalled", "timeout": "--max-time",
          "error": "error", "closed": "door on the frame", "open": "drawer at its travel"}


def overlay(t: float, door_deg: float, row: np.ndarray | None, events: dict, v_max: float, ramp_s: float,
            stop_reason: str, direction: str = "open", label: str = "", show_person: bool = False
            ) -> list[tuple[str, str, str]]:
    """The texts of one frame: values top left, phase and the events so far top right. direction "close":
    the resisting force is the push -F_z and the commanded speed is along -z. label: the phase's name in a
    campaign ("01-open"), shown above the rest. A drawer shows its travel instead of the door's angle;
    show_person adds the person's contact force (log column person_force_n)."""
    fz = row[LOG_FZ] if row is not None else float("nan")
    vz = row[LOG_VZ] if row is not None else float("nan")
    sense = -1.0 if direction == "close" else 1.0
    cmd = sense * row[LOG_CMD_VZ] if row is not None else 0.0
    force, speed = ("-F_z", "-v_cmd") if direction == "close" else ("F_z", "v_cmd")
    a, b, c = (events.get(k) for k in "abc")
    if a is None or t < a:
        phase = "settling (impedance on)"
    elif c is not None and t >= c:
        phase = f"stopped ({stop_reason})"
    elif ramp_s > 0 and t < a + ramp_s:
        phase = "ramp to v_max"
    elif cmd < 0.999 * v_max:
        phase = f"braking (18): {speed} < v_max"
    else:
        phase = ("pushing" if direction == "close" else "pulling") + f": {speed} = v_max"
    names, texts = ["phase"], [phase]
    if label:
        names.insert(0, "run")
        texts.insert(0, label)
    stop = _STOPS.get(stop_reason, stop_reason).replace("F_z", force)
    for key, what in (("a", "motion ordered"), ("b", f"{force} > F_0"), ("c", stop)):
        te = events.get(key)
        if te is not None and t >= te:
            names.append(key)
            texts.append(f"{te:5.2f} s  {what}")
    drawer = row[LOG_DRAWER] if row is not None and len(row) > LOG_DRAWER else float("nan")
    person = row[LOG_PERSON] if row is not None and len(row) > LOG_PERSON else float("nan")
    where = ("drawer", f"{drawer:6.3f} m") if math.isfinite(drawer) else ("door", f"{door_deg:6.1f} deg")
    keys, values = ["time", where[0], "F_z", "v_z"], [f"{t:6.2f} s", where[1], f"{fz:6.2f} N", f"{vz:7.4f} m/s"]
    if show_person and math.isfinite(person):
        keys.append("person")
        values.append(f"{person:6.1f} N")
    return [("top left", "\n".join(keys), "\n".join(values)), ("top right", "\n".join(names), "\n".join(texts))]


@dataclass
class Segment:
    """A stretch of a video: one run, or one phase of a campaign, whose log's t = 0 is clock_zero_s on the
    recorder's clock (RunResult.clock_zero_s); label names it in a campaign ("01-close")."""
    summary: dict
    log: np.ndarray
    clock_zero_s: float
    params: object          # StrategyParams: v_max and the ramp, for the phase shown
    label: str = ""

    @classmethod
    def of(cls, result, params, label: str = "") -> "Segment":
        return cls(result.summary, result.log, result.clock_zero_s, params, label)

    @property
    def end_s(self) -> float:
        return self.clock_zero_s + float(self.summary["duration_s"])


@dataclass
class RenderReport:
    frames: int
    render_s: float     # rendering alone, wall clock
    total_s: float      # with encoding
    still_time_s: float | None = None
    still_at_event: bool = False  # False: the event did not happen, the still is the last frame
    render_cpu_s: float = 0.0     # rendering alone, CPU time of the process's threads (llvmpipe's included)

    @property
    def ms_per_frame(self) -> float:
        return 1e3 * self.render_s / self.frames if self.frames else float("nan")

    @property
    def cpu_ms_per_frame(self) -> float:
        return 1e3 * self.render_cpu_s / self.frames if self.frames else float("nan")


def _ffmpeg(opts: VideoOptions, path: Path) -> subprocess.Popen:
    """ffmpeg reading raw frames on stdin, writing path; in a session of its own, so that a Ctrl-C reaches
    this process alone, which then stops it (and removes what it wrote)."""
    cmd = ["ffmpeg", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{opts.width}x{opts.height}",
           "-r", f"{opts.fps:g}", "-i", "-"]
    if opts.path.suffix.lower() == ".mp4":
        cmd += ["-c:v", "libx264", "-preset", "veryfast", "-crf", "23", "-pix_fmt", "yuv420p", "-movflags", "+faststart"]
    else:
        cmd += ["-filter_complex", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4",
                "-loop", "0"]
    return subprocess.Popen(cmd + [str(path)], stdin=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)


@contextmanager
def whole_or_nothing(path: Path):
    """Yields a temporary name beside path (same extension, so that ffmpeg and matplotlib know the format);
    renamed to path when the block ends normally, removed when it raises (an error, an interrupt): a file
    under its final name is always whole."""
    tmp = path.with_name(f".{path.stem}.partial{path.suffix}")
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, path)


def render_run(opts: VideoOptions, scene, params, states: Path, clock_zero_s: float, summary: dict,
               log: np.ndarray, models_dir: Path | None = None) -> RenderReport:
    """Renders one recorded run to opts.path (and opts.still); `scene` a DoorScene, `params` StrategyParams,
    `states` the SceneRecorder's file, `clock_zero_s` the log's t = 0 on its clock (RunResult.clock_zero_s)."""
    return render_segments(opts, scene, states, [Segment(summary, log, clock_zero_s, params)], models_dir=models_dir)


def render_segments(opts: VideoOptions, scene, states: Path, segments: list[Segment], still_segment: int = -1,
                    models_dir: Path | None = None) -> RenderReport:
    """Renders the recorded frames from the first segment's start to the last one's end, one video: a frame
    belongs to the last segment started by its time, and shows that segment's time, values and events. The
    still (opts.still) is segments[still_segment] at event opts.still_at: its overlay is the log's row at the
    event, its scene the recorded frame nearest to it; without the event, that segment's last frame. Both
    files are written under a temporary name and renamed when whole (whole_or_nothing); a progress bar on a
    terminal (tqdm) counts the frames."""
    t0 = time.monotonic()
    times, qpos = _recorded_frames(opts, states, segments)
    r = _renderer(opts, scene, models_dir, qpos.shape[1], states)
    starts = np.array([sg.clock_zero_s for sg in segments])
    owner = np.clip(np.searchsorted(starts, times + 1e-9) - 1, 0, len(segments) - 1)  # each frame's segment
    report = RenderReport(frames=len(times), render_s=0.0, total_s=0.0)
    with whole_or_nothing(opts.path) as tmp:
        _encode(opts, r, tmp, [(segments[owner[k]], float(t - segments[owner[k]].clock_zero_s), q)
                               for k, (t, q) in enumerate(zip(times, qpos))], report)
    if opts.still is not None:
        k = range(len(segments))[still_segment]
        _write_still(opts, r, segments[k], times[owner == k], qpos[owner == k], report)
    report.total_s = time.monotonic() - t0
    return report


def _recorded_frames(opts: VideoOptions, states: Path, segments: list[Segment]) -> tuple[np.ndarray, np.ndarray]:
    """The recorder's times and qpos from the first segment's start to the last one's end."""
    times, qpos = read_states(states)
    keep = (times >= segments[0].clock_zero_s - 1e-9) & (times <= segments[-1].end_s + 1e-9)
    if not keep.any():
        raise VideoError(f"--video {opts.path}: nothing was recorded during the run")
    return times[keep], qpos[keep]


def _renderer(opts: VideoOptions, scene, models_dir: Path | None, nq: int, states: Path):
    from safedoor.paths import ROOT

    _render = renderer_module()
    try:
        r = _render.SceneRenderer(scene.keys(), str(ROOT / "models" if models_dir is None else models_dir), opts.width,
                                  opts.height)
    except (RuntimeError, ValueError) as e:
        raise VideoError(f"--video {opts.path}: {e}") from None
    if nq != r.nq:
        raise VideoError(f"{states}: {nq} qpos values a sample, the scene has {r.nq}")
    return r


def frame_texts(r, sg: Segment, t: float, q: np.ndarray) -> list[tuple[str, str, str]]:
    """The overlay of segment sg at its time t: the log's last row at or before t, the door angle from the
    log where it has one (lockstep), else from the recorded hinge."""
    log_t = sg.log[:, LOG_T] if len(sg.log) else np.zeros(0)
    i = int(np.searchsorted(log_t, t + 1e-9)) - 1
    row = sg.log[i] if i >= 0 else None
    hinge = math.degrees(q[r.hinge_qpos]) if r is not None and r.hinge_qpos >= 0 else float("nan")  # a drawer: none
    door = row[1] if row is not None and math.isfinite(row[1]) else hinge
    s = sg.summary
    return overlay(t, door, row, s.get("events") or {}, sg.params.v_max_mps, sg.params.ramp_s,
                   s.get("stop_reason", ""), s.get("direction", "open"), sg.label, show_person=bool(s.get("person")))


def _encode(opts: VideoOptions, r, path: Path, frames: list, report: RenderReport) -> None:
    """Each (segment, its time, qpos) rendered and piped to ffmpeg, which writes path; ffmpeg is stopped if
    this raises (an interrupt)."""
    from tqdm import tqdm

    enc = _ffmpeg(opts, path)
    try:
        size = shutil.get_terminal_size((100, 20))  # a terminal that gives no size (0 x 0): 100 x 20
        bar = tqdm(frames, desc=f"rendering {opts.path.name}", unit="frame", disable=not sys.stderr.isatty(),
                   leave=False, ncols=size.columns, nrows=size.lines)
        for sg, t, q in bar:
            t1, c1 = time.monotonic(), time.process_time()
            frame = r.render(q, opts.camera, frame_texts(r, sg, t, q))
            report.render_s += time.monotonic() - t1
            report.render_cpu_s += time.process_time() - c1
            enc.stdin.write(frame.data)  # the array itself, not a copy
    except BrokenPipeError:
        pass  # ffmpeg died: its status and message below
    except BaseException:
        enc.kill()
        enc.wait()
        raise
    enc.stdin.close()
    err = enc.stderr.read().decode(errors="replace").strip()
    if enc.wait() != 0:
        raise VideoError(f"--video {opts.path}: ffmpeg failed: {err.splitlines()[-1] if err else enc.returncode}")


def _write_still(opts: VideoOptions, r, sg: Segment, times: np.ndarray, qpos: np.ndarray,
                 report: RenderReport) -> None:
    """The still of segment sg (its recorded frames times, qpos): at its event opts.still_at, the overlay of
    the log's row at the event and the scene of the nearest frame; without the event, its last frame."""
    from matplotlib import image

    if not len(times):
        raise VideoError(f"--still {opts.still}: no frame was recorded during {sg.label or 'the run'}")
    te = (sg.summary.get("events") or {}).get(opts.still_at)
    k = len(times) - 1 if te is None else int(np.argmin(np.abs(times - sg.clock_zero_s - te)))
    t = float(times[k] - sg.clock_zero_s) if te is None else float(te)
    frame = r.render(qpos[k], opts.camera, frame_texts(r, sg, t, qpos[k]))
    with whole_or_nothing(opts.still) as tmp:
        image.imsave(tmp, frame)
    report.still_time_s, report.still_at_event = t, te is not None


def add_options(parser, still_of: str = "the run") -> None:
    """--video, --fps, --video-size, --camera, --still, --still-at on a task script's parser; still_of: whose
    event the still shows."""
    g = parser.add_argument_group("video (recorded at the frame rate during the run, rendered after it)")
    g.add_argument("--video", type=Path, default=None, metavar="FILE",
                   help="a video of the run, rendered after it (default: none; valid: a writable FILE.mp4, H.264, "
                        "or FILE.gif)")
    g.add_argument("--fps", type=float, default=25.0,
                   help="frames per simulated second (default: 25; valid: [1, 120])")
    g.add_argument("--video-size", default="960x540", metavar="WxH",
                   help="the frame's width and height in pixels (default: 960x540; valid: each even, within "
                        "[16, 4096])")
    g.add_argument("--camera", choices=CAMERAS, default="front", help="front (arm, door, box), top (above the "
                   "hinge) or side (default: front; valid: front, top or side)")
    g.add_argument("--still", type=Path, default=None, metavar="FILE.png",
                   help="a PNG of the run at --still-at, with --video (default: none; valid: a writable .png)")
    g.add_argument("--still-at", choices=["a", "b", "c"], default="b",
                   help=f"the event of {still_of} the still shows: a motion ordered, b the resisting force "
                        f"above F_0, c the stop (default: b; valid: a, b or c)")


VIDEO_ARGS = ("video", "fps", "video_size", "camera", "still", "still_at")


def options_from(args) -> VideoOptions | None:
    """The parsed options as VideoOptions (None without --video), checked; VideoError otherwise."""
    if args.video is None:
        if args.still is not None:
            raise VideoError(f"--still {args.still}: needs --video (the still is a frame of the video)")
        return None
    w, h = parse_size(args.video_size)
    opts = VideoOptions(path=args.video, fps=args.fps, width=w, height=h, camera=args.camera, still=args.still,
                        still_at=args.still_at)
    check(opts)
    return opts
