"""The shape of a real deployment (design.md, "Two ways to run"): the emulator alone in its own
process (deployment/lwr_sim.xml, in a KRC's place), the FRI component in this one, FRI 1.0 over UDP
on loopback, both on real threads. The KRC clocks the link at 1 kHz; the remote answers every
measurement; the KRC's link quality reaches OK or PERFECT."""
import subprocess
import time

import pytest

import safedoor
from conftest import BIN, ROOT
from safedoor import cpf
from safedoor.task.link import free_udp_port

QUALITY_OK = safedoor._core.FRI_QUALITY_OK  # the lowest FRI quality at which the KRC may be commanded


def remote_xml(port: int) -> str:
    """FRIComponent alone on a real-time thread, bound to `port`, waiting up to 5 s for the KRC."""
    return cpf.properties_file(cpf.component(
        "FRI", "FRIComponent", "EventDrivenActivity", {"Timeout": 0.5, "Priority": 80, "Scheduler": "ORO_SCHED_RT"},
        {"local_port": port, "timeout_s": 5.0}))


def status(fri) -> dict:
    port = fri.ports["friStatus"]
    return port.read() or dict.fromkeys(port.fields, 0)  # zeros until the first cycle


def test_emulator_process_and_fri_remote_run_the_link_at_1khz_in_real_time(tmp_path):
    port = free_udp_port()
    xml = tmp_path / "remote.xml"
    xml.write_text(remote_xml(port))
    # The remote binds first, as FRIComponent waits for the KRC: no measurement is sent into the void.
    remote = safedoor.Deployment.load(xml, lockstep=False)
    remote.apply_auto()
    krc = subprocess.Popen(
        [str(BIN / "safedoor-deploy"), str(ROOT / "deployment" / "lwr_sim.xml"),
         "--set", f"LWRSim.remote_port={port}", "--duration", "4"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        fri = remote["FRI"]
        deadline = time.monotonic() + 10.0
        while status(fri)["received"] == 0:
            assert krc.poll() is None, krc.communicate()
            assert time.monotonic() < deadline, "no measurement from the emulator process"
            time.sleep(0.01)
        first = status(fri)
        t0 = time.monotonic()
        best_quality = 0
        while time.monotonic() - t0 < 3.0:
            time.sleep(0.05)
            best_quality = max(best_quality, int(status(fri)["quality"]))
        last = status(fri)
        elapsed = time.monotonic() - t0
        state = fri.state
    finally:
        remote.close()
    out, err = krc.communicate(timeout=20)

    received = last["received"] - first["received"]
    answered = last["answered"] - first["answered"]
    rate = received / elapsed
    print(f"[ figure ] {received:.0f} measurements in {elapsed:.2f} s ({rate:.0f} Hz), {answered:.0f} answered, "
          f"KRC quality {best_quality}, answer rate {last['answer_rate']:.3f}, "
          f"latency {last['latency'] * 1e6:.0f} us, jitter {last['jitter'] * 1e6:.0f} us")
    assert state == "Running"
    assert 900 <= rate <= 1100
    # Every measurement answered: the only unanswered ones are those superseded by a newer one
    # waiting in the same wake-up (a late wake-up of this process), which must stay rare.
    assert last["rejected"] == 0 and last["stale"] == 0 and last["duplicate"] == 0
    assert answered >= 0.99 * received
    assert last["answered"] + last["superseded"] == last["received"]
    assert best_quality >= QUALITY_OK
    assert last["answer_rate"] >= 0.9
    # Both stop cleanly: the emulator ran its duration out and stopped without an error.
    assert krc.returncode == 0, err
    assert "LWRSim (LWRSim): Stopped" in out, out
