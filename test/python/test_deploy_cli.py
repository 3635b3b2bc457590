"""safedoor-deploy: runs, lists, and refuses bad input in one line with exit status 2."""
import subprocess

import pytest

from conftest import BIN, DEPLOYMENT, one_line_error


def run(*args, timeout=60):
    return subprocess.run([str(BIN / "safedoor-deploy"), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def test_lockstep_run_prints_a_summary(sample):
    r = run(sample, "--lockstep", "--duration", "1")
    assert r.returncode == 0, r.stderr
    assert "1.000 s simulated" in r.stdout
    assert "Counter (Counter): Stopped, PeriodicActivity 1001 cycles" in r.stdout


def test_real_time_run_for_a_duration(sample):
    r = run(sample, "--duration", "0.3")
    assert r.returncode == 0, r.stderr
    assert "ran real time" in r.stdout


def test_sigint_stops_cleanly(sample):
    import os
    import select
    import signal

    ready_r, ready_w = os.pipe()  # --ready-fd: the signal is sent once the deployment runs, however slow the start
    p = subprocess.Popen([str(BIN / "safedoor-deploy"), str(sample), "--ready-fd", str(ready_w)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, pass_fds=(ready_w,))
    os.close(ready_w)
    readable, _, _ = select.select([ready_r], [], [], 30.0)
    said = os.read(ready_r, 64) if readable else b""
    os.close(ready_r)
    assert said == b"ready\n", said
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=20)
    assert p.returncode == 0, err
    assert "Counter (Counter): Stopped" in out


def test_list_shows_types_with_their_interface(sample):
    import safedoor

    safedoor.Deployment.load(sample).close()  # its Import registers Counter, whose interface --list prints
    listed = safedoor.describe_component_types()
    assert "Counter: sample component" in listed
    assert "step (int) = 1 range [-1000, 1000]: increment per cycle" in listed
    assert "reset() -> double: set the count back" in listed
    assert "add(n: double [amount to add]) -> double: add n to the count" in listed


def test_the_test_equipment_is_registered_only_where_a_deployment_imports_it(sample, tmp_path):
    r = run("--list")
    assert r.returncode == 0
    assert "FRIComponent: " in r.stdout and "LWRSim: " in r.stdout
    # test equipment: offered, registered only when a deployment Imports its module (door_sim_faults.xml)
    assert "UdpFaultProxy: " not in r.stdout
    assert ("module safedoor_fault_proxy (its types are registered when a deployment Imports it): UdpFaultProxy"
            in r.stdout), r.stdout
    assert ("module safedoor_samples (its types are registered when a deployment Imports it): Counter Adder"
            in r.stdout), r.stdout
    without_import = tmp_path / "no_import.xml"
    without_import.write_text(sample.read_text().replace(
        '<simple name="Import" type="string"><value>safedoor_samples</value></simple>', ''))
    r = run(without_import, "--lockstep", "--duration", "1")
    assert r.returncode == 2
    assert ("component type 'Counter' is in module 'safedoor_samples', registered only on request: add <simple "
            'name="Import" type="string"><value>safedoor_samples</value></simple>') in r.stderr, r.stderr


def test_malformed_file_gives_its_problems_and_status_2(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<properties>\n  <struct name=\"C\" type=\"Countr\">\n  </struct>\n</properties>\n")
    r = run(bad)
    assert r.returncode == 2
    assert r.stderr.startswith(f"{bad}:2: <struct name=\"C\" type=\"Countr\">: unknown component type 'Countr'")
    assert "Traceback" not in r.stderr


def test_bad_options_give_one_line_and_status_2(sample):
    cases = [
        (["--bogus"], "unrecognized arguments: --bogus"),
        ([sample, "--lockstep"], "--lockstep needs --duration S"),
        ([sample, "--duration", "-1"], "--duration -1.0: must be a finite number > 0"),
        ([sample, "--lockstep", "--duration", "inf"], "--duration inf: must be a finite number > 0"),
        ([sample, "--duration", "soon"], "argument --duration: invalid float value: 'soon'"),
        ([sample, "--set", "step=1"], "--set step=1: expected Instance.property=value"),
        ([], "a deployment file is required"),
    ]
    for args, message in cases:
        r = run(*args)
        assert r.returncode == 2, args
        assert r.stderr.count("\n") == 1, r.stderr
        assert message in r.stderr, (args, r.stderr)
        assert "Traceback" not in r.stderr


def test_bad_override_names_the_option(sample):
    r = run(sample, "--set", "Counter.step=x", "--lockstep", "--duration", "1")
    assert r.returncode == 2
    assert r.stderr.strip() == "--set Counter.step=x: Counter.step: 'x' is not an integer"


# Every bad option and file: one line naming it, exit status 2, no traceback.

RUN = ["--lockstep", "--duration", "0.01"]


@pytest.mark.parametrize("args, message", [
    (["--set", "LWRSim.remote_port=99999", *RUN], "--set LWRSim.remote_port=99999: LWRSim.remote_port: value 99999 is out"),
    (["--set", "Nope.x=1", *RUN], "--set Nope.x=1: no component instance 'Nope'"),
    (["--set", "FRI.nope=1", *RUN], "--set FRI.nope=1: FRI has no property 'nope'"),
    (["--set", "FRI.timeout_s=nan", *RUN], "--set FRI.timeout_s=nan: FRI.timeout_s: 'nan' is not a finite number"),
    (["--set", "FaultProxy.msr_drop_rate=2", *RUN], "FaultProxy.msr_drop_rate: value 2 is out of range [0, 1]"),
    (["--set", "FaultProxy.corrupt_mode=scramble", *RUN], "'scramble' is not one of 'flip', 'nan', 'mixed'"),
    (["--set", "=1", *RUN], "--set =1: expected Instance.property=value"),
    (["--set", "FRI.=1", *RUN], "--set FRI.=1: expected Instance.property=value"),
    (["--duration", "nan"], "--duration nan: must be a finite number > 0"),
    (["--duration", "0"], "--duration 0.0: must be a finite number > 0"),
    (["--lockstep"], "--lockstep needs --duration S"),
    (["--bogus"], "unrecognized arguments: --bogus"),
])
def test_safedoor_deploy_refuses_each_bad_option_in_one_line(args, message):
    one_line_error([str(BIN / "safedoor-deploy"), str(DEPLOYMENT / "door_sim_faults.xml"), *args], message)


@pytest.mark.parametrize("content, message", [
    (None, "deployment file not found"),
    (b"", "XML is not well-formed"),
    (b"hello\n", ":1: XML is not well-formed"),
    (b"<properties>", ":1: XML is not well-formed"),
])
def test_safedoor_deploy_refuses_a_file_that_is_no_deployment_in_one_line(tmp_path, content, message):
    f = tmp_path / "file.xml"
    if content is not None:
        f.write_bytes(content)
    one_line_error([str(BIN / "safedoor-deploy"), str(f)], f"{f}{message}" if message.startswith(":") else message)
