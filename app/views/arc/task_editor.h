#pragma once
// Editing a task's grids to save them as a new task file (the ARC view's Edit > Edit
// task as a new task...): a copy of the task, the grid chosen, and a GridEditor on
// it. Saving never replaces a file: a user's own tasks are new files. No ImGui here.
#include <string>

#include "app/views/arc/human_answer.h"
#include "tasks/transform/arc_task.h"

namespace gpm {

// One grid of a task: train or test, which pair, input or output.
struct TaskGridRef {
    bool test = false;
    int pair = 0;
    bool output = false;
    bool operator==(const TaskGridRef&) const = default;
};

class TaskEditor {
public:
    explicit TaskEditor(ArcTask task);  // starts on the first train input

    // The task with the grid being painted written in.
    ArcTask Task() const;
    const ArcTask& Source() const { return m_task; }
    TaskGridRef Chosen() const { return m_chosen; }
    // Paints `ref` next (the grid painted so far is kept; undo starts afresh). A test
    // output the task lacks is made, a copy of its input.
    void Choose(TaskGridRef ref);
    GridEditor& Editor() { return m_editor; }
    // "train 2 output", "test 1 input".
    static std::string Label(TaskGridRef ref);

    // A new pair at the end of train or test, a copy of the chosen pair's grids (or
    // of the last pair's), and chosen.
    void AddPair(bool test);
    // Removes the chosen grid's pair; "" or why not (a task keeps one train pair and
    // one test input).
    std::string RemoveChosenPair();
    // A test pair without output is saved without one (it is then not scored).
    void DropTestOutput(int pair);

    // Writes the task to `path` in the corpus's form; "" or why not: the path is
    // empty, is not .json, or names a file or folder that exists.
    std::string SaveAs(const std::string& path) const;

private:
    void Commit();  // the editor's grid into m_task
    ArcTask m_task;
    TaskGridRef m_chosen;
    GridEditor m_editor;
};

}  // namespace gpm
