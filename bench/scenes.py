#!/usr/bin/env python3
"""Writes the benchmark scenes of bench/ (run it from anywhere; it rewrites the *.json here).

The sphere scenes are glbench's (../shared/tools/glbench/glbench.c, `-t 80000` / `-t 1000000`),
so that `make bench` compares shadelab with Mesa's llvmpipe on the same work:
  - a UV sphere of radius 1 with S rings and 2S segments, 4S(S-1) triangles (S = 142: 80,088;
    S = 501: 1,002,000), rotated by Rx(0.35 rad)·Ry(0.6 rad);
  - fov_y 45°, the eye on +z at the distance where the sphere spans 60 % of the frame height,
    near/far = distance ∓ 1.5, 1920 × 1080, background (0.1, 0.1, 0.12);
  - Ka (0.05, 0.05, 0.06), Kd (0.75, 0.35, 0.2), Ks 0.6, shininess 32 (cook-torrance:
    roughness 0.35, F0 = Ks = 0.04), point lights with attenuation 1/(1 + 0.05 d + 0.01 d²):
    one at (3, 3, 4) of intensity 1.6, or eight coloured ones on an ellipse in front;
  - flat (GL's provoking vertex), Gouraud (Blinn–Phong, as fixed-function GL), Phong
    (reflect(-L, N)·V), Cook–Torrance (GGX, Smith).
Then scenes glbench has no equivalent for: a full-frame plane (shadebench's work), the Stanford
bunny (Debian's glmark2-data), a 4 × 4 area light and 64 point lights.
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
FOV = 45.0
TAN_HALF = math.tan(math.radians(FOV) / 2)
DIST = math.sqrt(1.0 + 1.0 / (0.6 * TAN_HALF) ** 2)  # glbench: sphere spans 60 % of the height
ATT = [1.0, 0.05, 0.01]


def euler_zyx_of_rx_ry(ax, ay):
    """Degrees (x, y, z) with Rz(z)·Ry(y)·Rx(x) = Rx(ax)·Ry(ay), the scene file's order."""
    cx, sx, cy, sy = math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay)
    # M = Rx(ax)·Ry(ay), row-major
    m = [[cy, 0.0, sy],
         [sx * sy, cx, -sx * cy],
         [-cx * sy, sx, cx * cy]]
    # For Rz(c)·Ry(b)·Rx(a): m[2][0] = -sin b, m[2][1] = cos b sin a, m[2][2] = cos b cos a,
    # m[1][0] = sin c cos b, m[0][0] = cos c cos b.
    b = math.asin(-m[2][0])
    a = math.atan2(m[2][1], m[2][2])
    c = math.atan2(m[1][0], m[0][0])
    return [round(math.degrees(a), 6), round(math.degrees(b), 6), round(math.degrees(c), 6)]


ROTATE = euler_zyx_of_rx_ry(0.35, 0.6)


def camera():
    return {"eye": [0, 0, round(DIST, 6)], "target": [0, 0, 0], "fov_y": FOV,
            "near": round(DIST - 1.5, 6), "far": round(DIST + 1.5, 6)}


def lights(n):
    ka = [1.0, 1.0, 1.0]  # light 0 carries the ambient (GL: its GL_AMBIENT with the material's Ka)
    if n == 1:
        return [{"type": "point", "position": [3, 3, 4], "ia": ka, "id": [1.6] * 3, "is": [1.6] * 3,
                 "attenuation": ATT}]
    out = []
    s = 3.2 / n + 0.2
    for i in range(n):
        a = 2 * math.pi * i / n + 0.3
        hue = i / n * 2 * math.pi
        col = [round(s * (0.6 + 0.4 * math.cos(hue + k)), 6) for k in (0.0, -2.094, 2.094)]
        out.append({"type": "point", "position": [round(3.5 * math.cos(a), 6), round(2.5 * math.sin(a), 6), 3],
                    "ia": ka if i == 0 else [0, 0, 0], "id": col, "is": col, "attenuation": ATT})
    return out


MATERIAL = {"ka": [0.05, 0.05, 0.06], "kd": [0.75, 0.35, 0.2], "ks": [0.6, 0.6, 0.6], "shininess": 32}
CT_MATERIAL = {"ka": [0.05, 0.05, 0.06], "kd": [0.75, 0.35, 0.2], "ks": [0.04, 0.04, 0.04], "roughness": 0.35}

