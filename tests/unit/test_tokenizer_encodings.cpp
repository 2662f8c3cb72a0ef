// The real encodings against the reference: the npm package `tiktoken` (tiktoken
// compiled to WebAssembly) run by node on the prompts the workbench builds — every
// ARC task's first test input in every format — and on a Unicode corpus; against the
// ids stored in tests/unit/data/tokenizer/expected_*.json when node or the package
// is absent. Also: invalid UTF-8, round trips, a Hugging Face form of r50k_base, the
// merge check on p50k_base and the ARC context-budget figures.
//
// Encodings are found in $GPM_TOKENIZER_DIR (NAME.json or NAME.tiktoken) or in the
// npm cache scripts/setup fills (${XDG_CACHE_HOME:-~/.cache}/gpm/npm); tests that need
// one are skipped when it is absent (tests/skip.h: under CI=true, a failure). node's answers are cached in
// ${XDG_CACHE_HOME:-~/.cache}/gpm/reference, keyed by a hash of everything they depend on. The unit tests link the domain
// library only, so this finder is the test's own (the app's is app/tokenizer_source).
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "tasks/core/error.h"
#include "tasks/core/rng.h"
#include "tasks/core/utf8.h"
#include "tasks/prompt/bpe_unicode_table.h"
#include "tasks/prompt/merge_check.h"
#include "tasks/prompt/merge_check_prompt.h"
#include "tasks/prompt/tokenizer.h"
#include "tasks/prompt/tokenizer_stats.h"
#include "tasks/complete/completion_run.h"
#include "tasks/complete/loops.h"
#include "tasks/complete/series_tasks.h"
#include "tasks/complete/sinusoid.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/arc_eval.h"
#include "tasks/transform/pcfg_eval.h"
#include "test_support.h"

using namespace gpm;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kEncodings = {"r50k_base", "p50k_base", "cl100k_base", "o200k_base"};

fs::path DataDir() { return gpm::test::SourceDir() / "tests" / "unit" / "data" / "tokenizer"; }

fs::path NpmCache() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "gpm" / "npm";
    const char* home = std::getenv("HOME");
    return fs::path(home ? home : "") / ".cache" / "gpm" / "npm";
}

fs::path PackageDir() { return NpmCache() / "node_modules" / "tiktoken"; }

std::optional<fs::path> FindEncodingFile(const std::string& name) {
    std::vector<fs::path> candidates;
    if (const char* dir = std::getenv("GPM_TOKENIZER_DIR"); dir && *dir) {
        candidates = {fs::path(dir) / (name + ".json"), fs::path(dir) / (name + ".tiktoken"),
                      fs::path(dir) / "encoders" / (name + ".json")};
    }
    candidates.push_back(PackageDir() / "encoders" / (name + ".json"));
    std::error_code ec;
    for (const auto& c : candidates)
        if (fs::is_regular_file(c, ec)) return c;
    return std::nullopt;
}

// Loaded once per test run.
const Tokenizer* Encoding(const std::string& name) {
    static std::map<std::string, std::unique_ptr<Tokenizer>> loaded;
    auto it = loaded.find(name);
    if (it == loaded.end()) {
        std::unique_ptr<Tokenizer> t;
        if (const auto file = FindEncodingFile(name)) t = std::make_unique<Tokenizer>(Tokenizer::LoadFile(*file));
        it = loaded.emplace(name, std::move(t)).first;
    }
    return it->second.get();
}

const Tokenizer* EncodingOrSkip(const std::string& name) {
    const Tokenizer* t = Encoding(name);
    if (!t) gpm::test::Skip("the " + name + " encoding", "run scripts/setup, or set GPM_TOKENIZER_DIR");
    return t;
}

std::string Run(const std::string& command, int* status) {
    std::string out;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) {
        *status = -1;
        return out;
    }
    char buffer[4096];
    size_t n = 0;
    while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
    *status = pclose(pipe);
    return out;
}

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

std::string ReadText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::uint64_t Fnv1a(std::string_view s, std::uint64_t h = 0xCBF29CE484222325ull) {
    for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
    return h;
}

