#pragma once
// Where tokenizer encodings come from: an explicit file (--tokenizer FILE), else a
// name looked up in $GPM_TOKENIZER_DIR (NAME.json, NAME.tiktoken, encoders/NAME.json)
// then in the npm cache scripts/setup fills
// (${XDG_CACHE_HOME:-$HOME/.cache}/gpm/npm/node_modules/tiktoken/encoders/NAME.json),
// then in the folder for every user it copies them to when run as root
// (/usr/local/share/gpm/encodings/NAME.json).
//
// Loaded tokenizers are kept for the life of the process (p50k_base takes ~50 ms to
// load, o200k_base ~200 ms); the cache is shared by threads.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tasks/prompt/tokenizer.h"

namespace gpm {

// The npm package version scripts/setup installs.
inline constexpr const char* kTiktokenNpmVersion = "1.0.22";
// Where scripts/setup also puts the encodings, for every user (when it may write there).
inline constexpr const char* kSystemEncodingsDir = "/usr/local/share/gpm/encodings";

std::string TokenizerNpmCacheDir();       // ${XDG_CACHE_HOME:-$HOME/.cache}/gpm/npm
std::string TiktokenPackageDir();         // TokenizerNpmCacheDir()/node_modules/tiktoken
std::vector<std::string> TokenizerSearchDirs();  // in the order they are tried

// The file for an encoding name, or nullopt.
std::optional<std::string> FindEncodingFile(const std::string& name);
// The names of the known encodings that can be found, in KnownEncodings() order.
std::vector<std::string> AvailableEncodings();
bool AnyEncodingAvailable();

// What to do when nothing is found, in one line.
std::string TokenizerInstallHint();

// Loads (once) by name or by file. On failure returns nullptr and sets *error to one
// line naming what was looked for and where, or the loader's message.
std::shared_ptr<const Tokenizer> LoadEncoding(const std::string& name, std::string* error);
std::shared_ptr<const Tokenizer> LoadTokenizerFile(const std::string& path, std::string* error);
// The window's setting: a path (it holds a '/') is a tokenizer file, else an encoding name.
bool IsTokenizerPath(const std::string& setting);
std::shared_ptr<const Tokenizer> LoadTokenizerSetting(const std::string& setting, std::string* error);
// --tokenizer FILE wins over --encoding NAME; with neither, p50k_base.
std::shared_ptr<const Tokenizer> LoadTokenizerChoice(const std::string& file, const std::string& name, std::string* error);

}  // namespace gpm
