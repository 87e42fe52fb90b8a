"""Validates `shadelab probe --json` output against docs/probe.schema.json, for pixels of several
scenes covering every shading mode, several reflection models, area lights and a background
pixel. Usage: validate_probe.py SHADELAB SOURCE_DIR"""
import json
import subprocess
import sys

import jsonschema

shadelab, source = sys.argv[1], sys.argv[2]
schema = json.load(open(f"{source}/docs/probe.schema.json"))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)

cases = [
    ("scenes/shading.json", "700,120", []),                       # phong
    ("scenes/shading.json", "240,160", []),                       # flat
    ("scenes/shading.json", "450,130", []),                       # gouraud
    ("scenes/shading.json", "5,5", []),                           # background
    ("scenes/lights.json", "830,100", []),                        # area light samples
    ("scenes/lights.json", "120,200", []),                        # a spot that adds nothing: outside its cone
    ("scenes/lights.json", "500,200", ["--shading", "gouraud"]),  # gouraud with every light type
    ("scenes/microfacet-comparison.json", "1020,150", []),        # cook-torrance
    ("scenes/roughness-sweep.json", "700,330", []),               # ggx + smith
    ("scenes/shapes.json", "700,190", ["--reflection", "oren-nayar", "--set", "render.flat_source=provoking"]),
]
checked = 0
for scene, pixel, extra in cases:
    out = subprocess.run([shadelab, "probe", f"{source}/{scene}", "--pixel", pixel, "--json", *extra],
                         capture_output=True, text=True, check=True).stdout
    doc = json.loads(out)
    errors = sorted(validator.iter_errors(doc), key=str)
    if errors:
        print(f"{scene} {pixel}: {errors[0].message} at {list(errors[0].absolute_path)}")
        sys.exit(1)
    checked += 1
print(f"{checked} passed, 0 failed")