MODES = {
    "flat": ({"shading": "flat", "reflection": "blinn-phong", "flat_source": "provoking"}, MATERIAL),
    "gouraud": ({"shading": "gouraud", "reflection": "blinn-phong"}, MATERIAL),
    "phong": ({"shading": "phong", "reflection": "phong"}, MATERIAL),
    "ct": ({"shading": "phong", "reflection": "cook-torrance",
            "microfacet": {"distribution": "ggx", "geometry": "smith"}}, CT_MATERIAL),
}


def sphere_scene(rings, mode, nlights):
    render, material = MODES[mode]
    return {
        "image": {"width": 1920, "height": 1080, "background": [0.1, 0.1, 0.12]},
        "camera": camera(),
        "render": render,
        "ambient": [0, 0, 0],
        "lights": lights(nlights),
        "objects": [{"shape": "sphere", "radius": 1, "segments": 2 * rings, "rings": rings,
                     "material": material, "transform": {"rotate": ROTATE}}],
    }


def write(name, scene):
    with open(os.path.join(HERE, name + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def main():
    for tag, rings in (("80k", 142), ("1m", 501)):
        for mode, n in (("flat", 1), ("gouraud", 1), ("gouraud", 8), ("phong", 1), ("phong", 8), ("ct", 1)):
            write(f"sphere-{tag}-{mode}-{n}", sphere_scene(rings, mode, n))

    # A plane filling the frame in per-pixel Phong, one light: every pixel shaded once, as in
    # shadebench. The plane (y up) is turned to face the camera and overfills the view.
    write("plane-phong-1", {
        "image": {"width": 1920, "height": 1080, "background": [0.1, 0.1, 0.12]},
        "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov_y": FOV},
        "render": {"shading": "phong", "reflection": "phong"},
        "ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [0.6, 0.4, 1.2], "ia": [1, 1, 1], "id": [1.6] * 3, "is": [1.6] * 3,
                    "attenuation": ATT}],
        "objects": [{"shape": "plane", "size": 8, "material": MATERIAL, "transform": {"rotate": [90, 0, 0]}}],
    })

    # The Stanford bunny (69,666 triangles, no normals: eq. 10.9 makes them; glmark2 scales it
    # to [-1, 1]), Phong, two lights.
    write("bunny-phong-2", {
        "image": {"width": 1920, "height": 1080, "background": [0.1, 0.1, 0.12]},
        "camera": {"eye": [0.0, 0.3, 3.0], "target": [0.0, 0.0, 0.0], "fov_y": FOV, "near": 0.5, "far": 10},
        "render": {"shading": "phong", "reflection": "blinn-phong"},
        "ambient": [0.05, 0.05, 0.05],
        "lights": [{"type": "point", "position": [2.0, 3.0, 4.0], "id": [0.9, 0.85, 0.8], "is": [1, 1, 1]},
                   {"type": "directional", "direction": [1, -0.3, -0.5], "id": [0.25, 0.3, 0.4], "is": [0.2, 0.2, 0.2]}],
        "objects": [{"shape": "mesh", "file": "/usr/share/glmark2/models/bunny.obj", "material": "white_plastic"}],
    })

    # An area light as 4 × 4 distributed point lights (Fig 10-8) over the 80k sphere, Phong.
    area = sphere_scene(142, "phong", 1)
    area["lights"] = [{"type": "area", "position": [2, 3, 3], "edge_u": [1.5, 0, 0], "edge_v": [0, 0, 1.5],
                       "samples": [4, 4], "ia": [1, 1, 1], "id": [1.6] * 3, "is": [1.6] * 3, "attenuation": ATT}]
    write("area-4x4-phong", area)

    # 64 coloured point lights on a spiral in front of the 80k sphere, Phong.
    many = sphere_scene(142, "phong", 1)
    many["lights"] = []
    for i in range(64):
        a = i * 2.39996  # the golden angle
        r = 1.2 + 2.3 * (i + 0.5) / 64
        hue = i / 64 * 2 * math.pi
        col = [round(0.08 * (0.6 + 0.4 * math.cos(hue + k)), 6) for k in (0.0, -2.094, 2.094)]
        many["lights"].append({"type": "point", "position": [round(r * math.cos(a), 6), round(r * math.sin(a), 6), 2.5],
                               "id": col, "is": col, "attenuation": ATT})
    write("lights-64-phong", many)


if __name__ == "__main__":
    main()
