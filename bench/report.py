"""docs/benchmarks.md from the figures of one bench/run_all.py run (the notes are written against them)."""
from __future__ import annotations

import json
from pathlib import Path

from safedoor import _core

QUALITY_NAMES = _core.FRI_QUALITY_NAMES  # FRI quality 0 UNACCEPTABLE .. 3 PERFECT


def _met(ok: bool) -> str:
    return "met" if ok else "**missed**"


def _load(info: dict, name: str) -> str:
    load = info.get("load_before", {}).get(name)
    return "" if load is None else f"(Load average over the minute before this run: {load:.2f}, on {info['nproc']} CPUs.)\n"


def _old_floor(b: dict) -> float:
    """bench_bare_mujoco's cost per step of the scene before issue 15 (every pair of the door, the box and the
    furniture tested: its variant "every pair tested ..."), NaN if it was not run."""
    old = next((v for v in b.get("variants", []) if v["name"].startswith("every pair tested")), None)
    return old["us_per_step"] if old else float("nan")


def floor_reading(b: dict) -> str:
    """What testing only the pairs that can touch saves, from the figures (5 %: the noise)."""
    old = _old_floor(b)
    if not old == old:
        return "The old scene was not measured (bench_bare_mujoco --no-variants)."
    saved = 100 * (1 - b["us_per_step"] / old)
    return (f"As built it costs {b['us_per_step']:.2f} µs per step, the old scene {old:.2f} µs: "
            + (f"{saved:.0f} % less." if saved > 5 else f"{saved:+.0f} %, within the noise."))


def lockstep_reading(l: dict) -> str:
    """Where the stack's cost beyond the floor goes, what 1.15 would leave for it, and for each missed target its
    measured cause and what would remove it, from the figures and bench/instruction_counts.json."""
    pc, floor = l["per_cycle_us"], 2 * l["bare"]["us_per_step"]
    budget = 0.15 * floor
    beyond = l["loop_us_per_cycle"] - floor
    emulator, controller = pc.get("LWRSim", 0) - floor, pc.get("FRI", 0)
    rest = beyond - emulator - controller - pc.get("Diagnostics", 0)
    text = (f"The stack spends {beyond:.1f} µs per cycle beyond the floor's {floor:.1f} µs: the emulator's own work "
            f"{emulator:.1f} µs, the controller {controller:.1f} µs, the executor and the Python task loop {rest:.1f} µs.")
    if beyond <= budget:
        text += f" That is within the {budget:.1f} µs that a ratio of 1.15 leaves."
    else:
        text += (f" A ratio of 1.15 leaves {budget:.1f} µs for all of it: the controller alone (the paper's "
                 f"trajectory generator and Cartesian impedance law, section 1) takes {controller / budget:.0%} of that.")
    rows = _instruction_rows()
    ratio = l.get("ratio", l["loop_us_per_cycle"] / floor)
    rtf = l.get("rtf_loop", 1000.0 / l["loop_us_per_cycle"])
    rtf_missed, ratio_missed = rtf < 28, ratio > 1.15
    if not rows or not (rtf_missed or ratio_missed):
        return text
    k = {key: r["after"] for key, r in rows.items() if key != "_"}
    cause = (f"By instructions (the table below) what is left beyond the physics' {k['physics']:.0f} k per cycle is "
             f"work the KRC or the paper's controller does every 1 ms, none of it twice any more: the emulator "
             f"{k['emulator']:.0f} k (the external-wrench estimate {k['wrench']:.0f} k: two J^T f products over the "
             f"constraint rows and two damped 6×6 solves, one of them for the tool's truth port; the measurement "
             f"{k['measurement']:.0f} k: link statistics, the KRC's commanded pose through the URDF, encoding; the "
             f"frame, Jacobian, mass matrix and gravity readout and law (5) at each substep), the controller "
             f"{k['controller']:.0f} k (CartesianImpedance {k['impedance']:.0f} k, most of it KDL's recursive pose and "
             f"Jacobian over the chain's segments), the executor and Diagnostics {k['executor']:.1f} k, and the Python "
             f"task loop {k['python']:.0f} k ({10 * k['python']:.0f} k per 10 ms period: the strategy's numpy "
             f"arithmetic, the command's record conversion, four port reads), which runs at far fewer instructions "
             f"per clock than MuJoCo.")
    remedies = ("What would remove more: a closed-form pose and Jacobian of the LWR4+ in place of KDL's solvers "
                "(CartesianImpedance and the KRC's commanded pose; the numbers would then differ from KDL's in the last "
                "bits, so the run would change within its tolerances rather than stay bit for bit the same), the "
                "tool's truth wrench computed only when read, and the task's period in C++ instead of Python.")
    missed = []
    if rtf_missed:
        missed.append(f"the real-time factor {rtf:.1f} misses 28 by "
                      f"{l['loop_us_per_cycle'] - 1000 / 28:.1f} µs per cycle")
    if ratio_missed:
        missed.append(f"stack / bare {ratio:.2f} misses 1.15 by {beyond - budget:.1f} µs per cycle")
    text += f"\n\nMissed: {' and '.join(missed)}. " + cause + " " + remedies
    if ratio_missed:
        text += (f" Even all three would leave the readout, the codec both ways, the impedance law and the "
                 f"executor, several µs against the {budget:.1f} µs of 1.15: that target is below what a KRC that "
                 f"sends its frame, Jacobian, mass matrix, gravity and wrench every 1 ms costs on top of bare "
                 f"MuJoCo, which computes none of them.")
    return text


