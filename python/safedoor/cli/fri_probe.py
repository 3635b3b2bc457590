"""safedoor-fri-probe: the first thing to point a real KRC at (docs/real-krc.md).

It binds the remote's UDP port, takes the first sender of a valid FRI 1.0 measurement as the KRC (the link is
then locked to it: datagrams from anywhere else are counted as foreign and never answered) and answers every
measurement in monitor mode only: the monitor-mode mirror of the robot (jntPos = cmdJntPos + cmdJntPosFriOffset,
the flags of the current control strategy, zero extra torque or wrench) with an empty KRL block, so it never asks
for command mode. Each second it prints what the KRC reports and what the probe refused; at the end it says
whether the link is fit to command, and its exit status says the same:

    0  fit: in the last second the KRC's quality was OK or PERFECT, its answer rate at least 0.9, the
       measurements came at 90 % or more of the KRC's sample rate, and no datagram was refused
    1  not fit (the last line says why)
    2  a bad option, or the port cannot be bound

The wire layout is KUKA's friComm.h (FRI 1.0: measurement 916 bytes, datagramId 0x2006; command 376 bytes,
0x1005), as components/fri/fri_codec.cpp encodes it."""
from __future__ import annotations

import math
import os
import select
import socket
import struct
import sys
import time
from dataclasses import dataclass, field

from safedoor import _core
from safedoor.cli.common import OneLineParser, described, fail, one_line_interrupts

PROG = "safedoor-fri-probe"
MSR_SIZE, MSR_ID = 916, 0x2006
CMD_SIZE, CMD_ID = 376, 0x1005
STATES = {0: "OFF", 1: "MON", 2: "CMD"}
QUALITIES = dict(enumerate(_core.FRI_QUALITY_NAMES))  # 0 UNACCEPTABLE .. 3 PERFECT (fri_types.hpp)
CONTROLS = {0: "OTHER", 1: "POSITION", 2: "CART_IMP", 3: "JNT_IMP"}
# cmdFlags of each control strategy's mirror (friComm.h FRI_CMD_*).
FLAGS = {1: 0x0001, 2: 0x0100 | 0x0400 | 0x1000 | 0x2000, 3: 0x0001 | 0x0004 | 0x0010 | 0x0020}


@dataclass
class Measurement:
    seq: int
    timestamp: float
    state: int
    quality: int
    msr_sample_time: float
    cmd_sample_time: float
    answer_rate: float
    latency: float
    jitter: float
    miss_rate: float
    miss_counter: int
    power: int
    control: int
    msr_jnt_pos: tuple
    msr_cart_pos: tuple
    commanded: tuple  # cmdJntPos + cmdJntPosFriOffset


def parse_measurement(data: bytes) -> Measurement | str:
    """The measurement, or the reason it is refused: 'size' or 'id' (a NaN counts as 'size': not FRI data)."""
    if len(data) != MSR_SIZE:
        return "size"
    seq, _refl, packet_size, datagram_id = struct.unpack_from("<HHHH", data, 0)
    if packet_size != MSR_SIZE:
        return "size"
    if datagram_id != MSR_ID:
        return "id"
    ts, state, quality, t_msr, t_cmd, _safety, rate, latency, jitter, miss_rate, misses = struct.unpack_from(
        "<fHHfffffffI", data, 140)
    power, control = struct.unpack_from("<HH", data, 180)
    q = struct.unpack_from("<7f", data, 216)
    cart = struct.unpack_from("<12f", data, 244)
    cmd = struct.unpack_from("<7f", data, 292)
    offset = struct.unpack_from("<7f", data, 320)
    values = (ts, t_msr, t_cmd, rate, latency, jitter, miss_rate) + q + cart + cmd + offset
    if not all(math.isfinite(v) for v in values):
        return "size"
    return Measurement(seq, ts, state, quality, t_msr, t_cmd, rate, latency, jitter, miss_rate, misses, power,
                       control, q, cart, tuple(a + b for a, b in zip(cmd, offset)))


def mirror_command(m: Measurement, send_seq: int) -> bytes:
    """The monitor-mode answer to m: KUKA's friRemote mirror, no KRL request."""
    b = bytearray(CMD_SIZE)
    struct.pack_into("<HHHH", b, 0, send_seq & 0xFFFF, m.seq, CMD_SIZE, CMD_ID)
    struct.pack_into("<I", b, 140, FLAGS.get(m.control, 0))
    struct.pack_into("<7f", b, 144, *m.commanded)
    if m.control == 2:
        struct.pack_into("<12f", b, 172, *m.msr_cart_pos)
        struct.pack_into("<6f", b, 352, *[0.7] * 6)
    elif m.control == 3:
        struct.pack_into("<7f", b, 300, *[0.7] * 7)
    return bytes(b)


@dataclass
class Second:
    """What one second of the link showed."""
    received: int = 0
    refused: dict = field(default_factory=lambda: {"size": 0, "id": 0, "stale": 0, "duplicate": 0})
    gaps: int = 0
    foreign: int = 0
    last: Measurement | None = None


