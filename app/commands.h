#pragma once
// The subcommands behind the CLI, callable from tests. Each returns the exit code and
// prints its own messages.
#include <optional>
#include <string>
#include <vector>

#include "render/backend.h"

namespace gpm {

inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitCancelled = 130;

struct SnapshotOptions {
    std::string scene;   // a scene file, or
    std::string view;    // a view name ("arc") with the options below
    std::string task;
    std::optional<int> test_index;
    std::string arc_dir;
    std::string split;   // "" = the scene's or "all"
    std::string format;
    std::string alphabet;  // a spec (ParseAlphabetSpec): digits, paper, random:SEED, a file
    std::string model;
    bool predict = false;
    bool show_truth = false;
    std::optional<render::Size> size;
    std::string out;
    int frames = 3;  // the third frame is the first whose scrollbars fit their content
    bool timings = false;  // print how long each phase took
};
int RunSnapshot(const SnapshotOptions& options);

// Renders every scene in assets/scenes to `out_dir` and prints the folder.
int RunTour(const std::string& out_dir, const std::string& arc_dir);

struct EvalArcOptions {
    std::string arc_dir;
    std::string split = "all";
    std::string model = "builtin:identity";  // builtin:NAME or openai:MODEL
    std::string format = "listing";
    std::string alphabet = "digits";  // as SnapshotOptions::alphabet
    std::string alphabets;  // "random:N": one run per random alphabet random:(seed + i), then mean ± sd
    std::string out;  // JSONL; "" = eval-arc-<split>.jsonl in the current folder
    double temperature = 0.0;
    unsigned long long seed = 0;
    int limit = 0;    // 0 = every task
    bool quiet = false;
    double top_p = 1.0;
    int max_tokens = 0;  // 0 = enough for the largest ARC answer in the format
    int samples = 1;
    std::string base_url;                        // for openai:
    std::string api_key_env = "OPENAI_API_KEY";  // the variable's name; the key is never stored
    std::string endpoint = "completions";        // completions | chat
    int concurrency = 0;  // 0 = 1 for built-ins, 8 for servers
    std::string resume;   // a run id or "last": continue that run, skipping stored items
    bool no_cache = false;
    bool constrain = false;  // answers restricted to well-formed grids where the server can
    int logprobs = 0;        // top-k logprobs per token to ask for (0 = none)
    int context = 0;         // > 0: prompts that leave fewer than `reserve` tokens of it are not sent
    int reserve = 1000;
    std::string encoding = "p50k_base";  // counts the tokens for --context
    std::string tokenizer;               // or this tokenizer file
    std::string store;    // "" = $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite
    // Options given on the command line ("--model"); with --resume they must agree
    // with the stored run.
    std::vector<std::string> given;
};
int RunEvalArc(const EvalArcOptions& options);

// `gpm runs list` (newest first) and `gpm runs export RUN|last`.
struct RunsOptions {
    std::string store;            // as EvalArcOptions::store
    int limit = 0;                // list: the newest N; 0 = all
    std::string run = "last";     // export; delete
    std::string format = "jsonl"; // export: jsonl | csv
    std::string out;              // export: "" or "-" = stdout
};
int RunRunsList(const RunsOptions& options);
int RunRunsExport(const RunsOptions& options);
// `gpm runs delete RUN`: the run and its results (an id, never "last").
int RunRunsDelete(const RunsOptions& options);

struct GuiOptions {
    std::string scene;
    std::string arc_dir;
    std::string split;
    bool fresh = false;  // ignore the saved session
    std::string alphabet;  // as SnapshotOptions::alphabet
    std::optional<render::Size> size;
};
int RunGui(const GuiOptions& options);

// "1280x800" -> {1280, 800}; nullopt if malformed or outside 64..8192.
std::optional<render::Size> ParseSize(const std::string& text);

}  // namespace gpm