def _instruction_rows() -> dict:
    """bench/instruction_counts.json's rows by key ({} if absent)."""
    import json
    from pathlib import Path

    path = Path(__file__).with_name("instruction_counts.json")
    if not path.exists():
        return {}
    ic = json.loads(path.read_text())
    return {"_": ic, **{r["key"]: r for r in ic["rows"]}}


def instruction_counts() -> str:
    """bench/instruction_counts.json as a table (callgrind's counts before and after this branch's work), or ""."""
    rows = _instruction_rows()
    if not rows:
        return ""
    ic = rows["_"]
    table = "\n".join(f"| {r['what']} | {r['before']:.1f} | {r['after']:.1f} | {100 * (r['after'] / r['before'] - 1):+.0f} % |"
                      for r in ic["rows"])
    phys, stack, whole = rows["physics"], rows["stack"], rows["whole"]
    return (f"Instruction counts ({ic['date']}, `bench/instruction_counts.json`): {ic['what']}. Before: {ic['before']}; "
            f"after: {ic['after']}.\n\n| k instructions per cycle | before | after | |\n|---|---|---|---|\n{table}\n\n"
            f"In instructions the stack's C++ is {stack['before'] / phys['before']:.2f} × the physics before and "
            f"{stack['after'] / phys['after']:.2f} × after, the whole process {whole['before'] / phys['before']:.2f} × and "
            f"{whole['after'] / phys['after']:.2f} × ({ic['history']}). The wall-clock ratio above adds what instructions "
            f"do not count: the Python interpreter's and the controller's lower instructions per clock than MuJoCo's "
            f"vectorised loops, cache misses, and the machine's other load.\n")


def targets(r: dict) -> list[tuple[str, str, str, bool]]:
    c, s, l, rt, b = r["controller"], r["scaling"], r["lockstep"], r["realtime"]["idle"], r["bare"]
    return [
        ("controller cycle, median", f"{c['median_us']:.2f} µs", "≤ 5 µs", c["median_us"] <= 5),
        ("controller cycle, p99.9", f"{c['p999_us']:.1f} µs", "≤ 25 µs", c["p999_us"] <= 25),
        ("heap allocations per controller cycle", f"{c['allocations'] / c['total_cycles']:g}", "0", c["allocations"] == 0),
        ("runtime cost per component-cycle", f"{s['chain_fit'][1]:.0f} ns; per component ×{s['chain_growth']:.2f} "
         "from 1 to 64 components", "linear (×1.5 at most), small", s["chain_growth"] <= 1.5),
        ("lockstep: stack / bare physics", f"{l['ratio']:.2f}", "≤ 1.15", l["ratio"] <= 1.15),
        ("lockstep: real-time factor of the loop", f"{l['rtf_loop']:.1f}", "≥ 28", l["rtf_loop"] >= 28),
        ("lockstep floor: bare MuJoCo per 0.5 ms step", f"{b['us_per_step']:.2f} µs (old scene {_old_floor(b):.2f} µs)",
         "below the old scene's", b["us_per_step"] < _old_floor(b)),
        ("real time, idle: lowest FRI quality", QUALITY_NAMES[int(rt["worst"]["quality"])], "≥ OK",
         rt["worst"]["quality"] >= _core.FRI_QUALITY_OK),
        ("real time, idle: KRC misses (miss_counter)", f"{rt['miss_counter']:.0f} in {rt['seconds']:.0f} s", "0",
         rt["miss_counter"] == 0),
    ] + _study_targets(r.get("study")) + _search_targets(study_search())


