// shadelab/tour.h — a guided tour through a chapter: steps, each with its text in two languages,
// a scene or a figure, the controls that matter, a task the tour checks and a question the probe
// answers. A tour is data (tours/chapter10.json; docs/tour.md says every key): the viewer walks
// it live (shadelab-view --tour), the page too (?tour=chapter10), and `shadelab gallery --tour`
// prints it. This part reads a tour with located errors and decides its conditions; the hosts
// find the values the conditions ask about (a scene key in the document, a probe field).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <shadelab/i18n.h>

namespace shadelab::tour {

/// A text in both languages (a tour must give both).
struct Text {
    std::string en, ko;
    const std::string& in(Language l) const { return l == Language::Korean ? ko : en; }
    bool empty() const { return en.empty(); }
};

/// One comparison: a scene key (a path in the scene document, "materials.m.shininess",
/// "lights.0.position.0") or a probe field (a path in the probe's JSON, "lights.0.terms.f_spot";
/// "*" stands for any element) against a value.
struct Condition {
    enum class Source { Scene, Probe };
    enum class Op { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };
    Source source = Source::Scene;
    std::string key;
    Op op = Op::Equal;
    nlohmann::ordered_json value;
    /// A probe field at this pixel of the pane, as fractions of its width and height (x right, y
    /// down); none: at the pixel the student clicked.
    std::optional<std::array<float, 2>> at;
    int pane = 0;
    std::string where;  ///< "chapter10.json:LINE:COLUMN", for messages
};

/// What "show me" does: overrides (as --set gives them) applied, then a click.
struct ShowMe {
    std::vector<std::string> set;
    std::optional<std::array<float, 2>> click;  ///< fractions of the pane, as Condition::at
    int pane = 0;
};

/// A control the step shows: a scene key with how to edit it.
struct Control {
    std::string key;
    Text label;  ///< empty: the key is its label
    double min = 0.0, max = 1.0;
    bool ranged = false;  ///< min and max were given (a vector is dragged without bounds otherwise)
    bool log = false;
    bool color = false;  ///< a 3-vector edited as a colour (else dragged)
    std::vector<std::string> choices;  ///< a string chosen among these
};

struct Task {
    Text text, hint, done;
    std::vector<Condition> when;  ///< all must hold
    ShowMe showMe;
    double hintAfter = 40.0;  ///< seconds before the hint is offered
};

struct Question {
    Text text, answer;
    std::vector<Condition> when;  ///< about the clicked pixel (or fixed ones)
    ShowMe showMe;
};

struct Section {
    std::string id;
    Text title;
};

struct Step {
    std::string id, section;
    Text title, text;
    std::string scene;   ///< a scene file, relative to the tour's folder (resolved by readTour)
    std::string figure;  ///< or a gallery figure's number
    std::vector<std::string> set;  ///< overrides applied after opening
    std::string split;   ///< a split's words ("flat gouraud phong"); empty: one pane (or the figure's)
    std::vector<Control> controls;
    std::optional<Task> task;
    std::optional<Question> question;
    std::string where;
};

struct Tour {
    std::string name;  ///< "chapter10": what resumes it and what the page's ?tour= names
    std::string file;
    Text title;
    std::vector<Section> sections;
    std::vector<Step> steps;
    /// The index of the section a step belongs to.
    std::size_t sectionOf(const Step& s) const;
};

/// Reads a tour file. Scenes are resolved against the file's folder (they must exist unless
/// `checkFiles` is false, as in the page, whose files are its own). Throws InputError
/// "FILE:LINE:COLUMN: KEY.PATH: what was expected" for anything wrong, unknown keys included.
Tour readTour(const std::string& path, bool checkFiles = true);
/// The same from a text already read (the page's copy of the file).
Tour parseTour(const std::string& file, const std::string& text, bool checkFiles = true);

using Json = nlohmann::ordered_json;  ///< the scene document's and the probe's

/// The values at `path` in `root`: one, none (absent), or several where a "*" stands for each
/// element of an array or object.
std::vector<const Json*> find(const Json& root, const std::string& path);

/// Whether `value` satisfies c's comparison (numbers within 1e-6 relative for == and !=; arrays
/// element by element; a value of another type never does).
bool compare(const Condition& c, const Json& value);
/// Whether any of the values found at c's key in `root` satisfies it (none found: false, but
/// true for "!=").
bool holds(const Condition& c, const Json& root);

/// "materials.m.shininess ≥ 80", "the clicked pixel's dominant.term = specular": for the test's
/// messages and the printed tour.
std::string describe(const Condition& c);

}  // namespace shadelab::tour
