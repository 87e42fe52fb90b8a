// A tour file read (shadelab/tour.h): its located errors, its conditions decided, and the tours
// the project ships read whole.
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <shadelab/error.h>
#include <shadelab/tour.h>

using namespace shadelab;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

// One step, with `extra` spliced into it (a key too many, a task), at line 4 of the text.
std::string oneStep(const std::string& extra) {
    return R"({"tour": "t", "title": {"en": "T", "ko": "ㅌ"},
"sections": [{"id": "10.2", "en": "Model", "ko": "모델"}],
"steps": [{"id": "a", "section": "10.2", "title": {"en": "A", "ko": "가"}, "text": {"en": "x", "ko": "엑스"},
  "figure": "10-34")" + extra + "}]}";
}

std::string errorOf(const std::string& text) {
    try {
        tour::parseTour("t.json", text, false);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

tour::Condition condition(tour::Condition::Op op, tour::Json value, const std::string& key = "k") {
    tour::Condition c;
    c.key = key;
    c.op = op;
    c.value = std::move(value);
    return c;
}

}  // namespace

TEST(Tour, ReadsAStep) {
    const tour::Tour t = tour::parseTour("t.json", oneStep(R"(, "task": {"text": {"en": "n up", "ko": "n 올리기"},
      "hint": {"en": "h", "ko": "힌트"}, "done": {"en": "d", "ko": "됨"},
      "when": [{"scene": "materials.m.shininess", ">=": 80}, {"probe": "lights.0.terms.NoL", "at": [0.7, 0.5], "<=": 0}],
      "show_me": {"set": ["materials.m.shininess=80"], "click": [0.5, 0.25]}})"), false);
    ASSERT_EQ(t.steps.size(), 1u);
    const tour::Step& s = t.steps[0];
    EXPECT_EQ(s.figure, "10-34");
    ASSERT_TRUE(s.task);
    ASSERT_EQ(s.task->when.size(), 2u);
    EXPECT_EQ(s.task->when[0].source, tour::Condition::Source::Scene);
    EXPECT_EQ(s.task->when[0].op, tour::Condition::Op::GreaterEqual);
    EXPECT_EQ(s.task->when[0].value, 80);
    EXPECT_EQ(s.task->when[1].source, tour::Condition::Source::Probe);
    ASSERT_TRUE(s.task->when[1].at);
    EXPECT_FLOAT_EQ((*s.task->when[1].at)[0], 0.7f);
    EXPECT_EQ(s.task->showMe.set, std::vector<std::string>{"materials.m.shininess=80"});
    ASSERT_TRUE(s.task->showMe.click);
    EXPECT_FLOAT_EQ((*s.task->showMe.click)[1], 0.25f);
    EXPECT_EQ(s.task->hintAfter, 40.0);
    EXPECT_EQ(tour::describe(s.task->when[0]), "materials.m.shininess ≥ 80");
}

// Each mistake at its place: line 4 is the step's figure line, where `extra` begins.
TEST(Tour, AMistakeIsLocatedAndSaysWhatWasExpected) {
    struct Case {
        std::string extra, says;
    } cases[] = {
        {R"(, "scnee": "x.json")", "t.json:4:22: steps.0.scnee: unknown key"},
        {R"(, "scene": "x.json")", "expected either \"scene\""},
        {R"(, "task": {"text": {"en": "a", "ko": ""}, "hint": {"en": "h", "ko": "ㅎ"}, "done": {"en": "d", "ko": "ㄷ"}, "when": [], "show_me": {"click": [0.1, 0.1]}})",
         "steps.0.task.text.ko: expected some text"},
        {R"(, "task": {"text": {"en": "a", "ko": "ㄱ"}, "hint": {"en": "h", "ko": "ㅎ"}, "done": {"en": "d", "ko": "ㄷ"}, "when": [{"scene": "a", "=>": 1}], "show_me": {"click": [0.1, 0.1]}})",
         "steps.0.task.when.0.=>: unknown key"},
        {R"(, "task": {"text": {"en": "a", "ko": "ㄱ"}, "hint": {"en": "h", "ko": "ㅎ"}, "done": {"en": "d", "ko": "ㄷ"}, "when": [{"scene": "a", ">": "x"}], "show_me": {"click": [0.1, 0.1]}})",
         "> compares numbers"},
        {R"(, "task": {"text": {"en": "a", "ko": "ㄱ"}, "hint": {"en": "h", "ko": "ㅎ"}, "done": {"en": "d", "ko": "ㄷ"}, "when": [{"scene": "a", ">": 1}], "show_me": {"click": [1.5, 0.1]}})",
         "steps.0.task.show_me.click: expected fractions in [0, 1)"},
        {R"(, "task": {"text": {"en": "a", "ko": "ㄱ"}, "hint": {"en": "h", "ko": "ㅎ"}, "done": {"en": "d", "ko": "ㄷ"}, "when": [{"scene": "a", ">": 1}], "show_me": {"set": ["nokey"]}})",
         "steps.0.task.show_me.set.0"},
        {R"(, "controls": [{"key": "a"}, {"key": "b"}, {"key": "c"}, {"key": "d"}])", "expected at most 3 controls"},
        {R"(, "split": 3)", "steps.0.split: expected a string, got 3"},
        {R"(, "split": "flat goraud")", "steps.0.split: split: 'goraud' is not a shading method"},
        {R"(, "split": "shininess")", "expected one value a pane"},
        {R"(, "task": {"text": {"en": "a", "ko": "ㄱ"}, "hint": {"en": "h", "ko": "ㅎ"}, "done": {"en": "d", "ko": "ㄷ"}, "when": [{"probe": "hit", "pane": 1, "==": true}], "show_me": {"click": [0.1, 0.1]}})",
         "steps.0.task.when.0.pane: pane goes with at"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.extra);
        const std::string e = errorOf(oneStep(c.extra));
        EXPECT_FALSE(e.empty());
        EXPECT_THAT(e, HasSubstr(c.says));
    }
    EXPECT_THAT(errorOf("{\"tour\": \"t\",\n  \"title\": {\"en\": \"T\"}}"), HasSubstr("t.json:2:12: title: missing \"ko\""));
    EXPECT_THAT(errorOf("{\"tour\": \"Chapter 10\"}"), HasSubstr("tour: expected a name of lowercase letters"));
}

TEST(Tour, ConditionsCompareNumbersStringsAndVectors) {
    using Op = tour::Condition::Op;
    const tour::Json doc = tour::Json::parse(R"({"materials": {"m": {"shininess": 80, "kd": [0.5, 0.2, 0.2]}},
        "render": {"shading": "gouraud"}, "lights": [{"terms": {"why": "lit"}}, {"terms": {"why": "shadowed"}}]})");
    // 80 ≥ 80 holds; 80 > 80 does not; 80 == 80.00000001 within 1e-6 relative.
    EXPECT_TRUE(tour::holds(condition(Op::GreaterEqual, 80, "materials.m.shininess"), doc));
    EXPECT_FALSE(tour::holds(condition(Op::Greater, 80, "materials.m.shininess"), doc));
    EXPECT_TRUE(tour::holds(condition(Op::Equal, 80.00000001, "materials.m.shininess"), doc));
    EXPECT_TRUE(tour::holds(condition(Op::Less, 0.3, "materials.m.kd.1"), doc));  // kd[1] = 0.2 < 0.3
    EXPECT_TRUE(tour::holds(condition(Op::Equal, tour::Json::array({0.5, 0.2, 0.2}), "materials.m.kd"), doc));
    EXPECT_FALSE(tour::holds(condition(Op::Equal, tour::Json::array({0.5, 0.2}), "materials.m.kd"), doc));
    EXPECT_TRUE(tour::holds(condition(Op::Equal, "gouraud", "render.shading"), doc));
    EXPECT_FALSE(tour::holds(condition(Op::Greater, 1, "render.shading"), doc));  // a string is no number
    // "*": any light; an absent key holds only for !=.
    EXPECT_TRUE(tour::holds(condition(Op::Equal, "shadowed", "lights.*.terms.why"), doc));
    EXPECT_FALSE(tour::holds(condition(Op::Equal, "outside_cone", "lights.*.terms.why"), doc));
    EXPECT_FALSE(tour::holds(condition(Op::Equal, 1, "materials.x.shininess"), doc));
    EXPECT_TRUE(tour::holds(condition(Op::NotEqual, 1, "materials.x.shininess"), doc));
    EXPECT_EQ(tour::find(doc, "lights.*.terms.why").size(), 2u);
    EXPECT_TRUE(tour::find(doc, "lights.7").empty());
}