def _loading(s: dict) -> str:
    """The loading table in words, from its figures, and the same bench before the change, for comparison."""
    n, last = s["load_sizes"], s["load_sizes"][-1]
    return (f"Loading (the last table) builds N periodic 1 ms Counters from one file, each N in a fresh process: "
            f"{s['load_fit'][1] * 1e6:.0f} µs per component (fit: {s['load_fit'][0]:.3f} s + "
            f"{s['load_fit'][1] * 1e6:.1f} µs × N), {s['load_s'][-1]:.2f} s for {last}; each component adds "
            f"{s['resident_fit'][1] * 1024:.1f} KB of resident memory ({s['resident_mb'][-1]:.0f} MB for {last}). Per "
            f"component, from N = {n[0]} to {last}, the load time changes ×{s['load_growth']:.2f} and the memory "
            f"×{s['resident_growth']:.2f}. One 1 ms cycle of all {last} costs {s['load_cycle_us'][-1] / 1e3:.1f} ms "
            f"({s['load_cycle_us'][-1] / last:.2f} µs per component-cycle). For comparison, the same bench at commit "
            "dd44b38, before the peers were held once (every component kept its own list of all the others) and "
            "before the lockstep executor kept its periodic activities in a heap (it scanned them all for the next "
            "one due): 1.2 s and 241 MB for 5000, 3.0 s and 864 MB for 10000, 16.6 s and 3252 MB for 20000, whose "
            "1 ms cycle took 20.7 s.")


def _study_targets(st: dict | None) -> list[tuple[str, str, str, bool]]:
    if not st:
        return []
    return [("K/B study: parallel efficiency per core", f"{st['efficiency']:.2f} on {st['workers']} workers", "≥ 0.85",
             st["efficiency"] >= 0.85),
            ("K/B study: per-task overhead over the direct run", f"{100 * st['overhead']:+.1f} %", "≤ 5 %",
             st["overhead"] <= 0.05)]


def study_search() -> dict | None:
    """bench/bench_study_search.py's figures, kept in bench/study_search.json (too long a run for `make bench`:
    the file is rewritten by `python bench/bench_study_search.py --json bench/study_search.json`)."""
    path = Path(__file__).resolve().parent / "study_search.json"
    return json.loads(path.read_text()) if path.exists() else None


def _search_targets(ss: dict | None) -> list[tuple[str, str, str, bool]]:
    if not ss:
        return []
    r = ss["results"]
    full, ada = r["full grid"], r["adaptive, pruned"]
    ratio = ada["computed"] / full["computed"]
    same = ada["recommendation"] == full["recommendation"]
    return [("K/B study: adaptive search's runs to the full grid's recommendation",
             f"{ratio:.2f} of the full grid's runs" + ("" if same else " (a different recommendation)"), "≤ 1/3",
             ratio <= 1 / 3 and same)]