// Reads the reference's output: per text a uint32 count and the ids.
std::optional<std::vector<std::vector<TokenId>>> ReadIds(const fs::path& file, size_t texts) {
    std::ifstream bin(file, std::ios::binary);
    std::vector<std::vector<TokenId>> ids;
    for (size_t i = 0; i < texts; ++i) {
        std::uint32_t count = 0;
        if (!bin.read(reinterpret_cast<char*>(&count), 4)) return std::nullopt;
        std::vector<TokenId> one(count);
        if (!bin.read(reinterpret_cast<char*>(one.data()), static_cast<std::streamsize>(count) * 4)) return std::nullopt;
        ids.push_back(std::move(one));
    }
    return ids;
}

// The reference's ids for every text, or nullopt with the reason it cannot run.
// node takes ~10 s per encoding on the 2,400 ARC prompts (the WebAssembly build is
// slow), so its answers are kept in ${cache}/gpm/reference under a hash of the
// script, the package version, the encoding and every text: any change reruns it.
std::optional<std::vector<std::vector<TokenId>>> Reference(const std::string& encoding,
                                                           const std::vector<std::string>& texts, std::string* why) {
    if (!fs::is_regular_file(PackageDir() / "package.json")) {
        *why = "npm package tiktoken not found in " + PackageDir().string() + "; run scripts/setup";
        return std::nullopt;
    }
    const fs::path script = DataDir() / "tiktoken_reference.js";
    std::uint64_t key = Fnv1a(ReadText(script));
    key = Fnv1a(ReadText(PackageDir() / "package.json"), key);
    key = Fnv1a(encoding, key);
    for (const auto& t : texts) key = Fnv1a(t, Fnv1a(std::to_string(t.size()), key));
    char name[64];
    std::snprintf(name, sizeof name, "%s-%016llx.bin", encoding.c_str(), static_cast<unsigned long long>(key));
    const fs::path cached = NpmCache().parent_path() / "reference" / name;
    if (fs::is_regular_file(cached))
        if (auto ids = ReadIds(cached, texts.size())) return ids;

    int status = 0;
    Run("node --version >/dev/null 2>&1", &status);
    if (status != 0) {
        *why = "node not found; run scripts/setup (it installs nodejs)";
        return std::nullopt;
    }
    gpm::test::TempDir dir;
    const fs::path in = dir.Path() / "texts.json", out = dir.Path() / "ids.bin";
    std::ofstream(in, std::ios::binary) << nlohmann::json(texts).dump();
    const std::string output = Run("node " + Quote(script) + " " + Quote(PackageDir()) + " encode " + encoding + " " +
                                       Quote(in) + " " + Quote(out) + " 2>&1",
                                   &status);
    // node and the package are there: a reference that fails is a failure, not a skip.
    if (status != 0) throw std::runtime_error("the reference failed: " + output);
    auto ids = ReadIds(out, texts.size());
    if (!ids) throw std::runtime_error("the reference wrote fewer results than the " + std::to_string(texts.size()) + " texts");
    std::error_code ec;
    fs::create_directories(cached.parent_path(), ec);
    fs::copy_file(out, cached, fs::copy_options::overwrite_existing, ec);  // a cache: failing to write it is harmless
    return ids;
}

std::vector<std::string> UnicodeCorpus() {
    return nlohmann::json::parse(ReadText(DataDir() / "unicode_corpus.json")).get<std::vector<std::string>>();
}

// Every task's first test input in every format, digits.
std::vector<std::string> ArcPrompts(const ArcTaskSet& set) {
    std::vector<std::string> prompts;
    for (const auto& format : GridFormats()) {
        ArcPromptSettings settings;
        settings.format = format.name;
        for (const auto& task : set.tasks) prompts.push_back(BuildArcPrompt(task, 0, settings));
    }
    return prompts;
}

std::string Hex(std::string_view s) {
    std::string out;
    char buf[4];
    for (const char c : s) {
        std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned char>(c));
        out += buf;
    }
    return out;
}

std::string FromHex(const std::string& hex) {
    std::string out;
    for (size_t i = 0; i + 1 < hex.size(); i += 2) out += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
    return out;
}

std::string Ids(const std::vector<TokenId>& ids) {
    std::string s = "[";
    for (size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
    return s + "]";
}

}  // namespace

