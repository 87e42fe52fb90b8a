// A tour file (docs/tour.md), read with the scene reader's located errors: FILE:LINE:COLUMN, the
// key path, what was expected; unknown keys are errors too. Its conditions decided here.
#include <shadelab/tour.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <shadelab/error.h>
#include <shadelab/names.h>
#include <shadelab/scene_document.h>
#include <shadelab/scene_json.h>

#include "io/json_reader.h"

namespace shadelab::tour {

namespace {

namespace fs = std::filesystem;
using detail::describeJson;
using detail::joinPath;
using nlohmann::json;

struct OpName {
    const char* key;
    Condition::Op op;
    const char* shown;
};
constexpr OpName kOps[] = {{"<", Condition::Op::Less, "<"},        {"<=", Condition::Op::LessEqual, "≤"},
                           {">", Condition::Op::Greater, ">"},     {">=", Condition::Op::GreaterEqual, "≥"},
                           {"==", Condition::Op::Equal, "="},      {"!=", Condition::Op::NotEqual, "≠"}};

class Reader {
public:
    Reader(std::string file, const std::string& text, bool checkFiles)
        : file_(std::move(file)), text_(text), doc_(detail::parseLocated(file_, text_)), located_(file_, text_), checkFiles_(checkFiles) {}

    Tour read() {
        Tour t;
        t.file = file_;
        const json& d = object(doc_, "");
        onlyKeys(d, "", {"tour", "title", "sections", "steps"});
        t.name = str(d, "tour", "", true);
        if (t.name.empty() || t.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") != std::string::npos)
            fail("tour", tr("expected a name of lowercase letters, digits, - and _ (what resumes the tour and ?tour= names)"));
        t.title = text(d, "title", "", true);
        const json& sections = array(need(d, "sections", ""), "sections");
        std::set<std::string> ids;
        for (std::size_t i = 0; i < sections.size(); ++i) {
            const std::string p = joinPath("sections", std::to_string(i));
            const json& s = object(sections[i], p);
            onlyKeys(s, p, {"id", "en", "ko"});
            Section sec;
            sec.id = str(s, "id", p, true);
            sec.title.en = str(s, "en", p, true);
            sec.title.ko = str(s, "ko", p, true);
            if (!ids.insert(sec.id).second) fail(joinPath(p, "id"), trf("a second section \"{}\"", sec.id));
            t.sections.push_back(std::move(sec));
        }
        if (t.sections.empty()) fail("sections", tr("expected at least one section"));
        const json& steps = array(need(d, "steps", ""), "steps");
        if (steps.empty()) fail("steps", tr("expected at least one step"));
        std::set<std::string> stepIds;
        std::size_t lastSection = 0;
        for (std::size_t i = 0; i < steps.size(); ++i) {
            Step s = step(steps[i], joinPath("steps", std::to_string(i)), ids);
            if (!stepIds.insert(s.id).second) fail(joinPath(joinPath("steps", std::to_string(i)), "id"), trf("a second step \"{}\"", s.id));
            const std::size_t sec = t.sectionOf(s);
            if (sec < lastSection)
                fail(joinPath(joinPath("steps", std::to_string(i)), "section"),
                     trf("section \"{}\" comes after \"{}\": a tour walks its sections in their order", s.section, t.sections[lastSection].id));
            lastSection = sec;
            t.steps.push_back(std::move(s));
        }
        return t;
    }

private:
    Step step(const json& j, const std::string& p, const std::set<std::string>& sections) const {
        object(j, p);
        onlyKeys(j, p, {"id", "section", "title", "text", "scene", "figure", "set", "split", "controls", "task", "question"});
        Step s;
        s.where = located_.where(p);
        s.id = str(j, "id", p, true);
        if (s.id.empty() || s.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos)
            fail(joinPath(p, "id"), tr("expected a name of lowercase letters, digits and -"));
        s.section = str(j, "section", p, true);
        if (!sections.count(s.section))
            fail(joinPath(p, "section"), trf("expected one of the sections' ids ({}), got \"{}\"", fmt::join(sections, ", "), s.section));
        s.title = text(j, "title", p, true);
        s.text = text(j, "text", p, true);
        s.scene = str(j, "scene", p, false);
        s.figure = str(j, "figure", p, false);
        if (s.scene.empty() == s.figure.empty()) fail(p, tr("expected either \"scene\" (a scene file) or \"figure\" (a gallery figure's number)"));
        if (!s.scene.empty()) {
            s.scene = (fs::path(file_).parent_path() / s.scene).lexically_normal().string();
            std::error_code ec;
            if (checkFiles_ && !fs::is_regular_file(s.scene, ec)) fail(joinPath(p, "scene"), trf("no scene file {}", s.scene));
        }
        s.set = overrides(j, "set", p);
        s.split = str(j, "split", p, false);
        if (!s.split.empty()) checkSplit(s.split, joinPath(p, "split"));
        if (j.contains("controls")) {
            const std::string cp = joinPath(p, "controls");
            const json& cs = array(j["controls"], cp);
            if (cs.size() > 3) fail(cp, trf("expected at most 3 controls (the ones that matter for the step), got {}", cs.size()));
            for (std::size_t i = 0; i < cs.size(); ++i) s.controls.push_back(control(cs[i], joinPath(cp, std::to_string(i))));
        }
        if (j.contains("task")) {
            const std::string tp = joinPath(p, "task");
            const json& t = object(j["task"], tp);
            onlyKeys(t, tp, {"text", "hint", "done", "when", "show_me", "hint_after"});
            Task task;
            task.text = text(t, "text", tp, true);
            task.hint = text(t, "hint", tp, true);
            task.done = text(t, "done", tp, true);
            task.when = conditions(t, tp);
            task.showMe = showMe(t, tp);
            if (t.contains("hint_after")) {
                if (!t["hint_after"].is_number() || t["hint_after"].get<double>() < 0.0)
                    fail(joinPath(tp, "hint_after"), trf("expected seconds (a number ≥ 0), got {}", describeJson(t["hint_after"])));
                task.hintAfter = t["hint_after"].get<double>();
            }
            s.task = std::move(task);
        }
        if (j.contains("question")) {
            const std::string qp = joinPath(p, "question");
            const json& q = object(j["question"], qp);
            onlyKeys(q, qp, {"text", "answer", "when", "show_me"});
            Question question;
            question.text = text(q, "text", qp, true);
            question.answer = text(q, "answer", qp, true);
            question.when = conditions(q, qp);
            question.showMe = showMe(q, qp);
            s.question = std::move(question);
        }
        return s;
    }

    // A split's words as the viewer's `split` takes them: shading methods, reflection models,
    // renderers, local and global; or a parameter swept (shininess, attenuation or a key path)
    // and one value a pane after it.
    void checkSplit(const std::string& split, const std::string& p) const {
        const std::vector<std::string> words = splitWords(split);
        const std::string& first = words.front();
        if (first == "shininess" || first == "attenuation" || first.find('.') != std::string::npos) {
            if (words.size() < 2) fail(p, trf("split {}: expected one value a pane after it, e.g. split shininess 2 20 200", first));
            if (words.size() > 5) fail(p, trf("expected at most 4 panes, got {}", words.size() - 1));
            return;
        }
        if (words.size() > 4) fail(p, trf("expected at most 4 panes, got {}", words.size()));
        static const char* const kOthers[] = {"local", "global", "cpu", "gl", "gl-fixed", "pathtrace"};
        for (const std::string& w : words)
            if (!fromName<ShadingMode>(w) && !fromName<ReflectionModel>(w) &&
                std::none_of(std::begin(kOthers), std::end(kOthers), [&](const char* o) { return w == o; }))
                fail(p, trf("split: '{}' is not a shading method ({}), a reflection model ({}), a renderer, local or global, or a "
                            "parameter to sweep (shininess, attenuation or a key path, then its values)",
                            w, nameList<ShadingMode>(), nameList<ReflectionModel>()));
    }

    Control control(const json& j, const std::string& p) const {
        object(j, p);
        onlyKeys(j, p, {"key", "label", "min", "max", "log", "color", "choices"});
        Control c;
        c.key = str(j, "key", p, true);
        if (j.contains("label")) c.label = text(j, "label", p, true);
        c.min = number(j, "min", p, 0.0);
        c.max = number(j, "max", p, 1.0);
        c.ranged = j.contains("min") || j.contains("max");
        if (c.max <= c.min) fail(joinPath(p, "max"), trf("expected more than min ({}), got {}", c.min, c.max));
        c.log = boolean(j, "log", p);
        if (c.log && c.min <= 0.0) fail(joinPath(p, "min"), trf("a log slider starts above 0, got {}", c.min));
        c.color = boolean(j, "color", p);
        if (j.contains("choices")) {
            const std::string cp = joinPath(p, "choices");
            const json& cs = array(j["choices"], cp);
            for (std::size_t i = 0; i < cs.size(); ++i) {
                if (!cs[i].is_string()) fail(joinPath(cp, std::to_string(i)), trf("expected a string, got {}", describeJson(cs[i])));
                c.choices.push_back(cs[i].get<std::string>());
            }
            if (c.choices.size() < 2) fail(cp, tr("expected two choices or more"));
        }
        return c;
    }

    std::vector<Condition> conditions(const json& j, const std::string& p) const {
        const std::string wp = joinPath(p, "when");
        const json& w = array(need(j, "when", p), wp);
        if (w.empty()) fail(wp, tr("expected at least one condition"));
        std::vector<Condition> out;
        for (std::size_t i = 0; i < w.size(); ++i) {
            const std::string cp = joinPath(wp, std::to_string(i));
            const json& c = object(w[i], cp);
            Condition cond;
            cond.where = located_.where(cp);
            int ops = 0;
            for (const auto& [key, v] : c.items()) {
                const std::string k = key;  // (a structured binding is not captured before C++20 in clang 14)
                const auto op = std::find_if(std::begin(kOps), std::end(kOps), [&](const OpName& o) { return k == o.key; });
                if (op != std::end(kOps)) {
                    ++ops;
                    cond.op = op->op;
                    if (!v.is_number() && !v.is_string() && !v.is_boolean() && !v.is_array())
                        fail(joinPath(cp, k), trf("expected a number, a string, true or false, or an array, got {}", describeJson(v)));
                    if (!v.is_number() && cond.op != Condition::Op::Equal && cond.op != Condition::Op::NotEqual)
                        fail(joinPath(cp, k), trf("{} compares numbers; got {}", k, describeJson(v)));
                    cond.value = Json::parse(v.dump());
                } else if (k != "scene" && k != "probe" && k != "at" && k != "pane") {
                    fail(joinPath(cp, k), tr("unknown key; expected scene or probe, one of <, <=, >, >=, ==, !=, and for a probe at and pane"), true);
                }
            }
            if (ops != 1) fail(cp, trf("expected exactly one comparison (<, <=, >, >=, == or !=), got {}", ops));
            const bool scene = c.contains("scene"), probe = c.contains("probe");
            if (scene == probe) fail(cp, tr("expected either \"scene\" (a scene key path) or \"probe\" (a field of the probe's JSON)"));
            cond.source = scene ? Condition::Source::Scene : Condition::Source::Probe;
            cond.key = str(c, scene ? "scene" : "probe", cp, true);
            if (cond.key.empty()) fail(joinPath(cp, scene ? "scene" : "probe"), tr("expected a key path, e.g. materials.m.shininess"));
            if (scene && (c.contains("at") || c.contains("pane"))) fail(cp, tr("at and pane belong to a probe condition"));
            if (c.contains("pane") && !c.contains("at"))
                fail(joinPath(cp, "pane"), tr("pane goes with at (a fixed pixel); without at the condition is about the pixel clicked, in any pane"), true);
            if (c.contains("at")) cond.at = fraction(c["at"], joinPath(cp, "at"));
            cond.pane = integer(c, "pane", cp);
            out.push_back(std::move(cond));
        }
        return out;
    }

    ShowMe showMe(const json& j, const std::string& p) const {
        const std::string sp = joinPath(p, "show_me");
        const json& s = object(need(j, "show_me", p), sp);
        onlyKeys(s, sp, {"set", "click", "pane"});
        ShowMe m;
        m.set = overrides(s, "set", sp);
        if (s.contains("click")) m.click = fraction(s["click"], joinPath(sp, "click"));
        m.pane = integer(s, "pane", sp);
        if (m.set.empty() && !m.click) fail(sp, tr("expected \"set\" (overrides), \"click\" (a pixel as fractions of the pane), or both"));
        return m;
    }

    std::vector<std::string> overrides(const json& j, const char* key, const std::string& p) const {
        std::vector<std::string> out;
        if (!j.contains(key)) return out;
        const std::string sp = joinPath(p, key);
        const json& a = array(j[key], sp);
        for (std::size_t i = 0; i < a.size(); ++i) {
            const std::string ip = joinPath(sp, std::to_string(i));
            if (!a[i].is_string()) fail(ip, trf("expected a string KEY=VALUE, got {}", describeJson(a[i])));
            try {
                parseOverride(a[i].get<std::string>());
            } catch (const std::exception& e) {
                fail(ip, e.what());
            }
            out.push_back(a[i].get<std::string>());
        }
        return out;
    }

    std::array<float, 2> fraction(const json& v, const std::string& p) const {
        if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
            fail(p, trf("expected [x, y], fractions of the pane's width and height, got {}", describeJson(v)));
        const std::array<float, 2> f{v[0].get<float>(), v[1].get<float>()};
        for (float x : f)
            if (!(x >= 0.0f && x < 1.0f)) fail(p, trf("expected fractions in [0, 1), got {}", v.dump()));
        return f;
    }

    Text text(const json& j, const char* key, const std::string& p, bool required) const {
        Text t;
        if (!j.contains(key)) {
            if (required) fail(p, trf("missing \"{}\" ({{\"en\": \"…\", \"ko\": \"…\"}})", key));
            return t;
        }
        const std::string tp = joinPath(p, key);
        const json& o = object(j[key], tp);
        onlyKeys(o, tp, {"en", "ko"});
        t.en = str(o, "en", tp, true);
        t.ko = str(o, "ko", tp, true);
        if (t.en.empty()) fail(joinPath(tp, "en"), tr("expected some text"));
        if (t.ko.empty()) fail(joinPath(tp, "ko"), tr("expected some text"));
        return t;
    }

    const json& need(const json& j, const char* key, const std::string& p) const {
        if (!j.contains(key)) fail(p, trf("missing \"{}\"", key));
        return j[key];
    }
    const json& object(const json& j, const std::string& p) const {
        if (!j.is_object()) fail(p, trf("expected an object, got {}", describeJson(j)));
        return j;
    }
    const json& array(const json& j, const std::string& p) const {
        if (!j.is_array()) fail(p, trf("expected an array, got {}", describeJson(j)));
        return j;
    }
    std::string str(const json& j, const char* key, const std::string& p, bool required) const {
        if (!j.contains(key)) {
            if (required) fail(p, trf("missing \"{}\"", key));
            return "";
        }
        if (!j[key].is_string()) fail(joinPath(p, key), trf("expected a string, got {}", describeJson(j[key])));
        return j[key].get<std::string>();
    }
    double number(const json& j, const char* key, const std::string& p, double fallback) const {
        if (!j.contains(key)) return fallback;
        if (!j[key].is_number()) fail(joinPath(p, key), trf("expected a number, got {}", describeJson(j[key])));
        return j[key].get<double>();
    }
    bool boolean(const json& j, const char* key, const std::string& p) const {
        if (!j.contains(key)) return false;
        if (!j[key].is_boolean()) fail(joinPath(p, key), trf("expected true or false, got {}", describeJson(j[key])));
        return j[key].get<bool>();
    }
    int integer(const json& j, const char* key, const std::string& p) const {
        if (!j.contains(key)) return 0;
        const json& v = j[key];
        if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 3)
            fail(joinPath(p, key), trf("expected a pane's index, 0 to 3, got {}", v.is_number() ? v.dump() : describeJson(v)));
        return v.get<int>();
    }
    void onlyKeys(const json& j, const std::string& p, std::initializer_list<const char*> known) const {
        for (const auto& item : j.items()) {
            const std::string k = item.key();
            if (std::none_of(known.begin(), known.end(), [&](const char* n) { return k == n; }))
                fail(joinPath(p, k), trf("unknown key; expected one of {}", fmt::join(known, ", ")), true);
        }
    }
    [[noreturn]] void fail(const std::string& p, const std::string& what, bool atKey = false) const { located_.fail(p, what, atKey); }

