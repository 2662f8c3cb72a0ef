// `gpm tokenize` and `gpm stats arc`.
#include "app/cli/command_tokenize.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>

#include "app/sources/arc_source.h"
#include "app/cli/exit_codes.h"
#include "app/cli/options.h"
#include "app/cli/progress_line.h"
#include "app/cli/server_options.h"
#include "app/models/llm/openai_model.h"
#include "app/sources/tokenizer_source.h"
#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/core/utf8.h"
#include "tasks/prompt/merge_check.h"
#include "tasks/prompt/merge_check_prompt.h"
#include "tasks/prompt/tokenizer_stats.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {

namespace {

// Length of the valid UTF-8 character at s[i], or 0 if the bytes there are not one.
size_t ValidCharAt(std::string_view s, size_t i) {
    const auto b = static_cast<unsigned char>(s[i]);
    const size_t length = b < 0x80 ? 1 : (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3 : (b & 0xF8) == 0xF0 ? 4 : 0;
    if (length == 0 || i + length > s.size()) return 0;
    const std::string_view c = s.substr(i, length);
    const auto decoded = DecodeUtf8(c);
    if (decoded.size() != 1) return 0;
    if (decoded[0] == 0xFFFD && c != "\xEF\xBF\xBD") return 0;
    return length;
}

// A token's bytes as one line: quoted, control characters and bytes that are not
// whole UTF-8 characters escaped.
std::string ShowToken(std::string_view bytes) {
    std::string out = "\"";
    for (size_t i = 0; i < bytes.size();) {
        const char c = bytes[i];
        const size_t length = ValidCharAt(bytes, i);
        if (length == 1 && c == '\n') out += "\\n";
        else if (length == 1 && c == '\t') out += "\\t";
        else if (length == 1 && c == '\r') out += "\\r";
        else if (length == 1 && (c == '"' || c == '\\')) out += std::string("\\") + c;
        else if (length > 1 || (length == 1 && static_cast<unsigned char>(c) >= 0x20 && c != 0x7F)) out += bytes.substr(i, length);
        else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned char>(c));
            out += buf;
            i += 1;
            continue;
        }
        i += length;
    }
    return out + "\"";
}

std::shared_ptr<const Tokenizer> ChooseTokenizer(const std::string& file, const std::string& name, const char* command) {
    std::string error;
    auto tokenizer = LoadTokenizerChoice(file, name, &error);
    if (!tokenizer) std::fprintf(stderr, "gpm %s: %s\n", command, error.c_str());
    return tokenizer;
}

}  // namespace

// --compare: the server's ids for the same text beside ours.
static int CompareWithServer(const TokenizeOptions& o, const Tokenizer& tokenizer, const std::string& text,
                             const std::vector<TokenId>& ids) {
    ModelSpec spec;
    spec.name = o.model;
    spec.base_url = o.compare;
    spec.server = o.server;
    spec.api_key_env = o.api_key_env;
    if (const std::string unreachable = ResolveServerKind(spec, "gpm tokenize"); !unreachable.empty()) {
        std::fprintf(stderr, "gpm tokenize: --compare: %s\n", unreachable.c_str());
        return kExitServerLost;
    }
    std::string error;
    std::unique_ptr<Model> made = CreateModel(spec, &error);
    auto* server = dynamic_cast<OpenAiModel*>(made.get());
    if (!server) {
        std::fprintf(stderr, "gpm tokenize: --compare: %s\n", error.c_str());
        return kExitBadInput;
    }
    const TokenizeResult theirs = server->Tokenize(text);
    if (!theirs.ok()) {
        std::fprintf(stderr, "gpm tokenize: --compare: %s\n", theirs.error.c_str());
        return theirs.error.starts_with("cannot connect") ? kExitServerLost : kExitFailure;
    }
    std::printf("%s: %zu tokens; the server (%s): %zu tokens\n", tokenizer.Name().c_str(), ids.size(),
                server->RootUrl().c_str(), theirs.tokens.size());
    size_t same = 0;
    while (same < ids.size() && same < theirs.tokens.size() && static_cast<long long>(ids[same]) == theirs.tokens[same])
        ++same;
    if (same == ids.size() && same == theirs.tokens.size()) {
        std::printf("the same ids\n");
        return kExitOk;
    }
    std::printf("the same for the first %zu tokens; then gpm has ", same);
    if (same < ids.size())
        std::printf("%u %s", static_cast<unsigned>(ids[same]), ShowToken(tokenizer.TokenBytes(ids[same])).c_str());
    else
        std::printf("nothing");
    std::printf(", the server has ");
    if (same < theirs.tokens.size()) std::printf("%lld\n", theirs.tokens[same]);
    else std::printf("nothing\n");
    return kExitFailure;
}

