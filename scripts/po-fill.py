#!/usr/bin/env python3
"""Writes Korean into po/ko.po from a JSON file of translations, for translating many strings at
once (docs/i18n.md); a translator's tool (Poedit, Lokalize) does the same one by one.

    scripts/po-fill.py FILE.json [--force]

FILE.json is a list of objects {"msgid": "…", "msgstr": "…"} with an optional "msgctxt". An
entry of po/ko.po with that context and msgid gets the msgstr if it has none (or always, with
--force); a plural entry gets it as its one Korean form. Translations that match no entry are
listed and the exit status is 1 (run `make po` first, so that po/ko.po has the sources' strings).
po/ko.po is written by msgmerge --no-wrap: each msgid and msgstr is one line.
"""
import json
import os
import re
import sys


def unquote(s):
    return json.loads(s)  # a .po string literal is a JSON string literal for what msgmerge writes


def quote(s):
    return json.dumps(s, ensure_ascii=False)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    force = "--force" in sys.argv
    if len(args) != 1:
        print(__doc__)
        return 2
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    po_path = os.path.join(root, "po/ko.po")
    wanted = {}
    for t in json.load(open(args[0], encoding="utf-8")):
        wanted[(t.get("msgctxt", ""), t["msgid"])] = t["msgstr"]
    blocks = open(po_path, encoding="utf-8").read().split("\n\n")
    used, filled = set(), 0
    for i, b in enumerate(blocks):
        lines = b.split("\n")
        ctx = next((unquote(l[8:]) for l in lines if l.startswith("msgctxt ")), "")
        mid = next((unquote(l[6:]) for l in lines if l.startswith("msgid ")), None)
        if mid is None or (ctx, mid) not in wanted or any(l.startswith("#~") for l in lines):
            continue
        used.add((ctx, mid))
        value = wanted[(ctx, mid)]
        for k, l in enumerate(lines):
            m = re.match(r'^(msgstr(\[0\])?) (".*")$', l)
            if m and (force or unquote(m.group(3)) == ""):
                lines[k] = f"{m.group(1)} {quote(value)}"
                filled += 1
        blocks[i] = "\n".join(lines)
    open(po_path, "w", encoding="utf-8").write("\n\n".join(blocks))
    unused = [k for k in wanted if k not in used]
    for ctx, mid in unused:
        print(f"no entry in po/ko.po: {ctx + ' | ' if ctx else ''}{mid}")
    print(f"po-fill: {filled} translations written, {len(unused)} without an entry")
    return 1 if unused else 0


if __name__ == "__main__":
    sys.exit(main())
