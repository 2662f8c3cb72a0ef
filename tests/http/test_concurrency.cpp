// Many threads on one client: the concurrency limit, the shared requests-per-minute
// budget, and Cancel() within 100 ms wherever a request is (in flight, waiting for a
// slot, waiting for a rate token, sleeping before a retry).
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "tests/http/fake_server.h"
#include "tests/http/test_support.h"

using namespace gpm;
using namespace gpm::testing;
using Clock = std::chrono::steady_clock;

namespace {

struct Outcome {
    std::vector<Completion> completions;
    Clock::time_point returned;
};

// Runs Complete() on `threads` threads, `each` times per thread.
std::vector<Outcome> RunThreads(OpenAiModel& model, int threads, int each,
                                const CompletionRequest& request = SimpleRequest()) {
    std::vector<Outcome> outcomes(static_cast<std::size_t>(threads * each));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            for (int i = 0; i < each; ++i) {
                Outcome& o = outcomes[static_cast<std::size_t>(t * each + i)];
                o.completions = model.Complete(request);
                o.returned = Clock::now();
            }
        });
    for (auto& th : pool) th.join();
    return outcomes;
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

TEST_CASE("concurrency: never more requests in flight than the limit") {
    FakeOpenAiServer server;
    server.SetBehaviour([&](int, const httplib::Request&, httplib::Response&) { server.Sleep(40); });
    for (int limit : {1, 4}) {
        CAPTURE(limit);
        OpenAiConfig config = FastConfig(server.BaseUrl());
        config.concurrency = limit;
        OpenAiModel model(config);
        const int before = server.CompletionCalls();
        const auto outcomes = RunThreads(model, 12, limit == 1 ? 1 : 3);
        for (const auto& o : outcomes) {
            REQUIRE(o.completions.size() == 1);
            CHECK(o.completions[0].error.empty());
        }
        CHECK(server.CompletionCalls() - before == static_cast<int>(outcomes.size()));
        CHECK(server.MaxInFlight() == limit);  // reached, never passed
    }
}

TEST_CASE("concurrency: 32 threads on one client all get their answers") {
    FakeOpenAiServer server;
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.concurrency = 32;
    OpenAiModel model(config);
    CompletionRequest request = SimpleRequest();
    request.samples = 2;
    const auto outcomes = RunThreads(model, 32, 8, request);
    for (const auto& o : outcomes) {
        REQUIRE(o.completions.size() == 2);
        CHECK(o.completions[0].text == "answer 0");
        CHECK(o.completions[1].text == "answer 1");
    }
    // At least: a keep-alive connection the server closes as it is reused is retried.
    CHECK(server.CompletionCalls() >= 32 * 8);
}

TEST_CASE("concurrency: the requests-per-minute budget is shared by all threads") {
    FakeOpenAiServer server;
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.concurrency = 8;
    config.requests_per_minute = 1200;  // 20 per second, a burst of 20
    std::mutex mutex;
    std::vector<Clock::time_point> arrivals;
    server.SetBehaviour([&](int, const httplib::Request&, httplib::Response&) {
        std::lock_guard lock(mutex);
        arrivals.push_back(Clock::now());
    });
    OpenAiModel model(config);
    const auto outcomes = RunThreads(model, 8, 5);  // 40 requests: 20 at once, 20 over one second
    for (const auto& o : outcomes) CHECK(o.completions[0].error.empty());
    // The budget's wait, as a lower bound on what the server saw (never an upper bound:
    // a busy machine only makes it longer).
    std::lock_guard lock(mutex);
    REQUIRE(arrivals.size() >= 40);
    std::sort(arrivals.begin(), arrivals.end());
    CHECK(Ms(arrivals[39] - arrivals[0]) >= 900);
}

