// The message catalogue's machinery (src/core/i18n.cpp, include/shadelab/i18n_format.h): the language a
// name or the environment asks for, the thread's language, lookups in and out of the catalogue.
// What the catalogue says is checked against the sources by tests/i18n/check_catalogue.py.
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ios>
#include <string>
#include <system_error>
#include <optional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <shadelab/i18n.h>

#include <shadelab/i18n_format.h>
#include "util/i18n_text.h"

namespace shadelab {
namespace {

using i18n::LanguageScope;

TEST(I18n, ParsesLanguageNames) {
    EXPECT_EQ(i18n::parseLanguage("ko"), Language::Korean);
    EXPECT_EQ(i18n::parseLanguage("ko_KR.UTF-8"), Language::Korean);
    EXPECT_EQ(i18n::parseLanguage("ko_KR"), Language::Korean);
    EXPECT_EQ(i18n::parseLanguage("KO"), Language::Korean);
    EXPECT_EQ(i18n::parseLanguage("en"), Language::English);
    EXPECT_EQ(i18n::parseLanguage("en_GB.UTF-8"), Language::English);
    EXPECT_EQ(i18n::parseLanguage("C"), Language::English);
    EXPECT_EQ(i18n::parseLanguage("C.UTF-8"), Language::English);
    EXPECT_EQ(i18n::parseLanguage("POSIX"), Language::English);
    EXPECT_FALSE(i18n::parseLanguage("fr_FR.UTF-8").has_value());
    EXPECT_FALSE(i18n::parseLanguage("").has_value());
}

// The environment as gettext reads it, whether or not the locale is generated: LANGUAGE's first
// known entry, else the first set of LC_ALL, LC_MESSAGES, LANG.
class Environment : public ::testing::Test {
protected:
    void SetUp() override {
        for (const char* v : kVars) {
            const char* value = std::getenv(v);
            saved_.push_back(value ? std::optional<std::string>(value) : std::nullopt);
            unsetenv(v);
        }
    }
    void TearDown() override {
        for (std::size_t i = 0; i < std::size(kVars); ++i) {
            if (saved_[i]) setenv(kVars[i], saved_[i]->c_str(), 1);
            else unsetenv(kVars[i]);
        }
    }
    static constexpr const char* kVars[] = {"LANGUAGE", "LC_ALL", "LC_MESSAGES", "LANG"};
    std::vector<std::optional<std::string>> saved_;
};

TEST_F(Environment, NothingSetIsEnglish) { EXPECT_EQ(i18n::languageFromEnvironment(), Language::English); }

TEST_F(Environment, LangKoreanIsKorean) {
    setenv("LANG", "ko_KR.UTF-8", 1);  // a locale this machine need not have generated
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::Korean);
}

TEST_F(Environment, LcAllComesBeforeLang) {
    setenv("LANG", "ko_KR.UTF-8", 1);
    setenv("LC_ALL", "C", 1);
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::English);
    setenv("LC_ALL", "ko_KR.UTF-8", 1);
    setenv("LANG", "en_US.UTF-8", 1);
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::Korean);
}

TEST_F(Environment, LcMessagesComesBeforeLang) {
    setenv("LANG", "en_US.UTF-8", 1);
    setenv("LC_MESSAGES", "ko_KR.UTF-8", 1);
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::Korean);
}

TEST_F(Environment, LanguageListFirstKnownEntry) {
    setenv("LANG", "en_US.UTF-8", 1);
    setenv("LANGUAGE", "fr:ko:en", 1);  // French is not known: Korean is the first known
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::Korean);
    setenv("LANGUAGE", "en:ko", 1);
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::English);
    setenv("LANGUAGE", "", 1);  // empty: the locale variables decide
    setenv("LANG", "ko_KR.UTF-8", 1);
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::Korean);
}

TEST_F(Environment, UnknownLocaleIsEnglish) {
    setenv("LANG", "de_DE.UTF-8", 1);
    EXPECT_EQ(i18n::languageFromEnvironment(), Language::English);
}

TEST(I18n, EnglishIsTheMsgidItself) {
    const LanguageScope en(Language::English);
    const char* msgid = "a message no catalogue has";
    EXPECT_EQ(i18n::tr(msgid), msgid);  // the same pointer: nothing is looked up
    EXPECT_STREQ(i18n::trn("{} warning", "{} warnings", 1), "{} warning");
    EXPECT_STREQ(i18n::trn("{} warning", "{} warnings", 2), "{} warnings");
    EXPECT_STREQ(i18n::trn("{} warning", "{} warnings", 0), "{} warnings");
    EXPECT_EQ(trnf("{} warning", "{} warnings", 3, 3), "3 warnings");
}

