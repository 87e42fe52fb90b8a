#include "cli_words.h"

#include <algorithm>
#include <regex>

#include <shadelab/i18n_format.h>

namespace shadelab::cli {

std::optional<Language> languageArgument(int argc, char** argv) {
    std::optional<Language> given;
    for (int i = 1; i < argc && argv[i]; ++i) {
        const std::string_view a = argv[i];
        if (a == "--") break;
        std::optional<std::string_view> value;
        if (a == "--language" && i + 1 < argc && argv[i + 1]) value = argv[i + 1];
        else if (a.rfind("--language=", 0) == 0) value = a.substr(11);
        if (value && (*value == "ko" || *value == "en")) given = i18n::parseLanguage(*value);
    }
    return given;
}

std::size_t displayWidth(std::string_view s) {
    std::size_t width = 0;
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        const std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
        char32_t cp = n == 1 ? c : c & (0x7F >> n);
        for (std::size_t k = 1; k < n && i + k < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
        i += n;
        if ((cp >= 0x0300 && cp < 0x0370) || (cp >= 0x1160 && cp < 0x1200) || cp == 0x200B) continue;  // combining, jungseong
        const bool wide = (cp >= 0x1100 && cp < 0x1160) || (cp >= 0x2E80 && cp < 0xA4D0) || (cp >= 0xAC00 && cp < 0xD7A4) ||
                          (cp >= 0xF900 && cp < 0xFB00) || (cp >= 0xFE30 && cp < 0xFE50) || (cp >= 0xFF00 && cp < 0xFF61) ||
                          (cp >= 0xFFE0 && cp < 0xFFE7);
        width += wide ? 2 : 1;
    }
    return width;
}

std::string padRight(std::string_view s, std::size_t width) {
    std::string out(s);
    for (std::size_t w = displayWidth(s); w < width; ++w) out += ' ';
    return out;
}

CLI::Validator rangeCheck(long long lo, long long hi) {
    return CLI::Validator(
        [lo, hi](std::string& input) {
            long long value = 0;
            if (!CLI::detail::lexical_cast(input, value) || value < lo || value > hi)
                return trf("Value {} not in range {} to {}", input, lo, hi);
            return std::string();
        },
        trf("INT in [{} - {}]", lo, hi));
}

CLI::Validator memberCheck(std::vector<std::string> names) {
    std::string set = "{";
    for (std::size_t i = 0; i < names.size(); ++i) set += (i ? "," : "") + names[i];
    set += "}";
    return CLI::Validator(
        [names, set](std::string& input) {
            if (std::find(names.begin(), names.end(), input) != names.end()) return std::string();
            return trf("{} not in {}", input, set);
        },
        set);
}


HelpFormatter::HelpFormatter() {
    for (const char* l : {N_("Usage"), N_("OPTIONS"), N_("SUBCOMMAND"), N_("SUBCOMMANDS"), N_("Positionals"), N_("REQUIRED"), N_("Env"),
                          N_("Needs"), N_("Excludes"), N_("TEXT"), N_("INT"), N_("UINT"), N_("FLOAT"), N_("NUMBER"), N_("BOOLEAN")})
        label(l, tr(l));
}

std::string HelpFormatter::make_option(const CLI::Option* opt, bool positional) const {
    return line(make_option_name(opt, positional) + make_option_opts(opt), make_option_desc(opt));
}

std::string HelpFormatter::make_subcommand(const CLI::App* sub) const { return line(sub->get_display_name(true), sub->get_description()); }

std::string HelpFormatter::make_option_opts(const CLI::Option* opt) const {
    std::string out;
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    if (opt->get_type_size() != 0) {
        const std::string type = opt->get_type_name();
        if (!type.empty()) {
            const auto colon = type.find(':');
            out += " " + get_label(type.substr(0, colon)) + (colon == std::string::npos ? "" : type.substr(colon));
        }
        if (!opt->get_default_str().empty()) out += "=" + opt->get_default_str();
        if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
        else if (opt->get_expected_min() > 1) out += " x " + std::to_string(opt->get_expected());
        if (opt->get_required()) out += " " + get_label("REQUIRED");
    }
    return out;
}

std::string HelpFormatter::line(const std::string& name, const std::string& description) const {
    const std::string left = "  " + name;
    std::string out = left;
    if (!description.empty()) {
        if (displayWidth(left) >= column_width_) out += "\n" + std::string(column_width_, ' ');
        else out = padRight(left, column_width_);
        for (const char c : description) {
            out += c;
            if (c == '\n') out += std::string(column_width_, ' ');
        }
    }
    return out + "\n";
}

// The option and subcommand groups CLI11 names ("Options", "Subcommands"), in the reader's language.
void translateGroups(CLI::App& app) {
    for (CLI::Option* o : app.get_options())
        if (o->get_group() == "Options") o->group(tr("Options"));
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        if (sub->get_group() == "Subcommands") sub->group(tr("Subcommands"));
        translateGroups(*sub);
    }
}

