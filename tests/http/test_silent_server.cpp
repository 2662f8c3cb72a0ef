// `gpm eval arc` against a server that accepts connections and never answers: each
// item is bounded by --timeout and --retries, its error stored, three in a row stop
// the sweep as a lost server (exit 4), and one Ctrl+C
// cancels the requests in flight (the finished results are kept, the run is marked
// cancelled, exit 130) instead of waiting out every attempt; `gpm eval clicker` too.
#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>

#include "app/store/experiment_store.h"
#include "app/sweep/clicker_store.h"
#include "tests/store/store_test_support.h"

using namespace gpm;
using gpm::test::RunIdOf;
using gpm::test::Child;
using gpm::test::TempDir;

namespace {

// Listens on 127.0.0.1 and never accepts: connecting works (the kernel completes the
// handshake), the request is buffered, no byte ever comes back.
class SilentServer {
public:
    SilentServer() {
        m_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        REQUIRE(m_fd >= 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        REQUIRE(::bind(m_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
        REQUIRE(::listen(m_fd, 64) == 0);
        socklen_t len = sizeof addr;
        ::getsockname(m_fd, reinterpret_cast<sockaddr*>(&addr), &len);
        m_port = ntohs(addr.sin_port);
    }
    ~SilentServer() { ::close(m_fd); }
    std::string Url() const { return "http://127.0.0.1:" + std::to_string(m_port) + "/v1"; }
    // A connection waits to be accepted: a request is in flight.
    bool RequestWaiting() const {
        pollfd p{m_fd, POLLIN, 0};
        return ::poll(&p, 1, 10) > 0;
    }

private:
    int m_fd = -1;
    int m_port = 0;
};

}  // namespace

TEST_CASE("a server that never answers: each item is bounded by --timeout and --retries, its error stored") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 2, 3);
    SilentServer server;
    const std::string store_path = dir / "s.sqlite";
    // Before: 5 attempts of 120 s an item, with no option to change it.
    Child child({"eval", "arc", "--arc-dir", tasks, "--model", "openai:m", "--base-url", server.Url(), "--server", "openai", "--timeout", "0.5",
                 "--retries", "1", "--concurrency", "1", "--store", store_path, "--out", dir / "x.jsonl", "--quiet"},
                {}, dir.Path(), "silent");
    // Bounded by the options: far below the old 10 minutes an item. Three items in a
    // row without an answer stop the sweep as a lost server (exit 4).
    CHECK(child.Wait(std::chrono::seconds(60)) == 4);
    const std::string id = RunIdOf(child.Stdout());
    ExperimentStore store(store_path);
    const auto results = store.Results(id);
    // The first two are stored with their errors; the third stops the sweep and, like
    // the items after it, is left for a resume.
    REQUIRE(results.size() == 2);
    for (const auto& r : results) {
        CAPTURE(r.error);
        CHECK(r.error.find("no answer from") != std::string::npos);
        CHECK(r.error.find("(2 attempts)") != std::string::npos);
    }
}

TEST_CASE("a server that never answers: one Ctrl+C cancels the requests in flight and exits 130, results kept") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 3, 5);
    SilentServer server;
    const std::string store_path = dir / "s.sqlite";
    Child child({"eval", "arc", "--arc-dir", tasks, "--model", "openai:m", "--base-url", server.Url(), "--server", "openai", "--timeout", "600",
                 "--store", store_path, "--out", dir / "x.jsonl", "--quiet"},
                {}, dir.Path(), "interrupted");
    // The sweep has started (its Ctrl+C handler is in place) once a request waits.
    while (!server.RequestWaiting()) REQUIRE(child.Running());
    child.Signal(SIGINT);
    // Before: "stopping after the requests in flight", then every attempt of 600 s.
    CHECK(child.Wait(std::chrono::seconds(30)) == 130);
    const std::string id = RunIdOf(child.Stdout());
    CHECK(child.Stderr().find("the requests in flight are cancelled") != std::string::npos);
    ExperimentStore store(store_path);
    CHECK(store.FindRun(id)->status == kRunCancelled);
    CHECK(store.Stats(id).done == 0);  // the cancelled items are not stored: a resume runs them
}

TEST_CASE("a server that never answers: one Ctrl+C stops eval clicker in its step, the finished tuples stored") {
    TempDir dir;
    SilentServer server;
    const std::string store_path = dir / "s.sqlite";
    // Two exploring episodes of 15 steps need no model; the first model step then waits.
    Child child({"eval", "clicker", "--model", "openai:m", "--base-url", server.Url(), "--server", "openai", "--timeout",
                 "600", "--episodes", "3", "--store", store_path, "--quiet"},
                {}, dir.Path(), "clicker");
    while (!server.RequestWaiting()) REQUIRE(child.Running());
    child.Signal(SIGINT);
    // Before: "stopping after the step in progress", which waited out every attempt of 600 s.
    CHECK(child.Wait(std::chrono::seconds(30)) == 130);
    const std::string id = RunIdOf(child.Stdout());
    CAPTURE(child.Stdout());
    CHECK(child.Stdout().find("stored: run " + id + " (cancelled, 30 tuples)") != std::string::npos);
    CHECK(child.Stderr().find("the requests in flight are cancelled") != std::string::npos);
    ExperimentStore store(store_path);
    CHECK(store.FindRun(id)->status == kRunCancelled);
    // The cancelled step is not stored as a fallback action: a resume asks it again.
    CHECK(StoredClickerTuples(store.Results(id)).size() == 30);
}

TEST_CASE("a server that never answers: one Ctrl+C stops eval loops and sweeping, the finished rows printed") {
    // Before: no Ctrl+C handling of their own; the first one killed the process with
    // no word of what had run.
    for (const char* command : {"loops", "sweeping"}) {
        CAPTURE(command);
        TempDir dir;
        SilentServer server;
        Child child({"eval", command, "--model", "builtin:sinefit,openai:m", "--trials", "1", "--base-url",
                     server.Url(), "--server", "openai", "--timeout", "600", "--quiet"},
                    {}, dir.Path(), command);
        while (!server.RequestWaiting()) REQUIRE(child.Running());
        child.Signal(SIGINT);
        CHECK(child.Wait(std::chrono::seconds(30)) == 130);
        CAPTURE(child.Stdout());
        CHECK(child.Stderr().find("the requests in flight are cancelled") != std::string::npos);
        CHECK(child.Stdout().find("builtin:sinefit") != std::string::npos);  // its rows were complete
        CHECK(child.Stdout().find("openai:m ") == std::string::npos);         // the cut one is not a row
        CHECK(child.Stdout().find("cancelled after ") != std::string::npos);
        CHECK(child.Stdout().find("results are not stored") != std::string::npos);
    }
}
