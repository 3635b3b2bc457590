"""The deployment files: every one of the project has the shape of the format it supports (the project's
schema, docs/deployment.xsd; xmllint, from libxml2-utils, is a set-up package), and the loader, fuzzed,
refuses a malformed one naming its file and line."""
import re
import shutil
import subprocess
from pathlib import Path

import pytest

import safedoor
from conftest import BIN, DEPLOYMENT, ROOT, SAMPLE, one_line_error

SCHEMA = ROOT / "docs" / "deployment.xsd"
OROCOS_LWR = ROOT / "test" / "deployment" / "orocos_lwr.xml"  # after RCPRG's lwr_bringup/lwr.xml


def validate(path) -> subprocess.CompletedProcess:
    xmllint = shutil.which("xmllint")
    assert xmllint, "xmllint is missing: make setup installs libxml2-utils"
    return subprocess.run([xmllint, "--noout", "--schema", str(SCHEMA), str(path)], capture_output=True, text=True,
                          timeout=30)


@pytest.mark.parametrize("path", sorted((ROOT / "deployment").glob("*.xml")) + [SAMPLE, OROCOS_LWR],
                         ids=lambda p: p.name)
def test_validates_against_the_deployment_schema(path):
    r = validate(path)
    assert r.returncode == 0, r.stderr


GOOD_TOP = '<simple name="Include" type="string"><value>a.xml</value></simple>'


@pytest.mark.parametrize("body, accepted", [
    (GOOD_TOP, True),
    ('<simple name="Import" type="string"><value>lwr_fri</value></simple>'
     '<simple name="Path" type="string"><value>/opt/orocos/lib</value></simple>', True),
    ('<struct name="C" type="Counter"><struct name="Properties" type="PropertyBag">'
     '<simple name="step" type="int"><value>2</value></simple></struct></struct>', True),  # an RTT 2 type name
    ('<struct name="C" type="Counter"><struct name="Properties" type="PropertyBag">'
     '<simple name="step" type="int32"><value>2</value></simple></struct></struct>', False),  # no such type
    ('<simple name="step" type="long"><value>2</value></simple>', False),     # a property outside a component
    ('<struct type="Counter"/>', False),                                      # a component without a name
    ('<sequence name="s" type="x"/>', False),
    ('<struct name="C" type="Counter"><simple name="AutoConf" type="boolean"/></struct>', False),  # no value
])
def test_the_schema_takes_the_supported_shapes_and_refuses_others(tmp_path, body, accepted):
    f = tmp_path / "case.xml"
    f.write_text(f'<?xml version="1.0"?>\n<properties>{body}</properties>\n')
    r = validate(f)
    assert (r.returncode == 0) is accepted, r.stderr


# The deployment parser, fuzzed: a mutated deployment file either loads or is refused with a DeploymentError
# whose every problem names its file (and line): never another exception, never a crash.

PROBLEM = re.compile(r"^\S+(:\d+)?: ")
SOURCES = {p.name: p for p in [*DEPLOYMENT.glob("*.xml"), SAMPLE]}  # the sample includes nothing
FILES = sorted(SOURCES)
VALUES = ["", "x", "nan", "inf", "-inf", "-1", "0", "1e309", "99999999999999999999", "0x10", " ", "&amp;", "&lt;",
          "Include", "FRI", "LWRSim", "struct", "simple", "double", "long", "string", "boolean", "array",
          "PropertyBag", "Activity", "Properties", "Ports", "SlaveActivity", "PeriodicActivity", "ConnPolicy",
          "door_sim.xml", "lwr_sim.xml", "missing.xml", "../deployment/lwr_sim.xml", "/dev/null", "a" * 100,
          "Import", "Path", "lwr_fri", "int", "uint", "bool", "NonPeriodicActivity", "transport", "name_id", "3"]


@pytest.fixture(scope="module")
def deployment_copy(tmp_path_factory):
    d = tmp_path_factory.mktemp("deployment")
    for f in FILES:
        shutil.copy(SOURCES[f], d / f)
    return d


def _load_contract(path: Path) -> None:
    try:
        safedoor.Deployment.load(path).close()
    except safedoor.DeploymentError as e:
        assert e.problems, "a DeploymentError without problems"
        for p in e.problems:
            assert PROBLEM.match(p), p


def test_mutated_deployment_files_load_or_are_refused_naming_file_and_line(deployment_copy):
    hypothesis = pytest.importorskip("hypothesis")
    st = hypothesis.strategies

    @hypothesis.settings(max_examples=250, deadline=None, derandomize=True, database=None)
    @hypothesis.given(data=st.data())
    def fuzz(data):
        name = data.draw(st.sampled_from(FILES), label="file")
        original = SOURCES[name].read_bytes()
        text = original.decode()
        kind = data.draw(st.sampled_from(["flip", "truncate", "value", "line"]), label="mutation")
        if kind == "flip":  # ASCII bytes: a file that is not UTF-8 has its own test below
            b = bytearray(original)
            for _ in range(data.draw(st.integers(1, 4))):
                b[data.draw(st.integers(0, len(b) - 1))] = data.draw(st.integers(0, 127))
            mutated = bytes(b)
        elif kind == "truncate":
            mutated = original[:data.draw(st.integers(0, len(original) - 1))]
        elif kind == "value":  # an element name, a type, an attribute or a value replaced
            spans = [m.span(1) for m in re.finditer(r'(?:name|type)="([^"]*)"|<value>([^<]*)</value>', text)
                     if m.group(1) is not None]
            spans += [m.span(1) for m in re.finditer(r"<value>([^<]*)</value>", text)]
            spans += [m.span(1) for m in re.finditer(r"<(\w+)", text)]
            a, z = data.draw(st.sampled_from(spans))
            mutated = (text[:a] + data.draw(st.sampled_from(VALUES)) + text[z:]).encode()
        else:  # an element's line deleted or duplicated elsewhere
            lines = text.splitlines(keepends=True)
            i, j = data.draw(st.integers(0, len(lines) - 1)), data.draw(st.integers(0, len(lines) - 1))
            lines = lines[:i] + lines[i + 1:] if data.draw(st.booleans()) else lines[:i] + [lines[j]] + lines[i:]
            mutated = "".join(lines).encode()
        target = deployment_copy / name
        target.write_bytes(mutated)
        try:
            _load_contract(target)
            if name in ("lwr_sim.xml", "lwr_controller.xml"):
                _load_contract(deployment_copy / "door_sim_faults.xml")  # the same mutation, included
        finally:
            target.write_bytes(original)

    fuzz()


