// ARC task files: validation of the JSON, loading of files and folders.
//
// Messages name the file, then the JSON path in the file's own 0-based indices
// (train[2].output, row 3, cell (1, 4) = rows[1][4]), so a user can find the spot
// with any JSON viewer.
#include "tasks/transform/arc_task.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <system_error>

#include "tasks/core/error.h"
#include "tasks/core/input_file.h"
#include "tasks/core/json_fields.h"
#include "tasks/core/json_read.h"

namespace gpm {

namespace {

using nlohmann::json;

std::string Range(int low, int high) { return std::to_string(low) + ".." + std::to_string(high); }

Grid ParseGrid(const json& value, const std::string& where) {
    if (!value.is_array()) throw InputError(where + ": expected an array of rows, got " + JsonTypeName(value));
    const int rows = static_cast<int>(value.size());
    if (rows < 1 || rows > kArcMaxSide) {
        throw InputError(where + ": " + std::to_string(rows) + " rows, expected " + Range(1, kArcMaxSide));
    }
    int cols = 0;
    Grid grid;
    for (int r = 0; r < rows; ++r) {
        const json& row = value[static_cast<size_t>(r)];
        const std::string row_name = where + ": row " + std::to_string(r);
        if (!row.is_array()) throw InputError(row_name + ": expected an array of cells, got " + JsonTypeName(row));
        const int n = static_cast<int>(row.size());
        if (r == 0) {
            if (n < 1 || n > kArcMaxSide) {
                throw InputError(row_name + " has " + std::to_string(n) + " cells, expected " +
                                 Range(1, kArcMaxSide));
            }
            cols = n;
            grid = Grid(rows, cols);
        } else if (n != cols) {
            throw InputError(row_name + " has " + std::to_string(n) + " cells, expected " + std::to_string(cols));
        }
        for (int c = 0; c < cols; ++c) {
            const json& cell = row[static_cast<size_t>(c)];
            // Integral JSON numbers only: 3.0 and "3" are not colours in the ARC format.
            const bool integer = cell.is_number_integer();
            const long long v = integer ? cell.get<long long>() : -1;
            if (!integer || v < 0 || v > 9) {
                throw InputError(where + ": cell (" + std::to_string(r) + ", " + std::to_string(c) + ") is " +
                                 JsonExcerpt(cell) + ", expected " +
                                 Range(0, 9));
            }
            grid.At(r, c) = static_cast<std::uint8_t>(v);
        }
    }
    return grid;
}

std::vector<ArcPair> ParsePairs(const json& root, const char* key, bool output_required, const std::string& label) {
    const auto it = root.find(key);
    if (it == root.end()) throw InputError(label + ": missing \"" + key + "\"");
    if (!it->is_array()) throw InputError(label + ": \"" + key + "\" must be an array of pairs");
    if (it->empty()) throw InputError(label + ": \"" + key + "\" has no pairs, expected at least 1");
    std::vector<ArcPair> pairs;
    pairs.reserve(it->size());
    for (size_t i = 0; i < it->size(); ++i) {
        const json& item = (*it)[i];
        const std::string where = label + ": " + key + "[" + std::to_string(i) + "]";
        if (!item.is_object()) {
            throw InputError(where + ": expected an object with \"input\"" +
                             (output_required ? " and \"output\"" : "") + ", got " + JsonTypeName(item));
        }
        ArcPair pair;
        const auto input = item.find("input");
        if (input == item.end()) throw InputError(where + ": missing \"input\"");
        pair.input = ParseGrid(*input, where + ".input");
        const auto output = item.find("output");
        // A test output of null means the same as none: the answer is not known.
        if (output != item.end() && !(output->is_null() && !output_required)) {
            pair.output = ParseGrid(*output, where + ".output");
        } else if (output_required) {
            throw InputError(where + ": missing \"output\"");
        }
        pairs.push_back(std::move(pair));
    }
    return pairs;
}

bool HasJsonExtension(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".json";
}

// The *.json regular files directly in `folder`, sorted by name so that loading and
// error lists do not depend on the file system's order.
std::vector<std::filesystem::path> ListJsonFiles(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code type_ec;
        if (it->is_regular_file(type_ec) && HasJsonExtension(it->path())) files.push_back(it->path());
    }
    if (ec) throw InputError(folder.string() + ": cannot list: " + ec.message());
    std::sort(files.begin(), files.end());
    return files;
}

bool IsFolder(const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_directory(p, ec);
}

}  // namespace