// The tours the project ships read, with every text in both languages (and the Korean not the
// English again), each step's scene there, and its sections in the chapter's order.
TEST(Tour, TheShippedToursRead) {
    const std::string src = SHADELAB_SOURCE_DIR;
    for (const std::string& file : {src + "/tours/chapter10.json", src + "/examples/tour/three-steps.json"}) {
        SCOPED_TRACE(file);
        tour::Tour t;
        ASSERT_NO_THROW(t = tour::readTour(file));
        for (const tour::Step& s : t.steps) {
            SCOPED_TRACE(s.id);
            std::vector<const tour::Text*> texts = {&s.title, &s.text};
            if (s.task) texts.insert(texts.end(), {&s.task->text, &s.task->hint, &s.task->done});
            if (s.question) texts.insert(texts.end(), {&s.question->text, &s.question->answer});
            for (const tour::Text* x : texts) {
                EXPECT_NE(x->en, x->ko);
                EXPECT_NE(x->ko.find_first_of("\xEA\xEB\xEC\xED"), std::string::npos) << x->ko;  // Hangul's lead bytes
            }
            if (!s.scene.empty()) {
                EXPECT_TRUE(fs::is_regular_file(s.scene)) << s.scene;
            }
        }
    }
    const tour::Tour chapter = tour::readTour(src + "/tours/chapter10.json");
    EXPECT_GE(chapter.steps.size(), 20u);
    ASSERT_EQ(chapter.sections.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k)
        EXPECT_TRUE(std::any_of(chapter.steps.begin(), chapter.steps.end(), [&](const tour::Step& s) { return chapter.sectionOf(s) == k; }));
}
