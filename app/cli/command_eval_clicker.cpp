// `gpm eval clicker` (see command_eval_clicker.h).
#include "app/cli/command_eval_clicker.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/exit_codes.h"
#include "app/cli/server_options.h"
#include "app/cli/interrupt.h"
#include "app/cli/open_store.h"
#include "app/cli/options.h"
#include "app/cli/progress_line.h"
#include "app/models/model_factory.h"
#include "app/store/experiment_store.h"
#include "app/sweep/clicker_store.h"
#include "tasks/core/error.h"
#include "tasks/improve/clicker_rewarder.h"
#include "tasks/improve/clicker_run.h"
#include "tasks/model/builtin_models.h"

namespace gpm {
namespace {

constexpr const char* kCommand = "gpm eval clicker";
constexpr int kMaxEpisodes = 10000;

struct ClickerCliOptions {
    std::string model = "builtin:clicker-nearest";
    int episodes = 10;
    std::string rewarder = "block-to-target";
    unsigned long long seed = 0;
    double step_seconds = 2.0;
    std::string base_url, endpoint = "completions", api_key_env = "OPENAI_API_KEY";
    ServerOptions server;  // --server, --timeout, --retries
    std::string store;
    std::string resume;
    bool quiet = false;
    std::vector<std::string> given;
};

bool Given(const ClickerCliOptions& o, const char* option) {
    return std::find(o.given.begin(), o.given.end(), option) != o.given.end();
}

std::vector<int> RewardsPerEpisode(const ClickerLoop& loop) {
    std::vector<int> rewards(loop.EpisodeEndDistances().size(), 0);
    for (const ClickerTuple& t : loop.Tuples())
        if (t.episode >= 0 && static_cast<std::size_t>(t.episode) < rewards.size()) rewards[static_cast<std::size_t>(t.episode)] += t.reward;
    return rewards;
}

void PrintEpisode(const ClickerLoop& loop, int e, const std::vector<int>& rewards) {
    const ClickerLoopConfig& c = loop.Config();
    std::printf("%7d  %-7s  %15.2f  %4d/%d\n", e + 1, e < c.explore_episodes ? "explore" : "model",
                loop.EpisodeEndDistances()[static_cast<std::size_t>(e)], rewards[static_cast<std::size_t>(e)],
                loop.StepsPerEpisode());
}

double Mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
    double sum = 0;
    for (std::size_t i = from; i < to; ++i) sum += v[i];
    return to > from ? sum / static_cast<double>(to - from) : 0.0;
}

int RunEvalClicker(const ClickerCliOptions& o) {
    if (o.episodes < 1 || o.episodes > kMaxEpisodes) {
        std::fprintf(stderr, "%s: --episodes: expected a whole number 1..%d, got %d\n", kCommand, kMaxEpisodes, o.episodes);
        return kExitBadInput;
    }
    // Checked before the store is touched: a typo leaves no run behind.
    try {
        if (o.resume.empty()) (void)ParseClickerRewarder(o.rewarder);
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: --%s\n", kCommand, e.what());
        return kExitBadInput;
    }
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, kCommand);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    try {
        ClickerStoredRun run;
        std::vector<ClickerTuple> stored;
        if (!o.resume.empty()) {
            for (const char* option : {"--model", "--rewarder", "--seed", "--step-seconds", "--base-url", "--endpoint"})
                if (Given(o, option))
                    throw InputError(std::string("--resume takes its settings from the run: leave out ") + option);
            const std::optional<RunRecord> record = store.FindRun(o.resume, kClickerFamily);
            if (!record)
                throw InputError(o.resume == "last" ? "--resume: no clicker run in " + store.Path()
                                                    : "--resume: no run \"" + o.resume + "\" in " + store.Path());
            run = ReopenClickerRun(*record);
            if (run.spec.rewarder == kClickerPerson)
                throw InputError("--resume: run " + record->id + " was trained by a person in the window; reopen it there");
            stored = StoredClickerTuples(store.Results(record->id));
        } else {
            ClickerRunSpec spec;
            spec.config.seed = o.seed;
            spec.config.scene.seed = o.seed;
            spec.config.step_seconds = o.step_seconds;
            spec.model = o.model;
            spec.server = IsBuiltinModelName(o.model) ? "builtin" : o.base_url;
            spec.rewarder = o.rewarder;
            spec.episodes = o.episodes;
            if (!(o.step_seconds >= 0.25 && o.step_seconds <= 10.0))
                throw InputError("--step-seconds: expected 0.25..10 seconds, got " + std::to_string(o.step_seconds));
            ValidateClickerLoopConfig(spec.config);
            ModelSpec probe;
            probe.name = o.model;
            probe.base_url = o.base_url;
            probe.endpoint = o.endpoint;
            probe.api_key_env = o.api_key_env;
            ApplyServerOptions(o.server, probe);
            std::string error;
            if (!CreateModel(probe, &error)) throw InputError("--model: " + error);
            run = CreateClickerRun(store, spec);
        }
        const ClickerRunSpec& spec = run.spec;
        ModelSpec model_spec;
        model_spec.name = spec.model;
        model_spec.base_url = spec.server == "builtin" ? "" : spec.server;
        model_spec.endpoint = o.endpoint;
        model_spec.api_key_env = o.api_key_env;
        ApplyServerOptions(o.server, model_spec);
        if (const std::string unreachable = ResolveServerKind(model_spec, kCommand); !unreachable.empty()) {
            std::fprintf(stderr, "%s: %s\n", kCommand, unreachable.c_str());
            return kExitServerLost;
        }
        std::string error;
        std::unique_ptr<Model> model = CreateModel(model_spec, &error);
        if (!model) throw InputError("--model: " + error);

        std::printf("run: %s\n", run.run.id.c_str());
        const ClickerLoopConfig& c = spec.config;
        const int target = Given(o, "--episodes") || o.resume.empty() ? o.episodes : std::max(spec.episodes, 1);
        ClickerLoop loop = stored.empty() ? ClickerLoop(c) : ClickerLoop::Rebuild(c, stored);
        std::printf("clicker training: %s, rewarder %s, seed %llu, %d episodes of %g s (%d steps of %g s), the first %d "
                    "exploring at random\n",
                    spec.model.c_str(), spec.rewarder.c_str(), static_cast<unsigned long long>(c.seed), target,
                    c.episode_seconds, loop.StepsPerEpisode(), c.step_seconds, c.explore_episodes);
        if (!stored.empty()) std::printf("resumed after %zu stored tuples\n", stored.size());
        std::printf("episode  actions  block-to-target  rewards\n");
        std::fflush(stdout);

        // The first Ctrl+C cancels the step in flight (its request and retries, within
        // a second) and takes no further step; the tuples of the finished steps are
        // stored, a resume asks that step again.
        const ClickerDriver driver{model.get(), ParseClickerRewarder(spec.rewarder), nullptr,
                                   [] { return InterruptScope::Flag().load(); }};
        std::size_t stored_count = stored.size();
        std::size_t printed = 0;
        std::vector<int> rewards = RewardsPerEpisode(loop);
        for (; printed < loop.EpisodeEndDistances().size() && static_cast<int>(printed) < target; ++printed)
            PrintEpisode(loop, static_cast<int>(printed), rewards);
        ProgressLine progress(o.quiet, ProgressLine::Piped::EveryFiveSeconds);
        bool cancelled = false;
        {
            InterruptScope interrupt(kCommand, [&] { model->Cancel(); });
            while (static_cast<int>(loop.EpisodeEndDistances().size()) < target) {
                if (InterruptScope::Flag().load()) {
                    cancelled = true;
                    break;
                }
                RunClickerSteps(loop, driver, 1);
                StoreNewClickerTuples(store, run.run.id, loop, &stored_count);
                if (loop.EpisodeEndDistances().size() > printed) {
                    progress.Clear();
                    rewards = RewardsPerEpisode(loop);
                    for (; printed < loop.EpisodeEndDistances().size(); ++printed)
                        PrintEpisode(loop, static_cast<int>(printed), rewards);
                    std::fflush(stdout);
                }
                const std::size_t ended = loop.EpisodeEndDistances().size();
                if (static_cast<int>(ended) < target)
                    progress.Show("episode " + std::to_string(ended + 1) + " of " + std::to_string(target) +
                                  ", step " + std::to_string(loop.StepsTaken()));
            }
        }
        if (!cancelled)
            progress.Show(std::to_string(target) + " of " + std::to_string(target) + " episodes, " +
                              std::to_string(loop.StepsTaken()) + " steps",
                          true);
        progress.Clear();
        const std::vector<double>& d = loop.EpisodeEndDistances();
        const std::size_t explore = std::min(d.size(), static_cast<std::size_t>(std::max(0, c.explore_episodes)));
        if (explore > 0 && d.size() > explore)
            std::printf("mean block-to-target: exploring %.2f, model %.2f (%zu episodes)\n", Mean(d, 0, explore),
                        Mean(d, explore, d.size()), d.size() - explore);
        if (loop.InvalidAnswerCount() > 0)
            std::printf("invalid answers: %d (replaced by seeded random actions)\n", loop.InvalidAnswerCount());
        const std::string status = cancelled ? kRunCancelled : kRunFinished;
        store.SetRunStatus(run.run.id, status);
        std::printf("stored: run %s (%s, %zu tuples) in %s\n", run.run.id.c_str(), status.c_str(), loop.Tuples().size(),
                    store.Path().c_str());
        if (IsBuiltinModelName(spec.model)) std::printf("%s is a built-in baseline, not a language model.\n", spec.model.c_str());
        if (cancelled) {
            std::printf("cancelled; go on with: gpm eval clicker --resume %s%s%s\n", run.run.id.c_str(),
                        o.store.empty() ? "" : " --store ", o.store.c_str());
            return kExitCancelled;
        }
        return kExitOk;
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", kCommand, e.what());
        return kExitBadInput;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", kCommand, e.what());
        return kExitFailure;
    }
}

}  // namespace