// A string that shows how the pattern classifies `cp` (letter, digit, mark, space or
// other): next to letters, digits, a space, a newline and contractions.
std::string Probe(char32_t cp) {
    const std::string u = EncodeUtf8(cp);
    return "a" + u + " " + u + u + "1" + u + "\n" + u + "A's" + u + "'S";
}

TEST_CASE("every ARC prompt (first test input, every format) and the Unicode corpus encode as npm tiktoken does") {
    std::vector<std::string> texts = UnicodeCorpus();
    // The first and last code point of every range the Unicode table adds (bpe_unicode_table.h).
    for (const auto& category : bpe::UnicodeAdditions())
        for (const auto& range : category.ranges) {
            texts.push_back(Probe(range.first));
            texts.push_back(Probe(range.last));
        }
    const size_t unicode = texts.size();
    const ArcTaskSet demo = LoadArcTasks(gpm::test::DemoArcDir());
    for (const auto& p : ArcPrompts(demo)) texts.push_back(p);
    std::string why;
    if (const ArcTaskSet* corpus = gpm::test::ArcCorpusOrSkip())
        for (auto& p : ArcPrompts(*corpus)) texts.push_back(std::move(p));
    for (const auto& name : kEncodings) {
        CAPTURE(name);
        const Tokenizer* t = EncodingOrSkip(name);
        if (!t) continue;
        const auto reference = Reference(name, texts, &why);
        if (!reference) return gpm::test::Skip("the reference tokenizer (npm tiktoken run by node)", why);
        int mismatches = 0;
        size_t tokens = 0, bytes = 0;
        for (size_t i = 0; i < texts.size(); ++i) {
            const auto ids = t->Encode(texts[i]);
            tokens += ids.size();
            bytes += texts[i].size();
            if (ids != (*reference)[i] && mismatches++ < 5)
                FAIL_CHECK(name << " text " << i << " (hex " << Hex(texts[i]).substr(0, 80) << "): ours " << Ids(ids).substr(0, 200)
                                << " reference " << Ids((*reference)[i]).substr(0, 200));
            REQUIRE(t->Decode(ids) == texts[i]);
        }
        CHECK(mismatches == 0);
        MESSAGE(name << ": " << texts.size() << " texts (" << unicode << " Unicode, " << texts.size() - unicode
                     << " ARC prompts), " << bytes << " bytes, " << tokens << " tokens, " << mismatches << " mismatches");
    }
}

// The other prompts the workbench writes: the demo ARC tasks under every preset
// alphabet (and three random ones when the word list is installed), PCFG tasks over
// the paper's grid with digits and the paper's words, sinusoids and loops.
std::vector<std::string> OtherWorkbenchPrompts() {
    std::vector<std::string> prompts;
    std::vector<Alphabet> alphabets = {SpacedDigitsAlphabet(), LettersAlphabet(), PaperAlphabet()};
    try {
        for (std::uint64_t seed : {1, 2, 3}) alphabets.push_back(RandomAlphabet(seed, DefaultVocabulary()));
    } catch (const InputError& e) {
        MESSAGE("random alphabets left out: " << e.what());
    }
    const ArcTaskSet demo = LoadArcTasks(gpm::test::DemoArcDir());
    for (const auto& alphabet : alphabets)
        for (const auto& format : GridFormats()) {
            ArcPromptSettings settings;
            settings.format = format.name;
            settings.alphabet = alphabet;
            for (const auto& task : demo.tasks) prompts.push_back(BuildArcPrompt(task, 0, settings));
        }
    for (const auto& cell : PcfgSweepCells({}))
        for (std::uint64_t seed : {1, 2})
            for (const Alphabet& alphabet : {Alphabet(), PaperAlphabet()}) {
                PcfgPromptSettings settings;
                settings.alphabet = alphabet;
                prompts.push_back(BuildPcfgPrompt(GeneratePcfgTask(cell.k, cell.w, seed), settings));
            }
    for (const SinusoidFamily family : {SinusoidFamily::Sin, SinusoidFamily::XSin, SinusoidFamily::Decay})
        for (const double periods : {3.0, 5.0})
            for (const bool spaced : {false, true}) {
                SinusoidParams p;
                p.family = family;
                p.context_periods = periods;
                CompletionSettings settings;
                settings.format.spaced_digits = spaced;
                prompts.push_back(BuildSeriesRequest(MakeSinusoidTask(p), settings, 0).prompt);
            }
    for (const LoopStyle style : kLoopStyles) {
        CompletionSettings settings;
        prompts.push_back(BuildSeriesRequest(MakeLoopTask(LoopStyleParams(style), LoopStyleName(style)), settings, 0).prompt);
    }
    return prompts;
}

