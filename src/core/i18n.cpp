// The message catalogue: po/ko.po compiled by msgfmt into a GNU .mo file at build time and
// embedded in the library (cmake/EmbedCatalogue.cmake), read here once into a hash map.
//
// Why not libintl's gettext(): it looks a language up through the C library's locale, so
// LANG=ko_KR.UTF-8 on a system without that locale generated would give English, it reads the
// .mo from an installed path the browser build does not have, and its language is one per
// process where the gallery draws a Korean image while the program speaks English. The file
// format is gettext's own (GNU gettext manual, "The Format of GNU MO Files"): a header of seven
// 32-bit words, then two tables of (length, offset) pairs, the originals sorted and the
// translations in the same order. A context is the msgid's prefix up to '\x04'; a plural entry's
// original is "singular\0plural" and its translation the forms separated by '\0'.
#include <shadelab/i18n.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <unordered_map>

namespace shadelab::i18n {

namespace detail {
// cmake/EmbedCatalogue.cmake: the bytes of the .mo msgfmt made from po/ko.po.
extern const unsigned char kCatalogueKo[];
extern const std::size_t kCatalogueKoSize;
}  // namespace detail

namespace {

constexpr char kContextSeparator = '\x04';

struct Catalogue {
    /// "context\x04msgid" or "msgid" (a view into the embedded bytes, as the .mo writes it) → the
    /// translation's first form
    std::unordered_map<std::string_view, std::string_view> map;
    std::vector<Entry> list;                               ///< in the file's order
};

std::uint32_t word(const unsigned char* p, bool swap) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return swap ? __builtin_bswap32(v) : v;
}

// Parses a .mo image; a malformed one (which msgfmt does not write) gives an empty catalogue.
Catalogue parse(const unsigned char* data, std::size_t size) {
    Catalogue c;
    if (size < 28) return c;
    const std::uint32_t magic = word(data, false);
    const bool swap = magic == 0xde120495u;
    if (!swap && magic != 0x950412deu) return c;
    const std::uint32_t count = word(data + 8, swap), originals = word(data + 12, swap), translations = word(data + 16, swap);
    auto string = [&](std::uint32_t table, std::uint32_t i, std::string_view& out) {
        const std::size_t at = static_cast<std::size_t>(table) + 8u * i;
        if (at + 8 > size) return false;
        const std::uint32_t length = word(data + at, swap), offset = word(data + at + 4, swap);
        if (static_cast<std::size_t>(offset) + length > size) return false;
        out = std::string_view(reinterpret_cast<const char*>(data) + offset, length);
        return true;
    };
    for (std::uint32_t i = 0; i < count; ++i) {
        std::string_view original, translation;
        if (!string(originals, i, original) || !string(translations, i, translation)) return {};
        if (original.empty()) continue;  // the header
        original = original.substr(0, original.find('\0'));  // a plural entry: its singular
        translation = translation.substr(0, translation.find('\0'));  // its first form (Korean has one)
        const auto sep = original.find(kContextSeparator);
        Entry e;
        if (sep != std::string_view::npos) {
            e.context = original.substr(0, sep);
            e.msgid = original.substr(sep + 1);
        } else {
            e.msgid = original;
        }
        e.translation = translation;
        c.map.emplace(original, translation);
        c.list.push_back(e);
    }
    return c;
}

const Catalogue& korean() {
    static const Catalogue c = parse(detail::kCatalogueKo, detail::kCatalogueKoSize);
    return c;
}

const Catalogue& catalogueOf(Language l) {
    static const Catalogue none;
    return l == Language::Korean ? korean() : none;
}

std::atomic<int> processLanguage{static_cast<int>(Language::English)};
thread_local int scopeLanguage = -1;

std::mutex missingMutex;
std::vector<std::string> missing;

// The catalogue's entry for msgid in context (none: null): a msgid alone is looked up as it is,
// one in a context as the .mo spells it, "context\x04msgid".
const std::string_view* find(const Catalogue& c, const char* context, const char* msgid) {
    std::string keyed;
    std::string_view k = msgid;
    if (context && *context) {
        keyed = std::string(context) + kContextSeparator + msgid;
        k = keyed;
    }
    const auto it = c.map.find(k);
    return it == c.map.end() ? nullptr : &it->second;
}

const char* lookup(Language l, const char* context, const char* msgid) {
    if (l == Language::English || !msgid || !*msgid) return msgid;
    const std::string_view* found = find(catalogueOf(l), context, msgid);
    // The translation is a view into the embedded bytes: msgfmt ends each string with a NUL.
    if (found && !found->empty()) return found->data();
    const std::lock_guard<std::mutex> lock(missingMutex);
    const std::string shown = context && *context ? std::string(context) + " | " + msgid : std::string(msgid);
    if (std::find(missing.begin(), missing.end(), shown) == missing.end()) missing.push_back(shown);
    return msgid;
}

std::string lower(std::string_view s) {
    std::string r(s);
    for (char& ch : r) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
    return r;
}

}  // namespace

void setLanguage(Language language) { processLanguage.store(static_cast<int>(language)); }

Language language() { return static_cast<Language>(scopeLanguage >= 0 ? scopeLanguage : processLanguage.load()); }

LanguageScope::LanguageScope(Language language) : previous_(scopeLanguage) { scopeLanguage = static_cast<int>(language); }
LanguageScope::~LanguageScope() { scopeLanguage = previous_; }

std::optional<Language> parseLanguage(std::string_view name) {
    // "ko_KR.UTF-8@euro" → "ko"; "C.UTF-8" → "c".
    const std::string n = lower(name.substr(0, name.find_first_of("_.@-")));
    if (n == "ko" || n == "kor" || n == "korean") return Language::Korean;
    if (n == "en" || n == "eng" || n == "english" || n == "c" || n == "posix") return Language::English;
    return std::nullopt;
}

Language languageFromEnvironment() {
    if (const char* list = std::getenv("LANGUAGE"); list && *list) {
        std::string_view rest(list);
        while (!rest.empty()) {
            const auto colon = rest.find(':');
            if (const auto l = parseLanguage(rest.substr(0, colon)); l && !rest.substr(0, colon).empty()) return *l;
            if (colon == std::string_view::npos) break;
            rest.remove_prefix(colon + 1);
        }
    }
    for (const char* var : {"LC_ALL", "LC_MESSAGES", "LANG"})
        if (const char* v = std::getenv(var); v && *v) return parseLanguage(v).value_or(Language::English);
    return Language::English;
}

const char* languageCode(Language language) { return language == Language::Korean ? "ko" : "en"; }

const char* tr(const char* msgid) { return lookup(language(), nullptr, msgid); }

const char* trc(const char* context, const char* msgid) { return lookup(language(), context, msgid); }

const char* trn(const char* singular, const char* plural, unsigned long n) {
    const Language l = language();
    if (l == Language::English) return n == 1 ? singular : plural;
    return lookup(l, nullptr, singular);
}

bool hasTranslation(Language language, const char* context, const char* msgid) {
    if (language == Language::English) return true;
    const std::string_view* found = find(catalogueOf(language), context, msgid);
    return found && !found->empty();
}

std::vector<std::string_view> translations(Language language) {
    std::vector<std::string_view> out;
    for (const Entry& e : catalogueOf(language).list) out.push_back(e.translation);
    return out;
}

std::vector<Entry> entries(Language language) { return catalogueOf(language).list; }

std::vector<std::string> untranslated() {
    const std::lock_guard<std::mutex> lock(missingMutex);
    return missing;
}

}  // namespace shadelab::i18n
