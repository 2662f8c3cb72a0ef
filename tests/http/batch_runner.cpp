#include "tests/http/batch_runner.h"

#include <fstream>
#include <stdexcept>

namespace gpm::testing {

using nlohmann::json;

std::string AnswerBatchLine(const std::string& request_line, const AnswerFunction& answer, BatchOutputShape shape) {
    const json request = json::parse(request_line);
    const std::string url = request.at("url").get<std::string>();
    const FakeAnswer a = answer(request.at("body"), url == "/v1/chat/completions");
    static int counter = 0;
    json line = {{"id", "batch_req_" + std::to_string(++counter)}, {"custom_id", request.at("custom_id")}};
    if (shape == BatchOutputShape::VllmWithoutStatus) {
        line["response"] = a.body;
    } else {
        line["response"] = {{"status_code", a.status}, {"request_id", "req_" + std::to_string(counter)}, {"body", a.body}};
        line["error"] = nullptr;
    }
    return line.dump();
}

int RunFakeBatch(const std::string& in, const std::string& out, const AnswerFunction& answer, BatchOutputShape shape) {
    std::ifstream input(in);
    if (!input) throw std::runtime_error("cannot read " + in);
    std::ofstream output(out, std::ios::binary);
    int lines = 0;
    for (std::string line; std::getline(input, line);) {
        if (line.empty()) continue;
        output << AnswerBatchLine(line, answer, shape) << '\n';
        ++lines;
    }
    return lines;
}

}  // namespace gpm::testing
