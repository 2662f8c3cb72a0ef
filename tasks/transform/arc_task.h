#pragma once
// ARC tasks: parsing and validation of the JSON format
//   {"train": [{"input": GRID, "output": GRID}, ...], "test": [{"input": GRID, "output"?: GRID}]}
// Grids are rectangular, 1..30 rows and columns, cells 0..9. At least one train pair
// and one test input; a test output is optional (then the prediction is not scored).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/core/grid.h"

namespace gpm {

struct ArcPair {
    Grid input;
    std::optional<Grid> output;  // always set for train pairs
};

struct ArcTask {
    std::string id;      // file stem, e.g. "007bbfb7"
    std::string split;   // "training", "evaluation", or "" for loose files
    std::string path;    // where it was loaded from, for messages
    std::vector<ArcPair> train;
    std::vector<ArcPair> test;
};

inline constexpr int kArcMaxSide = 30;
inline constexpr std::uintmax_t kArcMaxFileBytes = 4 * 1024 * 1024;  // largest real task is ~100 KB

// Throws InputError: "LABEL: train[2].output: row 3 has 5 cells, expected 6". Indices
// are the file's own, from 0 (cell (1, 4) is rows[1][4]). Unknown keys are ignored;
// a test "output" of null counts as absent.
ArcTask ParseArcTask(std::string_view json_text, const std::string& label);
ArcTask LoadArcTaskFile(const std::filesystem::path& file);
// The task in the corpus's own form (one line, no spaces, rows as arrays of
// numbers); a test pair without an output is written without "output".
// ParseArcTask(ArcTaskJson(t)) gives back t's pairs.
std::string ArcTaskJson(const ArcTask& task);

enum class ArcSplit { Training, Evaluation, All };
std::optional<ArcSplit> ParseArcSplit(std::string_view name);  // "training"|"evaluation"|"all"

struct ArcTaskSet {
    std::vector<ArcTask> tasks;        // sorted by split then id
    std::vector<std::string> errors;   // one line per file that was skipped
};

// `where` is a task file, a folder of task files, or a folder holding training/ and
// evaluation/ (then `split` picks). Bad files are reported in errors and skipped.
// Throws InputError when `where` does not exist or holds no task files at all.
// A single bad file gives no tasks and one error. A plain folder (non-recursive) or a
// single file has no splits: its tasks get split "" and only All is accepted (a
// training or evaluation split there is an InputError). A training/evaluation folder
// needs the split asked for (All takes whichever of the two exist). `loader` reads a
// folder's files (sorted) into the set in their order; the default does it on the
// calling thread with LoadArcTaskFiles (app/sources/ parses on several threads).
using ArcFileLoader =
    std::function<void(const std::vector<std::filesystem::path>& files, const std::string& split, ArcTaskSet& set)>;
ArcTaskSet LoadArcTasks(const std::filesystem::path& where, ArcSplit split = ArcSplit::All,
                        const ArcFileLoader& loader = {});
// Appends files [begin, end) to `set` in order: a task each, or its error.
void LoadArcTaskFiles(const std::vector<std::filesystem::path>& files, size_t begin, size_t end,
                      const std::string& split, ArcTaskSet& set);

}  // namespace gpm
