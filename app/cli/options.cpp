#include "app/cli/options.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "app/models/model_factory.h"
#include "app/version.h"
#include "tasks/core/number_text.h"
#include "tasks/model/builtin_models.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/prompt/grid_format.h"

namespace gpm {
namespace {

std::string BuiltinList() {
    std::string list;
    for (const auto& name : BuiltinModelNames()) list += (list.empty() ? "" : ", ") + name;
    return list;
}

bool IsBuiltin(const std::string& name) { return IsBuiltinModelName(name) && CreateBuiltinModel(name); }

const CLI::Validator kModel(
    [](std::string& value) -> std::string {
        if (IsBuiltin(value)) return "";
        if (value.rfind("openai:", 0) == 0 && value.size() > 7) return "";
        return "unknown model \"" + value + "\" (built-ins: " + BuiltinList() + "; servers: openai:MODEL with --base-url)";
    },
    "builtin:NAME|openai:MODEL");

const CLI::Validator kBuiltinModel(
    [](std::string& value) -> std::string {
        return IsBuiltin(value) ? "" : "unknown model \"" + value + "\" (available: " + BuiltinList() + ")";
    },
    "MODEL");

const CLI::Validator kEndpoint(
    [](std::string& value) -> std::string {
        return value == "completions" || value == "chat" ? "" : "expected completions or chat, got \"" + value + "\"";
    },
    "completions|chat");

const CLI::Validator kSeed(
    [](std::string& value) -> std::string {
        const std::string problem = "expected a whole number 0..18446744073709551615, got \"" + value + "\"";
        if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos) return problem;
        try {
            (void)std::stoull(value);
        } catch (const std::out_of_range&) {
            return problem;
        }
        return "";
    },
    "SEED");

const CLI::Validator kRun([](std::string& value) -> std::string { return value.empty() ? "expected a run id or last" : ""; },
                          "RUN|last");

const CLI::Validator kSplit(
    [](std::string& value) -> std::string {
        return value == "training" || value == "evaluation" || value == "all"
                   ? ""
                   : "expected training, evaluation or all, got \"" + value + "\"";
    },
    "training|evaluation|all");

const CLI::Validator kPromptFormat(
    [](std::string& value) -> std::string {
        return FindGridFormat(value) ? "" : "expected one of " + GridFormatNames() + ", got \"" + value + "\"";
    },
    "FORMAT");

const CLI::Validator kSize(
    [](std::string& value) -> std::string {
        return ParseSize(value) ? "" : "expected WxH such as 1280x800 (64..8192 each), got \"" + value + "\"";
    },
    "WxH");

}  // namespace

CLI::Validator PositiveNumberUpTo(double max) {
    return CLI::Validator(
        [max](std::string& value) -> std::string {
            const std::string expected = "expected a number above 0 and at most " + Typed(max) + ", got " + value.substr(0, 40);
            double x = 0.0;
            if (!CLI::detail::lexical_cast(value, x) || !std::isfinite(x) || x <= 0.0 || x > max) return expected;
            return "";
        },
        "NUMBER");
}

void AddVersionFlag(CLI::App* cmd) { cmd->set_version_flag("--version", std::string("gpm ") + ProgramVersion()); }

std::vector<std::string> GivenOptions(const CLI::App& cmd) {
    std::vector<std::string> given;
    for (const CLI::Option* option : cmd.get_options())
        if (option->count() > 0 && !option->get_lnames().empty()) given.push_back("--" + option->get_lnames().front());
    return given;
}

CLI::Option* AddModelOption(CLI::App* cmd, std::string& model) {
    return cmd->add_option("--model", model, "builtin:NAME or openai:MODEL")->check(kModel);
}

CLI::Option* AddModelListOption(CLI::App* cmd, std::vector<std::string>& models) {
    return cmd->add_option("--model", models, "Model names, comma-separated (builtin:NAME, openai:MODEL)")
        ->delimiter(',')
        ->check(kModel);
}

CLI::Option* AddBuiltinModelOption(CLI::App* cmd, std::string& model, const std::string& help) {
    return cmd->add_option("--model", model, help)->check(kBuiltinModel);
}