TEST_CASE("ARC prompts under every alphabet, PCFG, sinusoid and loop prompts encode as npm tiktoken does") {
    const std::vector<std::string> texts = OtherWorkbenchPrompts();
    REQUIRE(texts.size() > 200);
    for (const auto& name : kEncodings) {
        CAPTURE(name);
        const Tokenizer* t = EncodingOrSkip(name);
        if (!t) continue;
        std::string why;
        const auto reference = Reference(name, texts, &why);
        if (!reference) return gpm::test::Skip("the reference tokenizer (npm tiktoken run by node)", why);
        int mismatches = 0;
        for (size_t i = 0; i < texts.size(); ++i) {
            const auto ids = t->Encode(texts[i]);
            if (ids != (*reference)[i] && mismatches++ < 5)
                FAIL_CHECK(name << " text " << i << " (" << texts[i].substr(0, 80) << "): ours " << Ids(ids).substr(0, 200)
                                << " reference " << Ids((*reference)[i]).substr(0, 200));
        }
        CHECK(mismatches == 0);
        MESSAGE(name << ": " << texts.size() << " other workbench prompts, " << mismatches << " mismatches");
    }
}

TEST_CASE("the stored expected ids (tests/unit/data/tokenizer/expected_*.json) hold") {
    for (const auto& name : kEncodings) {
        CAPTURE(name);
        const fs::path file = DataDir() / ("expected_" + name + ".json");
        REQUIRE(fs::exists(file));
        const Tokenizer* t = EncodingOrSkip(name);
        if (!t) continue;
        std::ifstream in(file, std::ios::binary);
        const nlohmann::json j = nlohmann::json::parse(in);
        int cases = 0;
        for (const auto& c : j.at("cases")) {
            const std::string text = c.contains("hex") ? FromHex(c["hex"].get<std::string>()) : c.at("text").get<std::string>();
            CAPTURE(Hex(text).substr(0, 80));
            CHECK(Ids(t->Encode(text)) == Ids(c.at("ids").get<std::vector<TokenId>>()));
            CHECK(t->Decode(t->Encode(text)) == text);
            ++cases;
        }
        CHECK(cases >= 20);
    }
}

TEST_CASE("invalid UTF-8: the valid text on either side encodes as on its own, the bad bytes as bytes") {
    const std::vector<std::string> around = {"hello", " world", "日本", "  ", "8686", "'s", "\n", ""};
    const std::vector<std::string> junk = {"\xFF", "\xFE\xFF", "\xE6\x97", "\xC3", "\xED\xA0\x80", "\xF0\x9F\x98", "\x80\x80\x80"};
    for (const auto& name : kEncodings) {
        const Tokenizer* t = EncodingOrSkip(name);
        if (!t) continue;
        for (const auto& a : around)
            for (const auto& j : junk)
                for (const auto& b : around) {
                    const std::string text = a + j + b;
                    CAPTURE(Hex(text));
                    std::vector<TokenId> expected = t->Encode(a);
                    for (const TokenId id : t->Encode(j)) expected.push_back(id);
                    for (const TokenId id : t->Encode(b)) expected.push_back(id);
                    REQUIRE(t->Encode(text) == expected);
                    REQUIRE(t->Decode(expected) == text);
                }
        Rng rng(3);
        for (int k = 0; k < 300; ++k) {
            std::string bytes;
            const int n = static_cast<int>(rng.Below(200));
            for (int i = 0; i < n; ++i) bytes += static_cast<char>(k % 2 ? rng.Below(256) : 0x80 + rng.Below(64));
            REQUIRE(t->Decode(t->Encode(bytes)) == bytes);
            const TokenizedText r = t->EncodeWithOffsets(bytes);
            REQUIRE(r.ids == t->Encode(bytes));
            REQUIRE(r.offsets.back() == bytes.size());
        }
    }
}

