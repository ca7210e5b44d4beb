"""cspz.sample against the inchworm of doc/design.md computed in numpy."""
import subprocess

import numpy as np
import pytest

import cspz
from conftest import TOOL, voxel_angles

LINK, JOINT1_X, RADIUS, G = 0.10, 0.10, 0.015, 9.81
LINK_MASS, SERVO_MASS, FOOT_MASS = 0.05, 0.066, 0.04


def joint_positions(q_deg):
    """P_0 (joint 1) .. P_n (the free foot) of configurations q_deg (N, n): x and y, (N, n + 1)."""
    theta = np.cumsum(np.radians(q_deg), axis=1)
    zeros = np.zeros((len(q_deg), 1))
    x = JOINT1_X + np.hstack([zeros, np.cumsum(LINK * np.cos(theta), axis=1)])
    y = np.hstack([zeros, np.cumsum(LINK * np.sin(theta), axis=1)])
    return x, y


def tau1(q_deg):
    """g * sum m_j (x_j - x_joint1): link midpoints, servos at joints 2..n, the foot at the tip."""
    x, _ = joint_positions(q_deg)
    moment = LINK_MASS * ((x[:, :-1] + x[:, 1:]) / 2 - JOINT1_X).sum(axis=1)
    moment += SERVO_MASS * (x[:, 1:-1] - JOINT1_X).sum(axis=1)
    moment += FOOT_MASS * (x[:, -1] - JOINT1_X)
    return G * moment


def test_shapes_axes_and_dtypes(space):
    field, forbidden, axes = space
    assert field.shape == forbidden.shape == (13, 13, 13)
    assert field.dtype == np.float32 and forbidden.dtype == np.bool_
    assert axes == [(-90.0, 90.0, 13)] * 3


def test_field_is_the_static_torque_at_joint_1(space):
    field, _, axes = space
    index = np.argwhere(np.ones(field.shape, dtype=bool))
    expected = tau1(voxel_angles(axes, index))
    np.testing.assert_allclose(field.reshape(-1), expected, rtol=1e-5, atol=1e-6)


def test_links_reaching_into_the_truss_are_forbidden(space):
    _, forbidden, axes = space
    index = np.argwhere(np.ones(forbidden.shape, dtype=bool))
    x, _ = joint_positions(voxel_angles(axes, index))
    # A joint or the tip closer to x = 0 than the capsule radius puts a capsule into the truss.
    into_truss = x.min(axis=1) < RADIUS
    assert into_truss.any()
    assert forbidden.reshape(-1)[into_truss].all()
    # Stretched straight out along +x, clear of the truss and the obstacle box.
    assert not forbidden[6, 6, 6]
    assert 0.0 < forbidden.mean() < 1.0


def test_srdf_pairs_are_allowed_pairs(tmp_path):
    # The 5-joint inchworm: its links 1 and 5 meet in some poses that nothing else forbids.
    urdf = tmp_path / "inchworm5.urdf"
    subprocess.run([TOOL, "robot", "inchworm", "--dof", "5", "--urdf", str(urdf)], check=True)
    srdf = tmp_path / "inchworm5.srdf"
    srdf.write_text('<robot name="inchworm"><disable_collisions link1="link_1" link2="link_5" reason="Never"/></robot>')
    _, with_srdf, _ = cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=7, srdf=str(srdf))
    # The SRDF's pair is an allowed pair: never checked.
    _, by_hand, _ = cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=7, allowed_pairs=[("link_1", "link_5")])
    _, checked, _ = cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=7)
    np.testing.assert_array_equal(with_srdf, by_hand)
    assert with_srdf.sum() < checked.sum()
    srdf.write_text('<robot name="inchworm"><disable_collisions link1="link_1" link2="gripper"/></robot>')
    with pytest.raises(ValueError, match="names link 'gripper', which the URDF lacks"):
        cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=3, srdf=str(srdf))
    srdf.write_text("not xml <")
    with pytest.raises(ValueError, match="not XML"):
        cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=3, srdf=str(srdf))
    with pytest.raises(FileNotFoundError):
        cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=3, srdf=str(tmp_path / "none.srdf"))


def cube_stl(path, half):
    """An ASCII STL cube of edge 2 * half centred on the origin."""
    corners = [(x, y, z) for x in (-half, half) for y in (-half, half) for z in (-half, half)]
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    lines = ["solid cube"]
    for f in faces:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += ["vertex %g %g %g" % corners[i] for i in f]
        lines += ["endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid cube", ""]))


def test_mesh_shapes_are_read_beside_the_urdf(tmp_path):
    urdf = tmp_path / "inchworm3.urdf"
    subprocess.run([TOOL, "robot", "inchworm", "--dof", "3", "--urdf", str(urdf)], check=True)
    text = urdf.read_text()
    cylinder = '<cylinder radius="0.015" length="0.1"/>'
    assert cylinder in text
    # Every link's capsule-like cylinder becomes a cube of edge 0.3: far larger, so more poses touch.
    urdf.write_text(text.replace(cylinder, '<mesh filename="cube.stl" scale="1 1 1"/>'))
    cube_stl(tmp_path / "cube.stl", 0.15)
    _, with_cubes, _ = cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=7)
    urdf.write_text(text)
    _, with_cylinders, _ = cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=7)
    assert with_cubes.sum() > with_cylinders.sum()
    (tmp_path / "cube.stl").unlink()
    urdf.write_text(text.replace(cylinder, '<mesh filename="cube.stl"/>'))
    with pytest.raises(ValueError, match="cube.stl"):
        cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=3)


def test_other_fields_and_joint_counts():
    field, forbidden, axes = cspz.sample(dof=4, samples=5, field="effort")
    assert field.shape == (5, 5, 5, 5) and len(axes) == 4
    assert (field >= 0).all()


def test_the_inchworm_as_urdf_samples_as_the_built_in_model(space, tmp_path):
    urdf = tmp_path / "inchworm3.urdf"
    subprocess.run([TOOL, "robot", "inchworm", "--dof", "3", "--urdf", str(urdf)], check=True)
    field, forbidden, axes = cspz.sample_urdf(str(urdf), "foot", "free_foot", samples=13)
    assert axes == space[2]
    index = np.argwhere(np.ones(field.shape, dtype=bool))
    np.testing.assert_allclose(field.reshape(-1), tau1(voxel_angles(axes, index)), rtol=1e-5, atol=1e-6)
    np.testing.assert_array_equal(forbidden, space[1])
    with pytest.raises(ValueError, match="no link named 'hand'"):
        cspz.sample_urdf(str(urdf), "foot", "hand")
