"""safedoor-fri-probe (docs/real-krc.md) against the emulator in its own process, in real time: with a good link
it reports the KRC each second, never asks for command mode and says the link is fit; through the fault proxy
dropping and doubling datagrams it shows the refusals and says it is not. Bad options exit 2 in one line."""
import socket
import subprocess

import pytest

from conftest import BIN, ROOT
from safedoor import cpf
from safedoor.task.link import free_udp_port

PROBE = BIN / "safedoor-fri-probe"


def proxy_xml(proxy_port: int, probe_port: int) -> str:
    """The emulator (deployment/lwr_sim.xml) behind a fault proxy on `proxy_port` that drops and doubles datagrams
    on their way to the probe on `probe_port`."""
    proxy = cpf.component("FaultProxy", "UdpFaultProxy", "FileDescriptorActivity", {"Timeout": 0.0005},
                          {"krc_side_port": proxy_port, "remote_port": probe_port, "msr_drop_rate": 0.3,
                           "cmd_drop_rate": 0.3, "msr_duplicate_rate": 0.05})
    return cpf.properties_file(cpf.simple("Include", str(ROOT / "deployment" / "lwr_sim.xml")),
                               cpf.simple("Import", "safedoor_fault_proxy"), proxy)


def run_probe(krc_args: list[str], probe_port: int, seconds: float = 3.0):
    probe = subprocess.Popen([str(PROBE), "--host", "127.0.0.1", "--port", str(probe_port), "--seconds", str(seconds)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert "listening on 127.0.0.1:" in probe.stdout.readline()  # bound before the KRC sends
    krc = subprocess.Popen([str(BIN / "safedoor-deploy"), *krc_args, "--duration", str(seconds + 2)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = probe.communicate(timeout=seconds + 30)
    finally:
        krc_out, krc_err = krc.communicate(timeout=30)
    print(out)
    lines = [l for l in out.splitlines() if l.strip()[:1].isdigit()]
    return probe.returncode, out, err, lines, krc.returncode, krc_err


def test_with_a_good_link_the_probe_reports_every_second_stays_in_monitor_mode_and_says_fit():
    port = free_udp_port()
    status, out, err, lines, krc_status, krc_err = run_probe(
        [str(ROOT / "deployment" / "lwr_sim.xml"), "--set", f"LWRSim.remote_port={port}"], port)
    assert len(lines) >= 3, out
    assert all("KRC MON" in l for l in lines[1:]), out      # never asked for command mode
    assert "KRC CMD" not in out
    assert "control JNT_IMP" in lines[-1] and "power 0x7f" in lines[-1]
    assert "refused size 0 id 0 stale 0 duplicate 0" in lines[-1]
    assert status == 0, out + err
    assert out.rstrip().endswith("fit to command: yes")
    assert krc_status == 0, krc_err


def test_through_the_fault_proxy_the_probe_shows_the_refusals_and_says_not_fit(tmp_path):
    probe_port, proxy_port = free_udp_port(), free_udp_port()
    xml = tmp_path / "krc_behind_proxy.xml"
    xml.write_text(proxy_xml(proxy_port, probe_port))
    status, out, err, lines, krc_status, krc_err = run_probe(
        [str(xml), "--set", f"LWRSim.remote_port={proxy_port}"], probe_port)
    assert status == 1, out + err
    assert "fit to command: no: KRC quality UNACCEPTABLE" in out
    assert any(" duplicate 0," not in l for l in lines), out  # the doubled measurements refused as such
    assert any(" gaps 0," not in l for l in lines), out       # the dropped ones seen as sequence gaps
    assert "KRC CMD" not in out
    assert krc_status == 0, krc_err


@pytest.mark.parametrize("args, message", [
    (["--seconds", "0"], "--seconds 0.0: must be a finite number > 0"),
    (["--seconds", "inf"], "--seconds inf: must be a finite number > 0"),
    (["--port", "70000"], "--port 70000: must be 0..65535"),
    (["--port", "x"], "argument --port: invalid int value: 'x'"),
])
def test_bad_options_are_refused_in_one_line_with_status_2(args, message):
    r = subprocess.run([str(PROBE), *args], capture_output=True, text=True, timeout=30)
    assert r.returncode == 2
    assert message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_a_taken_port_is_refused_in_one_line_with_status_2():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as squatter:
        squatter.bind(("127.0.0.1", 0))
        port = squatter.getsockname()[1]
        r = subprocess.run([str(PROBE), "--host", "127.0.0.1", "--port", str(port)], capture_output=True, text=True,
                           timeout=30)
    assert r.returncode == 2
    assert f"cannot bind UDP 127.0.0.1:{port}: Address already in use" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def _python_remote_until_command_mode(port: int, timeout_s: float = 3.0):
    """A plain Python remote (the probe's codec): mirrors every measurement and asks for command mode with the KRL
    handshake once the KRC's quality is OK. Returns the seconds from the first measurement to command mode, or
    None, and the last quality seen."""
    import struct
    import time

    from safedoor.cli.fri_probe import Measurement, mirror_command, parse_measurement

    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", port))
    sock.settimeout(2.0)
    krc = subprocess.Popen([str(BIN / "safedoor-deploy"), str(ROOT / "deployment" / "lwr_sim.xml"),
                            "--set", f"LWRSim.remote_port={port}", "--duration", str(timeout_s + 2)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t_first, raised, seq, quality = None, False, 0, None
    try:
        while True:
            data, sender = sock.recvfrom(4096)
            m = parse_measurement(data)
            if not isinstance(m, Measurement):
                continue
            t_first = t_first or time.monotonic()
            quality = m.quality
            if m.state == 2:
                return time.monotonic() - t_first, quality
            if time.monotonic() - t_first > timeout_s:
                return None, quality
            ack = struct.unpack_from("<H", data, 136)[0] & 1
            raised = (raised or m.quality >= 2) and not ack  # raise at OK, lower on the acknowledge
            seq += 1
            c = bytearray(mirror_command(m, seq))
            if raised:
                struct.pack_into("<i", c, 72, 1)   # intData[0]: FRISTART
                struct.pack_into("<H", c, 136, 1)  # boolData bit 0
            sock.sendto(bytes(c), sender)
    finally:
        sock.close()
        krc.kill()
        krc.communicate(timeout=30)


def test_a_plain_python_remote_reaches_command_mode_in_every_run():
    times = []
    for _ in range(3):
        t, quality = _python_remote_until_command_mode(free_udp_port())
        times.append(t)
        assert t is not None, f"no command mode within 3 s (last quality {quality})"
    print(f"[ figure ] a Python remote reached command mode after {', '.join(f'{t:.3f}' for t in times)} s")
