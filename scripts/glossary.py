#!/usr/bin/env python3
"""Prints docs/ko/glossary.md, the glossary a teacher hands out, from i18n/glossary.json.

    scripts/glossary.py > docs/ko/glossary.md     (make glossary; a test fails when it is stale)
"""
import json
import os
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
g = json.load(open(os.path.join(root, "i18n/glossary.json"), encoding="utf-8"))


def cell(s):
    return (s or "").replace("|", "\\|")


out = []
out.append("# 용어집 — 「조명과 음영」의 용어\n")
out.append("shadelab의 한국어는 모두 이 장의 용어를 씁니다. 장에 용어가 없는 개념은 하나를 골라 어디서나 같은 말로 씁니다"
           " (\"장\" 칸이 ○이면 장에 있는 말, △이면 shadelab이 고른 말). 지엘 이름과 장면 파일의 키는 코드와 파일에 쓰는 그대로입니다."
           " 피할 말은 이 장을 읽은 학생이 장의 말로 알아보지 못할 말이며, 이 저장소의 한국어 어디에도 나오지 않도록"
           " 시험(`tests/i18n/check_terms.py`)이 지킵니다.\n")
out.append("이 쪽은 `i18n/glossary.json`에서 만듭니다: `make glossary`.\n")
for sec in g["sections"]:
    terms = [t for t in g["terms"] if t["section"] == sec["id"]]
    if not terms:
        continue
    out.append(f"\n## {sec['ko']}\n")
    out.append("| 이 장의 말 | 장 | 함께 쓰는 말 | English | 지엘 이름 · 장면 키 | 피할 말 |")
    out.append("|---|:-:|---|---|---|---|")
    for t in terms:
        gl = " · ".join(x for x in (t.get("gl", ""), f"`{t['key']}`" if t.get("key") else "") if x)
        avoid = ", ".join(a["shown"] if isinstance(a, dict) else a for a in t.get("avoid", []))
        also = ", ".join(t.get("also", []))
        if t.get("gloss"):
            avoid += " (괄호 안의 풀이로는 씀)"
        out.append(f"| **{cell(t['ko'])}** | {'○' if t.get('chapter') else '△'} | {cell(also)} | {cell(t['en'])} | {cell(gl)} | {cell(avoid)} |")
sys.stdout.write("\n".join(out) + "\n")
