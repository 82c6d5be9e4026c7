#!/usr/bin/env python3
"""Writes the small robots of the setup tests, each with its own naming convention:
biped.urdf (Mixamo-style CamelCase: Hips, LeftUpLeg, LeftFoot, RightHand, Head), dog.urdf
(quadruped, FL_/FR_/RL_/RR_ hip, thigh, calf, foot, ball feet) and crane.urdf (a six-axis arm,
link_0 ... link_6 and a flange). Run: python3 generate.py (writes beside itself)."""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def inertial(mass, size=0.05):
    i = mass * size * size / 6
    return (f'<inertial><mass value="{mass}"/>'
            f'<inertia ixx="{i:.6g}" ixy="0" ixz="0" iyy="{i:.6g}" iyz="0" izz="{i:.6g}"/></inertial>')


def geometry(kind, dims, xyz="0 0 0"):
    if kind == "box":
        shape = f'<box size="{dims}"/>'
    elif kind == "cylinder":
        radius, length = dims.split()
        shape = f'<cylinder radius="{radius}" length="{length}"/>'
    else:
        shape = f'<sphere radius="{dims}"/>'
    return (f'<visual><origin xyz="{xyz}"/><geometry>{shape}</geometry></visual>'
            f'<collision><origin xyz="{xyz}"/><geometry>{shape}</geometry></collision>')


class Robot:
    def __init__(self, name):
        self.name, self.parts = name, []

    def link(self, name, mass=0.0, shape=None):
        body = (inertial(mass) if mass > 0 else "") + (geometry(*shape) if shape else "")
        self.parts.append(f'  <link name="{name}">{body}</link>')

    def joint(self, name, kind, parent, child, xyz="0 0 0", axis="0 0 1", limit=(-1.5, 1.5)):
        text = f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="{xyz}"/>'
        if kind != "fixed":
            text += f'<axis xyz="{axis}"/><limit lower="{limit[0]}" upper="{limit[1]}" effort="50" velocity="5"/>'
        self.parts.append(text + '</joint>')

    def write(self, comment):
        with open(os.path.join(HERE, self.name + ".urdf"), "w") as out:
            out.write(f'<?xml version="1.0"?>\n<!-- {comment} (written by generate.py) -->\n<robot name="{self.name}">\n')
            out.write("\n".join(self.parts) + "\n</robot>\n")


def biped():
    r = Robot("biped")
    r.link("Hips", 10, ("box", "0.25 0.3 0.15"))
    for side, y in (("Left", 0.1), ("Right", -0.1)):
        r.link(f"{side}HipYawLink", 0.5)
        r.link(f"{side}HipRollLink", 0.5)
        r.link(f"{side}UpLeg", 5, ("box", "0.1 0.1 0.4", "0 0 -0.2"))
        r.link(f"{side}Leg", 3, ("box", "0.08 0.08 0.4", "0 0 -0.2"))
        r.link(f"{side}AnkleLink", 0.3)
        r.link(f"{side}Foot", 1, ("box", "0.24 0.1 0.05", "0.04 0 -0.055"))
        r.link(f"{side}ToeBase")
        r.joint(f"{side}HipYaw", "revolute", "Hips", f"{side}HipYawLink", f"0 {y} -0.1", "0 0 1")
        r.joint(f"{side}HipRoll", "revolute", f"{side}HipYawLink", f"{side}HipRollLink", "0 0 0", "1 0 0")
        r.joint(f"{side}HipPitch", "revolute", f"{side}HipRollLink", f"{side}UpLeg", "0 0 0", "0 1 0", (-2, 1))
        r.joint(f"{side}Knee", "revolute", f"{side}UpLeg", f"{side}Leg", "0 0 -0.4", "0 1 0", (0, 2.5))
        r.joint(f"{side}AnklePitch", "revolute", f"{side}Leg", f"{side}AnkleLink", "0 0 -0.4", "0 1 0")
        r.joint(f"{side}AnkleRoll", "revolute", f"{side}AnkleLink", f"{side}Foot", "0 0 0", "1 0 0", (-0.6, 0.6))
        r.joint(f"{side}ToeFrame", "fixed", f"{side}Foot", f"{side}ToeBase", "0.16 0 -0.08")
    r.link("Spine", 8, ("box", "0.2 0.3 0.3", "0 0 0.15"))
    r.link("Chest", 8, ("box", "0.22 0.36 0.25", "0 0 0.12"))
    r.joint("SpineYaw", "revolute", "Hips", "Spine", "0 0 0.08", "0 0 1", (-0.8, 0.8))
    r.joint("SpinePitch", "revolute", "Spine", "Chest", "0 0 0.3", "0 1 0", (-0.5, 0.8))
    for side, y, s in (("Left", 0.22, 1), ("Right", -0.22, -1)):
        r.link(f"{side}Shoulder", 0.5)
        r.link(f"{side}Arm", 2, ("box", "0.07 0.07 0.3", "0 0 -0.15"))
        r.link(f"{side}ForeArm", 1.2, ("box", "0.06 0.06 0.28", "0 0 -0.14"))
        r.link(f"{side}Hand", 0.4, ("box", "0.08 0.03 0.1", "0 0 -0.05"))
        r.joint(f"{side}ShoulderPitch", "revolute", "Chest", f"{side}Shoulder", f"0 {y} 0.22", "0 1 0", (-3, 1))
        r.joint(f"{side}ShoulderRoll", "revolute", f"{side}Shoulder", f"{side}Arm", "0 0 0", f"{s} 0 0", (-0.3, 2.5))
        r.joint(f"{side}Elbow", "revolute", f"{side}Arm", f"{side}ForeArm", "0 0 -0.3", "0 1 0", (-2.5, 0))
        r.joint(f"{side}Wrist", "fixed", f"{side}ForeArm", f"{side}Hand", "0 0 -0.28")
    r.link("Neck", 0.5, ("cylinder", "0.04 0.1", "0 0 0.05"))
    r.link("Head", 4, ("sphere", "0.11", "0 0 0.12"))
    r.joint("NeckYaw", "revolute", "Chest", "Neck", "0 0 0.25", "0 0 1")
    r.joint("NeckPitch", "revolute", "Neck", "Head", "0 0 0.1", "0 1 0", (-0.6, 0.6))
    r.write("an adult-size humanoid with Mixamo-style CamelCase names, box feet without sole frames")


