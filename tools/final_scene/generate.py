#!/usr/bin/env python3
"""Writes scenes/next_week_final.cfg: the final scene of "Ray Tracing: The Next Week" (its
section 10), every feature of the book at once. The book draws the ground boxes' heights and the
1000 small spheres' centres at random; this draws them from a fixed seed, so the file is the
same on every run. Run from the repository root: python3 tools/final_scene/generate.py
"""

import math
import random

rng = random.Random(2026)
GROUND = "{ r = 0.48; g = 0.83; b = 0.53; };"
WHITE = "{ r = 0.73; g = 0.73; b = 0.73; };"
out = []
w = out.append

w('# The final scene of "Ray Tracing: The Next Week" (section 10), written by')
w("# tools/final_scene/generate.py (a fixed seed for the book's random heights and centres): a")
w("# floor of 400 boxes of random height, a ceiling light, a moving sphere (motion blur), glass,")
w("# fuzzy metal, a glass sphere filled with blue scattering medium (the book's subsurface")
w("# sphere), the whole scene in a thin white fog (the book's sphere of radius 5000), the earth")
w("# (an image texture), a Perlin marble sphere and a turned box of 1000 small white spheres.")
w("# The book renders it at 800 × 800, 10000 samples, depth 40:")
w("# `raytracer render scenes/next_week_final.cfg --width 800 --height 800 --spp 10000`.")
w("# Small for the tests; the README picture uses more pixels and samples.")
w("camera :")
w("{")
w("  resolution = { width = 64; height = 64; };")
w("  samples = 8;")
w("  maxDepth = 40;")
w("  look_from = { x = 478.0; y = 278.0; z = -600.0; };")
w("  look_at = { x = 278.0; y = 278.0; z = 0.0; };")
w("  up = { x = 0.0; y = 1.0; z = 0.0; };")
w("  fieldOfView = 40.0;")
w("  shutter = [0.0, 1.0];")
w("};")
w("")
w("primitives :")
w("{")
w("  XZrectangles = (")
w("    { x0 = 123.0; x1 = 423.0; z0 = 147.0; z1 = 412.0; k = 554.0;")
w('      material = { name = "diffuseLight"; color = { r = 7.0; g = 7.0; b = 7.0; }; };')
w("      transform = { FlipFace = {}; }; }")
w("  );")
w("  cubes = (")
boxes = []
for i in range(20):
    for j in range(20):
        x0 = -1000.0 + i * 100.0
        z0 = -1000.0 + j * 100.0
        y1 = round(rng.uniform(1.0, 101.0), 3)
        boxes.append(
            f"    {{ p0 = {{ x = {x0:.1f}; y = 0.0; z = {z0:.1f}; }}; "
            f"p1 = {{ x = {x0 + 100.0:.1f}; y = {y1}; z = {z0 + 100.0:.1f}; }}; "
            f"color = {GROUND} }}"
        )
w(",\n".join(boxes))
w("  );")
w("  spheres = (")
spheres = [
    # The moving sphere: from (400, 400, 200) at time 0 to (430, 400, 200) at time 1.
    '    { x = 400.0; y = 400.0; z = 200.0; r = 50.0; velocity = { x = 30.0; };\n'
    '      material = { name = "Lambertian"; color = { r = 0.7; g = 0.3; b = 0.1; }; }; }',
    '    { x = 260.0; y = 150.0; z = 45.0; r = 50.0;\n'
    '      material = { name = "Dielectric"; refIdx = 1.5; }; }',
    '    { x = 0.0; y = 150.0; z = 145.0; r = 50.0;\n'
    '      material = { name = "Metal"; color = { r = 0.8; g = 0.8; b = 0.9; }; fuzz = 1.0; }; }',
    # Glass filled with a dense blue medium.
    '    { x = 360.0; y = 150.0; z = 145.0; r = 70.0;\n'
    '      material = { name = "Dielectric"; refIdx = 1.5; };\n'
    '      medium = { density = 0.2; color = { r = 0.2; g = 0.4; b = 0.9; }; }; }',
    '    { x = 400.0; y = 200.0; z = 400.0; r = 100.0;\n'
    '      material = { name = "Lambertian";\n'
    '                   texture = { name = "image"; file = "textures/earth.png"; }; }; }',
    '    { x = 220.0; y = 280.0; z = 300.0; r = 80.0;\n'
    '      material = { name = "Lambertian"; texture = { name = "noise"; scale = 0.2; }; }; }',
]
# The box of 1000 spheres, turned 15 degrees about +Y (right-handed, as the book's rotate_y)
# and moved by (-100, 270, 395): the centres are placed here, since a sphere looks the same
# turned.
cos, sin = math.cos(math.radians(15.0)), math.sin(math.radians(15.0))
for _ in range(1000):
    x, y, z = (rng.uniform(0.0, 165.0) for _ in range(3))
    x, z = cos * x + sin * z - 100.0, -sin * x + cos * z + 395.0
    y += 270.0
    spheres.append(
        f"    {{ x = {x:.3f}; y = {y:.3f}; z = {z:.3f}; r = 10.0; "
        f"color = {WHITE} }}"
    )
w(",\n".join(spheres))
w("  );")
w("};")
w("")
w("lights :")
w("{")
w("  fog = { density = 0.0001; color = { r = 1.0; g = 1.0; b = 1.0; }; };")
w("};")

with open("scenes/next_week_final.cfg", "w") as f:
    f.write("\n".join(out) + "\n")