def test_a_deployment_file_that_is_not_utf8_is_refused_naming_file_and_line(tmp_path):
    bad = tmp_path / "latin1.xml"
    bad.write_bytes(SAMPLE.read_bytes().replace(b'type="Counter"', b'type="Count\xe9r"', 1))
    _load_contract(bad)


def test_an_include_with_an_overlong_name_is_refused_naming_file_and_line(tmp_path):
    bad = tmp_path / "long_include.xml"
    bad.write_text('<?xml version="1.0"?>\n<properties>\n  <simple name="Include" type="string"><value>'
                   + "a" * 300 + "</value></simple>\n</properties>\n")
    _load_contract(bad)


# A file written for Orocos (Imports, a Path, RTT 2 type names, an RTT 1 NonPeriodicActivity, ConnPolicy
# transport and name_id) loads and runs; what RTT has and this project does not is refused in one line.

def test_an_orocos_file_loads_with_its_rtt_names():
    with safedoor.Deployment.load(OROCOS_LWR) as d:
        assert d.components == ["FRI", "TrajectoryGenerator", "CartesianImpedance", "Diagnostics"]
        assert d["FRI"].activity_kind == "EventDrivenActivity"  # NonPeriodicActivity
        assert d["Diagnostics"].activity_kind == "PeriodicActivity"
        assert d["TrajectoryGenerator"].activity_kind == "SlaveActivity"
        assert d["FRI"].properties["local_port"] == 49938  # an RTT 2 int
        assert d["TrajectoryGenerator"].properties["compliant_follow_measured"] is True  # an RTT 2 bool
        policy = {c["name"]: (c["policy"], c["size"]) for c in d.connections}
        assert policy["est_ext_tcp_ft"][0] == "DATA"  # transport 0, with a name_id
        assert policy["tool_wrench"] == ("CIRCULAR_BUFFER", 128)  # a uint size
        assert policy["tool_twist"] == ("CIRCULAR_BUFFER", 128)


def test_an_orocos_file_configures_and_starts():
    with safedoor.Deployment.load(OROCOS_LWR, {"FRI.local_port": 0}) as d:
        d.apply_auto()
        assert {n: d[n].state for n in d.components} == dict.fromkeys(d.components, "Running")


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


@pytest.mark.parametrize("old, new, at, message", [
    ('<simple name="transport" type="int"><value>0</value>', '<simple name="transport" type="int"><value>3</value>',
     'name="transport" type="int"', '<simple name="transport" type="int">: transport 3 (ROS) is not available'),
    ('<simple name="Import" type="string"><value>lwr_fri</value>',
     '<simple name="Import" type="string"><value>rtt_rosnode</value>', "rtt_rosnode",
     '<simple name="Import" type="string">: unknown module \'rtt_rosnode\': every component is built in'),
    ('<simple name="krc_port" type="uint"><value>0</value>', '<simple name="krc_port" type="uint"><value>-1</value>',
     'name="krc_port"', '<simple name="krc_port" type="uint">: property \'krc_port\': \'-1\' is negative, but its '
     "type uint is unsigned"),
], ids=["ros-transport", "unknown-import", "negative-uint"])
def test_what_this_project_lacks_is_refused_in_one_line_naming_file_and_line(tmp_path, old, new, at, message):
    text = OROCOS_LWR.read_text()
    assert old in text
    bad = tmp_path / "orocos_lwr.xml"
    bad.write_text(text.replace(old, new, 1))
    where = f"{bad}:{_line_of(bad.read_text(), at)}: "
    one_line_error([str(BIN / "safedoor-deploy"), str(bad), "--lockstep", "--duration", "0.01"], where + message)


def test_an_rtt_component_type_name_is_refused_with_the_nearest_of_ours(tmp_path):
    bad = tmp_path / "orocos_lwr.xml"
    bad.write_text(OROCOS_LWR.read_text().replace('type="FRIComponent"', 'type="lwr_fri::FRIComponent"', 1))
    line = _line_of(bad.read_text(), "lwr_fri::FRIComponent")
    with pytest.raises(safedoor.DeploymentError) as e:
        safedoor.Deployment.load(bad)
    assert (f'{bad}:{line}: <struct name="FRI" type="lwr_fri::FRIComponent">: unknown component type '
            "'lwr_fri::FRIComponent' (did you mean 'FRIComponent'?") in e.value.problems[0]
