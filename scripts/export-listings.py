#!/usr/bin/env python3
"""Writes the exported program that docs/export.md and docs/ko/export.md show, as `shadelab export`
writes it today (the test Cli.ExportDocsShowTheProgramAsWritten checks that they do):

    scripts/export-listings.py [BUILD]     (BUILD: the build folder, default build)

The listing is examples/export/spotlight.json's program up to main() (setup() and draw_scene()),
in English in docs/export.md and with Korean comments in docs/ko/export.md: the ```c block of each.
"""
import os
import re
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build")


def lesson(language):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "spotlight.c")
        args = [os.path.join(build, "shadelab"), "export", "examples/export/spotlight.json"]
        if language == "ko":
            args += ["--language", "ko"]
        subprocess.run(args + ["-o", out], cwd=root, check=True, capture_output=True)
        text = open(out, encoding="utf-8").read()
    end = text.index("\n#if HEADLESS\n", text.index("static void draw_scene"))
    return text[: end + 1]


for page, language in (("docs/export.md", "en"), ("docs/ko/export.md", "ko")):
    path = os.path.join(root, page)
    doc = open(path, encoding="utf-8").read()
    new, n = re.subn(r"```c\n.*?```", lambda m: "```c\n" + lesson(language) + "```", doc, count=1, flags=re.S)
    if n != 1:
        sys.exit(f"{page}: no ```c block")
    open(path, "w", encoding="utf-8").write(new)
    print(f"{page}: the listing written")