TEST(I18n, AMissingKoreanEntryIsShownInEnglishAndRemembered) {
    const LanguageScope ko(Language::Korean);
    const char* msgid = "a test's message that no source marks";
    EXPECT_STREQ(i18n::tr(msgid), msgid);
    EXPECT_STREQ(i18n::trc("a test's context", msgid), msgid);
    const auto missing = i18n::untranslated();
    EXPECT_NE(std::find(missing.begin(), missing.end(), msgid), missing.end());
    EXPECT_NE(std::find(missing.begin(), missing.end(), std::string("a test's context | ") + msgid), missing.end());
    EXPECT_FALSE(i18n::hasTranslation(Language::Korean, nullptr, msgid));
}

TEST(I18n, EveryEntryIsFoundAsItIsListed) {
    const auto entries = i18n::entries(Language::Korean);
    ASSERT_FALSE(entries.empty()) << "po/ko.po compiled into an empty catalogue";
    const LanguageScope ko(Language::Korean);
    for (const auto& e : entries) {
        const std::string context(e.context), msgid(e.msgid);
        const char* got = context.empty() ? i18n::tr(msgid.c_str()) : i18n::trc(context.c_str(), msgid.c_str());
        EXPECT_EQ(std::string_view(got), e.translation) << context << " | " << msgid;
        EXPECT_TRUE(i18n::hasTranslation(Language::Korean, context.empty() ? nullptr : context.c_str(), msgid.c_str()));
        EXPECT_NE(std::string_view(got), std::string_view(msgid)) << "the Korean of \"" << msgid << "\" is its English";
    }
    EXPECT_EQ(i18n::translations(Language::Korean).size(), entries.size());
}

TEST(I18n, AScopeIsTheThreadsAlone) {
    i18n::setLanguage(Language::English);
    Language inside = Language::English, other = Language::Korean;
    {
        const LanguageScope ko(Language::Korean);
        inside = i18n::language();
        std::thread t([&] { other = i18n::language(); });
        t.join();
        {
            const LanguageScope en(Language::English);  // scopes nest
            EXPECT_EQ(i18n::language(), Language::English);
        }
        EXPECT_EQ(i18n::language(), Language::Korean);
    }
    EXPECT_EQ(inside, Language::Korean);
    EXPECT_EQ(other, Language::English);  // another thread speaks the process's language
    EXPECT_EQ(i18n::language(), Language::English);
    i18n::setLanguage(Language::Korean);
    std::thread t([&] { other = i18n::language(); });
    t.join();
    EXPECT_EQ(other, Language::Korean);
    i18n::setLanguage(Language::English);
}

TEST(I18n, ABrokenTranslationFallsBackToItsEnglish) {
    // A translation that names an argument the call does not pass ({2} of two) cannot format:
    // the English of the msgid is formatted instead of throwing.
    EXPECT_EQ(detail::formatTranslated("{0} {2}", "{} then {}", 1, 2), "1 then 2");
    EXPECT_EQ(detail::formatTranslated("{1}, {0}", "{} then {}", 1, 2), "2, 1");  // reordered: fine
}

// shadelab::core does not link fmt: its messages fill their fields with fillFields (util/i18n_text.h).
TEST(I18n, FieldsAreFilledWithoutFmt) {
    EXPECT_EQ(fillFields("texture '{}': {} channels", {"a.png", "5"}), "texture 'a.png': 5 channels");
    EXPECT_EQ(fillFields("{1}에서 {0}", {"x", "y"}), "y에서 x");                        // numbered: reordered
    EXPECT_EQ(fillFields("{{literal}} {}", {"v"}), "{literal} v");                     // braces
    EXPECT_EQ(fillFields("{} and {} and {}", {"one"}), "one and {} and {}");          // a field with no argument stays
    EXPECT_EQ(fillFields("{2} {x}", {"a", "b"}), "{2} {x}");
    const LanguageScope ko(Language::Korean);
    EXPECT_EQ(fillFields(tr("--samples must be at least 1 (got {})"), {"0"}), "--samples는 1 이상이어야 합니다 (받은 값: 0)");
}

// The C library's words for an error: English as strerror says them, Korean from the catalogue.
TEST(I18n, SystemErrorsInTheReadersLanguage) {
    {
        const LanguageScope en(Language::English);
        EXPECT_EQ(systemError(ENOENT), std::strerror(ENOENT));
        EXPECT_EQ(systemError(std::make_error_code(std::errc::permission_denied)), std::strerror(EACCES));
    }
    const LanguageScope ko(Language::Korean);
    if (std::string(std::strerror(ENOENT)) == "No such file or directory") {  // glibc's words, untranslated (no ko locale)
        EXPECT_EQ(systemError(ENOENT), "그런 파일이나 디렉터리가 없습니다");
        EXPECT_EQ(systemError(std::make_error_code(std::errc::is_a_directory)), "디렉터리입니다");
    }
    EXPECT_EQ(systemError(std::error_code(1, std::iostream_category())), std::error_code(1, std::iostream_category()).message());
}

TEST(I18n, LanguageCodes) {
    EXPECT_STREQ(i18n::languageCode(Language::English), "en");
    EXPECT_STREQ(i18n::languageCode(Language::Korean), "ko");
}

}  // namespace
}  // namespace shadelab
