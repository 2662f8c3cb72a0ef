// `gpm eval cartpole|grid|marker` (see command_eval_improve.h).
#include "app/cli/command_eval_improve.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/cli/exit_codes.h"
#include "app/cli/server_options.h"
#include "app/models/llm/openai_protocol.h"
#include "tasks/model/builtin_models.h"
#include "app/cli/interrupt.h"
#include "app/cli/open_store.h"
#include "app/cli/options.h"
#include "app/cli/output_guard.h"
#include "app/cli/progress_line.h"
#include "app/models/model_factory.h"
#include "app/snapshot.h"
#include "app/store/experiment_store.h"
#include "app/sweep/arc_sweep.h"
#include "app/sweep/improve_run.h"
#include "render/png.h"
#include "tasks/core/error.h"

namespace gpm {
namespace {

struct ImproveCliOptions {
    ImproveTask task = ImproveTask::CartPole;
    std::string model = "builtin:nearest";
    int episodes = -1, random_episodes = -1, trials = 1, budget = kPaperTokenBudget;
    unsigned long long seed = 0;
    std::vector<std::string> orders = {"ascending"};
    bool no_rewards = false, compare = false;
    double temperature = 0.0;
    std::string base_url, endpoint = "completions", api_key_env = "OPENAI_API_KEY";
    ServerOptions server;  // --server, --timeout, --retries
    int concurrency = 0;
    std::string store, resume, plot;
    bool quiet = false;
    std::vector<std::string> given;
};

bool Given(const ImproveCliOptions& o, const char* option) {
    for (const std::string& g : o.given)
        if (g == option) return true;
    return false;
}

std::string Command(const ImproveCliOptions& o) { return std::string("gpm eval ") + ImproveTaskName(o.task); }

// The conditions to run: (ordering, labels) pairs.
std::vector<std::pair<BufferOrder, bool>> Conditions(const ImproveCliOptions& o) {
    if (o.compare) {
        if (Given(o, "--order") || o.no_rewards) throw InputError("--compare runs the paper's conditions: leave out --order and --no-rewards");
        return {{BufferOrder::Ascending, true}, {BufferOrder::Random, true}, {BufferOrder::Ascending, false}};
    }
    std::vector<std::pair<BufferOrder, bool>> out;
    for (const std::string& name : o.orders) {
        const std::optional<BufferOrder> order = ParseBufferOrder(name);
        if (!order || *order == BufferOrder::Manual)
            throw InputError("--order: expected ascending, descending, random or collected, got \"" + name + "\"");
        out.emplace_back(*order, !o.no_rewards);
    }
    if (out.empty()) throw InputError("--order: expected at least one ordering");
    return out;
}

// Runs (or resumes) one stored run to its end or Ctrl+C; prints "run: ID" and the table.
int RunOne(ImproveRun& run, std::vector<ResultRecord> stored, const ImproveCliOptions& o, ExperimentStore& store,
           std::vector<ImproveRunSummary>& summaries) {
    std::printf("run: %s\n", run.run.id.c_str());
    std::fflush(stdout);
    ModelSpec spec = run.spec.model;
    spec.api_key_env = o.api_key_env;
    if (o.concurrency > 0) spec.concurrency = o.concurrency;
    ApplyServerOptions(o.server, spec);
    std::string error;
    if (const std::string unreachable = ResolveServerKind(spec, Command(o)); !unreachable.empty()) {
        if (stored.empty()) store.SetRunStatus(run.run.id, kRunCancelled);
        std::fprintf(stderr, "%s: %s\n", Command(o).c_str(), unreachable.c_str());
        return kExitServerLost;
    }
    auto chain = SweepModelChain::Create(spec, store, CachePolicy::Auto, &error);
    if (!chain) {
        if (stored.empty()) store.SetRunStatus(run.run.id, kRunCancelled);
        throw InputError("--model: " + error);
    }
    ImproveControl control;
    control.concurrency = o.concurrency;
    control.cancel = &InterruptScope::Flag();
    ProgressLine progress(o.quiet, ProgressLine::Piped::EveryFiveSeconds);
    control.on_episode = [&](const ImproveEpisodeEvent& e) {
        progress.Show(std::string(ImproveTaskName(run.spec.environment)) + " run " + run.run.id + ": episode " +
                          std::to_string(e.progress->done) + " of " + std::to_string(e.progress->total) + ", return " +
                          std::to_string(e.episode->ret),
                      e.progress->done >= e.progress->total);
    };
    std::string status;
    try {
        InterruptScope interrupt(Command(o), [&] { chain->Base().Cancel(); });
        status = RunImproveTrials(run, chain->Get(), &store, control, stored);
    } catch (const InputError&) {
        progress.Clear();
        throw;
    } catch (const std::exception& e) {
        progress.Clear();
        std::fprintf(stderr, "%s: %s\n", Command(o).c_str(), e.what());
        return kExitFailure;
    }
    progress.Clear();
    const std::vector<ResultRecord> results = store.Results(run.run.id);
    summaries.push_back(SummarizeImproveRun(run, results));
    std::printf("%s", FormatImproveSummary(summaries.back()).c_str());
    std::printf("stored: run %s (%s, %zu of %d episodes) in %s\n", run.run.id.c_str(), status.c_str(), results.size(),
                run.Total(), store.Path().c_str());
    std::fflush(stdout);
    if (status == kRunCancelled) {
        std::printf("cancelled; go on with: %s --resume %s%s%s\n", Command(o).c_str(), run.run.id.c_str(),
                    o.store.empty() ? "" : " --store ", o.store.c_str());
        return kExitCancelled;
    }
    return kExitOk;
}

// The view of run `id`, rendered as `gpm snapshot` renders a scene.
int WritePlot(const ImproveCliOptions& o, const std::string& store_path, const std::string& id) {
    setenv("GPM_STORE", store_path.c_str(), 1);  // the view reads the run from this store
    AppState state;
    state.view = ImproveTaskName(o.task);
    state.views[state.view] = nlohmann::json{{"stored_run", id}};
    try {
        const render::Image image = RenderSceneOffscreen(state, "");
        std::string error;
        if (!render::WritePng(o.plot, image, &error)) {
            std::fprintf(stderr, "%s: --plot: %s\n", Command(o).c_str(), error.c_str());
            return kExitFailure;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: --plot: %s\n", Command(o).c_str(), e.what());
        return kExitFailure;
    }
    std::printf("plot: %s\n", o.plot.c_str());
    return kExitOk;
}

int RunEvalImprove(const ImproveCliOptions& o) {
    const std::string command = Command(o);
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    try {
        if (!o.plot.empty()) {
            namespace fs = std::filesystem;
            if (fs::path(o.plot).extension() != ".png") throw InputError("--plot: expected a FILE.png, got \"" + o.plot + "\"");
            if (const std::string conflict = OutputConflict("--plot", o.plot, {.store = store.Path()}); !conflict.empty())
                throw InputError(conflict);
        }
        std::vector<ImproveRunSummary> summaries;
        std::string last_id;
        int code = kExitOk;
        if (!o.resume.empty()) {
            for (const char* option : {"--model", "--episodes", "--random-episodes", "--trials", "--seed", "--order",
                                       "--no-rewards", "--budget", "--compare", "--temperature", "--base-url", "--endpoint"})
                if (Given(o, option)) throw InputError(std::string("--resume takes its settings from the run: leave out ") + option);
            const std::optional<RunRecord> record = store.FindRun(o.resume, kImproveFamily);
            if (!record)
                throw InputError(o.resume == "last" ? "--resume: no improve run in " + store.Path()
                                                    : "--resume: no improve run \"" + o.resume + "\" in " + store.Path());
            ImproveRun run = ReopenImproveRun(*record);
            if (run.spec.environment != o.task)
                throw InputError("--resume: run " + record->id + " is a " + ImproveTaskName(run.spec.environment) +
                                 " run: use gpm eval " + ImproveTaskName(run.spec.environment));
            last_id = run.run.id;
            code = RunOne(run, store.Results(record->id), o, store, summaries);
        } else {
            const auto conditions = Conditions(o);
            if (o.trials < 1 || o.trials > kImproveMaxTrials)
                throw InputError("--trials: expected 1.." + std::to_string(kImproveMaxTrials) + ", got " + std::to_string(o.trials));
            if (o.episodes < -1 || o.episodes > 100000) throw InputError("--episodes: expected 0..100000, got " + std::to_string(o.episodes));
            if (o.random_episodes < -1 || o.random_episodes > 100000)
                throw InputError("--random-episodes: expected 0..100000, got " + std::to_string(o.random_episodes));
            if (o.budget < 1) throw InputError("--budget: expected at least 1 token, got " + std::to_string(o.budget));
            ModelSpec model;
            model.name = o.model;
            model.base_url = o.base_url;
            model.endpoint = o.endpoint;
            model.api_key_env = o.api_key_env;
            if (o.concurrency > 0) model.concurrency = o.concurrency;
            ApplyServerOptions(o.server, model);
            if (const std::string unreachable = ResolveServerKind(model, Command(o)); !unreachable.empty()) {
                std::fprintf(stderr, "%s: %s\n", Command(o).c_str(), unreachable.c_str());
                return kExitServerLost;
            }
            // Every model step asks for one of the actions; say when the server cannot hold it to that.
            if (const auto kind = ParseServerKind(model.server); kind && !IsBuiltinModelName(model.name))
                if (const std::string problem = llm::ConstraintProblem(*kind, OutputConstraint{{"0", "1"}, "", ""});
                    !problem.empty())
                    std::fprintf(stderr, "%s: warning: the action constraint: %s (invalid answers are counted and "
                                 "replaced by random actions)\n", Command(o).c_str(), problem.c_str());
            const auto spec_of = [&](BufferOrder order, bool labels) {
                ImproveRunSpec spec;
                spec.environment = o.task;
                spec.model = model;
                spec.episodes = o.episodes;
                spec.random_episodes = o.random_episodes;
                spec.trials = o.trials;
                spec.seed = o.seed;
                spec.ordering = order;
                spec.reward_labels = labels;
                spec.token_budget = o.budget;
                spec.concurrency = o.concurrency;
                spec.params.temperature = o.temperature;
                spec.params.seed = o.seed;
                return spec;
            };
            for (const auto& [order, labels] : conditions) {
                const ImproveRunSpec spec = spec_of(order, labels);
                try {
                    PlanImproveRun(spec);
                } catch (const InputError& e) {
                    const std::string what = e.what();
                    // The spec's field names, as the options that set them.
                    if (what.rfind("settings.token_budget", 0) == 0) throw InputError("--budget: " + what);
                    if (what.rfind("episodes", 0) == 0 || what.rfind("settings.", 0) == 0) throw InputError("--episodes: " + what);
                    throw;
                }
            }
            for (const auto& [order, labels] : conditions) {
                ImproveRun run = CreateImproveRun(store, spec_of(order, labels));
                last_id = run.run.id;
                if (summaries.size() > 0) std::printf("\n");
                code = RunOne(run, {}, o, store, summaries);
                if (code != kExitOk) break;
            }
            if (code == kExitOk && summaries.size() > 1) {
                std::printf("\n%s", FormatImproveComparison(CompareImproveConditions(summaries)).c_str());
            }
        }
        std::fflush(stdout);
        if (code == kExitOk && !o.plot.empty() && !last_id.empty()) code = WritePlot(o, store.Path(), last_id);
        return code;
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
        return kExitBadInput;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
        return kExitFailure;
    }
}

void AddOne(CliRegistry& cli, ImproveTask task, const char* help) {
    auto o = std::make_shared<ImproveCliOptions>();
    o->task = task;
    CLI::App* cmd = cli.eval->add_subcommand(ImproveTaskName(task), help);
    AddModelOption(cmd, o->model)->capture_default_str();
    cmd->add_option("--episodes", o->episodes, "Model episodes per trial (-1 = the paper's: CartPole 100, Grid 50, Marker 1)")
        ->capture_default_str();
    cmd->add_option("--random-episodes", o->random_episodes,
                    "Random exploration episodes first (-1 = the task's: CartPole 100, Grid 20, Marker 0)")
        ->capture_default_str();
    cmd->add_option("--trials", o->trials, "Independent trials")->capture_default_str();
    AddSeedOption(cmd, o->seed, "Seed of the environments and the random policy");
    cmd->add_option("--order", o->orders,
                    "Context ordering: ascending, descending, random or collected; several, comma-separated, run one "
                    "after another and end with a comparison")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_flag("--no-rewards", o->no_rewards, "Leave the reward labels (\"NN: \") out of the prompts");
    cmd->add_flag("--compare", o->compare,
                  "Run the paper's three conditions (sorted, random order, no rewards) and compare them");
    cmd->add_option("--budget", o->budget, "Token budget of a prompt")->capture_default_str();
    AddTemperatureOption(cmd, o->temperature);
    AddBaseUrlOption(cmd, o->base_url);
    AddEndpointOption(cmd, o->endpoint);
    AddApiKeyEnvOption(cmd, o->api_key_env);
    AddConcurrencyOption(cmd, o->concurrency);
    AddServerOptions(cmd, o->server);
    AddStoreOption(cmd, o->store);
    AddResumeOption(cmd, o->resume, "Continue improve run RUN (or the last one) from its stored episodes");
    cmd->add_option("--plot", o->plot, "Render the view of the (last) run to FILE.png, headless");
    AddQuietFlag(cmd, o->quiet);
    cli.OnRun(cmd, [o, cmd] {
        o->given = GivenOptions(*cmd);
        return RunEvalImprove(*o);
    });
}

}  // namespace

void AddEvalImproveCommands(CliRegistry& cli) {
    AddOne(cli, ImproveTask::CartPole, "CartPole: online sequence improvement of pole balancing (returns per episode)");
    AddOne(cli, ImproveTask::Grid, "Grid: online sequence improvement of navigation to a goal on a 9 x 9 grid");
    AddOne(cli, ImproveTask::MarkerInCup, "Marker in Cup: trajectories improved towards a cup, by context ordering");
}

}  // namespace gpm
