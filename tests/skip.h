#pragma once
// Skipping a test that needs something from outside the repository (the tokenizer
// encodings, the ARC corpus, the word list, a display), so that it is never a silent
// pass:
//   - under CI=true a skip is a failure, with what is missing and how to install it;
//   - elsewhere the test returns early, the skip is listed at the end of the run, and
//     the executable exits with kSkipExitCode, which CTest reports as "Skipped"
//     (SKIP_RETURN_CODE in CMakeLists.txt) when nothing failed.
// Use: if (!tokenizer) return gpm::test::Skip("the p50k_base encoding", kInstallHint);
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

namespace gpm::test {

inline constexpr int kSkipExitCode = 77;

inline bool SkipsAreFailures() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

struct SkipLog {
    std::mutex mutex;
    std::vector<std::string> lines;
};
inline SkipLog& Skips() {
    static SkipLog log;
    return log;
}

// `missing` names what is absent, `fix` the command or variable that provides it.
inline void Skip(const std::string& missing, const std::string& fix) {
    const std::string line = missing + " is missing (" + fix + ")";
    if (SkipsAreFailures()) {
        FAIL_CHECK("CI=true and " << line << ": a test CI cannot run is a failure");
        return;
    }
    MESSAGE("skipped: " << line);
    std::lock_guard lock(Skips().mutex);
    Skips().lines.push_back(line);
}

// The end of a test executable's main: the skips listed, and the exit code.
inline int FinishRun(int doctest_result) {
    std::lock_guard lock(Skips().mutex);
    const auto& lines = Skips().lines;
    if (!lines.empty()) {
        std::fprintf(stderr, "\n%zu check(s) skipped:\n", lines.size());
        for (const auto& line : lines) std::fprintf(stderr, "  %s\n", line.c_str());
    }
    if (doctest_result != 0) return doctest_result;
    return lines.empty() ? 0 : kSkipExitCode;
}

}  // namespace gpm::test
