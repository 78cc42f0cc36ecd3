#!/usr/bin/env python3
"""Cross-checks the renderer's CPU backend against Mitsuba 3 on a few of the scenes in scenes/.

For each scene, the equivalent Mitsuba scene is built here by hand (Mitsuba cannot read the
libconfig format), both renderers draw it at the same small resolution with several seeds, and
the mean radiance of the whole image and of a few regions is compared per channel. The spread of
the per-seed means gives the Monte Carlo standard error of each mean, so a difference can be
told from noise: |z| = |ours - mitsuba| / sqrt(se_ours^2 + se_mitsuba^2) well above 3 is not
noise.

The conversion follows the scene semantics of docs/scene-format.md:
- the camera's `fieldOfView` is vertical (`fov_axis: 'y'`), the image has row 0 at the top;
- Lambertian and metal surfaces are two-sided (Mitsuba's `diffuse` and `conductor` are wrapped
  in `twosided`), dielectrics are air (index 1, not Mitsuba's default 1.000277) outside;
- a metal with `fuzz = 0` is a perfect mirror whose reflectance is its colour, whatever the
  angle: a `conductor` with `material: 'none'` (no Fresnel term) and that colour;
- `diffuseLight` emits from its front side only, like Mitsuba's `area` emitter;
- a `point` light's `intensity` is radiant intensity (W/sr), scaled by `lights.diffuse`; with
  `r > 0` it is a sphere of radiance `diffuse * I / (pi r^2)` that does not reflect;
- a `directional` light's `x, y, z` point toward the light and its `intensity` is irradiance;
- `ambient` is the radiance of the background: a `constant` emitter;
- an infinite plane is rectangles out to a distance where its edge is far below a pixel.
Path lengths match: our `maxDepth` counts ray segments, as Mitsuba's `max_depth` does (in
`cornell_smoke`, crossing a medium's boundary is a segment of ours and no bounce of Mitsuba's
`volpath`; at 50 both cut a negligible share of the paths);
- a primitive with a `medium` and no material is a `null`-BSDF boundary whose `interior` is a
  `homogeneous` medium of `sigma_t` = density, that `albedo` and an `isotropic` phase.

Our dielectric uses the exact Fresnel equations, as Mitsuba's `dielectric` does. (This check
is how the earlier Schlick approximation with the incident cosine, which the books use, was found
to reflect far too little light leaving the glass near the critical angle.)

Besides the region table, the image is cut into blocks of 8x8 pixels and each block's mean is
compared the same way: a difference confined to a small area shows there.

Run from the repository root after `cargo build --release`:
    python3 tools/crosscheck/mitsuba.py [--spp 128] [--seeds 16] [--size 64] [--scene NAME ...]
(`pip install mitsuba numpy`; the scalar_rgb variant needs no GPU and no LLVM.)
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

# This file is itself named mitsuba.py: drop its own folder from the module path so that the
# import below finds the Mitsuba package, not this script.
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path = [d for d in sys.path if os.path.abspath(d or os.curdir) != _HERE]
import mitsuba as mi  # noqa: E402

mi.set_variant("scalar_rgb")
T = mi.ScalarTransform4f

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.path.join(ROOT, "target", "release", "raytracer")


def rgb(c):
    return {"type": "rgb", "value": [float(x) for x in c]}


def lambertian(c):
    return {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": rgb(c)}}


def mirror(c):
    return {
        "type": "twosided",
        "bsdf": {"type": "conductor", "material": "none", "specular_reflectance": rgb(c)},
    }


def glass(ior):
    return {"type": "dielectric", "int_ior": float(ior), "ext_ior": 1.0}


BLACK = {"type": "diffuse", "reflectance": rgb((0, 0, 0))}


def frame(center, u, v, n):
    """The affine map whose columns are u, v, n and whose origin is `center`."""
    m = np.identity(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = u, v, n, center
    return T(m.tolist())


def rect(axis, a0, a1, b0, b1, k, bsdf, emit=None, flip=False):
    """Our axis-aligned rectangle: `axis` is its normal ('X', 'Y' or 'Z'), (a, b) the other two
    axes in the order of the scene format (YZ for X, XZ for Y, XY for Z), at coordinate k.
    Its front side faces +axis, or -axis when flipped (FlipFace)."""
    i = "XYZ".index(axis)
    ia, ib = [j for j in range(3) if j != i]
    e = np.identity(3)
    center = np.zeros(3)
    center[i], center[ia], center[ib] = k, (a0 + a1) / 2, (b0 + b1) / 2
    n = e[i] * (-1 if flip else 1)
    u, v = e[ia] * (a1 - a0) / 2, e[ib] * (b1 - b0) / 2
    # Mitsuba's rectangle faces local +z: keep (u, v, n) right-handed so that its normal is n.
    if np.dot(np.cross(u, v), n) < 0:
        u, v = v, u
    d = {"type": "rectangle", "to_world": frame(center, u, v, n), "bsdf": bsdf}
    if emit is not None:
        d["emitter"] = {"type": "area", "radiance": rgb(emit)}
        d["bsdf"] = BLACK
    return d


def plane_y(k, bsdf, inner=50.0, outer=1.0e6):
    """An infinite plane y = k, for Mitsuba: a square of half side `inner` where the scene is,
    ringed by four strips out to `outer`. Seen from a height h, the edge of a square of half
    side a sits h / a radians below the horizon: 1e6 puts it far below a pixel. One rectangle
    that large would place its hits with float32 errors of about 1e6 * 6e-8 = 0.06 units (the
    local coordinates are divided by the scale), which blurs shadows near the camera."""
    a, b = inner, outer
    tiles = [(-a, a, -a, a), (-b, b, a, b), (-b, b, -b, -a), (a, b, -a, a), (-b, -a, -a, a)]
    return [rect("Y", x0, x1, z0, z1, k, bsdf) for x0, x1, z0, z1 in tiles]


def sphere(c, r, bsdf, emit=None):
    d = {"type": "sphere", "center": [float(x) for x in c], "radius": float(r), "bsdf": bsdf}
    if emit is not None:
        d["emitter"] = {"type": "area", "radiance": rgb(emit)}
        d["bsdf"] = BLACK
    return d


def base(look_from, look_at, up, fov, max_depth, size):
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": max_depth, "hide_emitters": False},
        "sensor": {
            "type": "perspective",
            "fov": float(fov),
            "fov_axis": "y",
            # Mitsuba clips camera rays at 1e4 by default, which cuts the far floor off a
            # plane seen near its horizon; our camera rays have no far limit.
            "far_clip": 1.0e8,
            "to_world": T().look_at(origin=look_from, target=look_at, up=up),
            "sampler": {"type": "independent"},
            "film": {
                "type": "hdrfilm",
                "width": size,
                "height": size,
                "pixel_format": "rgb",
                # Our film averages samples jittered over the pixel: a box filter.
                "rfilter": {"type": "box"},
            },
        },
    }


def cornell(size):
    """scenes/cornell.cfg: Lambertian walls, a ceiling light (FlipFace), a mirror box (metal,
    fuzz 0) rotated 15 degrees, a glass sphere; the two `point` entries carry no energy."""
    s = base([278, 278, -800], [278, 278, 0], [0, 1, 0], 40.0, 8, size)
    red, green, white = (0.65, 0.05, 0.05), (0.12, 0.45, 0.15), (0.73, 0.73, 0.73)
    s["green"] = rect("X", 0, 555, 0, 555, 555, lambertian(green))
    s["red"] = rect("X", 0, 555, 0, 555, 0, lambertian(red))
    s["light"] = rect("Y", 213, 343, 227, 332, 554, None, emit=(15, 15, 15), flip=True)
    # The cfg gives the floor the red texture (the format's example scene does so too).
    s["floor"] = rect("Y", 0, 555, 0, 555, 0, lambertian(red))
    s["ceiling"] = rect("Y", 0, 555, 0, 555, 555, lambertian(white))
    s["back"] = rect("Z", 0, 555, 0, 555, 555, lambertian(white))
    # cube p0 = 0, p1 = (165, 330, 165); rotate 15 degrees about Y, then translate.
    s["box"] = {
        "type": "cube",
        "to_world": T()
        .translate([265, 0, 295])
        .rotate([0, 1, 0], 15.0)
        .translate([82.5, 165, 82.5])
        .scale([82.5, 165, 82.5]),
        "bsdf": mirror((0.8, 0.85, 0.88)),
    }
    s["sphere"] = sphere((190, 90, 190), 90, glass(1.5))
    return s


def sphere_floor(size):
    """The floor and sphere shared by lights_point.cfg and lights_directional.cfg."""
    s = base([0, 2, -7], [0, 0.5, 0], [0, 1, 0], 35.0, 8, size)
    for i, tile in enumerate(plane_y(0.0, lambertian((0.5, 0.5, 0.5)))):
        s[f"floor{i}"] = tile
    s["ball"] = sphere((0, 0.6, 0), 0.6, lambertian((0.7, 0.7, 0.7)))
    s["sky"] = {"type": "constant", "radiance": rgb((0.05, 0.05, 0.05))}
    return s


def lights_point(size):
    """scenes/lights_point.cfg: a true point light and a sphere light, `diffuse = 0.8`."""
    s = sphere_floor(size)
    diffuse = 0.8
    s["point"] = {
        "type": "point",
        "position": [-2.0, 3.0, -1.0],
        "intensity": rgb(diffuse * np.array([40.0, 30.0, 20.0])),
    }
    intensity = 30.0 * np.array([128, 160, 255]) / 255.0
    r = 0.3
    s["bulb"] = sphere((2, 2, -1), r, None, emit=diffuse * intensity / (math.pi * r * r))
    return s


def lights_directional(size):
    """scenes/lights_directional.cfg: a sun toward (-1, 2, -1), irradiance 3 * (1, 0.9, 0.7)."""
    s = sphere_floor(size)
    toward = np.array([-1.0, 2.0, -1.0])
    s["sun"] = {
        "type": "directional",
        # Mitsuba's direction is the one the light travels in.
        "direction": (-toward / np.linalg.norm(toward)).tolist(),
        "irradiance": rgb(3.0 * np.array([1.0, 0.9, 0.7])),
    }
    return s


def obj_mesh(name, to_world, bsdf, face_normals):
    """A model of scenes/models/ through Mitsuba's own OBJ reader: the same file, its vertex
    normals interpolated unless `face_normals`."""
    return {
        "type": "obj",
        "filename": os.path.join(ROOT, "scenes", "models", name),
        "to_world": to_world,
        "face_normals": face_normals,
        "bsdf": bsdf,
    }


def mesh_cornell(size):
    """scenes/mesh_cornell.cfg: the second book's Cornell box, whose two white boxes are the
    unit cube of cube.obj placed twice (scale, rotate about Y, translate), walls as rectangles."""
    s = base([278, 278, -800], [278, 278, 0], [0, 1, 0], 40.0, 8, size)
    red, green, white = (0.65, 0.05, 0.05), (0.12, 0.45, 0.15), (0.73, 0.73, 0.73)
    s["green"] = rect("X", 0, 555, 0, 555, 555, lambertian(green))
    s["red"] = rect("X", 0, 555, 0, 555, 0, lambertian(red))
    s["light"] = rect("Y", 213, 343, 227, 332, 554, None, emit=(15, 15, 15), flip=True)
    s["floor"] = rect("Y", 0, 555, 0, 555, 0, lambertian(white))
    s["ceiling"] = rect("Y", 0, 555, 0, 555, 555, lambertian(white))
    s["back"] = rect("Z", 0, 555, 0, 555, 555, lambertian(white))
    # Our transforms apply in the order written; Mitsuba's chain applies its last call first.
    s["tall"] = obj_mesh(
        "cube.obj",
        T().translate([265, 0, 295]).rotate([0, 1, 0], 15.0).scale([165, 330, 165]),
        lambertian(white),
        True,
    )
    s["short"] = obj_mesh(
        "cube.obj",
        T().translate([130, 0, 65]).rotate([0, 1, 0], -18.0).scale([165, 165, 165]),
        lambertian(white),
        True,
    )
    return s


def mesh_sphere(size):
    """scenes/mesh_sphere.cfg: the 320-triangle icosphere of icosphere.obj, smooth-shaded from
    its vertex normals, with its MTL colour (0.7, 0.12, 0.1), on a floor under a square ceiling
    light (FlipFace) and a sky of 0.05."""
    s = base([0, 2, -7], [0, 0.5, 0], [0, 1, 0], 35.0, 8, size)
    for i, tile in enumerate(plane_y(0.0, lambertian((0.5, 0.5, 0.5)))):
        s[f"floor{i}"] = tile
    s["light"] = rect("Y", -1.0, 1.0, -1.5, 0.5, 3.0, None, emit=(4, 4, 4), flip=True)
    s["ball"] = obj_mesh(
        "icosphere.obj",
        T().translate([0, 0.6, 0]).scale(0.6),
        lambertian((0.7, 0.12, 0.1)),
        False,
    )
    s["sky"] = {"type": "constant", "radiance": rgb((0.05, 0.05, 0.05))}
    return s


def smoke_box(to_world, density, albedo):
    """A cube of Mitsuba's (-1..1) placed by `to_world`, an index-matched boundary (`null`
    BSDF) of a homogeneous, isotropic medium: our cube with a `medium` and no material."""
    return {
        "type": "cube",
        "to_world": to_world,
        "bsdf": {"type": "null"},
        "interior": {
            "type": "homogeneous",
            "sigma_t": float(density),
            "albedo": rgb(albedo),
            "phase": {"type": "isotropic"},
        },
    }


def cornell_smoke(size):
    """scenes/cornell_smoke.cfg: the second book's Cornell smoke, its larger ceiling light of
    radiance 7 and two boxes of smoke of density 0.01, the tall one black (absorbing only), the
    short one white, both 0.1 above the floor; Mitsuba's `volpath` with `homogeneous` media
    behind `null` boundaries."""
    s = base([278, 278, -800], [278, 278, 0], [0, 1, 0], 40.0, 50, size)
    s["integrator"] = {"type": "volpath", "max_depth": 50, "hide_emitters": False}
    red, green, white = (0.65, 0.05, 0.05), (0.12, 0.45, 0.15), (0.73, 0.73, 0.73)
    s["green"] = rect("X", 0, 555, 0, 555, 555, lambertian(green))
    s["red"] = rect("X", 0, 555, 0, 555, 0, lambertian(red))
    s["light"] = rect("Y", 113, 443, 127, 432, 554, None, emit=(7, 7, 7), flip=True)
    s["floor"] = rect("Y", 0, 555, 0, 555, 0, lambertian(white))
    s["ceiling"] = rect("Y", 0, 555, 0, 555, 555, lambertian(white))
    s["back"] = rect("Z", 0, 555, 0, 555, 555, lambertian(white))
    s["tall"] = smoke_box(
        T().translate([265, 0.1, 295]).rotate([0, 1, 0], 15.0)
        .translate([82.5, 165, 82.5]).scale([82.5, 165, 82.5]),
        0.01, (0, 0, 0),
    )
    s["short"] = smoke_box(
        T().translate([130, 0.1, 65]).rotate([0, 1, 0], -18.0)
        .translate([82.5, 82.5, 82.5]).scale([82.5, 82.5, 82.5]),
        0.01, (1, 1, 1),
    )
    return s


def lights_ambient(size):
    """scenes/lights_ambient.cfg: the white furnace, albedo 0.5 under a sky of radiance 1."""
    s = base([0, 0, -5], [0, 0, 0], [0, 1, 0], 30.0, 8, size)
    s["ball"] = sphere((0, 0, 0), 1.0, lambertian((0.5, 0.5, 0.5)))
    s["sky"] = {"type": "constant", "radiance": rgb((1, 1, 1))}
    return s


def read_rgbe(path):
    """A Radiance HDR file (new-style run-length scanlines, as `image` writes them) decoded as
    the renderer decodes it: m * 2^(e - 136) per channel, no half-unit offset. Rows from the
    top, shape (h, w, 3), float64."""
    data = open(path, "rb").read()
    end = data.index(b"\n\n") + 2
    line_end = data.index(b"\n", end)
    dims = data[end:line_end].split()  # b"-Y", h, b"+X", w
    h, w = int(dims[1]), int(dims[3])
    pos = line_end + 1
    rgbe = np.zeros((h, w, 4), dtype=np.uint8)
    for y in range(h):
        if data[pos] == 2 and data[pos + 1] == 2 and w >= 8 and w < 32768:
            pos += 4
            for c in range(4):
                x = 0
                while x < w:
                    n = data[pos]
                    pos += 1
                    if n > 128:
                        rgbe[y, x:x + n - 128, c] = data[pos]
                        pos += 1
                        x += n - 128
                    else:
                        rgbe[y, x:x + n, c] = np.frombuffer(data[pos:pos + n], dtype=np.uint8)
                        pos += n
                        x += n
        else:
            rgbe[y] = np.frombuffer(data[pos:pos + 4 * w], dtype=np.uint8).reshape(w, 4)
            pos += 4 * w
    e = rgbe[:, :, 3].astype(np.float64)
    scale = np.where(e > 0, np.ldexp(1.0, (e - 136).astype(np.int64)), 0.0)
    return rgbe[:, :, :3].astype(np.float64) * scale[:, :, None]


def envmap_for_mitsuba(texels, k, tmp):
    """Our piecewise-constant map as an image for Mitsuba's `envmap`, which interpolates its
    texels bilinearly over a grid whose column x sits at u = (x + 0.5) / W and row y at
    v = y / (H - 1), pole to pole. The grid is k times finer than our texels: W = k w columns,
    whose edges between our columns fall midway between two of them, and H = k h + 1 rows, one
    on each of our row edges (it takes the mean of the two rows it parts). Each other grid
    point takes the value of our texel it falls in. Mitsuba's interpolation then blends only
    within 1/k of a texel of our edges, and keeps the integral of every row and column."""
    h, w, _ = texels.shape
    W, H = k * w, k * h + 1
    u = (np.arange(W) + 0.5) / W
    cols = np.minimum((u * w).astype(int), w - 1)
    fine_rows = []
    for y in range(H):
        r = y // k
        if y % k == 0 and 0 < r < h:
            fine_rows.append(0.5 * (texels[r - 1] + texels[r]))
        else:
            fine_rows.append(texels[min(r, h - 1)])
    fine = np.array(fine_rows)[:, cols].astype(np.float32)
    path = os.path.join(tmp, f"envmap_{k}.exr")
    mi.Bitmap(fine).write(path)
    return path


def sky(size, tmp):
    """scenes/sky.cfg: the generated sky of scenes/sky.hdr turned 30 degrees about +Y (our
    `rotate` is Mitsuba's to_world rotation about +Y) over a grey floor 40 units square with a
    Lambertian, a mirror (metal, fuzz 0) and a glass sphere. Mitsuba gets the map 32 times
    finer (see `envmap_for_mitsuba`): 8 times left the sky's blocks, seen directly and nearly
    noise-free, off by its interpolation near our texel edges (block |z| up to 39, 0.1%); 32
    times, none above 4. The floor is finite: with the infinite plane of `plane_y`, Mitsuba's
    float32 hits on its far tiles darkened the horizon by 0.9% under this sky's grazing light.
    """
    s = base([0, 1.5, -7], [0, 0.8, 0], [0, 1, 0], 40.0, 8, size)
    s["floor"] = rect("Y", -20, 20, -20, 20, 0.0, lambertian((0.5, 0.5, 0.5)))
    s["matte"] = sphere((-2, 0.8, 0), 0.8, lambertian((0.8, 0.35, 0.3)))
    s["mirror"] = sphere((0, 0.8, 0), 0.8, mirror((0.9, 0.9, 0.9)))
    s["glass"] = sphere((2, 0.8, 0), 0.8, glass(1.5))
    texels = read_rgbe(os.path.join(ROOT, "scenes", "sky.hdr"))
    s["sky"] = {
        "type": "envmap",
        "filename": envmap_for_mitsuba(texels, 32, tmp),
        "to_world": T().rotate([0, 1, 0], 30.0),
    }
    return s


SCENES = {
    "cornell": cornell,
    "lights_point": lights_point,
    "lights_directional": lights_directional,
    "lights_ambient": lights_ambient,
    "mesh_cornell": mesh_cornell,
    "mesh_sphere": mesh_sphere,
    "sky": sky,
    "cornell_smoke": cornell_smoke,
}

# Scenes whose Mitsuba translation writes files (into the run's temporary folder).
WITH_FILES = {"sky"}


def regions(n):
    """Named pixel boxes (rows, columns; row 0 at the top) of an n x n image."""
    h, t = n // 2, n // 3
    c0, c1 = n // 2 - n // 8, n // 2 + n // 8
    return {
        "whole": (slice(0, n), slice(0, n)),
        "top-left": (slice(0, h), slice(0, h)),
        "top-right": (slice(0, h), slice(h, n)),
        "bottom-left": (slice(h, n), slice(0, h)),
        "bottom-right": (slice(h, n), slice(h, n)),
        "left third": (slice(0, n), slice(0, t)),
        "right third": (slice(0, n), slice(n - t, n)),
        "centre": (slice(c0, c1), slice(c0, c1)),
    }


def read_exr(path):
    return np.array(mi.Bitmap(path), dtype=np.float64)[:, :, :3]


def render_ours(name, size, spp, seed, tmp):
    out = os.path.join(tmp, f"{name}_ours_{seed}.exr")
    cmd = [
        BINARY, "render", os.path.join(ROOT, "scenes", f"{name}.cfg"), "-o", out,
        "--backend", "cpu", "--spp", str(spp), "--width", str(size), "--height", str(size),
        "--seed", str(seed),
    ]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return read_exr(out)


def render_mitsuba(scene, spp, seed):
    return np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[:, :, :3]


def stats(images, box):
    """Mean over seeds of the per-seed region mean, and its standard error, per channel."""
    means = np.array([img[box].reshape(-1, 3).mean(axis=0) for img in images])
    return means.mean(axis=0), means.std(axis=0, ddof=1) / math.sqrt(len(images))


def block_z(ours, theirs, block=8):
    """z of every block x block tile's mean, per channel: shape (rows, columns, 3)."""
    def tiles(images):
        a = np.array(images)
        k, h, w, _ = a.shape
        return a.reshape(k, h // block, block, w // block, block, 3).mean(axis=(2, 4))

    o, m = tiles(ours), tiles(theirs)
    k = len(ours)
    se = np.sqrt(o.var(axis=0, ddof=1) / k + m.var(axis=0, ddof=1) / k)
    d = o.mean(axis=0) - m.mean(axis=0)
    # A block of background alone has no noise in either renderer; there a difference within
    # the rounding of our fixed-point film (2^-24 per sample) is no difference.
    same = np.abs(d) <= 2.0**-23
    return np.divide(d, se, out=np.where(same, 0.0, np.inf), where=se > 0)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--spp", type=int, default=128, help="samples per pixel per seed")
    p.add_argument("--seeds", type=int, default=16, help="independent renders per renderer")
    p.add_argument("--size", type=int, default=64, help="image width and height")
    p.add_argument("--scene", action="append", choices=sorted(SCENES), help="default: all")
    a = p.parse_args()
    if not os.path.exists(BINARY):
        sys.exit(f"{BINARY} is missing: run `cargo build --release` first")
    names = a.scene or list(SCENES)
    print(f"{a.size}x{a.size}, {a.spp} spp x {a.seeds} seeds per renderer; "
          f"z = (ours - mitsuba) / combined standard error")
    worst, blocks = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            make = SCENES[name]
            scene = mi.load_dict(make(a.size, tmp) if name in WITH_FILES else make(a.size))
            t0 = time.time()
            ours = [render_ours(name, a.size, a.spp, 1 + s, tmp) for s in range(a.seeds)]
            t1 = time.time()
            theirs = [render_mitsuba(scene, a.spp, 1 + s) for s in range(a.seeds)]
            t2 = time.time()
            print(f"\n== {name} (ours {t1 - t0:.0f} s, mitsuba {t2 - t1:.0f} s)")
            print(f"{'region':<13} {'ch':<2} {'ours':>10} {'±se':>8} {'mitsuba':>10} "
                  f"{'±se':>8} {'rel diff':>9} {'z':>6}")
            worst[name] = 0.0
            for rname, box in regions(a.size).items():
                mo, so = stats(ours, box)
                mm, sm = stats(theirs, box)
                for c, ch in enumerate("RGB"):
                    se = math.hypot(so[c], sm[c])
                    z = (mo[c] - mm[c]) / se if se > 0 else float("inf") * (mo[c] != mm[c])
                    rel = (mo[c] - mm[c]) / mm[c] if mm[c] != 0 else float("nan")
                    worst[name] = max(worst[name], abs(z) if not math.isnan(z) else 0.0)
                    print(f"{rname:<13} {ch:<2} {mo[c]:>10.5f} {so[c]:>8.5f} {mm[c]:>10.5f} "
                          f"{sm[c]:>8.5f} {rel:>+9.2%} {z:>+6.1f}")
            bz = np.abs(block_z(ours, theirs))
            blocks[name] = (bz.max(), int((bz > 4).sum()), bz.size)
            r, c, ch = np.unravel_index(np.argmax(bz), bz.shape)
            print(f"8x8-pixel blocks: largest |z| {bz.max():.1f} (block row {r}, column {c}, "
                  f"channel {'RGB'[ch]}); {blocks[name][1]} of {bz.size} block-channels "
                  f"with |z| > 4")
    print("\nsummary (largest |z| over the regions; over the 8x8 blocks; blocks with |z| > 4):")
    for n in names:
        b = blocks[n]
        print(f"  {n:<20} {worst[n]:>5.1f} {b[0]:>6.1f} {b[1]:>4d}/{b[2]}")


if __name__ == "__main__":
    main()
