"""The paper's experiments as performed: alternating closing and opening of the door, in one continuous
simulation, each cycle with its own parameter set.

    python scripts/door_cycles.py [--cycles N] [--campaign FILE.toml] [--start-angle DEG] [--hinge right|left]
        [--door-width M] [--obstacle-mass KG] [any door key: --door-mass KG, --spring NM/RAD, ... (--help)] [--v-max M/S] [--f-brake N] [--f-limit N] [--stiffness N/M]
        [--damping NS/M] [--period S] [--ramp S] [--max-time S] [--realtime] [--seed N] [--out DIR]
        [--video FILE.mp4|.gif [--fps 25] [--video-size 960x540] [--camera front|top|side] [--still FILE.png]
         [--still-at a|b|c]]

A cycle closes the door (from --start-angle, default 30 deg, the first time), then opens it with the box in
its way (--obstacle-mass, put back at its place before every opening; lockstep only). The campaign file gives
each cycle's K, B, v_max, F_0, F_l, ramp and box mass as [[cycle]] tables (safedoor/door/campaign_file.py), taken in turn;
the options give what a table leaves out. --cycles defaults to the number of tables (1 without a file).
With --out: a folder per phase (01-close/, 01-open/, ...: summary.json, log.csv, forces_velocities.png),
summary.json, campaign.csv (a row per phase), campaign.png, and forces_velocities.png of the last opening.
--video renders the whole campaign after it ends, one video of every phase in turn, each frame naming its
phase (01-close, ...) and showing that phase's time and events; --still is the frame at --still-at of the last
opening (the phase of forces_velocities.png).
Bad options or campaign files: one line on stderr (file:line for the file), exit status 2.
"""
from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from dataclasses import replace

from safedoor import interrupts, video
from safedoor.cli import exit_status
from safedoor.cli.common import fail, one_line_interrupts
from safedoor.cli.door_options import (LogFile, checked, door_parser, in_file_words, interrupted, parse_door_args,
                                       prepare_out, print_summary, run_options, run_params, scene_recording,
                                       video_options, write_atomically, write_outputs, write_video)

PROG = "door_cycles.py"
# each phase's own figures, as its summary.json has them, in the campaign's summary.json
PHASE_FIGURES = ("peak_force_z_n", "peak_force_z_1ms_n", "max_speed_z_mps", "peak_speed_z_1ms_mps", "duration_s")


def parse(argv):
    p = door_parser(PROG, __doc__.split("\n\n")[0], defaults={"--start-angle": 30.0})
    p.add_argument("--cycles", type=int, default=None, metavar="N",
                   help="close-open cycles (default: the campaign's tables, or 1; valid: 1 or more)")
    p.add_argument("--campaign", type=Path, default=None, metavar="FILE.toml",
                   help="each cycle's parameter set as [[cycle]] tables, taken in turn (default: none, the options' "
                        "for every cycle; valid: a TOML file of [[cycle]] tables with the keys stiffness, damping, "
                        "v_max, f_brake, f_limit, ramp, obstacle_mass)")
    video.add_options(p, still_of="the last opening")
    a, from_file = parse_door_args(PROG, p, argv)
    if a.cycles is not None and a.cycles < 1:
        fail(PROG, f"--cycles {a.cycles}: must be at least 1")
    campaign = None
    if a.campaign is not None:
        from safedoor.door.campaign_file import CampaignError, load_campaign

        try:
            campaign = load_campaign(a.campaign)
        except CampaignError as e:
            fail(PROG, str(e))
    cycles = a.cycles if a.cycles is not None else (len(campaign.cycles) if campaign else 1)
    masses = {a.obstacle_mass} | {c.get("obstacle_mass", a.obstacle_mass) for c in (campaign.cycles if campaign else [])}
    if a.realtime and len(masses) > 1:
        fail(PROG, f"--campaign {a.campaign}: box masses differ between cycles ({', '.join(f'{m:g}' for m in sorted(masses))} "
                   "kg): the box is put back with its mass in lockstep only (the emulator is in another process)")
    box = max(masses)  # the scene has the box if any cycle needs one; each opening sets its mass
    base = run_options(PROG, a, argv, from_file, obstacle_mass=box)

    from safedoor.door.cycle_runs import cycle_sets

    sets = cycle_sets(base, cycles, campaign, lambda opts, i: _checked_cycle(campaign, opts, i))
    prepare_out(PROG, a.out)
    return a, base, sets, box > 0, video_options(PROG, a)


def _checked_cycle(campaign, opts, i: int):
    """Cycle i's options validated; a bad value a campaign table gave is named by its file, line and key."""
    from safedoor.door.impedance_stability import instability

    where = {}
    if campaign:
        from safedoor.door.campaign_file import CampaignError, check_cycle, sources

        try:
            check_cycle(campaign, i, {"f_brake": opts.params.f_brake_n, "f_limit": opts.params.f_limit_n})
        except CampaignError as e:
            fail(PROG, str(e))
        where = sources(campaign, i)
    opts = checked(PROG, opts, where=f"cycle {i + 1}: " if not where else "", from_file=where)
    unstable = instability(opts.params.stiffness_n_per_m, opts.params.damping_ns_per_m)
    if unstable:
        fail(PROG, in_file_words(unstable, where) if where else unstable)
    return opts


