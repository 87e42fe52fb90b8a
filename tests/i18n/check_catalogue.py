#!/usr/bin/env python3
"""The message catalogue, po/ko.po, against the sources (docs/i18n.md):

    tests/i18n/check_catalogue.py ROOT

- msgfmt --check accepts it, with no fuzzy entry and the header Korean needs (one plural form);
- every string the sources mark (scripts/po.sh pot: tr, trc, trn, trf, N_, …) has a Korean
  translation in it, and it has none that no source marks any more (`make po` keeps it so);
- each translation names the same fmt arguments as its msgid ({} {:.3g} … in the same order, or
  numbered {0} {1} in any), so trf() formats it;
- a translation is not its English left as it is, where the English has words.

It prints what it counted: entries, and the characters of English and of Korean.
"""
import gettext
import os
import re
import subprocess
import sys
import tempfile

FIELD = re.compile(r"\{\{|\}\}|\{([^{}]*)\}")


def fields(s):
    """The replacement fields of an fmt string as (index, spec), auto-numbered ones numbered."""
    out, auto, manual = [], 0, False
    for m in FIELD.finditer(s):
        if m.group(1) is None:
            continue
        body = m.group(1)
        name, _, spec = body.partition(":")
        if name == "":
            out.append((auto, spec))
            auto += 1
        elif name.isdigit():
            manual = True
            out.append((int(name), spec))
        else:
            out.append((name, spec))
    if manual and auto:
        raise ValueError("mixes automatic {} and numbered {0} fields")
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    po = os.path.join(root, "po/ko.po")
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        mo = os.path.join(tmp, "ko.mo")
        r = subprocess.run(["msgfmt", "--check", "--statistics", "-o", mo, po], capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stderr)
            return 1
        stats = r.stderr.strip()
        if "fuzzy" in stats or "untranslated" in stats:
            problems.append(f"po/ko.po: {stats} (every entry translated, none fuzzy)")
        pot = os.path.join(tmp, "shadelab.pot")
        subprocess.run([os.path.join(root, "scripts/po.sh"), "pot", pot], check=True)
        full = pot
        r = subprocess.run(["msgcmp", "--use-untranslated", po, full], capture_output=True, text=True)
        for line in r.stderr.splitlines():
            if "this message is used but not defined" in line or "this message is not used" in line:
                problems.append(line.replace(tmp + "/", ""))
        r = subprocess.run(["msgcmp", po, full], capture_output=True, text=True)
        for line in r.stderr.splitlines():
            if "untranslated" in line:
                problems.append(line.replace(tmp + "/", ""))
        catalogue = gettext.GNUTranslations(open(mo, "rb"))
        info = catalogue.info()
        if "nplurals=1" not in info.get("plural-forms", ""):
            problems.append("po/ko.po: the header's Plural-Forms must be \"nplurals=1; plural=0;\" (Korean has one form)")
        entries = english = korean = 0
        for key, value in catalogue._catalog.items():
            if key == "":
                continue
            msgid = key[0] if isinstance(key, tuple) else key
            if isinstance(key, tuple) and key[1] != 0:
                continue  # a plural entry's other forms: Korean has the one
            context, _, msgid = msgid.rpartition("\x04")
            entries += 1
            english += len(msgid)
            korean += len(value)
            where = f"po/ko.po: {context + ' | ' if context else ''}\"{msgid[:70]}\""
            try:
                want, got = fields(msgid), fields(value)
            except ValueError as e:
                problems.append(f"{where}: {e}")
                continue
            if sorted(want, key=str) != sorted(got, key=str) or (want != got and not all(isinstance(i, int) for i, _ in got)):
                problems.append(f"{where}: the translation's arguments {[f'{{{i}:{s}}}' for i, s in got]} are not the msgid's "
                                f"{[f'{{{i}:{s}}}' for i, s in want]}")
            words = re.findall(r"[A-Za-z]{4,}", FIELD.sub("", msgid))
            if value == msgid and len(words) >= 2:
                problems.append(f"{where}: the translation is the English itself")
    for p in problems:
        print(p)
    print(f"[catalogue] po/ko.po: {entries} entries, {english} characters of English, {korean} of Korean; "
          f"{len(problems)} problem{'s' if len(problems) != 1 else ''}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