def search_section(ss: dict | None) -> str:
    """Section 7, the study's search: full grid, pruned, adaptive (bench/bench_study_search.py)."""
    if not ss:
        return ""
    r = ss["results"]
    full = r["full grid"]
    rows = "\n".join(f"| {name} | {x['computed']} | {x['computed'] / full['computed']:.2f} | {x['pruned']} | "
                      f"{x['points']} | {x['wall_s']:.0f} s | K {x['recommendation'][0]:g}, B {x['recommendation'][1]:g} |"
                      if x["recommendation"] else f"| {name} | {x['computed']} | | | | {x['wall_s']:.0f} s | none |"
                      for name, x in r.items())
    return f"""
## 7. The K/B study's search: full grid, pruned, adaptive

```
{ss['command']}
```
{ss['note']}

| search | runs computed | of the full grid's | runs pruned | points evaluated | wall time | recommendation |
|---|---|---|---|---|---|---|
{rows}

Each search started from an empty folder on one warmed-up local cluster of {ss['workers']} workers
({len(ss['grid'][0])} × {len(ss['grid'][1])} grid, {ss['doors']} doors; the paper's K/B on the same doors
included in every figure). Pruning cancels a point's remaining runs at its first failure, so it costs the
unsafe points little and the safe ones nothing: the recommendation stays the full grid's. The adaptive search
(docs/study.md) evaluates a coarse lattice, then only the cells around the best safe point, then its
neighbours; its runs are few because it evaluates few safe points, each of which costs every door. Load
average before: {ss['load_before']:.2f} on {ss.get('nproc', '?')} CPUs; the wall times are only as good as the
machine was idle, the run counts do not depend on it. Not rerun by `make bench` (it takes many minutes):
`python bench/bench_study_search.py --json bench/study_search.json` rewrites the figures.
"""


def study_section(info: dict, commands: dict, texts: dict, st: dict | None) -> str:
    """Section 5, the K/B study's engine (bench/bench_study.py)."""
    if not st:
        return ""
    return f"""
## 5. The K/B study's engine (Dask)

```
{commands['study']}
```
```
{texts['study']}
```
{_load(info, 'study')}
Each task is one whole lockstep door opening in a worker process of a Dask LocalCluster (the engine of
`scripts/select_impedance.py`, with its durable per-run files): throughput {st['one']['runs_per_s']:.3f} runs/s with
1 worker, {st['many']['runs_per_s']:.3f} runs/s with {st['workers']}; parallel efficiency
{st['efficiency']:.2f} per core. The per-task overhead compares the 1-worker sweep's wall time per run with
the same run made directly in one process ({st['direct_s']:.3f} s): {100 * st['overhead']:+.1f} %; of it, what the engine
adds outside the run itself (scheduling, transfer, the durable write of each run), measured against the
run's own time in the worker: {100 * st.get('engine_share', float('nan')):+.1f} %. The runs are CPU-bound, so any other load on
the cores comes off the efficiency and into the overhead: both figures are only as good as the machine
is idle (see the load above). Every process is warmed up before its clock starts (the imports and one short
run, as the engine does for each worker), and the direct runs are as many as each worker's. The CPU line
depends far less on the load (CPU time still varies by some 10 % with the other processes' use of the
caches): the run's own CPU time (its thread's) in a worker against the same run here, the CPU the engine
spends beside each run (the workers' event loops, the client, scheduler and nannies, the durable
writes), and the runs' share of all the CPU of the {st['workers']}-worker sweep ({st.get('cpu_efficiency', float('nan')):.2f}), which bounds
the efficiency when every core is busy. The engine keeps distributed's housekeeping rare (its event-loop
tick, memory and system monitors, profiler): by default they took about 12 % of a core beside 2 busy workers.
"""


def settings_reading(vs: dict) -> str:
    """What the model variants say about the settings as built, from their costs (5 %: the noise)."""
    solvers = {k: vs.get(f"solver {k}") for k in ("PGS", "CG")}
    slower = [k for k, v in solvers.items() if v is not None and v > 5]
    out = (f"Newton is cheaper than {' and '.join(slower)}" if slower else "Newton is not cheaper than PGS or CG here")
    cone = vs.get("elliptic friction cones")
    if cone is not None:
        out += (", pyramidal cones cheaper than elliptic ones" if cone > 5
                else f", elliptic cones cost {cone:+.0f} % (within the noise or cheaper)")
    cheaper = [f"{k} ({v:+.0f} %)" for k, v in vs.items() if v < -5]
    return out + (f". Cheaper than the model as built: {', '.join(cheaper)}." if cheaper
                  else ". No variant is cheaper than the model as built by more than the noise.")


