// Loading ARC folders in the app: the parallel loader parses contiguous parts of a
// folder on several threads and joins them in order, so the set and its error list
// are exactly those of one thread.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "app/sources/arc_source.h"

namespace {

std::vector<std::string> Ids(const gpm::ArcTaskSet& set) {
    std::vector<std::string> ids;
    for (const gpm::ArcTask& t : set.tasks) ids.push_back(t.id);
    return ids;
}

}  // namespace

TEST_CASE("a large folder parsed on 4 threads loads in file order, its errors in file order, as on one") {
    // 300 files: more than a thread's share (64), so 4 parts are joined.
    const auto dir = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "arc-parallel";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::set<int> broken = {0, 74, 75, 150, 299};  // at the ends of parts and inside them
    std::vector<std::string> expected;
    for (int i = 0; i < 300; ++i) {
        char id[16];
        std::snprintf(id, sizeof id, "t%03d", i);
        std::ofstream(dir / (std::string(id) + ".json"))
            << (broken.count(i) ? "{" : R"({"train": [{"input": [[1]], "output": [[2]]}], "test": [{"input": [[1]]}]})");
        if (!broken.count(i)) expected.push_back(id);
    }
    const gpm::ArcTaskSet parallel = gpm::LoadArcTasks(dir, gpm::ArcSplit::All, gpm::ParallelArcFileLoader(4));
    const gpm::ArcTaskSet serial = gpm::LoadArcTasks(dir);
    CHECK(Ids(parallel) == expected);
    CHECK(Ids(serial) == expected);
    REQUIRE(parallel.errors.size() == 5);
    CHECK(parallel.errors == serial.errors);
    const char* files[] = {"t000.json", "t074.json", "t075.json", "t150.json", "t299.json"};
    for (size_t i = 0; i < 5; ++i) CHECK(parallel.errors[i].find(files[i]) != std::string::npos);
}
