#include "app/batch/batch_file.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tasks/core/error.h"
#include "tasks/core/json_read.h"

namespace gpm {

using nlohmann::json;

std::string BatchCustomId(const std::string& run_id, const std::string& item_key, std::size_t request,
                          std::size_t requests) {
    std::string id = run_id + ":" + item_key;
    if (requests > 1) id += "#" + std::to_string(request);
    return id;
}

std::string BatchRunOf(std::string_view custom_id) {
    const std::size_t colon = custom_id.find(':');
    return colon == std::string_view::npos ? std::string() : std::string(custom_id.substr(0, colon));
}

std::string BatchRequestLine(const std::string& custom_id, const std::string& url, const std::string& body) {
    std::string line;
    line.reserve(body.size() + custom_id.size() + url.size() + 64);
    line += R"({"custom_id":)";
    line += json(custom_id).dump();
    line += R"(,"method":"POST","url":)";
    line += json(url).dump();
    line += R"(,"body":)";
    line += body;
    line += '}';
    return line;
}

BatchFileSplit SplitBatchLines(const std::string& out, const std::vector<std::string>& lines, std::size_t max_lines,
                               std::size_t max_bytes) {
    BatchFileSplit split;
    std::size_t count = 0, bytes = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::size_t size = lines[i].size() + 1;
        if (split.first_line.empty() || count == max_lines || (count > 0 && bytes + size > max_bytes)) {
            split.first_line.push_back(i);
            count = bytes = 0;
        }
        ++count;
        bytes += size;
    }
    if (split.first_line.empty()) split.first_line.push_back(0);
    if (split.first_line.size() == 1) {
        split.paths.push_back(out);
        return split;
    }
    const std::filesystem::path path(out);
    const std::string stem = (path.parent_path() / path.stem()).string();
    for (std::size_t f = 0; f < split.first_line.size(); ++f)
        split.paths.push_back(stem + "-" + std::to_string(f + 1) + path.extension().string());
    return split;
}

namespace {

// A line's JSON objects are small; a whole answer with logprobs stays far below this.
JsonLimits LineLimits() {
    JsonLimits limits;
    limits.max_bytes = 64u << 20;
    limits.what = "a batch output line";
    return limits;
}

[[noreturn]] void Refuse(const std::string& where, const std::string& field, const std::string& what) {
    throw InputError(where + ": " + field + ": " + what);
}

BatchOutputLine ReadLine(const json& value, const std::string& where) {
    if (!value.is_object()) Refuse(where, "line", "expected a JSON object, got " + JsonExcerpt(value));
    BatchOutputLine line;
    const auto id = value.find("custom_id");
    if (id == value.end()) Refuse(where, "custom_id", "missing");
    if (!id->is_string()) Refuse(where, "custom_id", "expected a string, got " + JsonExcerpt(*id));
    line.custom_id = id->get<std::string>();
    if (line.custom_id.empty()) Refuse(where, "custom_id", "empty");

    const auto error = value.find("error");
    const bool has_error = error != value.end() && !error->is_null();
    const auto response = value.find("response");
    bool has_response = response != value.end() && !response->is_null();
    if (has_response) {
        if (!response->is_object()) Refuse(where, "response", "expected an object, got " + JsonExcerpt(*response));
        long status_code = 200;
        if (const auto status = response->find("status_code"); status != response->end()) {
            if (!status->is_number_integer() || status->get<long long>() < 100 || status->get<long long>() > 599)
                Refuse(where, "response.status_code", "expected an HTTP status 100..599, got " + JsonExcerpt(*status));
            status_code = static_cast<long>(status->get<long long>());
        }
        const auto body = response->find("body");
        if (body != response->end() && !body->is_null()) {
            if (!body->is_object() && !body->is_string())
                Refuse(where, "response.body", "expected an object, got " + JsonExcerpt(*body));
            line.body = body->is_string() ? body->get<std::string>() : body->dump();
            line.status_code = status_code;
        } else if (response->contains("choices")) {
            // vLLM run-batch writes the completion itself as the response.
            line.body = response->dump();
            line.status_code = 200;
        } else if (has_error) {
            // vLLM run-batch's failed request: {"status_code": 400, "body": null} and the error beside it.
            has_response = false;
            if (response->contains("status_code")) line.status_code = status_code;
        } else {
            Refuse(where, "response", "has neither body nor choices");
        }
    }
    if (has_error) {
        std::string code, message;
        if (error->is_string()) {
            message = error->get<std::string>();
        } else if (error->is_object()) {
            if (const auto c = error->find("code"); c != error->end() && !c->is_null())
                code = c->is_string() ? c->get<std::string>() : c->dump();
            if (const auto m = error->find("message"); m != error->end() && m->is_string()) message = m->get<std::string>();
        } else {
            Refuse(where, "error", "expected an object or a string, got " + JsonExcerpt(*error));
        }
        if (code.empty() && message.empty()) message = error->dump();
        // A line with a response and an error: the response says more (its status).
        if (!has_response) line.error = code.empty() ? message : code + ": " + message;
    }
    if (!has_response && !has_error) Refuse(where, "response", "missing, and no error either");
    return line;
}

}  // namespace

