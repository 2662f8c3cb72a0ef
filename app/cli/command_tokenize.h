#pragma once
// `gpm tokenize` and `gpm stats arc`: tokens of a text, and the token budget of ARC
// prompts under an encoding.
//
//   gpm tokenize --encoding NAME|--tokenizer FILE [TEXT | --file F] [--count] [--special]
//       one token per line: id, a tab, the token's text quoted (bytes that are not
//       printable UTF-8 as \xNN); with --count only the number. Reads standard input
//       when neither TEXT nor --file is given.
//       --compare URL [--server KIND] [--model NAME]: the ids of a llama.cpp or vLLM
//       server's POST /tokenize beside gpm's, and the first place they differ; exit 0
//       when they are the same, 1 when they differ, 4 when the server cannot be reached.
//   gpm stats arc [--arc-dir DIR] [--split S] [--format NAME] [--encoding NAME|--tokenizer FILE]
//                 [--context N] [--reserve R]
//       tokens per task prompt (first test input; min, median, p90, max) and how many
//       prompts fit in N tokens with R left for the answer.
#include <string>

#include "app/cli/registry.h"

namespace gpm {

void AddTokenizeCommands(CliRegistry& cli);

struct TokenizeOptions {
    std::string encoding;   // "" = p50k_base unless a file is given
    std::string tokenizer;  // a file
    std::string text;
    std::string file;       // "-" = standard input
    bool count = false;
    bool special = false;   // parse special tokens in the text
    std::string compare;    // a server's base URL: compare with its /tokenize
    std::string server = "auto";
    std::string model = "openai:default";  // vLLM's /tokenize names the model
    std::string api_key_env = "OPENAI_API_KEY";
};
int RunTokenize(const TokenizeOptions& options);

struct StatsArcOptions {
    std::string arc_dir;
    std::string split = "all";
    std::string format = "listing";
    std::string encoding;
    std::string tokenizer;
    int context = 4097;   // text-davinci-003
    int reserve = 1000;   // tokens left for the answer
    bool quiet = false;   // no progress line
};
int RunStatsArc(const StatsArcOptions& options);

}  // namespace gpm