CLI::Option* AddBaseUrlOption(CLI::App* cmd, std::string& base_url) {
    return cmd->add_option("--base-url", base_url, "Server for openai: models, e.g. http://127.0.0.1:8080/v1");
}

CLI::Option* AddEndpointOption(CLI::App* cmd, std::string& endpoint) {
    return cmd->add_option("--endpoint", endpoint, "completions or chat")->capture_default_str()->check(kEndpoint);
}

CLI::Option* AddApiKeyEnvOption(CLI::App* cmd, std::string& variable) {
    return cmd->add_option("--api-key-env", variable, "Environment variable holding the API key")->capture_default_str();
}

CLI::Option* AddConcurrencyOption(CLI::App* cmd, int& concurrency) {
    return cmd->add_option("--concurrency", concurrency, "Requests in flight (default: 1 for built-ins, 8 for servers)")
        ->check(CLI::Range(1, 256));
}

void AddRequestLimitOptions(CLI::App* cmd, double& timeout_s, int& retries) {
    cmd->add_option("--timeout", timeout_s, "Seconds one request attempt to a server may take")
        ->capture_default_str()
        ->check(PositiveNumberUpTo(kMaxRequestTimeoutS));
    cmd->add_option("--retries", retries,
                    "Attempts after the first, for transient failures only (connections, timeouts, 429, 5xx)")
        ->capture_default_str()
        ->check(CLI::Range(0, kMaxRetries));
}

CLI::Option* AddTemperatureOption(CLI::App* cmd, double& temperature) {
    return cmd->add_option("--temperature", temperature, "Sampling temperature")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 2.0));
}

CLI::Option* AddSeedOption(CLI::App* cmd, unsigned long long& seed, const std::string& help) {
    return cmd->add_option("--seed", seed, help)->capture_default_str()->check(kSeed);
}

CLI::Option* AddStoreOption(CLI::App* cmd, std::string& store) {
    return cmd->add_option("--store", store,
                           "Experiment store (default: $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite)");
}

CLI::Option* AddResumeOption(CLI::App* cmd, std::string& run, const std::string& help) {
    return cmd->add_option("--resume", run, help)->check(kRun);
}

CLI::Option* AddStoredRunOption(CLI::App* cmd, std::string& run, const std::string& help) {
    return cmd->add_option("--run", run, help)->check(kRun);
}

CLI::Option* AddRunArgument(CLI::App* cmd, std::string& run, const std::string& help) {
    return cmd->add_option("run", run, help)->required()->check(kRun);
}

CLI::Option* AddNoCacheFlag(CLI::App* cmd, bool& no_cache) {
    return cmd->add_flag("--no-cache", no_cache, "Neither read nor write the completion cache");
}

CLI::Option* AddQuietFlag(CLI::App* cmd, bool& quiet) { return cmd->add_flag("--quiet", quiet, "No progress line"); }

CLI::Option* AddArcDirOption(CLI::App* cmd, std::string& arc_dir) {
    return cmd->add_option("--arc-dir", arc_dir, "ARC task file or folder (default: $GPM_ARC_DIR, else the demo tasks)");
}

CLI::Option* AddSplitOption(CLI::App* cmd, std::string& split) {
    return cmd->add_option("--split", split, "Which split of an ARC folder")->check(kSplit);
}

CLI::Option* AddPromptFormatOption(CLI::App* cmd, std::string& format) {
    return cmd->add_option("--format", format, "Prompt format")->check(kPromptFormat);
}

CLI::Option* AddAlphabetOption(CLI::App* cmd, std::string& alphabet) {
    return cmd->add_option("--alphabet", alphabet, "Alphabet: " + AlphabetSpecHelp());
}

CLI::Option* AddSizeOption(CLI::App* cmd, std::string& size, const std::string& help) {
    return cmd->add_option("--size", size, help)->check(kSize);
}

std::optional<render::Size> ParseSize(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return std::nullopt;
    if (w < 64 || h < 64 || w > 8192 || h > 8192) return std::nullopt;
    return render::Size{w, h};
}

}  // namespace gpm