// Why no tokenizer: a file that does not load or a name no encoding has is bad input
// (exit 2); a known encoding that is not installed is a failure of the set-up (1).
static int TokenizerExit(const std::string& file, const std::string& encoding) {
    if (!file.empty()) return kExitBadInput;
    return FindKnownEncoding(encoding) ? kExitFailure : kExitBadInput;
}

int RunTokenize(const TokenizeOptions& o) {
    const auto tokenizer = ChooseTokenizer(o.tokenizer, o.encoding, "tokenize");
    if (!tokenizer) return TokenizerExit(o.tokenizer, o.encoding);
    std::string text = o.text;
    if (!o.file.empty() || o.text.empty()) {
        std::istream* in = &std::cin;
        std::ifstream file;
        if (!o.file.empty() && o.file != "-") {
            file.open(o.file, std::ios::binary);
            if (!file) {
                std::fprintf(stderr, "gpm tokenize: %s: cannot open\n", o.file.c_str());
                return kExitBadInput;
            }
            in = &file;
        }
        text.assign(std::istreambuf_iterator<char>(*in), std::istreambuf_iterator<char>());
    }
    std::vector<TokenId> ids;
    try {
        ids = o.special ? tokenizer->EncodeWithSpecials(text) : tokenizer->Encode(text);
    } catch (const InputError& e) {
        std::fprintf(stderr, "gpm tokenize: %s\n", e.what());
        return kExitBadInput;
    }
    if (!o.compare.empty()) return CompareWithServer(o, *tokenizer, text, ids);
    if (o.count) {
        std::printf("%zu\n", ids.size());
        return kExitOk;
    }
    std::string out;
    for (const TokenId id : ids) out += std::to_string(id) + "\t" + ShowToken(tokenizer->TokenBytes(id)) + "\n";
    std::fwrite(out.data(), 1, out.size(), stdout);
    return kExitOk;
}

int RunStatsArc(const StatsArcOptions& o) {
    const auto tokenizer = ChooseTokenizer(o.tokenizer, o.encoding, "stats arc");
    if (!tokenizer) return TokenizerExit(o.tokenizer, o.encoding);
    if (o.context < 1 || o.reserve < 0) {
        std::fprintf(stderr, "gpm stats arc: --context must be at least 1 and --reserve at least 0\n");
        return kExitBadInput;
    }
    ArcSource source;
    try {
        source = LoadArcSource(o.arc_dir, "", o.split);
    } catch (const InputError& e) {
        std::fprintf(stderr, "gpm stats arc: %s\n", e.what());
        return kExitBadInput;
    }
    for (const auto& e : source.set.errors) std::fprintf(stderr, "gpm: skipped %s\n", e.c_str());
    ArcPromptSettings settings;
    settings.format = o.format;
    std::vector<size_t> counts;
    counts.reserve(source.set.tasks.size());
    size_t with_merges = 0;
    // Thousands of tasks take seconds: a progress line on a terminal, and every 5 s and
    // at the end when piped.
    ProgressLine progress(o.quiet, ProgressLine::Piped::EveryFiveSeconds);
    const size_t total = source.set.tasks.size();
    try {
        for (const auto& task : source.set.tasks) {
            const PromptWithSpans prompt = BuildArcPromptWithSpans(task, 0, settings);
            const TokenizedText tokens = tokenizer->EncodeWithOffsets(prompt.text);
            counts.push_back(tokens.ids.size());
            with_merges += CheckMerges(prompt.cells, tokens.offsets).Clean() ? 0 : 1;
            char line[96];
            std::snprintf(line, sizeof line, "stats arc: task %zu of %zu, %.1f s", counts.size(), total, progress.Seconds());
            progress.Show(line, counts.size() == total);
        }
    } catch (const InputError& e) {
        progress.Clear();
        std::fprintf(stderr, "gpm stats arc: %s\n", e.what());
        return kExitBadInput;
    }
    progress.Clear();
    const TokenCountSummary s =
        SummarizeTokenCounts(counts, static_cast<size_t>(o.context), static_cast<size_t>(o.reserve));
    std::printf("ARC prompts: %zu tasks from %s, %s format, digits, first test input, %s\n", s.prompts,
                source.label.c_str(), o.format.c_str(), tokenizer->Name().c_str());
    std::printf("tokens per prompt: min %s, median %s, p90 %s, max %s\n", WithCommas(s.min).c_str(), WithCommas(s.median).c_str(),
                WithCommas(s.p90).c_str(), WithCommas(s.max).c_str());
    std::printf("fit in %s tokens with %s left for the answer: %s of %s (%.1f%%)\n", WithCommas(s.context).c_str(),
                WithCommas(s.reserve).c_str(), WithCommas(s.fit).c_str(), WithCommas(s.prompts).c_str(),
                s.prompts ? 100.0 * static_cast<double>(s.fit) / static_cast<double>(s.prompts) : 0.0);
    std::printf("prompts with tokens that join or split cells: %s of %s\n", WithCommas(with_merges).c_str(),
                WithCommas(s.prompts).c_str());
    return kExitOk;
}