void AddEvalClickerCommands(CliRegistry& cli) {
    auto o = std::make_shared<ClickerCliOptions>();
    CLI::App* cmd = cli.eval->add_subcommand(
        "clicker", "Clicker training with a scripted rewarder: the block's distance to the target per episode");
    AddModelOption(cmd, o->model)->capture_default_str();
    cmd->add_option("--episodes", o->episodes, "Episodes to run (in total, with --resume)")->capture_default_str();
    cmd->add_option("--rewarder", o->rewarder, "Who clicks: closer-to-block or block-to-target")->capture_default_str();
    AddSeedOption(cmd, o->seed, "Seed of the exploration, the fallbacks and the observation noise");
    cmd->add_option("--step-seconds", o->step_seconds, "Seconds of scene time a step lasts (0.25..10)")->capture_default_str();
    AddBaseUrlOption(cmd, o->base_url);
    AddEndpointOption(cmd, o->endpoint);
    AddApiKeyEnvOption(cmd, o->api_key_env);
    AddServerOptions(cmd, o->server);
    AddStoreOption(cmd, o->store);
    AddResumeOption(cmd, o->resume, "Continue clicker run RUN (or the last one) until --episodes episodes have ended");
    AddQuietFlag(cmd, o->quiet);
    cli.OnRun(cmd, [o, cmd] {
        o->given = GivenOptions(*cmd);
        return RunEvalClicker(*o);
    });
}

}  // namespace gpm