ArcTask ParseArcTask(std::string_view json_text, const std::string& label) {
    const json root = ReadJson(json_text, label, {.max_bytes = kArcMaxFileBytes, .what = "a task file"});
    if (!root.is_object()) {
        throw InputError(label + ": expected an object with \"train\" and \"test\", got " + JsonTypeName(root));
    }
    ArcTask task;
    task.train = ParsePairs(root, "train", true, label);
    task.test = ParsePairs(root, "test", false, label);
    return task;
}

ArcTask LoadArcTaskFile(const std::filesystem::path& file) {
    const std::string label = file.string();
    ArcTask task = ParseArcTask(ReadInputFile(file, kArcMaxFileBytes, "a task file"), label);
    task.id = file.stem().string();
    task.path = label;
    return task;
}

void LoadArcTaskFiles(const std::vector<std::filesystem::path>& files, size_t begin, size_t end,
                      const std::string& split, ArcTaskSet& set) {
    for (size_t i = begin; i < end && i < files.size(); ++i) {
        try {
            ArcTask task = LoadArcTaskFile(files[i]);
            task.split = split;
            set.tasks.push_back(std::move(task));
        } catch (const InputError& e) {
            set.errors.emplace_back(e.what());
        }
    }
}

std::optional<ArcSplit> ParseArcSplit(std::string_view name) {
    if (name == "training") return ArcSplit::Training;
    if (name == "evaluation") return ArcSplit::Evaluation;
    if (name == "all") return ArcSplit::All;
    return std::nullopt;
}

ArcTaskSet LoadArcTasks(const std::filesystem::path& where, ArcSplit split, const ArcFileLoader& loader) {
    const ArcFileLoader load = loader ? loader : [](const auto& files, const std::string& name, ArcTaskSet& set) {
        LoadArcTaskFiles(files, 0, files.size(), name, set);
    };
    const std::string label = where.string();
    const std::string problem = IsFolder(where) ? "" : PathProblem(where);
    if (problem == "no such file") throw InputError(label + ": no such file or folder");
    // A symlink loop or an unreadable parent is not "missing": say what it is.
    if (!problem.empty() && problem != "not a regular file") throw InputError(label + ": " + problem);

    const char* const split_name = split == ArcSplit::Training ? "training" : "evaluation";
    ArcTaskSet set;
    if (!IsFolder(where)) {
        if (split != ArcSplit::All)
            throw InputError(label + ": a single task file has no " + split_name + " split (ask for all)");
        // A single file: a bad one is reported like any other, so every caller handles
        // one kind of result.
        try {
            set.tasks.push_back(LoadArcTaskFile(where));
        } catch (const InputError& e) {
            set.errors.emplace_back(e.what());
        }
        return set;
    }

    const bool has_training = IsFolder(where / "training");
    const bool has_evaluation = IsFolder(where / "evaluation");
    if (has_training || has_evaluation) {
        const auto load_split = [&](const char* name, bool present) {
            if (!present) throw InputError(label + ": no " + name + "/ folder");
            const auto files = ListJsonFiles(where / name);
            if (files.empty()) throw InputError((where / name).string() + ": no .json task files in this folder");
            load(files, name, set);
        };
        if (split == ArcSplit::All) {
            // Either half alone is still a usable corpus.
            if (has_training) load_split("training", true);
            if (has_evaluation) load_split("evaluation", true);
        } else if (split == ArcSplit::Training) {
            load_split("training", has_training);
        } else {
            load_split("evaluation", has_evaluation);
        }
    } else {
        // Silently loading everything for "training" would mislabel the results.
        if (split != ArcSplit::All)
            throw InputError(label + ": no " + split_name + "/ folder here, only task files (ask for all)");
        const auto files = ListJsonFiles(where);
        if (files.empty()) throw InputError(label + ": no .json task files in this folder");
        load(files, "", set);
    }
    std::sort(set.tasks.begin(), set.tasks.end(), [](const ArcTask& a, const ArcTask& b) {
        return a.split != b.split ? a.split < b.split : a.id < b.id;
    });
    return set;
}

std::string ArcTaskJson(const ArcTask& task) {
    auto rows = [](const Grid& g) {
        json out = json::array();
        for (int r = 0; r < g.rows; ++r) {
            json row = json::array();
            for (int c = 0; c < g.cols; ++c) row.push_back(static_cast<int>(g.At(r, c)));
            out.push_back(std::move(row));
        }
        return out;
    };
    auto pairs = [&](const std::vector<ArcPair>& list) {
        json out = json::array();
        for (const ArcPair& p : list) {
            json pair = {{"input", rows(p.input)}};
            if (p.output) pair["output"] = rows(*p.output);
            out.push_back(std::move(pair));
        }
        return out;
    };
    return json{{"train", pairs(task.train)}, {"test", pairs(task.test)}}.dump();
}

}  // namespace gpm