def busy_reading(idle: dict, busy: dict, fifo: bool) -> str:
    """What the busy run adds to the idle one, from the figures."""
    more_misses = busy["miss_counter"] > idle["miss_counter"]
    more_stalls = (busy.get("wakeup") or {}).get("over_500us", 0) > (idle.get("wakeup") or {}).get("over_500us", 0)
    if not more_misses:
        return "The busy loop added no misses."
    if fifo and more_stalls and busy["steal_s"] > idle["steal_s"]:
        return ("The 1 ms threads run `SCHED_FIFO` inside the machine, yet the bare thread's late wake-ups and the "
                "steal time rose with the misses: the busy core costs this virtual machine CPU time at the host.")
    return "The busy loop added misses."


def write_report(info: dict, commands: dict, texts: dict, r: dict) -> str:
    """docs/benchmarks.md: the machine and the targets, then a section per benchmark with its command, its
    output and the readings of its figures."""
    runs = (info, commands, texts)
    return (_header(info, r) + _controller_section(*runs, r["controller"]) + _scaling_section(*runs, r["scaling"])
            + _lockstep_section(*runs, r["lockstep"]) + _model_section(*runs, r["bare"])
            + _realtime_section(*runs, r["realtime"]) + study_section(info, commands, texts, r.get("study"))
            + _video(info, commands, texts, r) + search_section(study_search()))


def _header(info: dict, r: dict) -> str:
    """The machine and every figure against its target."""
    rows = "\n".join(f"| {n} | {m} | {t} | {_met(ok)} |" for n, m, t, ok in targets(r))
    return f"""# Benchmarks

Measured by `make bench` (`bench/run_all.sh`, which runs `bench/run_all.py`); this file and
`docs/bench_scaling.png` are written by it. No test asserts a timing: `test/python/test_bench_smoke.py`
only runs each benchmark briefly so that they keep working.

| machine | |
|---|---|
| date | {info['date']} |
| CPU | {info['cpu']}, `nproc` = {info['nproc']} |
| kernel | {info['kernel']} |
| load average at start | {' '.join(f'{x:.2f}' for x in info['load'])} |
| commit | {info['commit']} (and any uncommitted changes) |
| build | Release (`-O3`), GCC, MuJoCo 2.2.2 from Debian |

## Figures against the targets

| figure | measured | target | |
|---|---|---|---|
{rows}

"""


def _controller_section(info: dict, commands: dict, texts: dict, c: dict) -> str:
    """1: the controller's cycle."""
    compute_us = c["decode_us"] + c["trajectory_generator_us"] + c["cartesian_impedance_us"] + c["encode_us"]
    return f"""## 1. Per-cycle cost of the controller side

```
{commands['controller']}
```
```
{texts['controller']}
```
{_load(info, 'controller')}
The real components wired by `deployment/lwr_controller.xml` (loaded with `Deployment::load`, lockstep):
the bench plays the KRC and sends each measurement datagram (command mode, JNT_IMP, the arm moving along a
joint-space sine, its frame and Jacobian from the URDF) from its own `UdpSocket` over loopback, waits until
it is readable, then times one cycle of the FRI component's activity: draining the socket (two `recvfrom`,
the second finding it empty), decoding, publishing, the slaves TrajectoryGenerator and CartesianImpedance,
encoding and `sendto` of the answer; the answer is then checked (reflected sequence, JNT_IMP flags). The
task layer's command is written every 10 cycles outside the timed part, as the Python task does every 10
ms. Allocations are counted inside the timed part by the tests' heap counter (`test/components/heap_counter.hpp`:
`malloc` interposed, where `operator new` and Eigen both end up), proved to see one before the run. The parts are the
codec's median in a loop and the slaves' mean cycle time from their activities: the computing (decode,
both slaves, encode) takes {compute_us:.1f} µs of the {c['median_us']:.1f} µs median; the rest is the
three socket calls, which the real deployment makes too. The cycle does the same work every time and
allocated {c['allocations']:.0f} times in {c['total_cycles']:.0f} cycles; read its tail (p99.9
{c['p999_us']:.1f} µs) beside section 4's count of the late wake-ups of a bare thread on this machine.

"""


