"""The registry: every component is usable, and plugins come in through entry points."""

import pathlib
import subprocess
import sys
import textwrap

import pytest

import farsa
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


def _plugin(tmp_path, body, args=("-c", "from farsa import registry; print(registry.available('sensor'))")):
    (tmp_path / "farsa_plugin_demo.py").write_text(textwrap.dedent(body))
    info = tmp_path / "farsa_plugin_demo-0.1.dist-info"
    info.mkdir(exist_ok=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: farsa-plugin-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[farsa.components]\ndemo = farsa_plugin_demo\n")
    return subprocess.run([sys.executable, *args], cwd=tmp_path, capture_output=True, text=True,
                          env={"PYTHONPATH": str(tmp_path), "PATH": ""})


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


def test_a_broken_plugin_is_named_in_one_line_by_the_cli(tmp_path):
    out = _plugin(tmp_path, "raise ImportError('missing dependency xyz')\n", ("-m", "farsa", "+robot=icub", "+task=reach"))
    assert out.returncode == 2, out.stderr
    assert out.stderr.count("\n") == 1 and out.stderr.startswith("farsa: error: plugin entry point 'demo = farsa_plugin_demo'")
    assert "ImportError: missing dependency xyz" in out.stderr and "uninstall" in out.stderr
    assert not (tmp_path / "outputs").exists()  # nothing ran, nothing was made


def test_python_m_farsa_registry_lists_every_component_by_kind():
    out = subprocess.run([sys.executable, "-m", "farsa.registry"], capture_output=True, text=True, check=True).stdout
    for kind in registry.KINDS:
        assert f"{kind}:" in out
        for name in registry.available(kind):
            assert f"  {name} " in out, (kind, name)
    assert "winner_take_all" in out and "openai_es" in out and "rbf" in out


@pytest.mark.parametrize("preset", sorted(p.stem for p in (pathlib.Path(__file__).parents[1] / "conf" / "experiment").glob("*.yaml")))
def test_every_key_of_a_shipped_experiment_has_help(preset):
    """The workbench's config panel and the docs show each key's help: the shipped YAML's comment,
    else its schema field's (a comment beside it or a block above it), else a parent's."""
    from omegaconf import OmegaConf

    from farsa.config import key_help

    cfg = farsa.compose([f"+experiment={preset}"])
    helps = key_help(cfg)

    def keys(node, prefix=""):
        if isinstance(node, dict):
            return [key for name, value in node.items() for key in keys(value, f"{prefix}{name}.")]
        return [prefix[:-1]]

    missing = [k for k in keys(OmegaConf.to_container(cfg)) if k not in helps and not any(k.startswith(h + ".") for h in helps)]
    assert not missing, f"{preset}: no help for {missing}"
    assert helps["task.control_hz"].startswith("control steps a second")  # from the schema (TaskConfig)
