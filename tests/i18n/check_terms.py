#!/usr/bin/env python3
"""The chapter's terms everywhere: no form i18n/glossary.json says to avoid in any Korean text of
the project, and no Korean in the programs' sources outside the catalogue.

    tests/i18n/check_terms.py ROOT

Every text file under ROOT (but the build trees, caches and .git) is read; each line with Hangul
in it is searched for every term's `avoid` patterns. A term with `gloss` allows its avoided forms
inside parentheses ("확산광(난반사)": the chapter's own gloss). The glossary itself and the page
printed from it list the avoided forms on purpose and are not searched.

The programs' Korean lives in po/ko.po alone: a C++ source or header under src/, apps/ or
include/ with Hangul in it fails (the language's own name, 한국어, in a language menu excepted),
so every Korean word on a screen goes through the catalogue and this check.
"""
import json
import os
import re
import sys

HANGUL = re.compile(r"[\u1100-\u11ff\u3130-\u318f\uac00-\ud7a3]")
SKIP_DIRS = {".git", ".cache", "node_modules", "out"}
NOT_SEARCHED = {"i18n/glossary.json", "docs/ko/glossary.md", "tests/i18n/check_terms.py"}
TEXT = {".po", ".json", ".md", ".html", ".js", ".cpp", ".h", ".txt", ".py", ".sh", ".glsl", ".cmake", ".in"}
ENDONYM = "한국어"


def files(root):
    for d, dirs, names in os.walk(root):
        rel = os.path.relpath(d, root)
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS and not (rel == "." and x.startswith("build")))
        for n in sorted(names):
            if os.path.splitext(n)[1] in TEXT or n in ("Makefile", "CMakeLists.txt"):
                yield os.path.normpath(os.path.join(rel, n))


def without_glosses(line):
    """The line with every parenthesised part blanked (a gloss may use an avoided form)."""
    return re.sub(r"\([^()]*\)|（[^（）]*）", lambda m: " " * len(m.group(0)), line)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    glossary = json.load(open(os.path.join(root, "i18n/glossary.json"), encoding="utf-8"))
    rules = []
    for t in glossary["terms"]:
        for a in t.get("avoid", []):
            rx = re.compile(a["pattern"]) if isinstance(a, dict) else re.compile(re.escape(a))
            rules.append((rx, t, bool(t.get("gloss"))))
    problems, searched, lines = [], 0, 0
    for rel in files(root):
        if rel in NOT_SEARCHED:
            continue
        try:
            text = open(os.path.join(root, rel), encoding="utf-8").read()
        except (UnicodeDecodeError, OSError):
            continue
        if not HANGUL.search(text):
            continue
        searched += 1
        source = rel.split(os.sep)[0] in ("src", "apps", "include") and rel.endswith((".cpp", ".h"))
        for no, line in enumerate(text.splitlines(), 1):
            if not HANGUL.search(line):
                continue
            lines += 1
            code = line.split("//", 1)[0]  # a comment may quote Korean
            if source and HANGUL.search(code.replace(ENDONYM, "")):
                problems.append(f"{rel}:{no}: Korean in a program's source: it belongs in po/ko.po (tr(), docs/i18n.md): {line.strip()}")
            glossless = without_glosses(line)
            for rx, term, gloss in rules:
                for m in rx.finditer(glossless if gloss else line):
                    problems.append(f"{rel}:{no}:{m.start() + 1}: \"{m.group(0)}\": the chapter's term for {term['en']} is "
                                    f"\"{term['ko']}\" (i18n/glossary.json)")
    for p in problems:
        print(p)
    print(f"[terms] {len(rules)} forms to avoid, searched in {lines} Korean lines of {searched} files: "
          f"{len(problems)} problem{'s' if len(problems) != 1 else ''}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
