#include "app/cli.h"

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "app/app_state.h"
#include "app/cli_hooks.h"
#include "app/commands.h"
#include "app/commands_complete.h"
#include "app/commands_pcfg.h"
#include "app/commands_tokenize.h"
#include "app/version.h"
#include "tasks/model/builtin_models.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/prompt/grid_format.h"

namespace gpm {
namespace {

// CLI11 validators with messages that say what was expected.
const CLI::Validator kSizeValidator(
    [](std::string& value) -> std::string {
        return ParseSize(value) ? "" : "expected WxH such as 1280x800 (64..8192 each), got \"" + value + "\"";
    },
    "WxH");

const CLI::Validator kSplitValidator(
    [](std::string& value) -> std::string {
        return value == "training" || value == "evaluation" || value == "all"
                   ? ""
                   : "expected training, evaluation or all, got \"" + value + "\"";
    },
    "training|evaluation|all");

const CLI::Validator kFormatValidator(
    [](std::string& value) -> std::string {
        return FindGridFormat(value) ? "" : "expected one of " + GridFormatNames() + ", got \"" + value + "\"";
    },
    "FORMAT");

std::string ModelList() {
    std::string list;
    for (const auto& name : BuiltinModelNames()) list += (list.empty() ? "" : ", ") + name;
    return list;
}

const CLI::Validator kModelValidator(
    [](std::string& value) -> std::string {
        return CreateBuiltinModel(value) ? "" : "unknown model \"" + value + "\" (available: " + ModelList() + ")";
    },
    "MODEL");

// For `eval arc`: a built-in by name, or openai:MODEL for an OpenAI-compatible server.
const CLI::Validator kEvalModelValidator(
    [](std::string& value) -> std::string {
        if (CreateBuiltinModel(value)) return "";
        if (value.rfind("openai:", 0) == 0 && value.size() > 7) return "";
        return "unknown model \"" + value + "\" (built-ins: " + ModelList() + "; servers: openai:MODEL with --base-url)";
    },
    "builtin:NAME|openai:MODEL");

const CLI::Validator kEndpointValidator(
    [](std::string& value) -> std::string {
        return value == "completions" || value == "chat" ? "" : "expected completions or chat, got \"" + value + "\"";
    },
    "completions|chat");

const CLI::Validator kResumeValidator(
    [](std::string& value) -> std::string { return value.empty() ? "expected a run id or last" : ""; }, "RUN|last");

const CLI::Validator kViewValidator(
    [](std::string& value) -> std::string {
        for (const auto& name : ViewNames())
            if (value == name) return "";
        return "unknown view \"" + value + "\" (views: " + ViewNameList() + ")";
    },
    "VIEW");

}  // namespace

int RunCli(int argc, char** argv) {
    CLI::App app{"GPM Workbench: large language models as general pattern machines.\n"
                 "Without a subcommand, opens the workbench window."};
    app.set_version_flag("--version", std::string("gpm ") + ProgramVersion());
    app.require_subcommand(0, 1);
    app.fallthrough(false);

    GuiOptions gui;
    std::string gui_size;
    CLI::App* gui_cmd = app.add_subcommand("gui", "Open the workbench window (the default)");
    for (CLI::App* cmd : {static_cast<CLI::App*>(&app), gui_cmd}) {
        cmd->add_option("--scene", gui.scene, "Open this scene instead of the saved session")->check(CLI::ExistingFile);
        cmd->add_option("--arc-dir", gui.arc_dir, "ARC task file or folder (default: $GPM_ARC_DIR, else the demo tasks)");
        cmd->add_option("--split", gui.split, "Which split of an ARC folder")->check(kSplitValidator);
        cmd->add_flag("--fresh", gui.fresh, "Start from defaults, ignoring the saved session");
        cmd->add_option("--alphabet", gui.alphabet, "ARC alphabet: " + AlphabetSpecHelp());
        cmd->add_option("--size", gui_size, "Window size")->check(kSizeValidator);
    }
    gui_cmd->set_version_flag("--version", std::string("gpm ") + ProgramVersion());

    SnapshotOptions snap;
    std::string snap_size;
    CLI::App* snap_cmd = app.add_subcommand("snapshot", "Render a view offscreen to a PNG file");
    snap_cmd->set_version_flag("--version", std::string("gpm ") + ProgramVersion());
    auto* scene_opt = snap_cmd->add_option("--scene", snap.scene, "Scene file to render")->check(CLI::ExistingFile);
    auto* view_opt = snap_cmd->add_option("--view", snap.view, "View to render: " + ViewNameList())->check(kViewValidator);
    scene_opt->excludes(view_opt);
    snap_cmd->add_option("--task", snap.task, "Task id to show");
    snap_cmd->add_option("--test", snap.test_index, "Test input index (0-based)")->check(CLI::Range(0, 100));
    snap_cmd->add_option("--arc-dir", snap.arc_dir, "ARC task file or folder");
    snap_cmd->add_option("--split", snap.split, "Which split of an ARC folder")->check(kSplitValidator);
    snap_cmd->add_option("--format", snap.format, "Prompt format")->check(kFormatValidator);
    snap_cmd->add_option("--alphabet", snap.alphabet, "ARC alphabet: " + AlphabetSpecHelp());
    snap_cmd->add_option("--model", snap.model, "Model for --predict")->check(kModelValidator);
    snap_cmd->add_flag("--predict", snap.predict, "Run the model before rendering");
    snap_cmd->add_flag("--show-truth", snap.show_truth, "Show the expected answer");
    snap_cmd->add_flag("--timings", snap.timings, "Print how long each phase took");
    snap_cmd->add_option("--frames", snap.frames, "Frames to draw before the capture")->check(CLI::Range(1, 100));
    snap_cmd->add_option("--out", snap.out, "PNG file to write")->required();
    snap_cmd->add_option("--size", snap_size, "Image size (default: the scene's window, else 1280x800)")->check(kSizeValidator);

    std::string tour_out = "out/tour", tour_arc;
    CLI::App* tour_cmd = app.add_subcommand("tour", "Render every demo scene to PNG files");
    tour_cmd->set_version_flag("--version", std::string("gpm ") + ProgramVersion());
    tour_cmd->add_option("--out", tour_out, "Folder for the PNG files")->capture_default_str();
    tour_cmd->add_option("--arc-dir", tour_arc, "ARC tasks for the scenes (default: the demo tasks)");

    EvalArcOptions eval;
    CLI::App* eval_cmd = app.add_subcommand("eval", "Run a benchmark sweep");
    eval_cmd->set_version_flag("--version", std::string("gpm ") + ProgramVersion());
    eval_cmd->require_subcommand(1);
    CLI::App* eval_arc = eval_cmd->add_subcommand("arc", "Evaluate a model on ARC tasks");
    eval_arc->set_version_flag("--version", std::string("gpm ") + ProgramVersion());
    eval_arc->add_option("--arc-dir", eval.arc_dir, "ARC task file or folder (default: $GPM_ARC_DIR, else the demo tasks)");
    eval_arc->add_option("--split", eval.split, "training, evaluation or all")->capture_default_str()->check(kSplitValidator);
    eval_arc->add_option("--model", eval.model, "builtin:NAME or openai:MODEL")->capture_default_str()->check(kEvalModelValidator);
    eval_arc->add_option("--format", eval.format, "Prompt format")->capture_default_str()->check(kFormatValidator);
    auto* arc_alphabet = eval_arc->add_option("--alphabet", eval.alphabet, "Alphabet: " + AlphabetSpecHelp())->capture_default_str();
    eval_arc->add_option("--alphabets", eval.alphabets,
                         "random:N: one run per random alphabet random:SEED..SEED+N-1, then mean ± sd per split")
        ->excludes(arc_alphabet);
    eval_arc->add_option("--out", eval.out, "Per-task results as JSONL (default: eval-arc-SPLIT.jsonl)");
    eval_arc->add_option("--temperature", eval.temperature, "Sampling temperature")->capture_default_str()->check(CLI::Range(0.0, 2.0));
    eval_arc->add_option("--top-p", eval.top_p, "Nucleus sampling mass")->capture_default_str()->check(CLI::Range(0.0, 1.0));
    eval_arc->add_option("--max-tokens", eval.max_tokens, "Answer length limit (default: enough for a 30x30 grid)")->check(CLI::Range(1, 1000000));
    eval_arc->add_option("--samples", eval.samples, "Completions per test input (the first is scored)")->capture_default_str()->check(CLI::Range(1, 128));
    eval_arc->add_option("--seed", eval.seed, "Seed for sampling models")->capture_default_str();
    eval_arc->add_option("--limit", eval.limit, "Evaluate only the first N tasks")->check(CLI::Range(1, 1000000));
    eval_arc->add_option("--base-url", eval.base_url, "Server for openai: models, e.g. http://127.0.0.1:8080/v1");
    eval_arc->add_option("--api-key-env", eval.api_key_env, "Environment variable holding the API key")->capture_default_str();
    eval_arc->add_option("--endpoint", eval.endpoint, "completions or chat")->capture_default_str()->check(kEndpointValidator);
    eval_arc->add_option("--concurrency", eval.concurrency, "Requests in flight (default: 1 for built-ins, 8 for servers)")->check(CLI::Range(1, 256));
    eval_arc->add_option("--resume", eval.resume, "Continue run RUN (or the last one), skipping its stored items")->check(kResumeValidator);
    eval_arc->add_flag("--no-cache", eval.no_cache, "Neither read nor write the completion cache");
    eval_arc->add_flag("--constrain", eval.constrain,
                       "Ask the server to answer only with a well-formed grid (a regex; vLLM; others say if they cannot)");
    eval_arc->add_option("--logprobs", eval.logprobs, "Top-k logprobs per answer token to ask for and store")
        ->check(CLI::Range(0, 20));
    eval_arc->add_option("--context", eval.context,
                         "Context length: prompts leaving fewer than --reserve tokens are reported as over context, not sent")
        ->check(CLI::Range(1, 100000000));
    eval_arc->add_option("--reserve", eval.reserve, "Tokens left for the answer under --context")
        ->capture_default_str()
        ->check(CLI::Range(0, 100000000));
    eval_arc->add_option("--encoding", eval.encoding, "Encoding that counts tokens for --context")->capture_default_str();
    eval_arc->add_option("--tokenizer", eval.tokenizer, "Tokenizer file that counts tokens for --context")
        ->check(CLI::ExistingFile);
    eval_arc->add_option("--store", eval.store, "Experiment store (default: $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite)");
    eval_arc->add_flag("--quiet", eval.quiet, "No progress line");

    RunsOptions runs;
    CLI::App* runs_cmd = app.add_subcommand("runs", "List, export and delete the runs in the experiment store");
    runs_cmd->set_version_flag("--version", std::string("gpm ") + ProgramVersion());
    runs_cmd->require_subcommand(1);
    CLI::App* runs_list = runs_cmd->add_subcommand("list", "One line per run, newest first");
    runs_list->add_option("--store", runs.store, "Experiment store (default: $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite)");
    runs_list->add_option("--limit", runs.limit, "Only the newest N runs")->check(CLI::Range(1, 1000000));
    CLI::App* runs_export = runs_cmd->add_subcommand("export", "Every stored item of a run, as JSONL or CSV");
    runs_export->add_option("run", runs.run, "Run id, or last")->required()->check(kResumeValidator);
    runs_export->add_option("--format", runs.format, "jsonl or csv")->capture_default_str()->check(CLI::IsMember({"jsonl", "csv"}));
    runs_export->add_option("--out", runs.out, "File to write (default: standard output)");
    runs_export->add_option("--store", runs.store, "Experiment store (default: $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite)");
    CLI::App* runs_delete = runs_cmd->add_subcommand("delete", "Remove a run and its results (the cache keeps its answers)");
    runs_delete->add_option("run", runs.run, "Run id")->required()->check(kResumeValidator);
    runs_delete->add_option("--store", runs.store, "Experiment store (default: $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite)");

    // Command families that register themselves (app/cli_hooks.h).
    CliHooks hooks{app, *eval_cmd, {}};
    AddCompleteCommands(hooks);
    AddPcfgCommands(hooks);
    AddTokenizeCommands(hooks);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, whatever CLI11 would say, and exit 2.
        std::string what = e.what();
        for (char& c : what)
            if (c == '\n') c = ' ';
        std::fprintf(stderr, "gpm: %s (see gpm --help)\n", what.c_str());
        return kExitBadInput;
    }

    if (*snap_cmd) {
        if (snap.scene.empty() && snap.view.empty()) {
            std::fprintf(stderr, "gpm snapshot: give --scene FILE or --view NAME\n");
            return kExitBadInput;
        }
        if (!snap_size.empty()) snap.size = ParseSize(snap_size);
        return RunSnapshot(snap);
    }
    if (*tour_cmd) return RunTour(tour_out, tour_arc);
    for (const auto& [command, run] : hooks.runners)
        if (command->parsed()) return run();
    if (*eval_arc) {
        for (const CLI::Option* option : eval_arc->get_options())
            if (option->count() > 0 && !option->get_lnames().empty()) eval.given.push_back("--" + option->get_lnames().front());
        return RunEvalArc(eval);
    }
    if (*runs_list) return RunRunsList(runs);
    if (*runs_export) return RunRunsExport(runs);
    if (*runs_delete) return RunRunsDelete(runs);
    if (!gui_size.empty()) gui.size = ParseSize(gui_size);
    return RunGui(gui);
}

std::optional<render::Size> ParseSize(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return std::nullopt;
    if (w < 64 || h < 64 || w > 8192 || h > 8192) return std::nullopt;
    return render::Size{w, h};
}

}  // namespace gpm