// Cancel is checked by what it returns and in which order; how fast it is, is
// BM_CancelLatency (tests/bench/bench_http.cpp). The bounds below are hang guards:
// far below the server's sleep or the backoff that a missed cancel would wait out.
TEST_CASE("concurrency: Cancel() ends requests in flight and waiting for a slot") {
    FakeOpenAiServer server;
    server.SetBehaviour([&](int, const httplib::Request&, httplib::Response&) { server.Sleep(5000); });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.concurrency = 4;
    OpenAiModel model(config);
    std::vector<Outcome> outcomes;
    std::thread runner([&] { outcomes = RunThreads(model, 8, 1); });  // 4 in flight, 4 waiting
    for (int i = 0; i < 2000 && server.MaxInFlight() < 4; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto cancelled_at = Clock::now();
    model.Cancel();
    runner.join();
    REQUIRE(outcomes.size() == 8);
    for (const auto& o : outcomes) {
        REQUIRE(o.completions.size() == 1);
        CHECK(o.completions[0].error == "cancelled");
        CHECK(o.returned >= cancelled_at);
        CHECK(Ms(o.returned - cancelled_at) < 2500);  // hang guard: the server sleeps 5 s
    }
    // Work started after Cancel() fails without a request, until Resume().
    server.SetBehaviour(nullptr);
    const int calls = server.CompletionCalls();
    CHECK(model.Complete(SimpleRequest())[0].error == "cancelled");
    CHECK(model.ListModels().error == "cancelled");
    CHECK(server.CompletionCalls() == calls);
    model.Resume();
    CHECK(model.Complete(SimpleRequest())[0].error.empty());
}

TEST_CASE("concurrency: Cancel() ends a retry's backoff and a rate-limit wait") {
    FakeOpenAiServer server;
    SUBCASE("sleeping before a retry") {
        server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
            r.status = 503;
            r.set_content("{}", "application/json");
        });
        OpenAiConfig config = FastConfig(server.BaseUrl());
        config.backoff_initial_s = 10;
        config.backoff_max_s = 10;
        OpenAiModel model(config);
        Outcome outcome;
        std::thread t([&] { outcome = RunThreads(model, 1, 1)[0]; });
        for (int i = 0; i < 2000 && server.CompletionCalls() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const auto cancelled_at = Clock::now();
        model.Cancel();
        t.join();
        CHECK(outcome.completions[0].error == "cancelled");
        CHECK(Ms(outcome.returned - cancelled_at) < 5000);  // hang guard: the backoff is 10 s
    }
    SUBCASE("waiting for a rate token") {
        OpenAiConfig config = FastConfig(server.BaseUrl());
        config.requests_per_minute = 6;  // one now, the next in 10 s
        OpenAiModel model(config);
        CHECK(model.Complete(SimpleRequest())[0].error.empty());
        Outcome outcome;
        std::thread t([&] { outcome = RunThreads(model, 1, 1)[0]; });
        std::this_thread::sleep_for(std::chrono::milliseconds(150));
        const auto cancelled_at = Clock::now();
        model.Cancel();
        t.join();
        CHECK(outcome.completions[0].error == "cancelled");
        CHECK(Ms(outcome.returned - cancelled_at) < 5000);  // hang guard: the next token is 10 s away
        CHECK(server.CompletionCalls() == 1);
    }
}

TEST_CASE("concurrency: a Retry-After holds back the other threads too") {
    FakeOpenAiServer server;
    std::mutex mutex;
    std::vector<Clock::time_point> arrivals;
    server.SetBehaviour([&](int call, const httplib::Request&, httplib::Response& r) {
        {
            std::lock_guard lock(mutex);
            arrivals.push_back(Clock::now());
        }
        if (call == 0) {
            r.status = 429;
            r.set_header("Retry-After", "1");
            r.set_content("{}", "application/json");
        }
    });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.concurrency = 2;
    OpenAiModel model(config);
    Outcome first;
    std::thread t([&] { first = RunThreads(model, 1, 1)[0]; });
    for (int i = 0; i < 2000 && server.CompletionCalls() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto second = model.Complete(SimpleRequest());  // started during the pause
    t.join();
    CHECK(first.completions[0].error.empty());
    CHECK(second[0].error.empty());
    std::lock_guard lock(mutex);
    REQUIRE(arrivals.size() == 3);
    // Lower bounds only: both later requests waited out the Retry-After of the first.
    CHECK(Ms(arrivals[1] - arrivals[0]) >= 950);
    CHECK(Ms(arrivals[2] - arrivals[0]) >= 950);
}