def _scaling_section(info: dict, commands: dict, texts: dict, s: dict) -> str:
    """2: the runtime's cost against components and connections."""
    return f"""## 2. Scaling of the runtime

```
{commands['scaling']}
```
```
{texts['scaling']}
```
{_load(info, 'scaling')}
![cost per cycle against components and connections](bench_scaling.png)

Each case is a deployment file written to `/tmp` and loaded like any other, stepped in lockstep:
a chain is a periodic 1 ms Counter with N-1 Adder slaves, each reading the previous one's sum; the fan-out
keeps 65 components (a Counter and 64 Adder slaves) and connects N of them to `Counter.count`, so only the
connections change; the last column writes one `OutputPort<double>` with N DATA connections and no
components. A component-cycle (the activity's bookkeeping with two clock reads, the update, its port
writes, each also feeding a monitoring tap) costs about {s['chain_fit'][1]:.0f} ns, and the cost per
component grows ×{s['chain_growth']:.2f} from 1 to 64 components ({"within" if s['chain_growth'] <= 1.5
else "beyond"} the target's ×1.5 for linear); a connection-write costs {s['write_fit'][1]:.0f} ns. A
64-component deployment costs {s['chain_ns'][-1] / 1e3:.1f} µs per 1 ms cycle, {s['chain_ns'][-1] / 1e4:.2f} %
of the cycle.

{_loading(s)}

"""


def _lockstep_section(info: dict, commands: dict, texts: dict, l: dict) -> str:
    """3: the lockstep run against bare physics, and where its cycle goes."""
    pc, st = l["per_cycle_us"], l["stepping_us"]
    gain = 1 - st["1.0"] / st["0.01"]
    step_note = (f"calls of 1 s would save about {100 * gain:.0f} % of that" if gain > 0.05
                 else "longer calls would save nothing beyond the noise (5 %)")
    return f"""## 3. Lockstep throughput and the model's cost

```
{commands['lockstep']}
```
```
{texts['lockstep']}
```
{_load(info, 'lockstep')}
The stack is the default door opening, `run_door_opening(RunOptions())`, FRI over the in-process
datagram link that `deployment/door_sim.xml` chooses (the same bytes through the same codec, no socket);
the line "over loopback UDP" is the same run with `link="udp"`, bit for bit the same run
(`test/python/test_datagram_links.py`). Set-up (loading, model
compilation, inverse kinematics) is timed apart and left out of the loop's real-time factor. The floor is
`bench_bare_mujoco`: the model as the emulator's `ArmPhysics` builds it (the same scene, semi-implicit Euler,
the emulator's joint friction), copied and stepped bare by `mj_step1`/`mj_step2` with the arm gravity-compensated through `qfrc_applied`
and the door driven open along a 4.5 °/s ramp by a hinge torque, so it meets and pushes the box as in the
task, for the same simulated time; the two are run alternately and each keeps its fastest of three.

Per 1 ms cycle the stack spends {l['loop_us_per_cycle']:.1f} µs: the emulator {pc.get('LWRSim', 0):.1f} µs, of
which {2 * l['bare']['us_per_step']:.1f} µs are the two physics steps of the bare floor (the rest: law (5) at each
substep, the readout of frame, Jacobian, mass matrix and gravity torque once per cycle, the external-wrench
estimate, FRI encode and send); the controller {pc.get('FRI', 0):.1f} µs (section 1's cycle without its socket
calls); and {l['loop_us_per_cycle'] - pc.get('LWRSim', 0) - pc.get('FRI', 0) - pc.get('Diagnostics', 0):.1f} µs in
the executor and the Python task loop. Over loopback UDP the same run costs {l.get('udp_us_per_cycle', float('nan')):.1f} µs
per cycle. The task layer steps the deployment
one task period (10 ms) per call; the deployment alone, stepped in 1 ms, 10 ms and 1 s calls, costs
{st['0.001']:.1f}, {st['0.01']:.1f} and {st['1.0']:.1f} µs per cycle, so {step_note}.

What the cycle no longer does (the instruction table below; the run's `log.csv` and `summary.json` are unchanged,
opening and closing): the KRC's link statistics are computed once per change of their window, not three times a
cycle; the FRI codec loads and stores whole words instead of bytes; CartesianImpedance takes the flange pose from its
Jacobian's pass over the chain instead of a second forward kinematics (the same numbers bit for bit,
`test_kdl_vs_mujoco`); the wrench estimate's normal equations are solved by Cholesky. CartesianImpedance keeps its
own pose and Jacobian rather than the KRC's that FRI carries: those are float32 on the wire and MuJoCo's model, the
paper's law uses the controller's model, and the KRC's Jacobian is what it is checked against (`jacobian_tolerance`).
The task loop reads one field of FRI's status and of Diagnostics' record each period instead of converting both
records, and a port keeps its record schema instead of rebuilding it at every read and write.

{lockstep_reading(l)}

{instruction_counts()}

"""


