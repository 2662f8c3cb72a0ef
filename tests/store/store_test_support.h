#pragma once
// Helpers for the store tests: temporary folders, a fake model that counts its
// calls, generated ARC task folders, and running the gpm executable as a child
// process that a test can kill.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasks/core/grid.h"
#include "tasks/core/rng.h"
#include "tasks/model/model.h"

namespace gpm::test {

inline std::filesystem::path SourceDir() { return GPM_SOURCE_DIR; }
inline std::string DemoArcDir() { return (SourceDir() / "assets" / "demo" / "arc").string(); }

class TempDir {
public:
    TempDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "gpm-store-test-XXXXXX").string();
        REQUIRE(mkdtemp(pattern.data()) != nullptr);
        m_path = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(m_path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& Path() const { return m_path; }
    std::string operator/(const std::string& name) const { return (m_path / name).string(); }

private:
    std::filesystem::path m_path;
};

// Answers with a fixed text (or the query echoed through encode_answer) and counts
// how often it was asked. Thread-safe.
class CountingModel : public Model {
public:
    explicit CountingModel(std::string name = "test:counting") : m_name(std::move(name)) {}
    std::string Name() const override { return m_name; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest& request) override {
        ++calls;
        std::vector<Completion> out(static_cast<size_t>(std::max(1, request.samples)));
        for (auto& c : out) {
            if (fail) {
                c.error = "server said no";
                c.finish_reason = "error";
                continue;
            }
            c.text = request.structured && request.structured->encode_answer
                         ? request.structured->encode_answer(request.structured->query)
                         : "answer to " + std::to_string(request.prompt.size()) + " bytes";
            c.finish_reason = "stop";
            c.latency_ms = 1.5;
            c.prompt_tokens = 10;
            c.completion_tokens = 3;
        }
        return out;
    }
    std::atomic<int> calls{0};
    bool fail = false;

private:
    std::string m_name;
};

inline void WriteText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary);
    out << text;
    REQUIRE(out.good());
}

inline std::string ReadText(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// `count` small ARC tasks with 1..2 test inputs each, seeded; about half of the test
// outputs equal their inputs, so builtin:identity solves some and misses others.
inline void WriteGeneratedArcTasks(const std::filesystem::path& dir, int count, std::uint64_t seed) {
    std::filesystem::create_directories(dir);
    Rng rng(seed);
    const auto grid = [&](int rows, int cols) {
        nlohmann::json g = nlohmann::json::array();
        for (int r = 0; r < rows; ++r) {
            nlohmann::json row = nlohmann::json::array();
            for (int c = 0; c < cols; ++c) row.push_back(rng.Between(0, 9));
            g.push_back(row);
        }
        return g;
    };
    const auto pair = [&](bool same) {
        const int rows = rng.Between(1, 4), cols = rng.Between(1, 4);
        nlohmann::json input = grid(rows, cols);
        nlohmann::json output = input;
        if (!same) output[0][0] = (output[0][0].get<int>() + 1) % 10;
        return nlohmann::json{{"input", input}, {"output", output}};
    };
    for (int i = 0; i < count; ++i) {
        nlohmann::json task;
        task["train"] = nlohmann::json::array({pair(true), pair(false)});
        task["test"] = nlohmann::json::array();
        const int tests = rng.Between(1, 2);
        for (int t = 0; t < tests; ++t) task["test"].push_back(pair(rng.Chance(0.5)));
        char name[32];
        std::snprintf(name, sizeof name, "gen%04d.json", i);
        WriteText(dir / name, task.dump());
    }
}

// The gpm executable as a child process with its output in files.
class Child {
public:
    Child(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
          const std::filesystem::path& out_dir, const std::string& name)
        : m_stdout(out_dir / (name + ".out")), m_stderr(out_dir / (name + ".err")) {
        // Unwritten output of this process would be written again by the child.
        std::fflush(stdout);
        std::fflush(stderr);
        m_pid = fork();
        REQUIRE(m_pid >= 0);
        if (m_pid == 0) {
            for (const auto& [key, value] : env) setenv(key.c_str(), value.c_str(), 1);
            if (!freopen(m_stdout.c_str(), "w", stdout) || !freopen(m_stderr.c_str(), "w", stderr)) _exit(126);
            std::vector<std::string> all{GPM_EXE};
            all.insert(all.end(), args.begin(), args.end());
            std::vector<char*> argv;
            for (auto& a : all) argv.push_back(a.data());
            argv.push_back(nullptr);
            execv(argv[0], argv.data());
            _exit(127);
        }
    }
    ~Child() {
        if (m_pid > 0 && !m_reaped) {
            kill(m_pid, SIGKILL);
            waitpid(m_pid, nullptr, 0);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    pid_t Pid() const { return m_pid; }
    bool Running() {
        if (m_reaped) return false;
        int status = 0;
        if (waitpid(m_pid, &status, WNOHANG) == m_pid) {
            m_reaped = true;
            m_status = status;
            return false;
        }
        return true;
    }
    void Signal(int signal) { kill(m_pid, signal); }
    // The exit code, 128+N for signal N, or -1 after `timeout` (the child is killed).
    int Wait(std::chrono::seconds timeout = std::chrono::seconds(120)) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (Running()) {
            if (std::chrono::steady_clock::now() > end) {
                kill(m_pid, SIGKILL);
                waitpid(m_pid, nullptr, 0);
                m_reaped = true;
                return -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        if (WIFEXITED(m_status)) return WEXITSTATUS(m_status);
        if (WIFSIGNALED(m_status)) return 128 + WTERMSIG(m_status);
        return -1;
    }
    std::string Stdout() const { return ReadText(m_stdout); }
    std::string Stderr() const { return ReadText(m_stderr); }

private:
    pid_t m_pid = -1;
    bool m_reaped = false;
    int m_status = 0;
    std::filesystem::path m_stdout, m_stderr;
};

struct RunResult {
    int code = -1;
    std::string out, err;
};

// The id a command prints on its first line, "run: ID".
inline std::string RunIdOf(const std::string& out) {
    const std::string first = out.substr(0, out.find('\n'));
    REQUIRE(first.rfind("run: ", 0) == 0);
    return first.substr(5);
}

inline RunResult RunGpm(const std::vector<std::string>& args, const std::filesystem::path& dir,
                        std::map<std::string, std::string> env = {}) {
    static std::atomic<int> counter{0};
    if (!env.count("GPM_STORE")) env["GPM_STORE"] = (dir / "default-store.sqlite").string();
    Child child(args, env, dir, "run" + std::to_string(counter++));
    RunResult r;
    r.code = child.Wait();
    r.out = child.Stdout();
    r.err = child.Stderr();
    return r;
}

inline int LineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace gpm::test