TEST_CASE("offsets and special tokens on a real encoding") {
    const Tokenizer* t = EncodingOrSkip("cl100k_base");
    if (!t) return;
    const std::string text = "input:\n8686\n<|endoftext|> done";
    const TokenizedText r = t->EncodeWithOffsets(text);
    CHECK(r.ids == t->Encode(text));
    for (size_t i = 0; i < r.ids.size(); ++i)
        CHECK(text.substr(r.offsets[i], r.offsets[i + 1] - r.offsets[i]) == t->TokenBytes(r.ids[i]));
    const auto plain = t->Encode(text);
    CHECK(std::find(plain.begin(), plain.end(), 100257u) == plain.end());
    const auto special = t->EncodeWithSpecials(text);
    CHECK(std::count(special.begin(), special.end(), 100257u) == 1);
    CHECK(t->Decode(special) == text);
    CHECK(t->VocabularySize() == 100256 + 5);
    CHECK(t->MaxId() == 100276);
    CHECK_THROWS_AS(t->Decode({100256}), InputError);  // a hole in cl100k_base's ids
}

TEST_CASE("a Hugging Face tokenizer.json made from r50k_base encodes exactly as r50k_base") {
    const Tokenizer* r50k = EncodingOrSkip("r50k_base");
    if (!r50k) return;
    // Every token of two or more bytes is the merge of the two parts that rank
    // merging with only lower ranks leaves (how GPT-2's merges list becomes ranks).
    const auto byte_level = [](std::string_view bytes) {
        std::string out;
        for (const char ch : bytes) {
            const auto b = static_cast<unsigned char>(ch);
            char32_t next = 256, mapped = 0;
            for (int x = 0; x < 256; ++x) {
                const bool printable = (x >= '!' && x <= '~') || (x >= 0xA1 && x <= 0xAC) || (x >= 0xAE && x <= 0xFF);
                const char32_t m = printable ? static_cast<char32_t>(x) : next++;
                if (x == b) mapped = m;
            }
            out += EncodeUtf8(mapped);
        }
        return out;
    };
    nlohmann::json vocab = nlohmann::json::object();
    nlohmann::json merges_text = nlohmann::json::array(), merges_array = nlohmann::json::array();
    for (TokenId id = 0; id < 50256; ++id) {
        const std::string bytes(r50k->TokenBytes(id));
        vocab[byte_level(bytes)] = id;
        if (bytes.size() < 2) continue;
        std::vector<std::string> parts;
        for (const char c : bytes) parts.emplace_back(1, c);
        while (parts.size() > 2) {
            std::uint32_t best = UINT32_MAX;
            size_t at = 0;
            for (size_t i = 0; i + 1 < parts.size(); ++i) {
                const auto rank = r50k->Find(parts[i] + parts[i + 1]);
                if (rank && *rank < id && *rank < best) best = *rank, at = i;
            }
            REQUIRE(best != UINT32_MAX);
            parts[at] += parts[at + 1];
            parts.erase(parts.begin() + static_cast<long>(at) + 1);
        }
        merges_text.push_back(byte_level(parts[0]) + " " + byte_level(parts[1]));
        merges_array.push_back({byte_level(parts[0]), byte_level(parts[1])});
    }
    vocab["<|endoftext|>"] = 50256;
    std::vector<std::string> texts = UnicodeCorpus();
    const ArcTaskSet demo = LoadArcTasks(gpm::test::DemoArcDir());
    for (const auto& p : ArcPrompts(demo)) texts.push_back(p);
    if (const ArcTaskSet* corpus = gpm::test::ArcCorpusOrSkip()) {
        const auto prompts = ArcPrompts(*corpus);
        for (size_t i = 0; i < prompts.size(); i += 7) texts.push_back(prompts[i]);  // a sample: the heap path is slower
    }
    for (const bool array_spelling : {false, true}) {
        CAPTURE(array_spelling);
        nlohmann::json j;
        j["added_tokens"] = nlohmann::json::array({{{"id", 50256}, {"content", "<|endoftext|>"}, {"special", true}}});
        j["normalizer"] = nullptr;
        j["pre_tokenizer"] = {{"type", "ByteLevel"}, {"add_prefix_space", false}, {"trim_offsets", true}, {"use_regex", true}};
        j["model"] = {{"type", "BPE"}, {"vocab", vocab}, {"merges", array_spelling ? merges_array : merges_text}};
        const Tokenizer hf = Tokenizer::FromHuggingFaceJson(j.dump(), "r50k_as_hf.json", "r50k_hf");
        int mismatches = 0;
        for (const auto& text : texts) {
            if (hf.Encode(text) != r50k->Encode(text) && mismatches++ < 3) FAIL_CHECK("differs on " << Hex(text).substr(0, 80));
        }
        CHECK(mismatches == 0);
        CHECK(hf.EncodeWithSpecials("a<|endoftext|>") == r50k->EncodeWithSpecials("a<|endoftext|>"));
        MESSAGE("Hugging Face form of r50k_base (" << std::string(array_spelling ? "[a, b]" : "\"a b\"") << " merges) on "
                                                   << texts.size() << " texts: " << mismatches << " mismatches");
    }
}

