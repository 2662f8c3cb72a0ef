// Benchmarks of sequence improvement (scripts/bench): a million CartPole steps
// (target <= 50 ms), the next prompt from a full 1,024-token context buffer (target
// <= 20 us), and a CartPole run of 100 random and 100 builtin:nearest episodes
// (target <= 3 s).
#include <benchmark/benchmark.h>

#include <string>

#include "tasks/core/rng.h"
#include "tasks/improve/cartpole.h"
#include "tasks/improve/context_buffer.h"
#include "tasks/improve/online_loop.h"
#include "tasks/model/builtin_nearest.h"

namespace {

void BM_CartPoleMillionSteps(benchmark::State& state) {
    gpm::Rng rng(1);
    gpm::CartPole pole;
    for (auto _ : state) {
        long long total = 0;
        pole.Reset(rng);
        for (int i = 0; i < 1000000; ++i) {
            if (pole.Done()) pole.Reset(rng);
            total += pole.Step(1 + (i & 1));
        }
        benchmark::DoNotOptimize(total);
    }
    state.SetLabel("1,000,000 steps with resets");
}
BENCHMARK(BM_CartPoleMillionSteps)->Unit(benchmark::kMillisecond);

// A buffer of random-policy CartPole trajectories holding more than 1,024 tokens,
// and a 30-step partial trajectory that grows by one step per prompt.
void BM_NextPromptFullBuffer(benchmark::State& state) {
    gpm::ContextBuffer buffer(gpm::ImproveTask::CartPole);
    gpm::Rng rng(2);
    for (int e = 0; e < 100; ++e) {
        gpm::CartPole pole;
        pole.Reset(rng);
        gpm::Trajectory t;
        auto add = [&] {
            const auto o = pole.Observe();
            t.states.push_back(o.angle);
            t.states.push_back(o.velocity);
        };
        add();
        while (!pole.Done()) {
            const int a = rng.Between(1, 2);
            pole.Step(a);
            t.actions.push_back(a);
            add();
        }
        buffer.Add({t, pole.Return()});
    }
    gpm::Trajectory partial;
    partial.states = {50, 50};
    for (int i = 0; i < 30; ++i) {
        partial.actions.push_back(1 + (i & 1));
        partial.states.insert(partial.states.end(), {50, 45 + (i % 10)});
    }
    std::string prompt;
    gpm::PromptStats stats;
    int step = 0;
    for (auto _ : state) {
        // Alternate two partial lengths, as consecutive steps of an episode do.
        if ((++step & 1) == 0) {
            partial.actions.push_back(1);
            partial.states.insert(partial.states.end(), {50, 50});
        } else if (partial.actions.size() > 30) {
            partial.actions.pop_back();
            partial.states.resize(partial.states.size() - 2);
        }
        stats = buffer.BuildPrompt(prompt, partial, 120);
        benchmark::DoNotOptimize(prompt.data());
    }
    state.SetLabel(std::to_string(stats.Tokens()) + " tokens, " + std::to_string(stats.kept) + " trajectories kept");
}
BENCHMARK(BM_NextPromptFullBuffer)->Unit(benchmark::kMicrosecond);

void BM_CartPoleRunNearest(benchmark::State& state) {
    for (auto _ : state) {
        gpm::NearestModel model;
        gpm::OnlineSettings settings;
        settings.seed = 1;
        gpm::OnlineLoop loop(settings, &model);
        loop.Run();
        benchmark::DoNotOptimize(loop.Finished().back().ret);
    }
    state.SetLabel("100 random + 100 builtin:nearest episodes");
}
BENCHMARK(BM_CartPoleRunNearest)->Unit(benchmark::kMillisecond);

}  // namespace
