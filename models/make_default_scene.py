#!/usr/bin/python3
"""Writes models/default.gltf, the default scene shipped with linea.

Standard library only; deterministic (same bytes on every run). glTF 2.0, Y up, metres, one
embedded base64 buffer. Usage:  /usr/bin/python3 models/make_default_scene.py [OUT.gltf]
"""

import base64
import json
import math
import os
import struct
import sys

# ---------------------------------------------------------------- small vector helpers


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(a):
    n = math.sqrt(dot(a, a))
    return [a[0] / n, a[1] / n, a[2] / n]


def quat_from_axes(x, y, z):
    """Unit quaternion (x, y, z, w) of the rotation whose matrix has columns x, y, z
    (the images of the local axes)."""
    m00, m10, m20 = x
    m01, m11, m21 = y
    m02, m12, m22 = z
    tr = m00 + m11 + m22
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        q = [(m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s]
    elif m00 > m11 and m00 > m22:
        s = math.sqrt(1.0 + m00 - m11 - m22) * 2.0
        q = [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s]
    elif m11 > m22:
        s = math.sqrt(1.0 + m11 - m00 - m22) * 2.0
        q = [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s]
    else:
        s = math.sqrt(1.0 + m22 - m00 - m11) * 2.0
        q = [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s]
    if q[3] < 0.0:
        q = [-c for c in q]
    n = math.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def quat_rotate(q, v):
    """Rotates v by the unit quaternion q = (x, y, z, w)."""
    u = q[:3]
    w = q[3]
    t = [2.0 * c for c in cross(u, v)]
    r = cross(u, t)
    return [v[i] + w * t[i] + r[i] for i in range(3)]


def quat_axis_angle(axis, angle):
    a = normalize(axis)
    s = math.sin(0.5 * angle)
    return [a[0] * s, a[1] * s, a[2] * s, math.cos(0.5 * angle)]


def rounded(values, digits=9):
    # Rounds away the last-ulp noise of libm so the file does not depend on the platform.
    return [round(v, digits) + 0.0 for v in values]  # + 0.0 turns -0.0 into 0.0


def close(a, b, tol=1e-6):
    return all(abs(a[i] - b[i]) <= tol for i in range(len(a)))


# ---------------------------------------------------------------- meshes (local space)


def floor_mesh(size):
    h = 0.5 * size
    pos = [[-h, 0.0, -h], [-h, 0.0, h], [h, 0.0, h], [h, 0.0, -h]]
    nrm = [[0.0, 1.0, 0.0]] * 4
    idx = [0, 1, 2, 0, 2, 3]
    return pos, nrm, idx


def sphere_mesh(radius, segments, rings):
    """UV sphere: `segments` around the Y axis, `rings` bands from pole to pole; one vertex at
    each pole (no degenerate triangles), smooth normals."""
    pos, nrm = [], []
    pos.append([0.0, radius, 0.0])
    nrm.append([0.0, 1.0, 0.0])
    for i in range(1, rings):
        theta = math.pi * i / rings
        st, ct = math.sin(theta), math.cos(theta)
        for j in range(segments):
            phi = 2.0 * math.pi * j / segments
            n = [st * math.cos(phi), ct, -st * math.sin(phi)]
            nrm.append(n)
            pos.append([radius * c for c in n])
    south = len(pos)
    pos.append([0.0, -radius, 0.0])
    nrm.append([0.0, -1.0, 0.0])

    def ring(i, j):  # i in 1..rings-1
        return 1 + (i - 1) * segments + (j % segments)

    idx = []
    for j in range(segments):
        idx += [0, ring(1, j), ring(1, j + 1)]
    for i in range(1, rings - 1):
        for j in range(segments):
            a, b = ring(i, j), ring(i, j + 1)
            c, d = ring(i + 1, j), ring(i + 1, j + 1)
            idx += [a, c, d, a, d, b]
    for j in range(segments):
        idx += [south, ring(rings - 1, j + 1), ring(rings - 1, j)]
    return pos, nrm, idx


def cube_mesh(edge):
    """Axis-aligned cube centred at the origin, 4 vertices per face (24), flat normals."""
    h = 0.5 * edge
    pos, nrm, idx = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = [0.0, 0.0, 0.0]
            n[axis] = sign
            # Two tangents with u x v = n, so the quad (0,1,2,3) is counter-clockwise seen from
            # outside.
            u = [0.0, 0.0, 0.0]
            u[(axis + 1) % 3] = 1.0
            v = cross(n, u)
            base = len(pos)
            for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos.append([h * (n[k] + su * u[k] + sv * v[k]) for k in range(3)])
                nrm.append(list(n))
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, idx


def check_winding(name, pos, nrm, idx):
    """Every triangle is counter-clockwise seen from the side its normals point to."""
    assert len(idx) % 3 == 0
    for t in range(0, len(idx), 3):
        a, b, c = (pos[i] for i in idx[t:t + 3])
        g = cross(sub(b, a), sub(c, a))
        assert dot(g, g) > 0.0, f"{name}: degenerate triangle {t // 3}"
        mean_n = [sum(nrm[i][k] for i in idx[t:t + 3]) for k in range(3)]
        assert dot(g, mean_n) > 0.0, f"{name}: triangle {t // 3} is wound clockwise"


# ---------------------------------------------------------------- glTF assembly


class Builder:
    def __init__(self):
        self.data = bytearray()
        self.views = []
        self.accessors = []

    def _view(self, payload, target):
        while len(self.data) % 4:
            self.data.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.data),
                           "byteLength": len(payload), "target": target})
        self.data += payload
        return len(self.views) - 1

    def vec3(self, values, with_bounds):
        flat = [c for v in values for c in v]
        payload = struct.pack(f"<{len(flat)}f", *flat)
        stored = struct.unpack(f"<{len(flat)}f", payload)  # the float32 values in the file
        acc = {"bufferView": self._view(payload, 34962), "componentType": 5126,
               "count": len(values), "type": "VEC3"}
        if with_bounds:
            acc["min"] = [min(stored[k::3]) for k in range(3)]
            acc["max"] = [max(stored[k::3]) for k in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def indices(self, idx):
        assert max(idx) < 65535
        payload = struct.pack(f"<{len(idx)}H", *idx)
        self.accessors.append({"bufferView": self._view(payload, 34963), "componentType": 5123,
                               "count": len(idx), "type": "SCALAR",
                               "min": [min(idx)], "max": [max(idx)]})
        return len(self.accessors) - 1


def phong_material(name, diffuse, specular, shininess):
    # Fallback for viewers without LINEA_materials_phong: the inverse of linea's mapping
    # (n = 2 / alpha^2 - 2, alpha = roughness^2), dielectric.
    alpha = math.sqrt(2.0 / (shininess + 2.0))
    return {
        "name": name,
        "pbrMetallicRoughness": {"baseColorFactor": diffuse + [1.0], "metallicFactor": 0.0,
                                 "roughnessFactor": round(math.sqrt(alpha), 6)},
        "extensions": {"LINEA_materials_phong": {"diffuse": diffuse, "specular": specular,
                                                 "shininess": shininess}},
    }


def build():
    b = Builder()
    meshes = []
    for name, (pos, nrm, idx), material in (
            ("floor", floor_mesh(6.0), 0),
            ("sphere", sphere_mesh(0.6, 48, 24), 1),
            ("cube", cube_mesh(0.9), 2)):
        check_winding(name, pos, nrm, idx)
        prim = {"attributes": {"POSITION": b.vec3(pos, True), "NORMAL": b.vec3(nrm, False)},
                "indices": b.indices(idx), "material": material, "mode": 4}
        meshes.append({"name": name, "primitives": [prim]})

    materials = [
        phong_material("floor", [0.7, 0.7, 0.7], [0.3, 0.3, 0.3], 32),
        phong_material("sphere", [0.8, 0.25, 0.2], [0.5, 0.5, 0.5], 64),
        phong_material("cube", [0.2, 0.45, 0.8], [0.4, 0.4, 0.4], 16),
    ]

    # Cube: 25 degrees about +Y.
    cube_q = quat_axis_angle([0.0, 1.0, 0.0], math.radians(25.0))

    # Tube 2: local X runs along (1,0,1)/sqrt(2) tilted down by 15 degrees (+X end lower).
    tilt = math.radians(15.0)
    h = math.cos(tilt) / math.sqrt(2.0)
    tube_x = [h, -math.sin(tilt), h]
    tube_z = normalize(cross(tube_x, [0.0, 1.0, 0.0]))
    tube_y = cross(tube_z, tube_x)
    tube2_q = quat_from_axes(tube_x, tube_y, tube_z)
    assert close(quat_rotate(tube2_q, [1.0, 0.0, 0.0]), tube_x)

    # Camera at eye looking at target: local -Z towards the target, +Y up as far as possible.
    eye, target = [3.6, 2.6, 4.4], [0.0, 0.5, 0.0]
    cam_z = normalize(sub(eye, target))  # the camera looks down -Z
    cam_x = normalize(cross([0.0, 1.0, 0.0], cam_z))
    cam_y = cross(cam_z, cam_x)
    cam_q = quat_from_axes(cam_x, cam_y, cam_z)
    assert close(quat_rotate(cam_q, [0.0, 0.0, -1.0]), normalize(sub(target, eye)))
    assert abs(quat_rotate(cam_q, [1.0, 0.0, 0.0])[1]) < 1e-12  # no roll

    nodes = [
        {"name": "floor", "mesh": 0},
        # The tessellated sphere shadows as the exact sphere it approximates.
        {"name": "sphere", "mesh": 1, "translation": [-0.9, 0.6, 0.0],
         "extensions": {"LINEA_occluder": {"sphere": {"center": [0.0, 0.0, 0.0],
                                                      "radius": 0.6}}}},
        {"name": "cube", "mesh": 2, "translation": [1.0, 0.45, 0.3],
         "rotation": rounded(cube_q)},
        {"name": "tube 1", "translation": [0.0, 2.2, -0.6],
         "extensions": {"LINEA_lights_linear": {"light": 0}}},
        {"name": "tube 2", "translation": [0.2, 1.8, 1.2], "rotation": rounded(tube2_q),
         "extensions": {"LINEA_lights_linear": {"light": 1}}},
        {"name": "camera", "camera": 0, "translation": eye, "rotation": rounded(cam_q)},
    ]

    doc = {
        "asset": {"version": "2.0", "generator": "linea models/make_default_scene.py",
                  "copyright": "CC0 1.0, made by the linea project"},
        "extensionsUsed": ["LINEA_lights_linear", "LINEA_materials_phong", "LINEA_occluder"],
        "extensions": {"LINEA_lights_linear": {"lights": [
            {"name": "tube 1", "color": [1.0, 0.95, 0.85], "intensity": 3.0, "length": 2.4},
            {"name": "tube 2", "color": [0.85, 0.9, 1.0], "intensity": 2.0, "length": 1.6},
        ]}},
        "scene": 0,
        "scenes": [{"name": "default", "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "cameras": [{"name": "camera", "type": "perspective",
                     "perspective": {"yfov": 0.75, "aspectRatio": 1.3333, "znear": 0.05,
                                     "zfar": 50.0}}],
        "meshes": meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": len(b.data),
                     "uri": "data:application/octet-stream;base64,"
                            + base64.b64encode(bytes(b.data)).decode("ascii")}],
    }
    return doc


# ---------------------------------------------------------------- output


def dump(value, indent=0):
    """JSON with two-space indentation, arrays of numbers on one line."""
    pad = "  " * indent
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = [f'{pad}  {json.dumps(k)}: {dump(v, indent + 1)}' for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, list):
        if all(not isinstance(v, (dict, list)) for v in value):
            return "[" + ", ".join(json.dumps(v) for v in value) + "]"
        items = [pad + "  " + dump(v, indent + 1) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    return json.dumps(value)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "default.gltf")
    text = dump(build()) + "\n"
    json.loads(text)  # well-formed
    tmp = out + ".tmp"
    with open(tmp, "w", encoding="ascii", newline="\n") as f:
        f.write(text)
    os.replace(tmp, out)
    print(f"wrote {out} ({len(text)} bytes)")


if __name__ == "__main__":
    main()
