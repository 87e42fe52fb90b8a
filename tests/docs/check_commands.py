#!/usr/bin/env python3
"""Every command the Korean pages print runs as printed (README.ko.md, docs/ko/*.md).

    tests/docs/check_commands.py SOURCE BUILD [WITH_GL]

Each line of a ```sh block is run from a scratch folder laid out as a checkout (build/ is the
build tree, scenes/, examples/ and tours/ the sources'), so `build/shadelab render scenes/… -o out/…`
works as a reader types it; each must exit 0 (a "#" comment after it is the page's, not the
shell's concern). The viewer's commands open a window under Xvfb: they must still be running
after a few seconds (a bad option or file would have ended them with status 2), or, running a
--script, end with 0. The set-up
commands (`make run`, `make test`, `make web-serve`) are CI's own job and are not run here; in a
build without GL (WITH_GL 0) neither are the ones that need it (the viewer, --backend gl or
gl-fixed, `export` and the programs it writes), nor the viewer's where the build has none.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

NOT_RUN = ("make run", "make test", "make web-serve", "make view")


def commands(path):
    text = open(path, encoding="utf-8").read()
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            cmd = re.sub(r"\s+#.*$", "", line).strip()
            if cmd:
                yield cmd


def main():
    src, build = sys.argv[1], sys.argv[2]
    with_gl = len(sys.argv) < 4 or sys.argv[3] not in ("0", "OFF", "FALSE", "")
    has_viewer = os.path.exists(os.path.join(build, "shadelab-view"))
    pages = [os.path.join(src, "README.ko.md")] + sorted(
        os.path.join(src, "docs/ko", n) for n in os.listdir(os.path.join(src, "docs/ko")) if n.endswith(".md"))
    work = tempfile.mkdtemp(prefix="shadelab-docs-")
    for name in ("scenes", "examples", "tours"):
        os.symlink(os.path.join(src, name), os.path.join(work, name))
    os.symlink(build, os.path.join(work, "build"))
    env = dict(os.environ)
    for v in ("LANGUAGE", "LC_ALL", "LC_MESSAGES"):
        env.pop(v, None)
    env["LANG"] = "C.UTF-8"
    env["XDG_CONFIG_HOME"] = os.path.join(work, "config")  # where a tour keeps its step: not the reader's
    xvfb = shutil.which("xvfb-run")
    failed, ran, skipped = [], 0, 0
    for page in pages:
        rel = os.path.relpath(page, src)
        for cmd in commands(page):
            if cmd.startswith(NOT_RUN):
                skipped += 1
                continue
            viewer = cmd.startswith("build/shadelab-view")
            # The GL backends, and `export`: its programs are built (cc) and run (./NAME) with GL too.
            needs_gl = viewer or re.search(r"--backend gl(-fixed)?\b|^build/shadelab export |^cc |^\./", cmd) is not None
            if (needs_gl and not with_gl) or (viewer and not has_viewer):
                skipped += 1
                print(f"[not in this build] {rel}: {cmd}")
                continue
            if viewer:
                if not xvfb:
                    if os.environ.get("SHADELAB_REQUIRE_VIEWER"):
                        failed.append(f"{rel}: {cmd}: no xvfb-run to open the viewer's window under")
                    else:
                        skipped += 1
                    continue
                run = ["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", "timeout", "6", "bash", "-c", cmd]
            else:
                run = ["bash", "-c", cmd]
            r = subprocess.run(run, cwd=work, env=env, capture_output=True, text=True, timeout=600)
            ran += 1
            # A window stays open until the timeout; a script's run ends by itself, with 0.
            ok = (r.returncode == 124 or ("--script" in cmd and r.returncode == 0)) if viewer else r.returncode == 0
            if not ok:
                failed.append(f"{rel}: {cmd}: exit {r.returncode}\n{(r.stdout + r.stderr)[-2000:]}")
            else:
                print(f"[ok] {rel}: {cmd}")
    shutil.rmtree(work, ignore_errors=True)
    for f in failed:
        print("FAILED", f)
    print(f"[docs] {ran} commands run from {len(pages)} Korean pages, {skipped} left out (set-up commands, or what this build lacks); {len(failed)} failed")
    return 1 if failed or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