void AddTokenizeCommands(CliRegistry& cli) {
    auto tok = std::make_shared<TokenizeOptions>();
    CLI::App* tokenize = cli.root.add_subcommand("tokenize", "Show the tokens of a text under a BPE encoding");
    AddVersionFlag(tokenize);
    auto* enc = tokenize->add_option("--encoding", tok->encoding,
                                     "Encoding name: r50k_base, p50k_base (default), p50k_edit, cl100k_base, o200k_base");
    auto* file = tokenize->add_option("--tokenizer", tok->tokenizer,
                                      "Tokenizer file: tiktoken JSON, NAME.tiktoken or Hugging Face tokenizer.json")
                     ->check(CLI::ExistingFile);
    enc->excludes(file);
    auto* text = tokenize->add_option("text", tok->text, "Text to tokenize (default: standard input)");
    auto* input = tokenize->add_option("--file", tok->file, "Read the text from this file (- for standard input)");
    text->excludes(input);
    tokenize->add_flag("--count", tok->count, "Print only the number of tokens");
    tokenize->add_flag("--special", tok->special, "Read special tokens such as <|endoftext|> in the text as themselves");
    tokenize->add_option("--compare", tok->compare,
                         "Compare the ids with a llama.cpp or vLLM server's /tokenize, e.g. http://127.0.0.1:8080/v1");
    tokenize->add_option("--server", tok->server, "With --compare: the server kind (llamacpp, vllm, or auto)")
        ->capture_default_str()
        ->check(CLI::IsMember({"llamacpp", "vllm", "openai", "ollama", "auto"}));
    tokenize->add_option("--model", tok->model, "With --compare: the model vLLM tokenizes for, as openai:NAME")
        ->capture_default_str();
    AddApiKeyEnvOption(tokenize, tok->api_key_env);
    cli.OnRun(tokenize, [tok] { return RunTokenize(*tok); });

    auto st = std::make_shared<StatsArcOptions>();
    CLI::App* stats = cli.root.add_subcommand("stats", "Statistics of the prompts a benchmark builds");
    AddVersionFlag(stats);
    stats->require_subcommand(1);
    CLI::App* arc = stats->add_subcommand("arc", "Tokens per ARC task prompt and how many fit a context length");
    AddVersionFlag(arc);
    AddArcDirOption(arc, st->arc_dir);
    AddSplitOption(arc, st->split)->capture_default_str();
    AddPromptFormatOption(arc, st->format)->capture_default_str();
    auto* arc_enc = arc->add_option("--encoding", st->encoding, "Encoding name (default p50k_base, text-davinci-003's)");
    auto* arc_file = arc->add_option("--tokenizer", st->tokenizer, "Tokenizer file")->check(CLI::ExistingFile);
    arc_enc->excludes(arc_file);
    arc->add_option("--context", st->context, "Context length in tokens")->capture_default_str()->check(CLI::Range(1, 1 << 24));
    arc->add_option("--reserve", st->reserve, "Tokens left for the answer")->capture_default_str()->check(CLI::Range(0, 1 << 24));
    AddQuietFlag(arc, st->quiet);
    cli.OnRun(arc, [st] { return RunStatsArc(*st); });
}

}  // namespace gpm