class Probe:
    def __init__(self, sock: socket.socket):
        self.sock = sock
        self.krc = None
        self.last_seq = None
        self.send_seq = 0
        self.total_refused = 0
        self.total_foreign = 0

    def take(self, data: bytes, sender, sec: Second) -> None:
        if self.krc is not None and sender != self.krc:
            sec.foreign += 1
            self.total_foreign += 1
            return
        m = parse_measurement(data)
        if isinstance(m, str):
            sec.refused[m] += 1
            self.total_refused += 1
            return
        if self.last_seq is not None:
            step = (m.seq - self.last_seq) & 0xFFFF
            if step == 0 or step >= 0x8000:
                sec.refused["duplicate" if step == 0 else "stale"] += 1
                self.total_refused += 1
                return
            sec.gaps += step - 1
        self.krc = sender
        self.last_seq = m.seq
        sec.received += 1
        sec.last = m
        self.send_seq += 1
        self.sock.sendto(mirror_command(m, self.send_seq), sender)


def report_line(t: int, sec: Second) -> str:
    r = sec.refused
    refusals = f"refused size {r['size']} id {r['id']} stale {r['stale']} duplicate {r['duplicate']}, gaps {sec.gaps}"
    m = sec.last
    if m is None:
        return f"{t:4d} s  no measurement  {refusals}, foreign {sec.foreign}"
    q = " ".join(f"{a:+.4f}" for a in m.msr_jnt_pos)
    return (f"{t:4d} s  KRC {STATES.get(m.state, m.state)} quality {QUALITIES.get(m.quality, m.quality)}  "
            f"answer rate {m.answer_rate:.3f} latency {m.latency * 1e3:.3f} ms jitter {m.jitter * 1e3:.3f} ms "
            f"misses {m.miss_counter}  {sec.received} msr/s (msr {m.msr_sample_time * 1e3:.1f} ms, cmd "
            f"{m.cmd_sample_time * 1e3:.1f} ms)  power 0x{m.power:02x} control {CONTROLS.get(m.control, m.control)}  "
            f"q [{q}] rad  {refusals}, foreign {sec.foreign}")


def verdict(last: Second | None, probe: Probe) -> str:
    """'' when fit to command, else why not."""
    if last is None or last.last is None:
        return "no measurement in the last second"
    m = last.last
    if not _core.FRI_QUALITY_OK <= m.quality < len(QUALITIES):  # OK or PERFECT
        return f"KRC quality {QUALITIES.get(m.quality, m.quality)} (OK or PERFECT needed)"
    if m.answer_rate < 0.9:
        return f"KRC answer rate {m.answer_rate:.3f} (0.9 needed)"
    expected = 1.0 / m.msr_sample_time if m.msr_sample_time > 0 else 0.0
    if last.received < 0.9 * expected:
        return f"{last.received} measurements in the last second, {expected:.0f} expected"
    if probe.total_refused:
        return f"{probe.total_refused} datagrams refused (size, id or sequence)"
    return ""


def _real_time_priority() -> bool:
    """SCHED_FIFO at the FRI component's priority (deployment/lwr_controller.xml), if the system allows it: a
    probe at normal priority on a busy host answers late and makes a good link look bad."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(90))
        return True
    except (AttributeError, PermissionError, OSError):
        return False


@one_line_interrupts(PROG)
def main(argv: list[str] | None = None) -> int:
    p = OneLineParser(prog=PROG, description="Listen for a KUKA KRC on FRI 1.0 and answer in monitor mode only.")
    p.add_argument("--port", type=int, default=49938,
                   help="UDP port to bind (default: 49938, FRI's; valid: 0 to 65535, 0: any free one)")
    p.add_argument("--host", default="0.0.0.0",
                   help="address to bind (default: 0.0.0.0, every interface; valid: an IPv4 address of this host)")
    p.add_argument("--seconds", type=float, default=10.0, metavar="S",
                   help=described("how long to listen", 10.0, "s", "(0, inf)"))
    args = p.parse_args(argv)
    if not 0 <= args.port <= 65535:
        fail(PROG, f"--port {args.port}: must be 0..65535")
    if not (args.seconds > 0 and math.isfinite(args.seconds)):
        fail(PROG, f"--seconds {args.seconds}: must be a finite number > 0")
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.bind((args.host, args.port))
    except (OSError, OverflowError) as e:
        fail(PROG, f"cannot bind UDP {args.host}:{args.port}: {e.strerror or e}")
    sock.setblocking(False)
    rt = _real_time_priority()
    print(f"{PROG}: listening on {args.host}:{sock.getsockname()[1]} for {args.seconds:g} s, monitor mode only, "
          f"{'real-time priority' if rt else 'normal priority (SCHED_FIFO refused: answers may come late)'}",
          flush=True)

    probe = Probe(sock)
    t0 = time.monotonic()
    end = t0 + args.seconds
    sec, last, n = Second(), None, 1
    while True:
        now = time.monotonic()
        if now >= t0 + n or now >= end:
            print(report_line(n, sec), flush=True)
            if now >= t0 + n:
                last, sec, n = sec, Second(), n + 1
            if now >= end:
                break
        ready, _, _ = select.select([sock], [], [], max(0.0, min(t0 + n, end) - now))
        if not ready:
            continue
        while True:
            try:
                data, sender = sock.recvfrom(4096)
            except BlockingIOError:
                break
            probe.take(data, sender, sec)
    sock.close()
    why = verdict(last, probe)
    if probe.krc is not None:
        print(f"KRC at {probe.krc[0]}:{probe.krc[1]}; {probe.total_foreign} datagrams from elsewhere ignored")
    print("fit to command: yes" if not why else f"fit to command: no: {why}", flush=True)
    return 0 if not why else 1


if __name__ == "__main__":
    sys.exit(main())