def _model_section(info: dict, commands: dict, texts: dict, b: dict) -> str:
    """3, the model: where a physics step goes, and the settings' variants."""
    vs = {v["name"]: 100 * (v["us_per_step"] / b["us_per_step"] - 1) for v in b["variants"]}
    stages = sorted(b["stages_us"].items(), key=lambda kv: -kv[1])
    total = sum(b["stages_us"].values())
    variants = "\n".join(f"| {v['name']} | {v['us_per_step']:.2f} µs | {vs[v['name']]:+.0f} % |" for v in b["variants"])
    return f"""### The model

```
{commands['bare']}
```
```
{texts['bare']}
```
{_load(info, 'bare')}
Where a step goes (MuJoCo's stage timers, {total:.1f} µs per step with the timers on):
{', '.join(f'{k} {v:.1f} µs' for k, v in stages[:4])}. Every contact is one the experiment needs: the box
standing on the counter (about four points) and the door panel against the box once it is reached; the
arm's and the handle's geoms are already visual only (`contype = conaffinity = 0`), so no arm contact is
ever tested. About {b['nefc']:.0f} constraint rows per step: the weld (6), the seven joints' dry friction
(`frictionloss`, 7), the hinge's friction and limit, and 4 pyramidal rows per contact. Newton takes
{b['iterations']:.1f} iterations per step on average.

The same run with one setting changed in memory (the model files are unchanged):

| setting | µs per step | vs as built |
|---|---|---|
{variants}

The scene tests only the geometry pairs that can touch (`components/lwr_sim/door_scene.cpp`,
`contype`/`conaffinity`): the box against the counter, the floor and the door panel. The door never
reaches the counter, the floor or the cabinet, and the box never the cabinet; before, MuJoCo tested each of
those pairs at every step (the variant "every pair tested", the old floor). {floor_reading(b)} The run
is the same, bit for bit: none of the pairs left out ever made a contact (`test_door_scene`, a whole opening
through the box in both scenes). {settings_reading(vs)}

"""


def _realtime_section(info: dict, commands: dict, texts: dict, rt: dict) -> str:
    """4: two processes over loopback UDP, idle and (if run) with a busy core."""
    idle = rt["idle"]
    wake = idle.get("wakeup") or {}
    fifo_note, busy_note = _fifo_note(idle["fifo_threads"]), _busy_note(idle, rt.get("busy"))
    return f"""## 4. Real time: two processes over loopback UDP

```
{commands['realtime']}
```
```
{texts['realtime']}
```
{_load(info, 'realtime')}
The emulator runs in `safedoor-deploy deployment/lwr_sim.xml` (a second process), the controller from
`deployment/lwr_controller.xml` on real threads in the benchmark's process; once the KRC's quality is OK
the FRI component's `request_command_mode` is called, and during the run the task layer's hold command
(zero velocity, the task's impedance) is written every 10 ms while `friStatus` is sampled. {fifo_note} The "meanwhile" line is `bench_wakeup`, a small
cyclictest run alongside for the same seconds: one more `SCHED_FIFO` thread sleeping to absolute 1 ms
deadlines, with none of the stack.

During the idle run the bare `SCHED_FIFO` thread woke later than 500 µs {wake.get('over_500us', '?')}
times (max {wake.get('max_us', 0) / 1e3:.1f} ms) and the hypervisor took {idle['steal_s'] * 1e3:.0f} ms of CPU
time from this machine's {info['nproc']} CPUs. The KRC counted {idle['miss_counter']:.0f} misses; the emulator
overran {(idle['emulator'] or {}).get('overruns', 0):.0f} times over its whole run, and the FRI component found
{idle['superseded']:.0f} measurements superseded by a newer one (its thread woke too late to answer the
first). An answer that misses its cycle puts the spread of the KRC's last 100 answer delays (its jitter)
above 0.5 ms, which is quality BAD for the next 100 cycles. The KRC's mean latency over 100 cycles never
exceeded {idle['worst']['latency_s'] * 1e6:.0f} µs. {busy_note}
"""


