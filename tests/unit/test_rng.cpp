#include <doctest/doctest.h>

#include <set>
#include <vector>

#include "tasks/core/rng.h"

TEST_CASE("Rng: the same seed gives the same numbers on every machine") {
    gpm::Rng a(42), b(42), c(43);
    const std::uint64_t first = a.Next();
    CHECK(first == b.Next());
    CHECK(first != c.Next());
    // Pinned values: a change to the generator changes every seeded experiment.
    gpm::Rng pinned(0);
    CHECK(pinned.Next() == 0x99EC5F36CB75F2B4ull);
}

TEST_CASE("Rng: Below and Between stay in range and reach every value") {
    gpm::Rng rng(7);
    std::set<int> seen;
    for (int i = 0; i < 1000; ++i) {
        const int v = rng.Between(-2, 3);
        CHECK(v >= -2);
        CHECK(v <= 3);
        seen.insert(v);
    }
    CHECK(seen.size() == 6);
    for (int i = 0; i < 1000; ++i) {
        const double u = rng.Unit();
        CHECK(u >= 0.0);
        CHECK(u < 1.0);
    }
}

TEST_CASE("Rng: Shuffle permutes and Derive gives independent streams") {
    gpm::Rng rng(1);
    std::vector<int> v{1, 2, 3, 4, 5, 6, 7, 8};
    rng.Shuffle(v);
    CHECK(std::multiset<int>(v.begin(), v.end()) == std::multiset<int>{1, 2, 3, 4, 5, 6, 7, 8});
    // Pinned: a change of Shuffle or Derive changes every stored experiment's seeds.
    CHECK(v == std::vector<int>{8, 1, 2, 5, 4, 3, 7, 6});
    CHECK(gpm::Rng::Derive(5, 0).Next() == 4840409016018813228ull);
    CHECK(gpm::Rng::Derive(5, 1).Next() == 6814913806103895440ull);
}
