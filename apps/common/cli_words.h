// The command line's words in the reader's language, for both tools (`shadelab` and
// `shadelab-view`): CLI11 says its labels, checks and parse errors in English, so here they are
// said again through the catalogue (docs/i18n.md), and --help's columns are counted on screen (a
// Hangul syllable is two columns and three bytes, where CLI11 counts bytes).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include <shadelab/i18n.h>

namespace shadelab::cli {

/// The language `--language en|ko` (or `--language=…`) names in argv before a "--", the last
/// one given; read before any option is made, so that the help is made in it.
std::optional<Language> languageArgument(int argc, char** argv);

/// The columns a UTF-8 string takes on a terminal (a Hangul syllable: two), and the string padded
/// with spaces to `width` columns: Korean labels line up as English ones do.
std::size_t displayWidth(std::string_view s);
std::string padRight(std::string_view s, std::size_t width);

/// Option checks whose help and messages are in the reader's language (CLI::Range and
/// CLI::IsMember speak English; in English these say what those say): an integer in [lo, hi];
/// one of `names`.
CLI::Validator rangeCheck(long long lo, long long hi);
CLI::Validator memberCheck(std::vector<std::string> names);

/// CLI11's help in the reader's language: its labels (Usage, OPTIONS, REQUIRED, the type names)
/// from the catalogue, and the columns lined up by display width.
class HelpFormatter : public CLI::Formatter {
public:
    HelpFormatter();
    std::string make_option(const CLI::Option* opt, bool positional) const override;
    std::string make_subcommand(const CLI::App* sub) const override;
    /// CLI::Formatter's, with the type name's first word (TEXT, INT, …) translated: what follows
    /// a ':' is a check's own description, already in the reader's language.
    std::string make_option_opts(const CLI::Option* opt) const override;

private:
    std::string line(const std::string& name, const std::string& description) const;
};

/// The option and subcommand groups CLI11 names ("Options", "Subcommands"), in the reader's
/// language, in `app` and all its subcommands.
void translateGroups(CLI::App& app);

/// A parse error in the reader's language: said again from its kind and the option names in it
/// (one of a shape not known here, and every one in English, as CLI11 wrote it).
std::string parseErrorInWords(const CLI::ParseError& e);

}  // namespace shadelab::cli
