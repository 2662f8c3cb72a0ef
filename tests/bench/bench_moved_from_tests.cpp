// Timings that used to be assertions in the tests (tests belong to behaviour, figures
// to BENCHMARKS.md):
//   - BM_RefuseHugeTaskFile: refusing a 50 MB ARC task file (was < 50 ms in
//     test_arc_task.cpp); it is refused by its size, before it is read.
//   - BM_PcfgSearchOverrun: a search with a 5 ms budget on a task it cannot solve
//     in time (was elapsed < 505 ms in test_pcfg_search.cpp); the counter
//     `elapsed_ms` is what the search itself measured.
//   - BM_CancelLatency: Cancel() while 4 requests wait on a server that sleeps 5 s and
//     4 more wait for a slot; the time until the last of the 8 returns (was < 100 ms
//     in test_concurrency.cpp).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "app/models/llm/openai_model.h"
#include "tasks/core/error.h"
#include "tasks/transform/arc_task.h"
#include "tasks/transform/pcfg.h"
#include "tasks/transform/pcfg_search.h"
#include "tests/http/raw_http_server.h"

namespace {

using Clock = std::chrono::steady_clock;

void BM_RefuseHugeTaskFile(benchmark::State& state) {
    const auto file = std::filesystem::temp_directory_path() / "gpm_bench_huge_task.json";
    {
        std::ofstream out(file, std::ios::binary);
        const std::string chunk(1024 * 1024, ' ');
        out << "{\"train\": [";
        for (int i = 0; i < 50; ++i) out << chunk;
    }
    for (auto _ : state) {
        try {
            gpm::LoadArcTaskFile(file);
            state.SkipWithError("a 50 MB file was accepted");
        } catch (const gpm::InputError&) {
        }
    }
    std::filesystem::remove(file);
}
BENCHMARK(BM_RefuseHugeTaskFile)->Unit(benchmark::kMicrosecond);

void BM_PcfgSearchOverrun(benchmark::State& state) {
    const gpm::PcfgTask task = gpm::GeneratePcfgTask(32, 31, 1);
    gpm::PcfgSearchLimits limits;
    limits.time_budget_ms = 5;
    double elapsed = 0;
    for (auto _ : state) {
        const gpm::PcfgSearchResult result = gpm::SearchPcfgProgram(task.examples, 32, limits);
        elapsed = result.elapsed_ms;
    }
    state.counters["elapsed_ms"] = elapsed;
    state.SetLabel("budget 5 ms");
}
BENCHMARK(BM_PcfgSearchOverrun)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CancelLatency(benchmark::State& state) {
    gpm::testing::RawHttpServer server([](const gpm::testing::RawHttpServer::Request&) {
        gpm::testing::RawHttpServer::Reply reply;
        reply.bytes = gpm::testing::RawHttpServer::JsonReply(200, "{}");
        reply.delay_ms = 5000;
        return reply;
    });
    gpm::OpenAiConfig config;
    config.base_url = "http://127.0.0.1:" + std::to_string(server.Port()) + "/v1";
    config.concurrency = 4;
    config.max_retries = 0;
    for (auto _ : state) {
        gpm::OpenAiModel model(config);
        std::vector<std::thread> threads;
        std::vector<Clock::time_point> returned(8);
        gpm::CompletionRequest request;
        request.prompt = "1, 2, 3,";
        request.max_tokens = 4;
        for (size_t i = 0; i < returned.size(); ++i)
            threads.emplace_back([&, i] {
                model.Complete(request);
                returned[i] = Clock::now();
            });
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // 4 in flight, 4 waiting
        const auto cancelled_at = Clock::now();
        model.Cancel();
        for (auto& t : threads) t.join();
        Clock::time_point last = cancelled_at;
        for (const auto& t : returned) last = std::max(last, t);
        state.SetIterationTime(std::chrono::duration<double>(last - cancelled_at).count());
    }
    state.SetLabel("8 requests, 4 in flight");
}
BENCHMARK(BM_CancelLatency)->UseManualTime()->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace
