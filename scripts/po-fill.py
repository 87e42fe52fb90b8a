#!/usr/bin/env python3
"""Writes Korean into po/ko.po from a JSON file of translations, for translating many strings at
once (docs/i18n.md); a translator's tool (Poedit, Lokalize) does the same one by one.

    scripts/po-fill.py FILE.json [--force]

FILE.json is a list of objects {"msgid": "…", "msgstr": "…"} with an optional "msgctxt". An
entry of po/ko.po with that context and msgid gets the msgstr if it has none (or always, with
--force); a plural entry gets it as its one Korean form. Translations that match no entry are
listed and the exit status is 1 (run `make po` first, so that po/ko.po has the sources' strings).
A msgid or msgstr split over lines (msgmerge breaks them after each "\\n") is read whole.
"""
import json
import os
import re
import sys


def unquote(s):
    return json.loads(s)  # a .po string literal is a JSON string literal for what msgmerge writes


def quote(s):
    return json.dumps(s, ensure_ascii=False)


def joined(lines, keyword):
    """The string after `keyword`, with its continuation lines ("…" alone on a line) joined; None if absent."""
    for k, l in enumerate(lines):
        if l.startswith(keyword):
            value = unquote(l[len(keyword):])
            for more in lines[k + 1:]:
                if not more.startswith('"'):
                    break
                value += unquote(more)
            return value
    return None if keyword == "msgid " else ""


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
        ctx = joined(lines, "msgctxt ")
        mid = joined(lines, "msgid ")
        if not mid or (ctx, mid) not in wanted or any(l.startswith("#~") for l in lines):  # "": the header
            continue
        used.add((ctx, mid))
        value = wanted[(ctx, mid)]
        for k, l in enumerate(lines):
            m = re.match(r'^(msgstr(\[0\])?) (".*")$', l)
            if m:
                end = k + 1  # the msgstr's continuation lines go with it
                while end < len(lines) and lines[end].startswith('"'):
                    end += 1
                current = unquote(m.group(3)) + "".join(unquote(x) for x in lines[k + 1:end])
                if force or current == "":
                    lines[k:end] = [f"{m.group(1)} {quote(value)}"]
                    filled += 1
                break
        blocks[i] = "\n".join(lines)
    open(po_path, "w", encoding="utf-8").write("\n\n".join(blocks))
    unused = [k for k in wanted if k not in used]
    for ctx, mid in unused:
        print(f"no entry in po/ko.po: {ctx + ' | ' if ctx else ''}{mid}")
    print(f"po-fill: {filled} translations written, {len(unused)} without an entry")
    return 1 if unused else 0


if __name__ == "__main__":
    sys.exit(main())
