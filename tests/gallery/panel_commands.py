#!/usr/bin/env python3
"""Every panel's reproduce-it command makes the panel's bytes.

The gallery fixture (made with --panels) wrote each panel as rendered, before its label and
overlays, to panels/*.png, and gallery.json's figures[].panel_renders[] names each with its
command. Each command is run as printed (through the shell, two at a time), its `-o panel.png`
replaced by a file of this test's, and the PNG it writes must equal the panel's byte for byte
(the gallery and `render` write PNGs with the same encoder, so equal pixels are equal files).

    panel_commands.py GALLERY_DIR
"""
import concurrent.futures
import json
import os
import shlex
import subprocess
import sys
import tempfile


def main():
    gallery = sys.argv[1]
    with open(os.path.join(gallery, "gallery.json"), encoding="utf-8") as f:
        figures = json.load(f)["figures"]
    panels = [(fig["numbers"][0], p) for fig in figures for p in fig.get("panel_renders", [])]
    if not panels:
        print("gallery.json lists no panel_renders", file=sys.stderr)
        return 1
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        jobs = []
        for number, p in panels:
            if "file" not in p:
                failures.append(f"figure {number} panel {p['index']}: no file (was the gallery made with --panels?)")
                continue
            command = p["command"]
            if command.count(" -o panel.png ") != 1:
                failures.append(f"figure {number} panel {p['index']}: the command has no single '-o panel.png': {command}")
                continue
            out = os.path.join(tmp, os.path.basename(p["file"]))
            jobs.append((number, p, out, command.replace(" -o panel.png ", f" -o {shlex.quote(out)} ")))

        def run(job):
            number, p, out, command = job
            r = subprocess.run(command, shell=True, capture_output=True, text=True)
            return job, r

        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            for (number, p, out, command), r in pool.map(run, jobs):
                what = f"figure {number} panel {p['index']} ({p['label']})"
                if r.returncode != 0:
                    failures.append(f"{what}: exit {r.returncode}: {command}\n{r.stderr}")
                    continue
                with open(os.path.join(gallery, p["file"]), "rb") as f:
                    want = f.read()
                with open(out, "rb") as f:
                    got = f.read()
                if got != want:
                    failures.append(f"{what}: {command}\n  writes {len(got)} bytes that differ from {p['file']} ({len(want)} bytes)")
    for f in failures:
        print(f, file=sys.stderr)
    print(f"{len(panels) - len(failures)} of {len(panels)} panels reproduced byte for byte by their commands")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