BatchOutputFile ParseBatchOutput(std::string_view text, const std::string& file) {
    BatchOutputFile out;
    std::size_t at = 0;
    int number = 0;
    while (at < text.size()) {
        std::size_t end = text.find('\n', at);
        if (end == std::string_view::npos) end = text.size();
        // The last line with anything on it: a cut there is a file cut short.
        const bool last = end == text.size() || text.find_first_not_of(" \t\r\n", end) == std::string_view::npos;
        std::string_view raw = text.substr(at, end - at);
        at = end + 1;
        ++number;
        if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
        if (raw.find_first_not_of(" \t") == std::string_view::npos) continue;
        const std::string where = file + ": line " + std::to_string(number);
        json value;
        try {
            value = ReadJson(raw, where, LineLimits());
        } catch (const JsonSyntaxError& e) {
            if (last && e.at_end) {
                out.truncated = where + " stops inside its JSON (" + std::to_string(raw.size()) +
                                " bytes): left out";
                break;
            }
            throw;
        }
        BatchOutputLine line = ReadLine(value, where);
        line.file = file;
        line.line = number;
        out.lines.push_back(std::move(line));
    }
    return out;
}

namespace {

std::string ReadBatchFile(const std::string& path, const char* what) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(path + ": cannot read: " + ec.message());
    if (size > (std::uintmax_t{1} << 30)) throw InputError(path + ": larger than the 1 GB limit for " + what);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open");
    std::string text(static_cast<std::size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) throw InputError(path + ": cannot read it whole");
    return text;
}

}  // namespace

BatchOutputFile ReadBatchOutputFile(const std::string& path) {
    return ParseBatchOutput(ReadBatchFile(path, "a batch output file"), path);
}

std::vector<BatchRequest> ParseBatchRequests(std::string_view text, const std::string& file) {
    std::vector<BatchRequest> requests;
    JsonLimits limits = LineLimits();
    limits.what = "a batch request line";
    std::size_t at = 0;
    int number = 0;
    while (at < text.size()) {
        std::size_t end = text.find('\n', at);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view raw = text.substr(at, end - at);
        at = end + 1;
        ++number;
        if (raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
        const std::string where = file + ": line " + std::to_string(number);
        const json value = ReadJson(raw, where, limits);
        if (!value.is_object()) Refuse(where, "line", "expected a JSON object, got " + JsonExcerpt(value));
        const auto id = value.find("custom_id");
        if (id == value.end() || !id->is_string()) Refuse(where, "custom_id", "expected a string");
        const auto body = value.find("body");
        if (body == value.end() || !body->is_object()) Refuse(where, "body", "expected an object");
        requests.push_back({id->get<std::string>(), body->dump()});
    }
    return requests;
}

std::vector<BatchRequest> ReadBatchRequestFile(const std::string& path) {
    return ParseBatchRequests(ReadBatchFile(path, "a batch request file"), path);
}

}  // namespace gpm