def _fifo_note(fifo: dict) -> str:
    return ("Both 1 ms activities (the emulator's and FRI's) got `SCHED_FIFO`, priority 90."
            if fifo["controller"] >= 1 and fifo["emulator"] >= 1 else
            f"`SCHED_FIFO` was refused (threads with it: controller {fifo['controller']}, emulator "
            f"{fifo['emulator']}), so both 1 ms activities ran `SCHED_OTHER`.")


def _busy_note(idle: dict, busy: dict | None) -> str:
    """The busy run's figures beside the idle one's ("" without a busy run)."""
    if not busy:
        return ""
    wake = idle.get("wakeup") or {}
    return (f"With the busy loop pinned to the second core: {busy['miss_counter']:.0f} misses (idle "
            f"{idle['miss_counter']:.0f}), lowest quality {QUALITY_NAMES[int(busy['worst']['quality'])]}, "
            f"{busy['superseded']:.0f} measurements superseded (idle {idle['superseded']:.0f}), the bare thread's "
            f"wake-ups later than 500 µs {(busy.get('wakeup') or {}).get('over_500us', '?')} (idle "
            f"{wake.get('over_500us', '?')}), hypervisor steal {busy['steal_s'] * 1e3:.0f} ms (idle "
            f"{idle['steal_s'] * 1e3:.0f} ms); load average {busy['load'][0]:.1f} to {busy['load'][1]:.1f} (idle run "
            f"{idle['load'][0]:.1f} to {idle['load'][1]:.1f}), the busy loop counting 1. "
            + busy_reading(idle, busy, idle["fifo_threads"]["controller"] >= 1))


def _video(info: dict, commands: dict, texts: dict, r: dict) -> str:
    v = r.get("video")
    if not v:
        return ""
    extra = v["cli_video_s"] - v["cli_plain_s"]
    return f"""
## 6. Video: recording during the run, rendering after it

```
{commands['video']}
```
```
{texts['video']}
```
{_load(info, 'video')}
`--video` costs {extra:.1f} s on top of the {v['cli_plain_s']:.1f} s run, almost all of it after the run:
{v['frames']} frames of {v['width']}x{v['height']} rendered by MuJoCo 2.2 in an OSMesa context (Mesa's
llvmpipe, on the CPU) at {v['ms_per_frame']:.1f} ms a frame ({v['cpu_ms_per_frame']:.1f} ms of CPU time on its
threads), and H.264 encoding by ffmpeg ({v['render_encode_s']:.1f} s together; the frames are piped to ffmpeg as
they are rendered, so that libx264, preset veryfast, encodes one while the next is drawn). The command took
{v['cli_video_cpu_s']:.1f} s of CPU time with the video, {v['cli_plain_cpu_s']:.1f} s without. What a frame costs:
llvmpipe's two rasterising threads do about four fifths of the work; multisampling (4×, llvmpipe's only
count above none) about triples it, and is kept, as edges and the frame's thin seal stair-step without it; the
light's shadow map is drawn at 1024 texels a side, not MuJoCo's 4096 (a third of the frame's time, for
shadows that differ in 0.02 % of the pixels); the overlay is drawn on the resolved picture, which is read
as RGBA. During the run only the
SceneRecorder works, a 25 Hz activity copying one port sample: the run took {v['run_recorded_s']:.2f} s with it
and {v['run_plain_s']:.2f} s without ({100 * (v['run_recorded_s'] / v['run_plain_s'] - 1):+.0f} %).
"""
