#pragma once
// What the two PCFG views share: the task a user chooses (k, w, examples, seed,
// alphabet), its limits, and the words they use for tasks, alphabets and verdicts.
#include <cstdint>
#include <string>
#include <vector>

#include "tasks/transform/pcfg.h"
#include "tasks/transform/pcfg_eval.h"

namespace gpm {

inline constexpr int kPcfgViewMaxK = 256;  // the view draws every symbol as a chip: bounded so a frame stays cheap
inline constexpr int kPcfgViewMaxExamples = 100;
inline constexpr long long kPcfgViewMaxSeed = 1ll << 53;  // what a JSON number holds exactly

// What the user chooses; everything else is generated from it.
struct PcfgViewParams {
    int k = 8;
    int w = 3;
    int examples = PcfgTaskOptions{}.examples;
    std::uint64_t seed = 0;
    std::string alphabet = "digits";  // a PcfgViewAlphabets() name
    std::uint64_t random_seed = 0;    // for alphabet "random"
    bool operator==(const PcfgViewParams&) const = default;
};

// The alphabet presets the view offers: digits, spaced-digits, letters, paper, random.
const std::vector<std::string>& PcfgViewAlphabets();
// How the alphabet menus name a preset: "spaced digits", "paper (offence, Subject, ...)".
const char* PcfgAlphabetTitle(const std::string& name);
// "" when the parameters make a task, else why not ("w must be below k ...").
std::string PcfgParamsProblem(const PcfgViewParams& params);
// The alphabet spec of ParseAlphabetSpec: "paper", "random:7", ...
std::string PcfgAlphabetSpec(const PcfgViewParams& params);

// "correct", "2 of 9 wrong", "wrong length: ...", "could not decode: ..."; *good
// when correct.
std::string PcfgVerdict(const PcfgTaskResult& result, bool* good);

}  // namespace gpm
