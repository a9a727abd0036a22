"""mrkit.urdf_geometry: URDF shapes, mesh paths resolved as Pinocchio does, and link poses along
a chain checked against Pinocchio's forward kinematics."""

from __future__ import annotations

import sysconfig
from pathlib import Path

import numpy as np
import pytest

import mrkit
from mrkit.urdf_geometry import chain_links, load_geometry, origin_transform, resolve_mesh_path

pin = pytest.importorskip("pinocchio")
pytest.importorskip("trimesh")

SHARE = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
PANDA = SHARE / "example-robot-data/robots/panda_description/urdf/panda.urdf"
if not PANDA.is_file():  # pragma: no cover - example-robot-data is a test dependency
    pytest.skip("example-robot-data is not installed", allow_module_level=True)


def test_origin_matches_pinocchio_rpy():
    rng = np.random.default_rng(1)
    for _ in range(20):
        rpy, xyz = rng.uniform(-3, 3, 3), rng.normal(size=3)
        T = origin_transform(xyz, rpy)
        np.testing.assert_allclose(T[:3, :3], pin.rpy.rpyToMatrix(*rpy), atol=1e-14)
        np.testing.assert_allclose(T[:3, 3], xyz)


def test_panda_collision_shapes_match_pinocchio_geometry_model():
    """Same shapes, same placements in their parent link, same meshes (vertex counts)."""
    model = pin.buildModelFromUrdf(str(PANDA))
    gm = pin.buildGeomFromUrdf(model, str(PANDA), pin.COLLISION, package_dirs=[str(SHARE)])
    geo = load_geometry(PANDA, package_dirs=[SHARE], meshes="collision")
    ours = [(name, g) for name, link in geo.links.items() for g in link.collisions]
    assert len(ours) == len(gm.geometryObjects)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    for (name, g), go in zip(ours, gm.geometryObjects):
        # Pinocchio places a geometry in its parent joint's frame; bring it to the link frame
        f = model.frames[model.getFrameId(name)]
        T_link = (f.placement.inverse() * go.placement).homogeneous
        np.testing.assert_allclose(T_link, g.origin, atol=1e-12)
        if g.kind == "mesh":
            assert Path(go.meshPath).resolve() == g.path.resolve()
            assert g.vertices.shape == (go.geometry.num_vertices, 3)
            assert g.faces.shape == (go.geometry.num_tris, 3)
        elif g.kind == "box":
            np.testing.assert_allclose(2 * go.geometry.halfSide, g.size)


def test_link_poses_along_the_chain_match_pinocchio_frames():
    model = pin.buildModelFromUrdf(str(PANDA))
    data = model.createData()
    chain = mrkit.OpenChain.from_urdf(PANDA, "panda_link0", "panda_hand")
    cl = chain_links(PANDA, "panda_link0", "panda_hand")
    assert cl.joint_names == tuple(chain.joint_names)
    assert {l.name for l in cl.links} == {f.name for f in model.frames if f.type == pin.BODY}
    rng = np.random.default_rng(2)
    for _ in range(10):
        th = rng.uniform(-2.5, 2.5, 7)
        q = pin.neutral(model)
        q[:7] = th
        pin.framesForwardKinematics(model, data, q)
        for l in cl.links:
            T_pin = data.oMf[model.getFrameId(l.name)].homogeneous
            np.testing.assert_allclose(cl.link_pose(chain, th, l.name), T_pin, atol=1e-12)


def test_package_resolution_rules(tmp_path):
    mesh = tmp_path / "share" / "mypkg" / "meshes" / "m.stl"
    mesh.parent.mkdir(parents=True)
    mesh.write_text("solid x\nendsolid x\n")
    uri = "package://mypkg/meshes/m.stl"
    # the directory containing the package, or the package directory itself
    assert resolve_mesh_path(uri, package_dirs=[tmp_path / "share"]) == mesh
    assert resolve_mesh_path(uri, package_dirs=[tmp_path / "share" / "mypkg"]) == mesh
    assert resolve_mesh_path(uri, package_dirs=[tmp_path], base_dir=tmp_path) is None
    # the directories above the URDF file (base_dir) are searched last
    assert resolve_mesh_path(uri, base_dir=tmp_path / "share" / "mypkg" / "urdf") == mesh
    assert resolve_mesh_path(f"file://{mesh}") == mesh
    assert resolve_mesh_path("meshes/m.stl", base_dir=mesh.parents[1]) == mesh
    assert resolve_mesh_path("meshes/nothere.stl", base_dir=mesh.parents[1]) is None


def _xml(body: str) -> str:
    return f'<robot name="r"><link name="a">{body}</link></robot>'


def test_missing_mesh_names_the_file_or_is_listed():
    xml = _xml(
        '<collision><geometry><mesh filename="package://p/none.stl"/></geometry></collision>'
    )
    with pytest.raises(FileNotFoundError, match=r"none\.stl.*link 'a'|link 'a'.*none\.stl"):
        load_geometry(xml)
    geo = load_geometry(xml, skip_missing=True)
    assert geo.missing == ("package://p/none.stl",)
    assert geo.links["a"].collisions[0].vertices is None


def test_unreadable_mesh_and_bad_values(tmp_path):
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"\x00\x01garbage")
    with pytest.raises(ValueError, match="bad.stl"):
        load_geometry(_xml(f'<collision><geometry><mesh filename="{bad}"/></geometry></collision>'))
    for shape, msg in [
        ('<sphere radius="-1"/>', "sphere radius"),
        ('<box size="1 1"/>', "box size"),
        ('<box size="1 nan 1"/>', "box size"),
        ('<cylinder radius="0.1"/>', "cylinder length"),
        ("<cone/>", "unknown geometry"),
    ]:
        with pytest.raises(ValueError, match=msg):
            load_geometry(_xml(f"<visual><geometry>{shape}</geometry></visual>"))
    with pytest.raises(ValueError, match="meshes"):
        load_geometry(_xml(""), meshes="some")  # type: ignore[arg-type]


def test_materials_named_at_robot_level_and_inline():
    xml = """<robot name="r"><material name="red"><color rgba="1 0 0 1"/></material>
      <link name="a">
        <visual><geometry><sphere radius="1"/></geometry><material name="red"/></visual>
        <visual><geometry><sphere radius="1"/></geometry>
          <material name="g"><color rgba="0 1 0 0.5"/></material></visual>
        <visual><geometry><sphere radius="1"/></geometry></visual>
      </link></robot>"""
    v = load_geometry(xml).links["a"].visuals
    assert [x.rgba for x in v] == [(1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 0.5), None]
    assert [x.material for x in v] == ["red", "g", None]
