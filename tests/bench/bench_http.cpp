// Benchmarks of the HTTP client (app/llm/):
//   - BM_HttpSweep: 800 requests to a loopback server that answers after 100 ms, from 32
//     threads calling Complete() at concurrency 32. The ideal is 800 * 0.1 s / 32 = 2.5 s;
//     the counter `vs_ideal` is wall time over that (target <= 1.15).
//   - BM_HttpOverhead: a server that answers at once, so that the figure is the client's
//     own cost per request.
// The server runs in a child process (fork), so getrusage(RUSAGE_SELF) measures the
// client's CPU alone; the server's CPU comes from wait4() on the child.
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "app/models/llm/openai_model.h"
#include "tests/http/raw_http_server.h"

namespace {

using Clock = std::chrono::steady_clock;

const std::string kAnswer =
    R"({"id":"cmpl-bench","object":"text_completion","choices":[{"index":0,"text":" 4, 5, 6","finish_reason":"stop"}],)"
    R"("usage":{"prompt_tokens":12,"completion_tokens":4,"total_tokens":16}})";

struct ServerProcess {
    pid_t pid = -1;
    int port = 0;
    int control = -1;  // the child serves until this pipe closes
};

ServerProcess StartServer(int delay_ms) {
    int port_pipe[2], control_pipe[2];
    if (::pipe(port_pipe) != 0 || ::pipe(control_pipe) != 0) return {};
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(port_pipe[0]);
        ::close(control_pipe[1]);
        {
            gpm::testing::RawHttpServer server([delay_ms](const gpm::testing::RawHttpServer::Request&) {
                gpm::testing::RawHttpServer::Reply reply;
                reply.bytes = gpm::testing::RawHttpServer::JsonReply(200, kAnswer);
                reply.delay_ms = delay_ms;
                return reply;
            });
            const int port = server.Port();
            if (::write(port_pipe[1], &port, sizeof port) != sizeof port) _exit(1);
            ::close(port_pipe[1]);
            char byte;
            while (::read(control_pipe[0], &byte, 1) > 0) {
            }
        }
        _exit(0);
    }
    ::close(port_pipe[1]);
    ::close(control_pipe[0]);
    ServerProcess server;
    server.pid = pid;
    server.control = control_pipe[1];
    if (::read(port_pipe[0], &server.port, sizeof server.port) != sizeof server.port) server.port = 0;
    ::close(port_pipe[0]);
    return server;
}

double CpuSeconds(const rusage& r) {
    return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) +
           static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec) * 1e-6;
}

// Ends the child; its CPU seconds.
double StopServer(ServerProcess& server) {
    ::close(server.control);
    int status = 0;
    rusage usage{};
    ::wait4(server.pid, &status, 0, &usage);
    return CpuSeconds(usage);
}

double ProcessCpuSeconds() {
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    return CpuSeconds(usage);
}

// args: requests, threads (= concurrency), server delay in ms
void RunSweep(benchmark::State& state) {
    const int requests = static_cast<int>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    const int delay_ms = static_cast<int>(state.range(2));
    ServerProcess server = StartServer(delay_ms);
    if (server.port <= 0) {
        state.SkipWithError("could not start the loopback server");
        return;
    }
    gpm::OpenAiConfig config;
    config.base_url = "http://127.0.0.1:" + std::to_string(server.port) + "/v1";
    config.model = "bench";
    config.api_key_env = "GPM_BENCH_NO_KEY";
    config.concurrency = threads;
    config.max_retries = 0;
    gpm::CompletionRequest request;
    request.prompt = "1, 2, 3,";
    request.max_tokens = 8;

    double wall_total = 0, cpu_total = 0;
    int errors = 0;
    for (auto _ : state) {
        gpm::OpenAiModel model(config);  // new connections every iteration, as a new sweep has
        std::atomic<int> next{0}, failed{0};
        const double cpu_before = ProcessCpuSeconds();
        const auto start = Clock::now();
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t)
            pool.emplace_back([&] {
                while (next.fetch_add(1) < requests)
                    if (!model.Complete(request)[0].error.empty()) ++failed;
            });
        for (auto& t : pool) t.join();
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        cpu_total += ProcessCpuSeconds() - cpu_before;
        wall_total += wall;
        errors += failed.load();
        state.SetIterationTime(wall);
    }
    const double server_cpu = StopServer(server);
    const double n = static_cast<double>(state.iterations());
    const double total_requests = n * requests;
    const double ideal = static_cast<double>(requests) * delay_ms / 1000.0 / threads;
    state.counters["wall_s"] = wall_total / n;
    if (ideal > 0) {
        state.counters["ideal_s"] = ideal;
        state.counters["vs_ideal"] = wall_total / n / ideal;
    }
    state.counters["req_per_s"] = total_requests / wall_total;
    state.counters["client_cpu_us_per_req"] = cpu_total / total_requests * 1e6;
    state.counters["server_cpu_us_per_req"] = server_cpu / total_requests * 1e6;
    state.counters["errors"] = errors;
}

void BM_HttpSweep(benchmark::State& state) { RunSweep(state); }
BENCHMARK(BM_HttpSweep)->Args({800, 32, 100})->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_HttpOverhead(benchmark::State& state) { RunSweep(state); }
BENCHMARK(BM_HttpOverhead)->Args({4000, 4, 0})->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
