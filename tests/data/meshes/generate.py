#!/usr/bin/env python3
"""Writes the small meshes the renderer tests load (run from anywhere; writes next to itself).

Every mesh is an axis-aligned box with outward, counter-clockwise triangles:
  box_binary.stl      binary STL, 0.1 m cube spanning x in [0.05, 0.15] (off-centre: mirroring moves it)
  box_ascii.STL       ASCII STL, upper-case extension, 0.2 × 0.1 × 0.05 m centred
  box_mm.stl          binary STL in millimetres, 100 mm cube centred (URDF scale 0.001 → 0.1 m)
  box.obj + box.mtl   OBJ, 0.1 m cube centred, material colour red (0.8, 0.1, 0.1)
  tall_zup.dae        COLLADA, Z_UP, 0.1 × 0.1 × 0.3 m (tall along z), material colour green
  tall_yup.dae        COLLADA, Y_UP, the same box authored tall along y: loads tall along z
  textured.obj + textured.mtl + checker.png
                      OBJ, 0.1 m cube centred, each face mapped to a 2 × 2 red/blue checker texture
  not_a_mesh.stl      garbage, for the unreadable-mesh warning
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def box(lo, hi):
    """Triangles (a, b, c) of an axis-aligned box, counter-clockwise seen from outside."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (3, 0, 4, 7)]
    tris = []
    for a, b, c, d in quads:
        tris.append((v[a], v[b], v[c]))
        tris.append((v[a], v[c], v[d]))
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    length = sum(c * c for c in n) ** 0.5
    return tuple(c / length for c in n)


def write_binary_stl(name, tris):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(b"marionette test mesh".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(t)))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(struct.pack("<H", 0))


def write_ascii_stl(name, tris):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("solid box\n")
        for t in tris:
            f.write("  facet normal %g %g %g\n    outer loop\n" % normal(t))
            for p in t:
                f.write("      vertex %g %g %g\n" % p)
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid box\n")


def write_obj(name, tris, color):
    base = os.path.splitext(name)[0]
    with open(os.path.join(HERE, base + ".mtl"), "w") as f:
        f.write("newmtl paint\nKd %g %g %g\nd 1\n" % color)
    with open(os.path.join(HERE, name), "w") as f:
        f.write("mtllib %s.mtl\nusemtl paint\n" % base)
        for t in tris:
            for p in t:
                f.write("v %g %g %g\n" % p)
        for i in range(len(tris)):
            f.write("f %d %d %d\n" % (3 * i + 1, 3 * i + 2, 3 * i + 3))


def write_png(name, width, height, pixel):
    """An 8-bit RGB PNG; pixel(x, y) gives (r, g, b) with y = 0 the top row."""
    rows = b"".join(b"\x00" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)

    with open(os.path.join(HERE, name), "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(rows)))
        f.write(chunk(b"IEND", b""))


def write_textured_obj(name, tris, texture):
    """Each face of the box gets the whole texture: UVs from the two axes the face spans."""
    base = os.path.splitext(name)[0]
    with open(os.path.join(HERE, base + ".mtl"), "w") as f:
        f.write("newmtl checker\nKd 1 1 1\nd 1\nmap_Kd %s\n" % texture)
    lo = [min(p[i] for t in tris for p in t) for i in range(3)]
    hi = [max(p[i] for t in tris for p in t) for i in range(3)]
    with open(os.path.join(HERE, name), "w") as f:
        f.write("mtllib %s.mtl\nusemtl checker\n" % base)
        for t in tris:
            n = normal(t)
            axes = [i for i in range(3) if abs(n[i]) < 0.5]
            for p in t:
                f.write("v %g %g %g\n" % p)
                f.write("vt %g %g\n" % tuple((p[i] - lo[i]) / (hi[i] - lo[i]) for i in axes))
        for i in range(len(tris)):
            f.write("f %d/%d %d/%d %d/%d\n" % tuple(3 * i + k for k in (1, 1, 2, 2, 3, 3)))


def write_dae(name, tris, up, color):
    positions = " ".join("%g %g %g" % p for t in tris for p in t)
    normals = " ".join("%g %g %g" % normal(t) for t in tris)
    count = len(tris)
    indices = " ".join("%d %d" % (3 * i + k, i) for i in range(count) for k in range(3))
    with open(os.path.join(HERE, name), "w") as f:
        f.write(f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>{up}</up_axis></asset>
  <library_effects><effect id="paint-effect"><profile_COMMON><technique sid="common"><phong>
    <diffuse><color>{color[0]} {color[1]} {color[2]} 1</color></diffuse>
  </phong></technique></profile_COMMON></effect></library_effects>
  <library_materials><material id="paint" name="paint"><instance_effect url="#paint-effect"/></material></library_materials>
  <library_geometries><geometry id="box" name="box"><mesh>
    <source id="box-positions"><float_array id="box-positions-array" count="{9 * count}">{positions}</float_array>
      <technique_common><accessor source="#box-positions-array" count="{3 * count}" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <source id="box-normals"><float_array id="box-normals-array" count="{3 * count}">{normals}</float_array>
      <technique_common><accessor source="#box-normals-array" count="{count}" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="box-vertices"><input semantic="POSITION" source="#box-positions"/></vertices>
    <triangles material="paint" count="{count}">
      <input semantic="VERTEX" source="#box-vertices" offset="0"/>
      <input semantic="NORMAL" source="#box-normals" offset="1"/>
      <p>{indices}</p>
    </triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene" name="scene">
    <node id="box-node" name="box-node"><instance_geometry url="#box"><bind_material><technique_common>
      <instance_material symbol="paint" target="#paint"/>
    </technique_common></bind_material></instance_geometry></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
""")


if __name__ == "__main__":
    write_binary_stl("box_binary.stl", box((0.05, -0.05, -0.05), (0.15, 0.05, 0.05)))
    write_ascii_stl("box_ascii.STL", box((-0.1, -0.05, -0.025), (0.1, 0.05, 0.025)))
    write_binary_stl("box_mm.stl", box((-50, -50, -50), (50, 50, 50)))
    write_obj("box.obj", box((-0.05, -0.05, -0.05), (0.05, 0.05, 0.05)), (0.8, 0.1, 0.1))
    write_dae("tall_zup.dae", box((-0.05, -0.05, 0.0), (0.05, 0.05, 0.3)), "Z_UP", (0.1, 0.7, 0.2))
    write_dae("tall_yup.dae", box((-0.05, 0.0, -0.05), (0.05, 0.3, 0.05)), "Y_UP", (0.1, 0.7, 0.2))
    write_png("checker.png", 2, 2, lambda x, y: (220, 30, 30) if (x + y) % 2 == 0 else (30, 30, 220))
    write_textured_obj("textured.obj", box((-0.05, -0.05, -0.05), (0.05, 0.05, 0.05)), "checker.png")
    with open(os.path.join(HERE, "not_a_mesh.stl"), "w") as f:
        f.write("this is not a mesh\n")