// CLI11's parse errors are English sentences with the option names in them; in another language
// they are said again from their kind and those names (an error of a shape not known here is
// left as CLI11 wrote it).
std::string parseErrorInWords(const CLI::ParseError& e) {
    const std::string what = e.what();
    if (i18n::language() == Language::English) return what;
    std::smatch m;
    auto is = [&](const char* pattern) { return std::regex_match(what, m, std::regex(pattern)); };
    if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
        if (is("The following arguments? (?:was|were) not expected: (.*)")) return trf("unexpected arguments: {}", m.str(1));
    } else if (dynamic_cast<const CLI::RequiredError*>(&e)) {
        if (what == "A subcommand is required") return tr("a command is required (render, probe, check, bench, info, …)");
        if (is("(.*) is required")) return trf("{}: required", m.str(1));
    } else if (dynamic_cast<const CLI::ConversionError*>(&e)) {
        if (is("Could not convert: (.*) = (.*)")) return trf("{}: cannot read the value {}", m.str(1), m.str(2));
        if (is("The value (.*) is not an allowed value for (.*)")) return trf("{1}: {0} is not an allowed value", m.str(1), m.str(2));
        if (is("(.*): too many inputs for a flag")) return trf("{}: too many values for a flag", m.str(1));
        if (is("(.*): Should be true/false or a number")) return trf("{}: expected true, false or a number", m.str(1));
    } else if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
        if (is("Expected exactly (\\d+) arguments to (.*), got (\\d+)"))
            return trf("{}: expected exactly {} values, got {}", m.str(2), m.str(1), m.str(3));
        if (is("Expected at least (\\d+) arguments to (.*), got (\\d+)"))
            return trf("{}: expected at least {} values, got {}", m.str(2), m.str(1), m.str(3));
        if (is("(.*): At least (\\d+) required but received (\\d+)"))
            return trf("{}: expected at least {} values, got {}", m.str(1), m.str(2), m.str(3));
        if (is("(.*): At Most (\\d+) required but received (\\d+)"))
            return trf("{}: expected at most {} values, got {}", m.str(1), m.str(2), m.str(3));
        if (is("(.*): (\\d+) required (\\S+) missing")) {
            const std::string type = m.str(3);
            return trf("{}: {} value missing ({})", m.str(1), m.str(2), HelpFormatter().get_label(type));
        }
        if (is("(.*) was given a disallowed flag override")) return trf("{}: a flag that takes no value was given one", m.str(1));
    } else if (dynamic_cast<const CLI::RequiresError*>(&e)) {
        if (is("(.*) requires (.*)")) return trf("{}: needs {} too", m.str(1), m.str(2));
    } else if (dynamic_cast<const CLI::ExcludesError*>(&e)) {
        if (is("(.*) excludes (.*)")) return trf("{}: cannot be given with {}", m.str(1), m.str(2));
    } else if (dynamic_cast<const CLI::FileError*>(&e)) {
        if (is("(.*) was not readable \\(missing\\?\\)")) return trf("{}: not readable (missing?)", m.str(1));
    } else if (dynamic_cast<const CLI::InvalidError*>(&e)) {
        if (is("(.*): Too many positional arguments with unlimited expected args"))
            return trf("{}: too many positional arguments", m.str(1));
    }
    return what;  // ValidationError: "NAME: " and the check's own message, already translated
}

}  // namespace shadelab::cli