    std::string file_;
    const std::string& text_;
    json doc_;
    detail::LocatedJson located_;
    bool checkFiles_;
};

void findInto(const Json& at, const std::vector<std::string>& parts, std::size_t i, std::vector<const Json*>& out) {
    if (i == parts.size()) {
        out.push_back(&at);
        return;
    }
    const std::string& k = parts[i];
    if (k == "*") {
        if (at.is_array() || at.is_object())
            for (const Json& v : at) findInto(v, parts, i + 1, out);
        return;
    }
    if (at.is_object()) {
        if (const auto it = at.find(k); it != at.end()) findInto(*it, parts, i + 1, out);
    } else if (at.is_array() && !k.empty() && k.size() <= 9 && k.find_first_not_of("0123456789") == std::string::npos) {
        std::size_t n = 0;
        std::from_chars(k.data(), k.data() + k.size(), n);
        if (n < at.size()) findInto(at[n], parts, i + 1, out);
    }
}

bool sameNumber(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }

bool equal(const Json& a, const Json& b) {
    if (a.is_number() && b.is_number()) return sameNumber(a.get<double>(), b.get<double>());
    if (a.is_array() && b.is_array()) {
        if (a.size() != b.size()) return false;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (!equal(a[i], b[i])) return false;
        return true;
    }
    return a == b;
}

}  // namespace

std::size_t Tour::sectionOf(const Step& s) const {
    for (std::size_t i = 0; i < sections.size(); ++i)
        if (sections[i].id == s.section) return i;
    return 0;
}

Tour parseTour(const std::string& file, const std::string& text, bool checkFiles) { return Reader(file, text, checkFiles).read(); }

Tour readTour(const std::string& path, bool checkFiles) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(trf("cannot read the tour {}", path));
    std::stringstream ss;
    ss << in.rdbuf();
    return parseTour(path, ss.str(), checkFiles);
}