def dog():
    r = Robot("dog")
    r.link("trunk", 8, ("box", "0.5 0.2 0.12"))
    for leg, x, y in (("FL", 0.2, 0.08), ("FR", 0.2, -0.08), ("RL", -0.2, 0.08), ("RR", -0.2, -0.08)):
        r.link(f"{leg}_hip", 0.6, ("cylinder", "0.04 0.04"))
        r.link(f"{leg}_thigh", 1.0, ("box", "0.04 0.03 0.2", "0 0 -0.1"))
        r.link(f"{leg}_calf", 0.3, ("box", "0.03 0.02 0.2", "0 0 -0.1"))
        r.link(f"{leg}_foot", 0.05, ("sphere", "0.02"))
        r.joint(f"{leg}_hip_joint", "revolute", "trunk", f"{leg}_hip", f"{x} {y} 0", "1 0 0", (-0.8, 0.8))
        r.joint(f"{leg}_thigh_joint", "revolute", f"{leg}_hip", f"{leg}_thigh", f"0 {0.06 if y > 0 else -0.06} 0", "0 1 0", (-1.5, 3))
        r.joint(f"{leg}_calf_joint", "revolute", f"{leg}_thigh", f"{leg}_calf", "0 0 -0.2", "0 1 0", (-2.7, 0.9))
        r.joint(f"{leg}_foot_fixed", "fixed", f"{leg}_calf", f"{leg}_foot", "0 0 -0.2")
    r.write("a quadruped with Unitree-style names (FL_hip, FL_thigh, FL_calf, FL_foot) and ball feet")


def crane():
    r = Robot("crane")
    r.link("link_0", 4, ("cylinder", "0.08 0.1", "0 0 0.05"))
    axes = ["0 0 1", "0 1 0", "0 1 0", "0 0 1", "0 1 0", "0 0 1"]
    lengths = [0.1, 0.0, 0.35, 0.3, 0.0, 0.08]
    for i in range(1, 7):
        r.link(f"link_{i}", 2.0 / i, ("cylinder", f"0.04 {max(lengths[i - 1], 0.05)}", f"0 0 {max(lengths[i - 1], 0.05) / 2}"))
        r.joint(f"joint_{i}", "revolute", f"link_{i - 1}", f"link_{i}", f"0 0 {0.1 if i == 1 else lengths[i - 2]}", axes[i - 1], (-3, 3))
    r.link("flange", 0.1, ("cylinder", "0.03 0.01", "0 0 0.005"))
    r.joint("flange_mount", "fixed", "link_6", "flange", "0 0 0.08")
    r.write("a six-axis arm with numbered links (link_0 ... link_6) and a flange")


biped()
dog()
crane()
