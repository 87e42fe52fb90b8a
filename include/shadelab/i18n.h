// shadelab/i18n.h — the languages shadelab speaks: English, the messages' own text, and Korean,
// the chapter's language, from the gettext catalogue po/ko.po (compiled into the library at
// build time, so it needs no installed locale and works in the browser build too).
//
// Every user-facing string goes through tr() and its kin, with the English text as the msgid:
//
//     throw InputError(trf("{}: cannot open the scene file", path));   // fmt, in io and the tools
//     ImGui::Text("%s", tr("Shininess n"));
//     trc("light type", "point")      // a short word whose translation depends on where it is shown
//     trn("{} warning", "{} warnings", n)
//
// xgettext finds them by these names (po/POTFILES, `make po`); a string kept in a table is
// marked with N_() or NC_() where it is written and translated where it is shown. The words are
// the chapter's (i18n/glossary.json); docs/i18n.md says how to add one.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shadelab {

enum class Language { English, Korean };

namespace i18n {

/// The process's language: English until a program sets it (the CLI from --language or the
/// environment, the viewer from its switch).
void setLanguage(Language language);
/// The language of the calling thread: its innermost LanguageScope's, else the process's.
Language language();

/// Sets the calling thread's language for the scope's life: the gallery draws a Korean image
/// this way while the program speaks the user's language.
class LanguageScope {
public:
    explicit LanguageScope(Language language);
    ~LanguageScope();
    LanguageScope(const LanguageScope&) = delete;
    LanguageScope& operator=(const LanguageScope&) = delete;

private:
    int previous_;
};

/// "ko", "ko_KR", "ko_KR.UTF-8", "korean" → Korean; "en", "en_US.UTF-8", "C", "POSIX", "C.UTF-8"
/// → English; anything else → nullopt.
std::optional<Language> parseLanguage(std::string_view name);

/// The language the environment asks for, read as gettext reads it and whether or not the
/// system has generated that locale: the first entry of LANGUAGE that names a known language,
/// else the first set of LC_ALL, LC_MESSAGES, LANG. English when none names Korean.
Language languageFromEnvironment();

/// "en" or "ko".
const char* languageCode(Language language);

/// gettext: msgid in the calling thread's language (msgid itself in English, and where the
/// catalogue has no entry: such a msgid is remembered, see untranslated()).
const char* tr(const char* msgid);
/// pgettext: the same for a msgid in a context ("light type", "point").
const char* trc(const char* context, const char* msgid);
/// ngettext: the singular or the plural for n (Korean has one form).
const char* trn(const char* singular, const char* plural, unsigned long n);

/// Whether `language`'s catalogue has a translation of msgid (in context, where not null).
bool hasTranslation(Language language, const char* context, const char* msgid);

/// Every translation in `language`'s catalogue (the viewer's font takes its glyphs from them).
std::vector<std::string_view> translations(Language language);

/// The catalogue's entries as (context, msgid, translation); context "" where none.
struct Entry {
    std::string_view context, msgid, translation;
};
std::vector<Entry> entries(Language language);

/// Msgids asked for in Korean that the catalogue lacks, in the order first asked. A string the
/// sources mark reaches the catalogue through `make po`, and a test fails on one without Korean;
/// this catches a string that went through tr() without being marked.
std::vector<std::string> untranslated();

}  // namespace i18n
}  // namespace shadelab

/// Marks a string for the catalogue where it is written (a table) without translating it there.
#define N_(msgid) msgid
/// The same for a msgid in a context: expands to the msgid; translate it with trc(context, msgid).
#define NC_(context, msgid) msgid
