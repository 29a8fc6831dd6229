"""The registry: every component is usable, and plugins come in through entry points."""

import subprocess
import sys
import textwrap

import pytest

from farsa import registry
from farsa.errors import UnknownComponentError


def test_unknown_component_lists_the_available_ones():
    with pytest.raises(UnknownComponentError, match="unknown sensor 'sonr'.*available: .*image_offset, infrared, joint_position"):
        registry.lookup("sensor", "sonr")


def test_a_component_must_derive_from_the_base_of_its_kind():
    with pytest.raises(TypeError, match="sensor 'not_a_sensor' .* must derive from farsa.interfaces.Sensor"):
        @registry.register("sensor", "not_a_sensor")
        class NotASensor:
            pass
    assert "not_a_sensor" not in registry.available("sensor")


def _plugin(tmp_path, body):
    (tmp_path / "farsa_plugin_demo.py").write_text(textwrap.dedent(body))
    info = tmp_path / "farsa_plugin_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: farsa-plugin-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[farsa.components]\ndemo = farsa_plugin_demo\n")
    return subprocess.run([sys.executable, "-c", "from farsa import registry; print(registry.available('sensor'))"],
                          cwd=tmp_path, capture_output=True, text=True, env={"PYTHONPATH": str(tmp_path), "PATH": ""})


def test_third_party_components_come_through_entry_points(tmp_path):
    out = _plugin(tmp_path, """
        from farsa.interfaces import Sensor
        from farsa.registry import register

        @register("sensor", "demo_light")
        class DemoLight(Sensor):
            def read(self, sim, out):
                out[:] = 0.5
        """)
    assert out.returncode == 0, out.stderr
    assert "demo_light" in out.stdout and "relative_position" in out.stdout


def test_a_broken_plugin_is_named(tmp_path):
    out = _plugin(tmp_path, "raise ImportError('missing dependency xyz')\n")
    assert out.returncode != 0
    assert "plugin entry point 'demo = farsa_plugin_demo'" in out.stderr and "missing dependency xyz" in out.stderr
