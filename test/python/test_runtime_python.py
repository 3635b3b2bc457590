"""The Python round trip over the runtime: load, lifecycle, properties, ports, operations, connections."""
import numpy as np
import pytest

import safedoor


def test_load_step_and_read_ports(sample):
    d = safedoor.Deployment.load(sample)
    assert d.lockstep
    assert d.components == ["Counter", "Doubler", "Listener"]
    d.apply_auto()
    assert d["Counter"].state == "Running"
    d.step(0.5)
    assert d.time == pytest.approx(0.5)
    assert d["Counter"].ports["count"].read() == 501.0
    assert d["Doubler"].ports["sum"].read() == 1002.0
    v = d["Doubler"].ports["vector_out"].read()
    assert isinstance(v, np.ndarray) and v.shape == (3,)
    np.testing.assert_allclose(v, [0, 0, 1002.0])  # direction (0, 0, 1) from the XML array, times gain 2
    value, status = d["Counter"].ports["count"].read_status()
    assert status == "OldData"
    d.close()
    assert d["Counter"].state == "PreOperational"


def test_overrides_and_typed_properties(sample):
    d = safedoor.Deployment.load(sample, overrides={"Counter.step": 3, "Doubler.gain": 0.5})
    c = d["Counter"]
    assert c.properties["step"] == 3
    assert d["Doubler"].properties["gain"] == 0.5
    c.properties["start_value"] = 10
    assert c.properties["start_value"] == 10.0
    c.properties["direction"] = [1, 2, 3]
    np.testing.assert_array_equal(c.properties["direction"], [1, 2, 3])
    with pytest.raises(RuntimeError, match=r"Counter.step: value 5000 is out of range \[-1000, 1000\]"):
        c.properties["step"] = 5000
    with pytest.raises(RuntimeError, match="expected a int, got a string"):
        c.properties["step"] = "two"
    with pytest.raises(RuntimeError, match=r"expected 3 values \(3x1\), got 2"):
        c.properties["direction"] = [1, 2]
    info = c.properties.info("step")
    assert info["type"] == "int" and info["description"] == "increment per cycle"
    assert set(c.properties) >= {"step", "start_value", "direction"}


def test_property_refused_while_running(sample):
    d = safedoor.Deployment.load(sample)
    d.apply_auto()
    with pytest.raises(RuntimeError, match="while Counter runs"):
        d["Counter"].properties["step"] = 2


def test_operations_and_lifecycle_refusals(sample):
    d = safedoor.Deployment.load(sample)
    d.apply_auto()
    d.step(0.01)
    c = d["Counter"]
    assert c.operations["add"](100) == 111.0
    assert c.call("reset") == 0.0
    with pytest.raises(RuntimeError, match="takes 1 argument"):
        c.operations["add"]()
    with pytest.raises(KeyError):
        c.operations["launch"]
    with pytest.raises(RuntimeError, match="cannot start Counter: it is Running"):
        c.start()


def test_connections_with_policies(sample):
    d = safedoor.Deployment.load(sample)
    conns = {c["name"]: c for c in d.connections}
    assert conns["sums"]["policy"] == "CIRCULAR_BUFFER" and conns["sums"]["size"] == 16
    assert conns["count"]["writer"] == "Counter.count"
    assert conns["count"]["readers"] == ["Doubler.a"]


def test_host_writes_unconnected_input_only(sample):
    d = safedoor.Deployment.load(sample)
    d.apply_auto()
    listener = d["Listener"]
    listener.ports["b"].write(5.0)  # unconnected: the host may write it
    d.step(0.002)
    assert listener.ports["sum"].read() == pytest.approx(5.0 + 2 * 3.0)  # gain 1 * (a + b)
    with pytest.raises(RuntimeError, match="one writer per connection"):
        listener.ports["a"].write(1.0)
    with pytest.raises(RuntimeError, match="written by its component only"):
        listener.ports["sum"].write(1.0)


def test_deployment_error_lists_every_problem(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<properties>\n  <simple name="Import" type="string"><value>safedoor_samples</value></simple>\n'
                   '  <struct name="A" type="Nope">\n  </struct>\n'
                   '  <struct name="B" type="Counter">\n'
                   '    <struct name="Properties" type="PropertyBag">\n'
                   '      <simple name="step" type="double"><value>1</value></simple>\n'
                   '    </struct>\n  </struct>\n</properties>\n')
    with pytest.raises(safedoor.DeploymentError) as e:
        safedoor.Deployment.load(bad)
    assert len(e.value.problems) == 2
    assert e.value.problems[0].startswith(f"{bad}:3: ")
    assert e.value.problems[1].startswith(f"{bad}:7: ")
    assert "wrong value type for property 'step'" in e.value.problems[1]


def test_runtime_error_and_recover_from_python(sample):
    d = safedoor.Deployment.load(sample, overrides={"Counter.error_at": 5})
    d.apply_auto()
    d.step(0.01)
    c = d["Counter"]
    assert c.state == "RunTimeError"
    assert c.message == "count reached error_at"
    c.recover()
    assert c.state == "Running"


def test_lockstep_is_deterministic(sample):
    def trace():
        d = safedoor.Deployment.load(sample)
        d.apply_auto()
        out = []
        for _ in range(50):
            d.step(0.0123)
            out.append((d["Listener"].ports["sum"].read(), d["Counter"].ports["time"].read()))
        return out

    assert trace() == trace()


def test_real_time_run_from_python(sample):
    import time

    d = safedoor.Deployment.load(sample, lockstep=False)
    d.apply_auto()
    time.sleep(0.05)
    d.stop()
    assert d["Counter"].activity_stats["cycles"] > 5
    with pytest.raises(RuntimeError, match="lockstep"):
        d.step(0.1)
    d.cleanup()
