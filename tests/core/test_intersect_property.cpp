// Issue 10 item 6: random pairs of every surface kind intersected through the model reader.
// Every pair either succeeds with valid meshes or is refused for a documented reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "intersect_pair_generator.h"

using namespace shellforge;
using namespace shellforge::property;

TEST(IntersectProperty, RandomPairsSucceedOrAreRefusedForADocumentedReason) {
    const auto kinds = kindPairs();
    const int pairs = 10 * int(kinds.size());  // 280: ten of each kind pair
    int success = 0, noCurve = 0;
    std::map<std::string, int> refused, internal;
    std::vector<std::string> failures;
    for (int i = 0; i < pairs; ++i) {
        const auto [ka, kb] = kinds[std::size_t(i) % kinds.size()];
        const PairCase pair = makePair(ka, kb, std::uint64_t(1000 + i));
        const PairOutcome o = runPair(pair);
        switch (o.status) {
        case PairOutcome::Status::Success:
            ++success;
            if (o.curves == 0) ++noCurve;
            break;
        case PairOutcome::Status::Refused: ++refused[o.family]; break;
        case PairOutcome::Status::Internal:
            ++internal[o.family];
            failures.push_back(pair.label() + ": " + o.family + ": " + o.message + "\n" + pair.json);
            break;
        case PairOutcome::Status::Violation:
            failures.push_back(pair.label() + ": " + o.message + "\n" + pair.json);
            break;
        }
    }
    std::printf("%d pairs: %d succeeded (%d without a curve), %.1f%%\n", pairs, success, noCurve,
                100.0 * success / pairs);
    for (const auto& [f, n] : refused) std::printf("  refused, %s: %d\n", f.c_str(), n);
    for (const auto& [f, n] : internal) std::printf("  internal failure, %s: %d\n", f.c_str(), n);
    for (const auto& f : failures) std::printf("FAILED %s\n", f.c_str());
    EXPECT_TRUE(failures.empty());
}
