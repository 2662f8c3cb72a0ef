#include "app/views/arc/task_editor.h"

#include <filesystem>
#include <system_error>

#include "app/store/atomic_file.h"

namespace gpm {
namespace {

namespace fs = std::filesystem;

std::vector<ArcPair>& PairsOf(ArcTask& task, bool test) { return test ? task.test : task.train; }

Grid& GridOf(ArcTask& task, TaskGridRef ref) {
    ArcPair& pair = PairsOf(task, ref.test)[static_cast<size_t>(ref.pair)];
    if (!ref.output) return pair.input;
    if (!pair.output) pair.output = pair.input;
    return *pair.output;
}

}  // namespace

TaskEditor::TaskEditor(ArcTask task) : m_task(std::move(task)) {
    if (m_task.train.empty()) m_task.train.push_back({Grid(3, 3), Grid(3, 3)});
    if (m_task.test.empty()) m_task.test.push_back({Grid(3, 3), std::nullopt});
    m_editor = GridEditor(m_task.train[0].input);
}

void TaskEditor::Commit() { GridOf(m_task, m_chosen) = m_editor.Current(); }

ArcTask TaskEditor::Task() const {
    TaskEditor copy = *this;
    copy.Commit();
    return copy.m_task;
}

void TaskEditor::Choose(TaskGridRef ref) {
    const auto& pairs = PairsOf(m_task, ref.test);
    if (ref.pair < 0 || ref.pair >= static_cast<int>(pairs.size())) return;
    Commit();
    m_chosen = ref;
    m_editor = GridEditor(GridOf(m_task, ref));
}

std::string TaskEditor::Label(TaskGridRef ref) {
    return std::string(ref.test ? "test " : "train ") + std::to_string(ref.pair + 1) + (ref.output ? " output" : " input");
}

void TaskEditor::AddPair(bool test) {
    Commit();
    auto& pairs = PairsOf(m_task, test);
    const bool same_list = m_chosen.test == test;
    ArcPair copy = pairs[static_cast<size_t>(same_list ? m_chosen.pair : static_cast<int>(pairs.size()) - 1)];
    if (!test && !copy.output) copy.output = copy.input;  // a train pair always has both
    pairs.push_back(std::move(copy));
    Choose({test, static_cast<int>(pairs.size()) - 1, false});
}

std::string TaskEditor::RemoveChosenPair() {
    auto& pairs = PairsOf(m_task, m_chosen.test);
    if (pairs.size() <= 1)
        return m_chosen.test ? "a task needs a test input: this is its only one" : "a task needs a train pair: this is its only one";
    Commit();
    pairs.erase(pairs.begin() + m_chosen.pair);
    m_chosen.pair = std::min(m_chosen.pair, static_cast<int>(pairs.size()) - 1);
    m_editor = GridEditor(GridOf(m_task, m_chosen));
    return "";
}

void TaskEditor::DropTestOutput(int pair) {
    if (pair < 0 || pair >= static_cast<int>(m_task.test.size())) return;
    if (m_chosen == TaskGridRef{true, pair, true}) Choose({true, pair, false});
    m_task.test[static_cast<size_t>(pair)].output.reset();
}

std::string TaskEditor::SaveAs(const std::string& path) const {
    if (path.empty()) return "type the path of the new task file (NAME.json)";
    if (fs::path(path).extension() != ".json") return path + ": a task file is named NAME.json";
    std::error_code ec;
    if (fs::exists(fs::symlink_status(path, ec)))
        return path + " exists: a task is saved as a new file (choose another name; nothing was written)";
    const ArcTask task = Task();
    const std::string text = ArcTaskJson(task);
    try {
        ParseArcTask(text, path);  // what is written reads back as a task
        WriteFileAtomically(path, text + "\n");
    } catch (const std::exception& e) {
        return std::string("cannot save the task: ") + e.what();
    }
    return "";
}

}  // namespace gpm
