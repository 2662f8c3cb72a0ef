#pragma once
// The options that more than one `gpm` command takes, each declared here once with
// its help text and validation. A command asks for the ones it takes:
//
//   AddStoreOption(cmd, o->store);
//   AddModelOption(cmd, o->model)->capture_default_str();
//
// Each returns the CLI11 option, for what only that command adds (a default shown,
// excludes). Validators say what was expected, naming the value that was given.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/models/model_factory.h"
#include "render/backend.h"

namespace gpm {

// --version, on the commands whose help lists it.
void AddVersionFlag(CLI::App* cmd);

// The long names of the options given on the command line ("--model", ...).
std::vector<std::string> GivenOptions(const CLI::App& cmd);

// ---- models and servers ----
// One model: builtin:NAME or openai:MODEL.
CLI::Option* AddModelOption(CLI::App* cmd, std::string& model);
// Several, comma-separated; each checked as AddModelOption's.
CLI::Option* AddModelListOption(CLI::App* cmd, std::vector<std::string>& models);
// A built-in only (the window's models), e.g. for snapshot --predict.
CLI::Option* AddBuiltinModelOption(CLI::App* cmd, std::string& model, const std::string& help);
CLI::Option* AddBaseUrlOption(CLI::App* cmd, std::string& base_url);
CLI::Option* AddEndpointOption(CLI::App* cmd, std::string& endpoint);
CLI::Option* AddApiKeyEnvOption(CLI::App* cmd, std::string& variable);
CLI::Option* AddConcurrencyOption(CLI::App* cmd, int& concurrency);
CLI::Option* AddTemperatureOption(CLI::App* cmd, double& temperature);
// A whole number 0..2^64-1 (CLI11 alone would wrap "-1"); `help` says what it seeds.
CLI::Option* AddSeedOption(CLI::App* cmd, unsigned long long& seed, const std::string& help);

// --timeout SECONDS (one request attempt, default 60, at most 3600) and --retries N
// (attempts after the first, for transient failures only, default 2, at most 10): a
// server that never answers costs an item at most timeout x (1 + 2 x retries), the
// backoff waits included. Declared once here; AddServerOptions adds them.
void AddRequestLimitOptions(CLI::App* cmd, double& timeout_s, int& retries);

// ---- the experiment store and its runs ----
CLI::Option* AddStoreOption(CLI::App* cmd, std::string& store);
// --resume RUN|last; `help` says what is skipped.
CLI::Option* AddResumeOption(CLI::App* cmd, std::string& run, const std::string& help);
// --run RUN|last: a stored run to show (snapshot, export); `help` says what of it.
CLI::Option* AddStoredRunOption(CLI::App* cmd, std::string& run, const std::string& help);
// The positional RUN|last of `gpm runs`.
CLI::Option* AddRunArgument(CLI::App* cmd, std::string& run, const std::string& help);
CLI::Option* AddNoCacheFlag(CLI::App* cmd, bool& no_cache);
CLI::Option* AddQuietFlag(CLI::App* cmd, bool& quiet);

// ---- ARC tasks and prompts ----
CLI::Option* AddArcDirOption(CLI::App* cmd, std::string& arc_dir);
CLI::Option* AddSplitOption(CLI::App* cmd, std::string& split);
CLI::Option* AddPromptFormatOption(CLI::App* cmd, std::string& format);
CLI::Option* AddAlphabetOption(CLI::App* cmd, std::string& alphabet);

// ---- numbers ----
// A finite number above 0, at most `max`: "expected a number above 0 and at most 100,
// got 0". (CLI::PositiveNumber lets nan and inf through and prints DBL_MAX in full.)
CLI::Validator PositiveNumberUpTo(double max);

// ---- windows and images ----
// WxH, read with ParseSize after parsing.
CLI::Option* AddSizeOption(CLI::App* cmd, std::string& size, const std::string& help);
// "1280x800" -> {1280, 800}; nullopt if malformed or outside 64..8192.
std::optional<render::Size> ParseSize(const std::string& text);

}  // namespace gpm
