"""URDF text of the SoftArm, generated from ArmConfig so geometry lives in one place.

Links are primitives (a cylinder column, a sphere yaw housing, capsule links) with uniform
rod inertias about their centres; the same capsules as `kinematics.ArmKinematics`.
"""

from __future__ import annotations

import math

from ..config import ArmConfig

_COLOURS = ("0.55 0.55 0.6 1", "0.2 0.4 0.8 1", "0.9 0.6 0.1 1", "0.9 0.6 0.1 1")


def _inertial(mass: float, xyz: str, ixx: float, iyy: float, izz: float) -> str:
    return (
        f'<inertial><origin xyz="{xyz}" rpy="0 0 0"/><mass value="{mass:.6g}"/>'
        f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>'
        f"</inertial>"
    )


def _shape(geometry: str, xyz: str, rpy: str, colour: str) -> str:
    origin = f'<origin xyz="{xyz}" rpy="{rpy}"/>'
    return (
        f"<visual>{origin}<geometry>{geometry}</geometry>"
        f'<material name="c{_COLOURS.index(colour)}"><color rgba="{colour}"/></material></visual>'
        f"<collision>{origin}<geometry>{geometry}</geometry></collision>"
    )


def arm_urdf(cfg: ArmConfig) -> str:
    """The URDF document for `cfg`."""
    h, rb = cfg.base_height_m, cfg.base_radius_m
    parts = ['<?xml version="1.0"?>', '<robot name="softarm">']
    parts.append(
        '<link name="column">'
        + _inertial(0.0, "0 0 0", 0, 0, 0)
        + _shape(f'<cylinder radius="{rb}" length="{h}"/>', f"0 0 {h / 2}", "0 0 0", _COLOURS[0])
        + "</link>"
    )
    parent, joint_origin = "column", f"0 0 {h}"
    for i, j in enumerate(cfg.joints):
        m, r, length = j.link_mass_kg, j.link_radius_m, j.link_length_m
        if length <= 0.0:  # a housing sphere on the joint axis
            inertia = 0.4 * m * r * r
            body = _inertial(m, "0 0 0", inertia, inertia, inertia) + _shape(
                f'<sphere radius="{r}"/>', "0 0 0", "0 0 0", _COLOURS[i + 1]
            )
        else:  # a capsule along the link's x axis from the joint to the next joint
            axial = 0.5 * m * r * r
            transverse = m * (3 * r * r + length * length) / 12.0
            body = _inertial(m, f"{length / 2} 0 0", axial, transverse, transverse) + _shape(
                f'<capsule radius="{r}" length="{length}"/>', f"{length / 2} 0 0", f"0 {math.pi / 2} 0", _COLOURS[i + 1]
            )
        axis = "0 0 1" if j.axis == "yaw" else "0 -1 0"
        parts.append(f'<link name="{j.name}_link">{body}</link>')
        parts.append(
            f'<joint name="{j.name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{j.name}_link"/><origin xyz="{joint_origin}" rpy="0 0 0"/>'
            f'<axis xyz="{axis}"/><limit lower="{j.lower_limit_rad}" upper="{j.upper_limit_rad}" '
            f'effort="{cfg.urdf_effort_limit_nm:g}" velocity="{cfg.urdf_velocity_limit_rad_per_s:g}"/></joint>'
        )
        parent, joint_origin = f"{j.name}_link", f"{max(length, 0.0)} 0 0"
    parts.append("</robot>")
    return "\n".join(parts)
