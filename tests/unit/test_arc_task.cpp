#include <doctest/doctest.h>

#include <fstream>

#include "tasks/core/error.h"
#include "tasks/transform/arc_task.h"
#include "test_support.h"

using namespace gpm;
using gpm::test::TempDir;

namespace {

const char* const kSmallTask =
    R"({"train": [{"input": [[1, 0], [0, 0]], "output": [[0, 1], [0, 0]]},)"
    R"(           {"input": [[0, 0], [2, 0]], "output": [[0, 0], [0, 2]]}],)"
    R"( "test": [{"input": [[3, 0], [0, 0]], "output": [[0, 3], [0, 0]]}, {"input": [[0, 4]]}]})";

// The message ParseArcTask gives for `text`, or "" if it parsed.
std::string ParseError(const std::string& text) {
    try {
        ParseArcTask(text, "x.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// A task whose first train input is `grid` (JSON text), everything else valid.
std::string WithTrainInput(const std::string& grid) {
    return R"({"train": [{"input": )" + grid + R"(, "output": [[1]]}], "test": [{"input": [[1]]}]})";
}

std::string Rows(int rows, int cols) {
    std::string text = "[";
    for (int r = 0; r < rows; ++r) {
        text += r ? ",[" : "[";
        for (int c = 0; c < cols; ++c) text += c ? ",0" : "0";
        text += "]";
    }
    return text + "]";
}

}  // namespace

TEST_CASE("a valid task parses with its pairs, and a test output is optional") {
    const ArcTask task = ParseArcTask(kSmallTask, "small.json");
    REQUIRE(task.train.size() == 2);
    REQUIRE(task.test.size() == 2);
    CHECK(task.train[1].input == GridFromRows({{0, 0}, {2, 0}}));
    CHECK(task.train[1].output == GridFromRows({{0, 0}, {0, 2}}));
    CHECK(task.test[0].output == GridFromRows({{0, 3}, {0, 0}}));
    CHECK_FALSE(task.test[1].output.has_value());
    CHECK(task.test[1].input.rows == 1);
    CHECK(task.test[1].input.cols == 2);
}

TEST_CASE("a task written as JSON reads back the same, in the corpus's compact form") {
    const ArcTask task = ParseArcTask(kSmallTask, "small.json");
    const std::string text = ArcTaskJson(task);
    CHECK(text.rfind(R"({"test":[{"input":[[3,0],[0,0]],"output":[[0,3],[0,0]]},{"input":[[0,4]]}],"train":)", 0) == 0);
    const ArcTask back = ParseArcTask(text, "back.json");
    REQUIRE(back.train.size() == task.train.size());
    REQUIRE(back.test.size() == task.test.size());
    for (size_t i = 0; i < task.train.size(); ++i) {
        CHECK(back.train[i].input == task.train[i].input);
        CHECK(back.train[i].output == task.train[i].output);
    }
    CHECK(back.test[0].output == task.test[0].output);
    CHECK_FALSE(back.test[1].output.has_value());
}

TEST_CASE("a test output of null means unknown; unknown keys are ignored") {
    const ArcTask task = ParseArcTask(
        R"({"name": "x", "train": [{"input": [[1]], "output": [[2]], "note": 1}], "test": [{"input": [[1]], "output": null}]})",
        "x.json");
    CHECK_FALSE(task.test[0].output.has_value());
}

TEST_CASE("bad JSON is reported with the file name and the position") {
    CHECK(ParseError(R"({"train": [{"input": [[1, 2], [3)") ==
          "x.json: line 1, column 33: invalid JSON: syntax error while parsing array - unexpected end of input; "
          "expected ']'");
    CHECK(ParseError("").starts_with("x.json: line 1, column 1: invalid JSON: "));
}

TEST_CASE("hostile JSON: deep nesting, repeated keys and huge cells give a short error") {
    // A 100k-deep array as a cell used to crash (the message printed it recursively).
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    CHECK(ParseError(WithTrainInput("[[" + deep + "]]")) ==
          "x.json: train[0].input[0][0][0][0][0]...: nested deeper than 64 levels");
    CHECK(ParseError(WithTrainInput("[[[[[1]]]]]")) == "x.json: train[0].input: cell (0, 0) is [[[1]]], expected 0..9");
    // Duplicate keys were silently resolved to the last one.
    CHECK(ParseError(R"({"train": [{"input": [[1]], "output": [[1]], "input": [[2]]}], "test": [{"input": [[1]]}]})") ==
          "x.json: train[0]: \"input\" appears twice");
    CHECK(ParseError(R"({"train": [], "train": [{"input": [[1]], "output": [[1]]}], "test": [{"input": [[1]]}]})") ==
          "x.json: \"train\" appears twice");
    // A 3 MB string cell used to give a 3 MB error line.
    const std::string message = ParseError(WithTrainInput("[[\"" + std::string(3u << 20, 'x') + "\"]]"));
    CHECK(message == "x.json: train[0].input: cell (0, 0) is \"" + std::string(80, 'x') + "\"..., expected 0..9");
}

TEST_CASE("wrong types name the field") {
    CHECK(ParseError("[]") == "x.json: expected an object with \"train\" and \"test\", got an array");
    CHECK(ParseError(R"({"train": {"input": [[1]]}, "test": []})") == "x.json: \"train\" must be an array of pairs");
    CHECK(ParseError(R"({"train": [[1]], "test": [{"input": [[1]]}]})") ==
          "x.json: train[0]: expected an object with \"input\" and \"output\", got an array");
    CHECK(ParseError(WithTrainInput(R"({"rows": 1})")) == "x.json: train[0].input: expected an array of rows, got an object");
    CHECK(ParseError(WithTrainInput(R"([[1], 2])")) == "x.json: train[0].input: row 1: expected an array of cells, got an integer");
    CHECK(ParseError(WithTrainInput(R"([["1", "2"]])")) == "x.json: train[0].input: cell (0, 0) is \"1\", expected 0..9");
    CHECK(ParseError(WithTrainInput(R"([[1, 2.5]])")) == "x.json: train[0].input: cell (0, 1) is 2.5, expected 0..9");
    CHECK(ParseError(WithTrainInput(R"([[1, null]])")) == "x.json: train[0].input: cell (0, 1) is null, expected 0..9");
}

TEST_CASE("grids must be rectangular, 1..30 on each side, cells 0..9") {
    CHECK(ParseError(WithTrainInput("[[1, 2], [3, 4], [5, 6], [7, 8, 9]]")) ==
          "x.json: train[0].input: row 3 has 3 cells, expected 2");
    CHECK(ParseError(WithTrainInput("[[0, 0], [0, 10]]")) == "x.json: train[0].input: cell (1, 1) is 10, expected 0..9");
    CHECK(ParseError(WithTrainInput("[[0, -1]]")) == "x.json: train[0].input: cell (0, 1) is -1, expected 0..9");
    CHECK(ParseError(WithTrainInput("[]")) == "x.json: train[0].input: 0 rows, expected 1..30");
    CHECK(ParseError(WithTrainInput("[[]]")) == "x.json: train[0].input: row 0 has 0 cells, expected 1..30");
    CHECK(ParseError(WithTrainInput(Rows(31, 31))) == "x.json: train[0].input: 31 rows, expected 1..30");
    CHECK(ParseError(WithTrainInput(Rows(1, 31))) == "x.json: train[0].input: row 0 has 31 cells, expected 1..30");
    CHECK(ParseError(WithTrainInput(Rows(30, 30))).empty());
    const std::string test_grid = R"({"train": [{"input": [[1]], "output": [[1]]}], "test": [{"input": )" + Rows(31, 2) + "}]}";
    CHECK(ParseError(test_grid) == "x.json: test[0].input: 31 rows, expected 1..30");
    CHECK(ParseError(R"({"train": [{"input": [[1]], "output": [[1]]}], "test": [{"input": [[1]], "output": [[1, 2], [3]]}]})") ==
          "x.json: test[0].output: row 1 has 1 cells, expected 2");
}

TEST_CASE("train and test must be present, with at least one pair each") {
    CHECK(ParseError(R"({"test": [{"input": [[1]]}]})") == "x.json: missing \"train\"");
    CHECK(ParseError(R"({"train": [{"input": [[1]], "output": [[1]]}]})") == "x.json: missing \"test\"");
    CHECK(ParseError(R"({"train": [], "test": [{"input": [[1]]}]})") == "x.json: \"train\" has no pairs, expected at least 1");
    CHECK(ParseError(R"({"train": [{"input": [[1]], "output": [[1]]}], "test": []})") ==
          "x.json: \"test\" has no pairs, expected at least 1");
    CHECK(ParseError(R"({"train": [{"input": [[1]]}], "test": [{"input": [[1]]}]})") == "x.json: train[0]: missing \"output\"");
    CHECK(ParseError(R"({"train": [{"output": [[1]]}], "test": [{"input": [[1]]}]})") == "x.json: train[0]: missing \"input\"");
    CHECK(ParseError(R"({"train": [{"input": [[1]], "output": null}], "test": [{"input": [[1]]}]})") ==
          "x.json: train[0].output: expected an array of rows, got null");
}

TEST_CASE("a file is loaded with its stem as id") {
    TempDir dir;
    const auto file = dir.Write("corner_swap.json", kSmallTask);
    const ArcTask task = LoadArcTaskFile(file);
    CHECK(task.id == "corner_swap");
    CHECK(task.path == file.string());
    CHECK(task.split.empty());
    CHECK_THROWS_WITH_AS(LoadArcTaskFile(dir.Path() / "absent.json"), ((dir.Path() / "absent.json").string() + ": no such file").c_str(),
                         InputError);
}

TEST_CASE("a symlink loop is reported as such, not as a missing file") {
    TempDir dir;
    const auto loop = dir.Path() / "loop.json";
    std::filesystem::create_symlink(loop, loop);
    CHECK_THROWS_WITH_AS(LoadArcTaskFile(loop), (loop.string() + ": too many levels of symbolic links").c_str(), InputError);
    CHECK_THROWS_WITH_AS(LoadArcTasks(loop), (loop.string() + ": too many levels of symbolic links").c_str(), InputError);
    const auto dangling = dir.Path() / "dangling.json";
    std::filesystem::create_symlink(dir.Path() / "gone.json", dangling);
    CHECK_THROWS_WITH_AS(LoadArcTaskFile(dangling), (dangling.string() + ": a symbolic link to a missing file").c_str(),
                         InputError);
}

TEST_CASE("a 50 MB file is refused before it is read") {
    TempDir dir;
    const auto file = dir.Path() / "huge.json";
    {
        std::ofstream out(file, std::ios::binary);
        const std::string chunk(1024 * 1024, ' ');
        out << "{\"train\": [";
        for (int i = 0; i < 50; ++i) out << chunk;
    }
    std::string message;
    try {
        LoadArcTaskFile(file);
    } catch (const InputError& e) {
        message = e.what();
    }
    // The size in the message comes from the file system: the file was not parsed.
    // How fast the refusal is: BM_RefuseHugeTaskFile.
    CHECK(message == file.string() + ": 50.0 MB, larger than the 4 MB limit for a task file");
}

TEST_CASE("ParseArcSplit knows the three names") {
    CHECK(ParseArcSplit("training") == ArcSplit::Training);
    CHECK(ParseArcSplit("evaluation") == ArcSplit::Evaluation);
    CHECK(ParseArcSplit("all") == ArcSplit::All);
    CHECK_FALSE(ParseArcSplit("Training").has_value());
    CHECK_FALSE(ParseArcSplit("test").has_value());
}

TEST_CASE("a folder loads every .json file, reports a bad one and skips it") {
    TempDir dir;
    dir.Write("b_task.json", kSmallTask);
    dir.Write("a_task.json", kSmallTask);
    dir.Write("broken.json", R"({"train": [{"input": [[1, 2], [3]], "output": [[1]]}], "test": [{"input": [[1]]}]})");
    dir.Write("notes.txt", "not a task");
    dir.Write("nested/c_task.json", kSmallTask);  // not recursive

    const ArcTaskSet set = LoadArcTasks(dir.Path());
    REQUIRE(set.tasks.size() == 2);
    CHECK(set.tasks[0].id == "a_task");
    CHECK(set.tasks[1].id == "b_task");
    CHECK(set.tasks[0].split.empty());
    REQUIRE(set.errors.size() == 1);
    CHECK(set.errors[0] == (dir.Path() / "broken.json").string() + ": train[0].input: row 1 has 1 cells, expected 2");
}

TEST_CASE("a plain folder or a single file has no splits: asking for one is an error, not ignored") {
    TempDir dir;
    dir.Write("a_task.json", kSmallTask);
    CHECK(LoadArcTasks(dir.Path(), ArcSplit::All).tasks.size() == 1);
    CHECK_THROWS_WITH_AS(LoadArcTasks(dir.Path(), ArcSplit::Training),
                         (dir.Path().string() + ": no training/ folder here, only task files (ask for all)").c_str(), InputError);
    CHECK_THROWS_WITH_AS(LoadArcTasks(dir.Path() / "a_task.json", ArcSplit::Evaluation),
                         ((dir.Path() / "a_task.json").string() + ": a single task file has no evaluation split (ask for all)").c_str(),
                         InputError);
}

TEST_CASE("a single file is a set of one; a bad single file is one error") {
    TempDir dir;
    const ArcTaskSet good = LoadArcTasks(dir.Write("one.json", kSmallTask));
    REQUIRE(good.tasks.size() == 1);
    CHECK(good.tasks[0].id == "one");
    CHECK(good.errors.empty());
    const ArcTaskSet bad = LoadArcTasks(dir.Write("bad.json", "{"));
    CHECK(bad.tasks.empty());
    REQUIRE(bad.errors.size() == 1);
    CHECK(bad.errors[0].starts_with((dir.Path() / "bad.json").string() + ": line 1, column 2: invalid JSON: "));
}

TEST_CASE("a training/evaluation folder loads the split asked for, sorted by split then id") {
    TempDir dir;
    dir.Write("training/ffff0000.json", kSmallTask);
    dir.Write("training/0000ffff.json", kSmallTask);
    dir.Write("evaluation/12345678.json", kSmallTask);
    dir.Write("evaluation/bad.json", R"({"train": []})");

    const ArcTaskSet all = LoadArcTasks(dir.Path(), ArcSplit::All);
    REQUIRE(all.tasks.size() == 3);
    CHECK(all.tasks[0].split == "evaluation");
    CHECK(all.tasks[0].id == "12345678");
    CHECK(all.tasks[1].split == "training");
    CHECK(all.tasks[1].id == "0000ffff");
    CHECK(all.tasks[2].id == "ffff0000");
    REQUIRE(all.errors.size() == 1);
    CHECK(all.errors[0] == (dir.Path() / "evaluation" / "bad.json").string() + ": \"train\" has no pairs, expected at least 1");

    const ArcTaskSet training = LoadArcTasks(dir.Path(), ArcSplit::Training);
    REQUIRE(training.tasks.size() == 2);
    CHECK(training.errors.empty());
    CHECK(training.tasks[0].split == "training");

    const ArcTaskSet evaluation = LoadArcTasks(dir.Path(), ArcSplit::Evaluation);
    CHECK(evaluation.tasks.size() == 1);
    CHECK(evaluation.errors.size() == 1);
}

TEST_CASE("a missing path, a missing split or a folder without tasks is an error") {
    TempDir dir;
    const auto absent = dir.Path() / "nowhere";
    CHECK_THROWS_WITH_AS(LoadArcTasks(absent), (absent.string() + ": no such file or folder").c_str(), InputError);

    dir.Write("empty/readme.txt", "no tasks here");
    CHECK_THROWS_WITH_AS(LoadArcTasks(dir.Path() / "empty"),
                         ((dir.Path() / "empty").string() + ": no .json task files in this folder").c_str(), InputError);

    dir.Write("half/training/a.json", kSmallTask);
    CHECK(LoadArcTasks(dir.Path() / "half", ArcSplit::All).tasks.size() == 1);
    CHECK_THROWS_WITH_AS(LoadArcTasks(dir.Path() / "half", ArcSplit::Evaluation),
                         ((dir.Path() / "half").string() + ": no evaluation/ folder").c_str(), InputError);
}

TEST_CASE("the demo tasks load without errors") {
    const ArcTaskSet set = LoadArcTasks(gpm::test::DemoArcDir());
    CHECK(set.errors.empty());
    CHECK(set.tasks.size() >= 6);
    CHECK(set.tasks.size() <= 8);
}
