// Edit > Edit task as a new task: a person paints a copy of a task's grids, adds and
// removes pairs, and saves it as a new ARC file, which reads back as a task; the
// file the task came from, and any file that exists, are never written.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/views/arc/task_editor.h"
#include "tasks/transform/arc_task.h"
#include "tests/ui/ui_driver.h"

using gpm::testing::UiDriver;
namespace fs = std::filesystem;

namespace {

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

int CellsDiffering(const gpm::Grid& a, const gpm::Grid& b) {
    REQUIRE(a.SameShape(b));
    int n = 0;
    for (size_t i = 0; i < a.cells.size(); ++i) n += a.cells[i] != b.cells[i];
    return n;
}

}  // namespace

TEST_CASE("task editor: paint a train output, add a test input, save as a new file that reads back") {
    const fs::path dir = fs::temp_directory_path() / ("gpm-task-editor-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string source = gpm::testing::DemoDir() + "/corners.json";
    const std::string before = ReadFile(source);
    UiDriver ui({}, {1280, 800});
    ui.Arc().OpenTaskEditor();
    ui.Frame();
    ui.Frame();  // a dialog is placed on the frame after it appears
    ui.Click("task_editor/grid/train 1 output");
    ui.Click("task_editor/colour/5");
    ui.Click("task_editor/grid");
    ui.Click("task_editor/add_test");
    CHECK(ui.Shows("task_editor/grid/test 2 input"));

    const std::string out = (dir / "my_corners.json").string();
    auto& s = ui.Arc().Panels().task_editor;
    s.path = out;
    ui.Click("task_editor/save");
    REQUIRE_MESSAGE(s.error.empty(), s.error);
    CHECK(ui.wb->Status().find("saved the task to " + out) == 0);

    const gpm::ArcTask original = gpm::LoadArcTaskFile(source);
    const gpm::ArcTask saved = gpm::LoadArcTaskFile(out);
    REQUIRE(saved.train.size() == original.train.size());
    CHECK(saved.test.size() == original.test.size() + 1);
    CHECK(CellsDiffering(*saved.train[0].output, *original.train[0].output) == 1);
    CHECK(saved.train[0].input == original.train[0].input);
    CHECK(saved.test[1].input == original.test[0].input);  // a copy of the pair it was added after
    CHECK(ReadFile(source) == before);                    // the task it came from is unchanged

    // Saving again over the new file is refused, and the file stays as it was.
    const std::string written = ReadFile(out);
    ui.Arc().OpenTaskEditor();
    ui.Frame();
    ui.Frame();
    s.path = out;
    ui.Click("task_editor/save");
    CHECK(s.error.find("exists") != std::string::npos);
    CHECK(ReadFile(out) == written);
    fs::remove_all(dir);
}

TEST_CASE("task editor: a task keeps a train pair and a test input; a test output can be dropped") {
    gpm::ArcTask task = gpm::LoadArcTaskFile(gpm::testing::DemoDir() + "/corners.json");
    task.train.resize(1);
    gpm::TaskEditor editor(task);
    CHECK(editor.RemoveChosenPair().find("needs a train pair") != std::string::npos);
    editor.Choose({true, 0, false});
    CHECK(editor.RemoveChosenPair().find("needs a test input") != std::string::npos);
    editor.Choose({true, 0, true});
    editor.DropTestOutput(0);
    CHECK_FALSE(editor.Task().test[0].output.has_value());
    CHECK(editor.Chosen() == gpm::TaskGridRef{true, 0, false});
    // A test output the task lacks is made from its input when chosen.
    editor.Choose({true, 0, true});
    REQUIRE(editor.Task().test[0].output.has_value());
    CHECK(*editor.Task().test[0].output == task.test[0].input);
    CHECK(editor.SaveAs("").find("type the path") != std::string::npos);
    CHECK(editor.SaveAs("task.txt").find("NAME.json") != std::string::npos);
}
