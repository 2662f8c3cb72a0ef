#pragma once
// Helpers shared by the unit tests: where the demo tasks and the ARC corpus are, and
// temporary folders that clean up after themselves.
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <unistd.h>

#include "tasks/transform/arc_task.h"
#include "tests/skip.h"

namespace gpm::test {

inline std::filesystem::path SourceDir() { return GPM_SOURCE_DIR; }
inline std::filesystem::path DemoArcDir() { return SourceDir() / "assets" / "demo" / "arc"; }

// $GPM_ARC_DIR, else ../shared/data/arc beside the checkout; nullopt (with the
// reason) when neither holds the corpus.
inline std::optional<std::filesystem::path> FindArcCorpus(std::string* why) {
    std::filesystem::path dir;
    if (const char* env = std::getenv("GPM_ARC_DIR"); env && *env) {
        dir = env;
    } else {
        dir = SourceDir() / ".." / "shared" / "data" / "arc";
    }
    std::error_code ec;
    if (!std::filesystem::is_directory(dir / "training", ec) || !std::filesystem::is_directory(dir / "evaluation", ec)) {
        *why = "not found at " + dir.string() + "; set GPM_ARC_DIR to a folder holding training/ and evaluation/";
        return std::nullopt;
    }
    return dir;
}

// Loaded once for all tests that need it; nullptr, with the skip recorded
// (tests/skip.h), when the corpus is not there.
inline const ArcTaskSet* ArcCorpusOrSkip() {
    static std::string reason;
    static const std::optional<ArcTaskSet> corpus = [] () -> std::optional<ArcTaskSet> {
        const auto dir = FindArcCorpus(&reason);
        if (!dir) return std::nullopt;
        return LoadArcTasks(*dir, ArcSplit::All);
    }();
    if (!corpus) Skip("the ARC corpus", reason);
    return corpus ? &*corpus : nullptr;
}

class TempDir {
public:
    TempDir() {
        static std::atomic<int> counter{0};
        m_path = std::filesystem::temp_directory_path() /
                 ("gpm_unit_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(m_path);
        std::filesystem::create_directories(m_path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(m_path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& Path() const { return m_path; }
    std::filesystem::path Write(const std::filesystem::path& relative, const std::string& text) const {
        const auto file = m_path / relative;
        std::filesystem::create_directories(file.parent_path());
        std::ofstream(file, std::ios::binary) << text;
        return file;
    }

private:
    std::filesystem::path m_path;
};

}  // namespace gpm::test
