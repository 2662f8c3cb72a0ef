#include "app/sources/arc_source.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <thread>

#include "tasks/core/error.h"
#include "tasks/prompt/alphabet_presets.h"

namespace gpm {

std::string AssetDir() {
    if (const char* env = std::getenv("GPM_ASSET_DIR"); env && *env) return env;
    return GPM_ASSET_DIR;
}

std::string DemoArcDir() { return AssetDir() + "/demo/arc"; }

std::vector<std::string> ArcAlphabetTokens(const std::string& spec, const std::string& format_name) {
    const Alphabet alphabet = ParseAlphabetSpec(spec);
    const GridFormat* format = FindGridFormat(format_name);
    if (!format) throw InputError("unknown format \"" + format_name + "\", expected one of: " + GridFormatNames());
    RequireUsableAlphabet(alphabet, GridAlphabetRules(*format), spec);
    if (alphabet.Size() != 10) throw InputError(spec + ": an ARC alphabet needs 10 tokens, one per colour, got " + std::to_string(alphabet.Size()));
    return alphabet.Tokens() == Alphabet::Digits().Tokens() ? std::vector<std::string>{} : alphabet.Tokens();
}

ArcFileLoader ParallelArcFileLoader(int max_threads) {
    return [max_threads](const std::vector<std::filesystem::path>& files, const std::string& split, ArcTaskSet& set) {
        constexpr size_t kFilesPerThread = 64;  // fewer files are not worth a thread
        const size_t wanted = max_threads > 0 ? static_cast<size_t>(max_threads)
                                              : std::min<size_t>(std::thread::hardware_concurrency(), 4);
        const size_t threads = std::clamp<size_t>(wanted, 1, std::max<size_t>(1, files.size() / kFilesPerThread));
        std::vector<ArcTaskSet> parts(threads);
        std::vector<std::thread> workers;
        for (size_t t = 1; t < threads; ++t)
            workers.emplace_back([&, t] {
                LoadArcTaskFiles(files, files.size() * t / threads, files.size() * (t + 1) / threads, split, parts[t]);
            });
        LoadArcTaskFiles(files, 0, files.size() / threads, split, parts[0]);
        for (std::thread& w : workers) w.join();
        set.tasks.reserve(set.tasks.size() + files.size());
        for (ArcTaskSet& part : parts) {
            for (ArcTask& task : part.tasks) set.tasks.push_back(std::move(task));
            for (std::string& error : part.errors) set.errors.push_back(std::move(error));
        }
    };
}

static bool IsDemoDir(const std::string& path) {
    std::error_code ec1, ec2;
    const auto a = std::filesystem::weakly_canonical(path, ec1);
    const auto b = std::filesystem::weakly_canonical(DemoArcDir(), ec2);
    return !ec1 && !ec2 && a == b;
}

ArcSource LoadArcSource(const std::string& cli_dir, const std::string& scene_dir, const std::string& split_name,
                        int threads) {
    const auto split = ParseArcSplit(split_name);
    if (!split) throw InputError("--split: expected training, evaluation or all, got \"" + split_name + "\"");
    ArcSource source;
    if (!cli_dir.empty()) {
        source.path = cli_dir;
    } else if (!scene_dir.empty()) {
        source.path = scene_dir;
    } else if (const char* env = std::getenv("GPM_ARC_DIR"); env && *env) {
        source.path = env;
    } else {
        source.path = DemoArcDir();
        source.label = "demo tasks";
    }
    // The shipped demo folder is named, not spelled out: its absolute path depends on
    // where the program was built, and goldens must not.
    if (source.label.empty()) source.label = IsDemoDir(source.path) ? "demo tasks" : source.path;
    source.set = LoadArcTasks(source.path, *split, ParallelArcFileLoader(threads));
    source.split = split_name;
    if (source.set.tasks.empty())
        throw InputError(source.path + ": no valid ARC task (" + std::to_string(source.set.errors.size()) +
                         " files skipped; first: " + (source.set.errors.empty() ? "" : source.set.errors.front()) + ")");
    return source;
}

}  // namespace gpm
