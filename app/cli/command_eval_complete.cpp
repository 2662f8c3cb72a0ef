// `gpm eval loops | sweeping` and what `gpm eval sinusoid` shares with them
// (complete_cli.h); the stored sinusoid sweep is command_eval_sinusoid.cpp.
//
// Index: shared options, settings, models and table (complete_cli.h) | loops |
// sweeping | AddEvalCompleteCommands
#include "app/cli/command_eval_complete.h"
#include "app/cli/complete_cli.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/exit_codes.h"
#include "app/cli/server_options.h"
#include "app/cli/listed_models.h"
#include "app/cli/options.h"
#include "app/cli/interrupt.h"
#include "app/cli/progress_line.h"
#include "app/models/model_factory.h"
#include "tasks/complete/series_tasks.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"

namespace gpm {
namespace complete_cli {

void AddCommon(CLI::App* cmd, CommonOptions& o, int default_trials) {
    o.trials = default_trials;
    AddModelListOption(cmd, o.models)->capture_default_str();
    cmd->add_option("--trials", o.trials, "Samples per prompt")->capture_default_str()->check(CLI::Range(1, 1000));
    AddSeedOption(cmd, o.seed, "Seed of the first trial (trial i uses seed + i)");
    AddTemperatureOption(cmd, o.temperature);
    cmd->add_option("--separator", o.separator, "Between steps (\\n for a newline)")->capture_default_str();
    cmd->add_flag("--spaced-digits", o.spaced_digits, "LLMTime style: 123 written \"1 2 3\"");
    cmd->add_option("--fill", o.fill, "Malformed or missing steps: repeat the last value, leave a NaN gap, or cut")
        ->capture_default_str()
        ->check(CLI::IsMember({"repeat", "nan", "cut"}));
    cmd->add_option("--band", o.band, "Sakoe-Chiba band of DTW in steps (-1 = none)")->capture_default_str()->check(CLI::Range(-1, 1000000));
    AddBaseUrlOption(cmd, o.base_url);
    AddEndpointOption(cmd, o.endpoint);
    AddApiKeyEnvOption(cmd, o.api_key_env);
    AddServerOptions(cmd, o.server);
}

std::string SeparatorOf(const std::string& typed) {
    std::string sep;
    for (size_t i = 0; i < typed.size(); ++i) {
        if (typed[i] == '\\' && i + 1 < typed.size() && typed[i + 1] == 'n') {
            sep += '\n';
            ++i;
        } else {
            sep += typed[i];
        }
    }
    return sep;
}

CompletionSettings Settings(const CommonOptions& o, int dims) {
    CompletionSettings s;
    s.trials = o.trials;
    s.seed = o.seed;
    s.temperature = o.temperature;
    s.dtw.band = o.band;
    s.fill = *ParseFillPolicy(o.fill);
    s.format.step_separator = SeparatorOf(o.separator);
    if (dims > 1 && o.spaced_digits) s.format.dim_separator = ";";
    s.format.spaced_digits = o.spaced_digits;
    try {
        ValidateSeriesFormat(s.format, dims, "format");
    } catch (const InputError& e) {
        std::string what = e.what();
        const std::string prefix = "format.step_separator: ";
        if (what.rfind(prefix, 0) == 0) what = "--separator: " + what.substr(prefix.size());
        throw InputError(what);
    }
    return s;
}

std::vector<std::unique_ptr<Model>> Models(const CommonOptions& o) {
    std::vector<std::unique_ptr<Model>> models;
    for (ModelSpec& spec : ListedModelSpecs(o.models, o.base_url, o.endpoint, o.api_key_env, o.server)) {
        if (const std::string unreachable = ResolveServerKind(spec, "gpm eval"); !unreachable.empty())
            throw InputError("--base-url: " + unreachable);
        models.push_back(CreateModelOrThrow(spec));
    }
    return models;
}

void PrintHeader(const char* setting, bool versus_fit) {
    std::printf("%-18s %-16s %7s %9s %8s %9s %8s %8s %8s %7s%s\n", "model", setting, "trials", "DTW mean", "sd", "median",
                "min", "max", "invalid", "errors", versus_fit ? "  vs sinefit" : "");
}

void PrintRow(const std::string& model, const std::string& setting, const TrialSummary& s, double fit_median) {
    auto num = [](double v) {
        char b[32];
        if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.2f", v);
        else std::snprintf(b, sizeof b, "-");
        return std::string(b);
    };
    std::string versus;
    if (!std::isnan(fit_median)) {
        char b[32];
        if (std::isfinite(s.dtw.median) && std::isfinite(fit_median)) std::snprintf(b, sizeof b, "%+12.2f", s.dtw.median - fit_median);
        else std::snprintf(b, sizeof b, "%12s", "-");
        versus = b;
    }
    std::printf("%-18s %-16s %3d/%-3d %9s %8s %9s %8s %8s %7.1f%% %7d%s\n", model.c_str(), setting.c_str(), s.dtw.count,
                s.trials, num(s.dtw.mean).c_str(), num(s.dtw.sd).c_str(), num(s.dtw.median).c_str(), num(s.dtw.min).c_str(),
                num(s.dtw.max).c_str(), 100.0 * s.invalid_fraction, s.model_errors, versus.c_str());
}

int ExitFor(const std::vector<TrialSummary>& summaries) {
    for (const TrialSummary& s : summaries)
        if (s.trials > 0 && s.model_errors == s.trials) return kExitFailure;
    return kExitOk;
}

}  // namespace complete_cli

namespace {

using namespace complete_cli;

struct LoopsOptions {
    CommonOptions common;
    std::vector<std::string> styles = {"narrow", "medium", "wide"};
    bool quiet = false;
};

struct SweepingOptions {
    CommonOptions common;
    int demos = 30;
    std::vector<std::string> csv;
    double noise = 0.004, rate = 3.0;
    bool quiet = false;
};

// Counts the trials of the whole command, every model's, on the progress line: on a
// terminal, and every 5 s and at the end when piped (--quiet: none).
class TrialProgress {
public:
    TrialProgress(bool quiet, size_t total) : m_line(quiet, ProgressLine::Piped::EveryFiveSeconds), m_total(total) {}
    // Runs one task's trials, counting each as it ends; after a Ctrl+C none starts and
    // the one cut short is not counted (the caller prints no row for a cut task).
    std::vector<TrialResult> Run(const SeriesTask& task, Model& model, const CompletionSettings& s) {
        const auto interrupted = [] { return InterruptScope::Flag().load(); };
        return RunTrials(task, model, s, interrupted, [&](int) {
            if (interrupted()) return;
            ++m_done;
            m_line.Show(model.Name() + ": trial " + std::to_string(m_done) + " of " + std::to_string(m_total) + ", " +
                            Seconds() + " s",
                        m_done == m_total);
        });
    }
    // Before a table row: the row starts on a clean line.
    void Clear() { m_line.Clear(); }
    size_t Done() const { return m_done; }
    size_t Total() const { return m_total; }

private:
    std::string Seconds() const {
        char b[32];
        std::snprintf(b, sizeof b, "%.1f", m_line.Seconds());
        return b;
    }
    ProgressLine m_line;
    size_t m_total, m_done = 0;
};

// Runs every trial of every task for one model.
std::vector<TrialResult> RunAll(const std::vector<SeriesTask>& tasks, Model& model, const CompletionSettings& s,
                                TrialProgress& progress) {
    std::vector<TrialResult> all;
    for (const SeriesTask& task : tasks)
        for (TrialResult& t : progress.Run(task, model, s)) all.push_back(std::move(t));
    progress.Clear();
    return all;
}

// After a Ctrl+C: these tables are not stored, so what ran is said and nothing resumes.
int Cancelled(const char* command, const TrialProgress& progress) {
    std::printf("cancelled after %zu of %zu trials: the rows above are complete; %s results are not stored, "
                "so run the command again for the whole table\n",
                progress.Done(), progress.Total(), command);
    return kExitCancelled;
}

int RunLoops(const LoopsOptions& o) {
    try {
        const CompletionSettings settings = Settings(o.common, 2);
        std::vector<SeriesTask> tasks;
        for (const std::string& name : o.styles) {
            const LoopStyle style = *ParseLoopStyle(name);
            tasks.push_back(MakeLoopTask(LoopStyleParams(style), name));
        }
        auto models = Models(o.common);
        std::printf("whiteboard loops: 2 loops of context, 1 to draw, 5 Hz, values 0..300, %d trials, seed %llu\n",
                    settings.trials, o.common.seed);
        std::printf("DTW to the ground truth (lower is better; x-y steps, Euclidean cost)\n\n");
        PrintHeader("style");
        std::fflush(stdout);
        std::vector<TrialSummary> summaries;
        TrialProgress progress(o.quiet, models.size() * tasks.size() * static_cast<size_t>(settings.trials));
        std::atomic<Model*> running{nullptr};  // read by the interrupt's watcher thread
        InterruptScope interrupt("gpm eval loops", [&] {
            if (Model* m = running) m->Cancel();
        });
        for (auto& model : models)
            for (size_t i = 0; i < tasks.size(); ++i) {
                running = model.get();
                const TrialSummary s = Summarise(progress.Run(tasks[i], *model, settings));
                progress.Clear();
                if (InterruptScope::Flag().load()) return Cancelled("loops", progress);
                PrintRow(model->Name(), o.styles[i], s);
                std::fflush(stdout);
                summaries.push_back(s);
            }
        return ExitFor(summaries);
    } catch (const InputError& e) {
        std::fprintf(stderr, "gpm eval loops: %s\n", e.what());
        return kExitBadInput;
    }
}

int RunSweeping(const SweepingOptions& o) {
    try {
        const CompletionSettings settings = Settings(o.common, 7);
        std::vector<SeriesTask> tasks;
        const bool synthetic = o.csv.empty();
        if (synthetic) {
            SweepingParams p;
            p.seed = o.common.seed;
            p.noise = o.noise;
            p.rate_hz = o.rate;
            ValidateSweepingParams(p, "--");
            for (int i = 0; i < o.demos; ++i) {
                const SweepDemo demo = GenerateSyntheticSweep(p, i);
                tasks.push_back(MakeSweepTask(demo, BinSweep(demo)));
            }
        } else {
            for (const std::string& path : o.csv) {
                const SweepDemo demo = LoadSweepCsv(path, o.rate);
                tasks.push_back(MakeSweepTask(demo, BinSweep(demo)));
            }
        }
        auto models = Models(o.common);
        if (synthetic)
            std::printf("table sweeping: SYNTHETIC demonstrations (generated from seed %llu, not recorded on a robot)\n",
                        o.common.seed);
        else
            std::printf("table sweeping: %zu recorded demonstration%s from CSV\n", tasks.size(), tasks.size() == 1 ? "" : "s");
        std::printf("%zu demonstrations, 7-D pose binned to 0..100, first two thirds as context, %d trial%s each\n",
                    tasks.size(), settings.trials, settings.trials == 1 ? "" : "s");
        std::printf("DTW to the ground truth (lower is better), over every demonstration and trial\n\n");
        PrintHeader("demonstrations");
        std::fflush(stdout);
        std::vector<TrialSummary> summaries;
        TrialProgress progress(o.quiet, models.size() * tasks.size() * static_cast<size_t>(settings.trials));
        std::atomic<Model*> running{nullptr};  // read by the interrupt's watcher thread
        InterruptScope interrupt("gpm eval sweeping", [&] {
            if (Model* m = running) m->Cancel();
        });
        for (auto& model : models) {
            running = model.get();
            const TrialSummary s = Summarise(RunAll(tasks, *model, settings, progress));
            if (InterruptScope::Flag().load()) return Cancelled("sweeping", progress);
            PrintRow(model->Name(), synthetic ? "synthetic" : "csv", s);
            std::fflush(stdout);
            summaries.push_back(s);
        }
        return ExitFor(summaries);
    } catch (const InputError& e) {
        std::string what = e.what();
        if (what.rfind("--.", 0) == 0) what = "--" + what.substr(3);
        std::fprintf(stderr, "gpm eval sweeping: %s\n", what.c_str());
        return kExitBadInput;
    }
}

}  // namespace

void AddEvalCompleteCommands(CliRegistry& cli) {
    AddEvalSinusoidCommands(cli);

    auto loops = std::make_shared<LoopsOptions>();
    CLI::App* l = cli.eval->add_subcommand("loops", "Whiteboard loops: draw the third loop from two (DTW)");
    AddCommon(l, loops->common, 3);
    l->add_option("--style", loops->styles, "narrow, medium, wide; comma-separated")
        ->delimiter(',')
        ->capture_default_str()
        ->check(CLI::IsMember({"narrow", "medium", "wide"}));
    AddQuietFlag(l, loops->quiet);
    cli.OnRun(l, [loops] { return RunLoops(*loops); });

    auto sweeping = std::make_shared<SweepingOptions>();
    CLI::App* w = cli.eval->add_subcommand("sweeping", "Table sweeping (SYNTHETIC demonstrations unless --csv): DTW");
    AddCommon(w, sweeping->common, 1);
    w->add_option("--demos", sweeping->demos, "Synthetic demonstrations")->capture_default_str()->check(CLI::Range(1, 1000));
    w->add_option("--csv", sweeping->csv, "Recorded demonstrations instead: CSV files, one pose (x,y,z,qx,qy,qz,qw) a row")
        ->delimiter(',')
        ->check(CLI::ExistingFile);
    w->add_option("--noise", sweeping->noise, "Noise of the synthetic poses (m)")->capture_default_str()->check(CLI::Range(0.0, 1.0));
    w->add_option("--rate", sweeping->rate, "Poses per second")->capture_default_str()->check(CLI::Range(0.001, 1000.0));
    AddQuietFlag(w, sweeping->quiet);
    cli.OnRun(w, [sweeping] { return RunSweeping(*sweeping); });
}

}  // namespace gpm