std::vector<const Json*> find(const Json& root, const std::string& path) {
    std::vector<std::string> parts;
    std::stringstream ss(path);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    std::vector<const Json*> out;
    findInto(root, parts, 0, out);
    return out;
}

bool compare(const Condition& c, const Json& v) {
    using Op = Condition::Op;
    if (c.op == Op::Equal) return equal(v, c.value);
    if (c.op == Op::NotEqual) return !equal(v, c.value);
    if (!v.is_number() || !c.value.is_number()) return false;
    const double a = v.get<double>(), b = c.value.get<double>();
    switch (c.op) {
        case Op::Less: return a < b;
        case Op::LessEqual: return a <= b;
        case Op::Greater: return a > b;
        case Op::GreaterEqual: return a >= b;
        default: return false;
    }
}

bool holds(const Condition& c, const Json& root) {
    const std::vector<const Json*> values = find(root, c.key);
    if (values.empty()) return c.op == Condition::Op::NotEqual;
    return std::any_of(values.begin(), values.end(), [&](const Json* v) { return compare(c, *v); });
}

std::string describe(const Condition& c) {
    const auto op = std::find_if(std::begin(kOps), std::end(kOps), [&](const OpName& o) { return o.op == c.op; });
    const std::string value = c.value.is_string() ? c.value.get<std::string>() : c.value.dump();
    if (c.source == Condition::Source::Scene) return fmt::format("{} {} {}", c.key, op->shown, value);
    if (c.at) return trf("the probe's {} at ({:.2f}, {:.2f}) of pane {} {} {}", c.key, (*c.at)[0], (*c.at)[1], c.pane, op->shown, value);
    return trf("the clicked pixel's {} {} {}", c.key, op->shown, value);
}

}  // namespace shadelab::tour
