#include "app/sources/tokenizer_source.h"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "tasks/core/error.h"

namespace gpm {

namespace fs = std::filesystem;

std::string TokenizerNpmCacheDir() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return (fs::path(xdg) / "gpm" / "npm").string();
    const char* home = std::getenv("HOME");
    return (fs::path(home && *home ? home : ".") / ".cache" / "gpm" / "npm").string();
}

std::string TiktokenPackageDir() { return (fs::path(TokenizerNpmCacheDir()) / "node_modules" / "tiktoken").string(); }

std::vector<std::string> TokenizerSearchDirs() {
    std::vector<std::string> dirs;
    if (const char* dir = std::getenv("GPM_TOKENIZER_DIR"); dir && *dir) {
        dirs.push_back(dir);
        dirs.push_back((fs::path(dir) / "encoders").string());
    }
    dirs.push_back((fs::path(TiktokenPackageDir()) / "encoders").string());
    dirs.push_back(kSystemEncodingsDir);
    return dirs;
}

std::optional<std::string> FindEncodingFile(const std::string& name) {
    if (name.empty() || name.find('/') != std::string::npos) return std::nullopt;
    std::error_code ec;
    for (const auto& dir : TokenizerSearchDirs()) {
        for (const char* ext : {".json", ".tiktoken"}) {
            const fs::path file = fs::path(dir) / (name + ext);
            if (fs::is_regular_file(file, ec)) return file.string();
        }
    }
    return std::nullopt;
}

std::vector<std::string> AvailableEncodings() {
    std::vector<std::string> names;
    for (const auto& e : KnownEncodings())
        if (e.name != "gpt2" && FindEncodingFile(e.name)) names.push_back(e.name);
    return names;
}

bool AnyEncodingAvailable() { return !AvailableEncodings().empty(); }

std::string TokenizerInstallHint() {
    return std::string("no tokenizer encodings found: run scripts/setup (it installs the npm package tiktoken@") +
           kTiktokenNpmVersion + " into " + TokenizerNpmCacheDir() + " and, as root, " + kSystemEncodingsDir +
           "), or set GPM_TOKENIZER_DIR to a folder of NAME.json / NAME.tiktoken files";
}

namespace {

std::mutex g_mutex;
std::map<std::string, std::shared_ptr<const Tokenizer>>& Loaded() {
    static std::map<std::string, std::shared_ptr<const Tokenizer>> loaded;
    return loaded;
}

}  // namespace

std::shared_ptr<const Tokenizer> LoadTokenizerFile(const std::string& path, std::string* error) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(path, ec).string();
    {
        std::lock_guard<std::mutex> lock(g_mutex);
        if (auto it = Loaded().find(key); it != Loaded().end()) return it->second;
    }
    try {
        // Loading takes tens of milliseconds: not under the lock.
        auto tokenizer = std::make_shared<const Tokenizer>(Tokenizer::LoadFile(path));
        std::lock_guard<std::mutex> lock(g_mutex);
        return Loaded().emplace(key, std::move(tokenizer)).first->second;
    } catch (const InputError& e) {
        *error = e.what();
    } catch (const std::exception& e) {
        *error = path + ": " + e.what();
    }
    return nullptr;
}

std::shared_ptr<const Tokenizer> LoadEncoding(const std::string& name, std::string* error) {
    const auto file = FindEncodingFile(name);
    if (!file) {
        std::string where;
        for (const auto& dir : TokenizerSearchDirs()) where += (where.empty() ? "" : ", ") + dir;
        const bool known = FindKnownEncoding(name) != nullptr;
        *error = "encoding \"" + name + "\" not found (looked in " + where + ")" +
                 (known ? "; " + TokenizerInstallHint() : "; known encodings: r50k_base, p50k_base, p50k_edit, cl100k_base, o200k_base");
        return nullptr;
    }
    return LoadTokenizerFile(*file, error);
}

bool IsTokenizerPath(const std::string& setting) { return setting.find('/') != std::string::npos; }

std::shared_ptr<const Tokenizer> LoadTokenizerSetting(const std::string& setting, std::string* error) {
    return IsTokenizerPath(setting) ? LoadTokenizerFile(setting, error) : LoadEncoding(setting, error);
}

std::shared_ptr<const Tokenizer> LoadTokenizerChoice(const std::string& file, const std::string& name, std::string* error) {
    if (!file.empty()) return LoadTokenizerFile(file, error);
    return LoadEncoding(name.empty() ? "p50k_base" : name, error);
}

}  // namespace gpm