TEST_CASE("merge check under p50k_base: \"8686\" is flagged, \" 8 6 8 6\" is not, and the fix is suggested") {
    const Tokenizer* t = EncodingOrSkip("p50k_base");
    if (!t) return;
    const Grid row = GridFromRows({{8, 6, 8, 6}});
    for (const char* name : {"dense", "spaced", "listing"}) {
        CAPTURE(name);
        const GridFormat& format = *FindGridFormat(name);
        const PromptWithSpans p = EncodeTransformPromptWithSpans({{row, row}}, row, format, Alphabet());
        const TokenizedText tokens = t->EncodeWithOffsets(p.text);
        const MergeCheck check = CheckMerges(p.cells, tokens.offsets);
        const bool dense = std::string(name) == "dense";
        CHECK(check.Clean() == !dense);
        if (dense) {
            // "8686" is "86" "86" or "8" "686": either way tokens hold several cells.
            CHECK(check.tokens_joining_cells >= 3);
            CHECK(ExplainMerges(check, p.text, p.cells, tokens.offsets).find("tokens join cells") != std::string::npos);
            const MergeSuggestion s = SuggestCleanFormat(*t, {{row, row}}, row, format, Alphabet());
            CHECK(s.format == "spaced");
            CHECK_FALSE(s.digits);
            CHECK(s.text.find("try the spaced format") == 0);
        }
    }
    CHECK(t->Encode("8686").size() == 2);
    CHECK(t->Encode(" 8 6 8 6").size() == 4);
    // The paper's random alphabet under p50k_base: tokens that begin with a space stay whole.
    const Alphabet paper({" offence", " Subject", " Lub", " Fail", " Chev", " symb", " swung", " Ul", " escalate", " Chromebook"}, "p");
    const Grid g = GridFromRows({{0, 1, 2, 3, 4}, {5, 6, 7, 8, 9}});
    const PromptWithSpans p = EncodeTransformPromptWithSpans({{g, g}}, g, *FindGridFormat("dense"), paper);
    const MergeCheck check = CheckMerges(p.cells, t->EncodeWithOffsets(p.text).offsets);
    CHECK(check.tokens_joining_cells == 0);
    MESSAGE("paper alphabet with leading spaces, dense: " << check.cells_split << " of " << check.cells << " cells split");
}

TEST_CASE("ARC context budget under p50k_base, listing format: the paper-era reference figures") {
    // Measured with npm tiktoken: median 1,706 tokens per task, max 16,238; 571 of 800
    // tasks fit text-davinci-003's 4,097 tokens with 1,000 left for the answer.
    const Tokenizer* t = EncodingOrSkip("p50k_base");
    if (!t) return;
    const ArcTaskSet* corpus = gpm::test::ArcCorpusOrSkip();
    if (!corpus) return;
    std::vector<size_t> counts;
    for (const auto& task : corpus->tasks) counts.push_back(t->Count(BuildArcPrompt(task, 0, ArcPromptSettings())));
    const TokenCountSummary s = SummarizeTokenCounts(counts, 4097, 1000);
    MESSAGE("min " << s.min << " median " << s.median << " p90 " << s.p90 << " max " << s.max << ", fit " << s.fit);
    CHECK(s.prompts == 800);
    CHECK(s.median == 1706);  // the lower middle: the two middle counts are 1,706 and 1,712
    CHECK(s.max == 16238);
    CHECK(s.fit == 571);
}
