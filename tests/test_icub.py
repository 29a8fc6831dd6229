"""The derived iCub model against the official URDF."""

import mujoco

import farsa
import numpy as np
import pytest

from farsa.robots.icub import constants, model_builder
from farsa.robots.icub.urdf_kinematics import UrdfChain


@pytest.fixture(scope="module")
def full_model():
    return mujoco.MjModel.from_xml_string(model_builder.cached_xml())


def test_official_joint_names_and_limits(full_model):
    chain = UrdfChain(model_builder.urdf_path())
    import xml.etree.ElementTree as ET

    limits = {j.get("name"): (float(j.find("limit").get("lower")), float(j.find("limit").get("upper")))
              for j in ET.parse(model_builder.urdf_path()).getroot().findall("joint") if j.get("type") == "revolute"}
    names = [full_model.joint(i).name for i in range(full_model.njnt)]
    assert set(names) == set(constants.JOINTS)
    for name in names:
        # MJCF text keeps 6 significant digits: 1e-5 rad is 0.0006 degrees
        np.testing.assert_allclose(full_model.joint(name).range, limits[name], atol=1e-5)
    assert chain.parent_joint  # the URDF parsed


def test_hand_frames_match_urdf_within_1mm(full_model):
    chain = UrdfChain(model_builder.urdf_path())
    data = mujoco.MjData(full_model)
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(50):
        angles = {}
        for i in range(full_model.njnt):
            joint = full_model.joint(i)
            angles[joint.name] = rng.uniform(*joint.range)
            data.qpos[joint.qposadr[0]] = angles[joint.name]
        mujoco.mj_kinematics(full_model, data)
        for site in constants.HAND_FRAME_SITES:
            expected_pos, expected_rot = chain.frame(site, angles)
            worst = max(worst, np.linalg.norm(data.site(site).xpos - expected_pos))
            np.testing.assert_allclose(data.site(site).xmat.reshape(3, 3), expected_rot, atol=1e-4)
    assert worst < 1e-3, f"hand frame off by {worst * 1000:.3f} mm"


def test_capsules_and_the_hand_links_hulls_with_cad_inertias(full_model):
    """Every link a fitted capsule; the links the hand and ball meet also their mesh's hull (the robot keeps one)."""
    assert sorted(full_model.mesh(i).name for i in range(full_model.nmesh)) == sorted(f"{l}_hull" for l in constants.HULL_LINKS)
    kinds = {int(mujoco.mjtGeom.mjGEOM_CAPSULE): 0, int(mujoco.mjtGeom.mjGEOM_MESH): 0}
    for kind in full_model.geom_type.tolist():
        kinds[kind] += 1
    assert kinds[int(mujoco.mjtGeom.mjGEOM_MESH)] == len(constants.HULL_LINKS) and kinds[int(mujoco.mjtGeom.mjGEOM_CAPSULE)] > 20
    for overrides, hulls in (([], {"icub/r_forearm_hull", "icub/r_wrist_1_hull"}), (["robot.hull_links=[]"], set())):
        model = farsa.compile(farsa.compose(["+robot=icub", "+task=reach_grasp"] + overrides)).model
        meshes = {model.geom(g).name for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH}
        assert meshes == hulls and model.nmesh == len(hulls)  # the unused hulls are not compiled
        for link in ("r_forearm", "r_wrist_1"):  # each link collides as one shape
            assert (f"icub/{link}_capsule" in {model.geom(g).name for g in range(model.ngeom)}) == (not hulls)
    # real-robot inertias, not the Gazebo models' 0.01 kg m^2 stand-ins
    assert not np.any(np.isclose(full_model.body_inertia[1:], 0.01))
    assert 1.0 < full_model.body_mass.sum() < 20.0


def test_free_fall_of_every_joint_is_stable(full_model):
    data = mujoco.MjData(full_model)
    for _ in range(2000):  # 10 s of limp arms under gravity, limits and damping only
        mujoco.mj_step(full_model, data)
    assert np.all(np.isfinite(data.qpos)) and data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0


def test_attribution_ships_with_the_model():
    readme = (model_builder.pathlib.Path(model_builder.__file__).parent / "README.md").read_text()
    assert "CC BY-SA 4.0" in readme and "Istituto Italiano di Tecnologia" in readme