@one_line_interrupts(PROG)
def main(argv=None) -> int:
    """The campaign: its phases run, each phase's files and the campaign's written, the console lines, the
    video; the exit status of its worst phase (safedoor.cli.exit_status)."""
    a, base, sets, has_box, vo = parse(argv)
    recording = scene_recording(vo, seconds=sum(2 * cs.opts.max_time_s for cs in sets) + 120.0)
    run, error = _run(a, base, sets, has_box, recording)
    if run is None:
        _drop(recording)
        print(f"stop: error ({error})")
        return exit_status.ERROR
    try:
        _write_phases(a, base, run)
        if a.out:
            _write_campaign(a, base, sets, run)
    except interrupts.Interrupted as e:
        _drop(recording)
        return interrupted(PROG, e.signal_name, a.out)
    if interrupts.requested():
        _drop(recording)
        return interrupted(PROG, interrupts.requested(), a.out, run.phases[-1].t_end_s - run.phases[0].t_start_s)
    for ph in run.phases:
        print(f"cycle {ph.cycle} {ph.name}: ", end="")
        print_summary(ph.result.summary, None)
    if a.out:
        print(f"wrote {a.out}/: {', '.join(ph.folder for ph in run.phases)}, summary.json, campaign.csv, "
              f"campaign.png, forces_velocities.png (door angle, F_z and v_z over the campaign in campaign.png)")
    status = exit_status.worst(exit_status.of_stop(ph.result.summary["stop_reason"]) for ph in run.phases)
    if vo:
        openings = [i for i, ph in enumerate(run.phases) if ph.name == "open"]
        segments = [video.Segment.of(ph.result, ph.params, ph.folder) for ph in run.phases]
        if not write_video(PROG, vo, base.scene, recording, segments, openings[-1] if openings else -1):
            status = exit_status.worst([status, exit_status.ERROR])
    return status


def _drop(recording) -> None:
    if recording:
        shutil.rmtree(recording.path.parent, ignore_errors=True)


def _run(a, base, sets, has_box, recording):
    """The campaign on one link, each phase's log.csv written as it goes: (CampaignRun, None), or (None, why)
    when the link could not be set up or broke."""
    from safedoor.door.cycle_runs import run_campaign
    from safedoor.task.link import RunError, open_link

    logs: list[LogFile] = []

    def phase_log(cycle: int, name: str):
        if not a.out:
            return None
        folder = a.out / f"{cycle:02d}-{name}"
        folder.mkdir(exist_ok=True)
        logs.append(LogFile(folder))
        return logs[-1].on_row

    say = lambda line: print(line, file=sys.stderr, flush=True)  # noqa: E731
    with interrupts.deferred():  # a signal during the set-up ends the campaign at its first period
        link = open_link(base.scene, base.seed, base.realtime, link=base.link, record=recording)
        try:
            link.wait_for_command_mode()
            run = run_campaign(link, sets, has_box, base.realtime, on_phase_start=phase_log, progress=say)
        except RunError as e:
            return None, str(e)
        finally:
            for log in logs:
                log.close()
            link.close()
    run.final_door_angle_deg = link.final_door_angle_deg()
    return run, None


def _write_phases(a, base, run) -> None:
    """Each phase's summary.json and forces_velocities.png (its log.csv is written already)."""
    if not a.out:
        return
    for ph in run.phases:
        write_outputs(a.out / ph.folder, ph.result, {**run_params(a), **vars(ph.params)},
                      f"door_cycles.py: cycle {ph.cycle}, {'the closing' if ph.name == 'close' else 'the opening'}",
                      ph.params, replace(base.scene, obstacle_mass=ph.obstacle_mass_kg))


def _write_campaign(a, base, sets, run) -> None:
    """The campaign's summary.json (each phase's own figures), campaign.csv, campaign.png and the last
    opening's forces_velocities.png."""
    from safedoor.door.cycle_runs import trace_array, write_table
    from safedoor.door.plots import CampaignPhase, campaign_title, plot_campaign

    summary = {"cycles": len(sets), "final_door_angle_deg": run.final_door_angle_deg, "phases": [
        {"folder": ph.folder, "cycle": ph.cycle, "phase": ph.name, "stop_reason": ph.result.summary["stop_reason"],
         "stop_detail": ph.result.summary["stop_detail"], "start_angle_deg": ph.start_angle_deg,
         "door_angle_deg": ph.result.summary["door_angle_deg"],
         **{k: ph.result.summary[k] for k in PHASE_FIGURES}, "note": ph.note} for ph in run.phases]}
    summary["params"] = {k: (str(v) if isinstance(v, Path) else v) for k, v in run_params(a).items()}
    write_atomically(a.out / "summary.json", json.dumps(summary, indent=2) + "\n")
    write_table(a.out / "campaign.csv", run)
    trace = trace_array(run)
    t0 = trace[0, 0] if len(trace) else 0.0
    trace[:, 0] -= t0
    plot_campaign(trace, [CampaignPhase(ph.folder, ph.t_start_s - t0, ph.t_end_s - t0, ph.params, ph.obstacle_mass_kg)
                          for ph in run.phases], a.out / "campaign.png", title=campaign_title(len(sets), base.scene))
    openings = [ph for ph in run.phases if ph.name == "open"]
    if openings:  # the paper's Fig. 3: an opening that follows a closure
        shutil.copyfile(a.out / openings[-1].folder / "forces_velocities.png", a.out / "forces_velocities.png")


if __name__ == "__main__":
    sys.exit(main())
