#!/usr/bin/env bash
# The message catalogue (docs/i18n.md).
#   scripts/po.sh pot FILE   the strings the sources mark (tr, trc, trn, trf, …), as a template
#   scripts/po.sh update     po/ko.po brought up to the sources: new strings added untranslated,
#                            gone ones marked obsolete (make po)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

# The functions that take a msgid, and where (docs/i18n.md, "Marking a string").
keywords=(
    --keyword= --keyword=tr --keyword=trc:1c,2 --keyword=trn:1,2
    --keyword=trf --keyword=trcf:1c,2 --keyword=trnf:1,2
    --keyword=N_ --keyword=NC_:1c,2 --keyword=L --keyword=tooltip
    --flag=trf:1:python-brace-format --flag=trcf:2:python-brace-format
    --flag=trnf:1:python-brace-format --flag=trnf:2:python-brace-format
    # None is a printf format, though a "%" in one ("{:.0f} % of I") looks like one to xgettext.
    --flag=tr:1:no-c-format --flag=trc:2:no-c-format --flag=trn:1:no-c-format --flag=trn:2:no-c-format
    --flag=trf:1:no-c-format --flag=trcf:2:no-c-format --flag=trnf:1:no-c-format --flag=trnf:2:no-c-format
    --flag=N_:1:no-c-format --flag=NC_:2:no-c-format --flag=L:1:no-c-format --flag=tooltip:1:no-c-format
)

pot() {
    local out=$1
    find src apps include -name '*.cpp' -o -name '*.h' | LC_ALL=C sort > "$out.files"
    # (xgettext advises ASCII msgids; ours are the chapter's symbols, N·L and θ: its advice is
    # left out, any other message kept.)
    xgettext "${keywords[@]}" --language=C++ --from-code=UTF-8 --add-location=file --sort-by-file --no-wrap \
        --package-name=shadelab --msgid-bugs-address= -o "$out" -f "$out.files" 2> "$out.log" || { cat "$out.log"; exit 1; }
    grep -v -e 'contains non-ASCII characters' -e 'problems to translators' -e 'different from yours' \
        -e 'Consider using a pure ASCII' -e 'msgid-bugs-address' -e '^[[:space:]]' "$out.log" >&2 || true
    rm -f "$out.files" "$out.log"
    if [[ ! -s $out ]]; then  # nothing marked: xgettext writes no file
        printf 'msgid ""\nmsgstr ""\n"Content-Type: text/plain; charset=UTF-8\\n"\n' > "$out"
    fi
    sed -i 's/charset=CHARSET/charset=UTF-8/' "$out"
}

case ${1:-} in
    pot)
        pot "${2:?scripts/po.sh pot FILE}"
        ;;
    update)
        tmp=$(mktemp -d)
        trap 'rm -rf "$tmp"' EXIT
        pot "$tmp/shadelab.pot"
        msgmerge --quiet --no-fuzzy-matching --add-location=file --sort-by-file --no-wrap -o "$tmp/ko.po" po/ko.po "$tmp/shadelab.pot"
        mv "$tmp/ko.po" po/ko.po
        msgfmt --statistics --check -o /dev/null po/ko.po
        ;;
    *)
        sed -n '2,6p' "$0"
        exit 2
        ;;
esac
