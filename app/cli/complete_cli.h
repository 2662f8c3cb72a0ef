#pragma once
// What `gpm eval sinusoid | loops | sweeping` share (command_eval_complete.cpp
// defines them; the stored sinusoid sweep is command_eval_sinusoid.cpp): the common
// options, the settings and models made from them, and the table's header and rows.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli/server_options.h"
#include "tasks/complete/completion_run.h"
#include "tasks/model/model.h"

namespace gpm::complete_cli {

struct CommonOptions {
    std::vector<std::string> models = {"builtin:sinefit"};
    int trials = 11;
    unsigned long long seed = 0;
    double temperature = 0.0;
    std::string separator = ",";
    bool spaced_digits = false;
    std::string fill = "repeat";
    int band = -1;
    std::string base_url, endpoint = "completions", api_key_env = "OPENAI_API_KEY";
    ServerOptions server;  // --server, --timeout, --retries
};

void AddCommon(CLI::App* cmd, CommonOptions& o, int default_trials);
// "\n" typed as backslash-n is a newline.
std::string SeparatorOf(const std::string& typed);
// Settings from the common options; throws InputError naming the option.
CompletionSettings Settings(const CommonOptions& o, int dims);
// Every model, created before any trial runs so a bad name stops the command at once.
std::vector<std::unique_ptr<Model>> Models(const CommonOptions& o);

void PrintHeader(const char* setting, bool versus_fit = false);
// `fit_median`: builtin:sinefit's median DTW on the same prompts, printed as the
// difference (NaN: no column).
void PrintRow(const std::string& model, const std::string& setting, const TrialSummary& s,
              double fit_median = std::numeric_limits<double>::quiet_NaN());
// A model whose every trial failed makes the command fail (exit 1): its numbers are
// not results.
int ExitFor(const std::vector<TrialSummary>& summaries);

}  // namespace gpm::complete_cli
