// Benchmark: the long run of the intersection property test's generator (tests/core/
// intersect_pair_generator.h): thousands of random pairs of every surface kind, intersected
// through the model reader. Prints the success rate per kind pair and per refusal family, the
// internal failures and invariant violations (each with its model file with --verbose) and the
// slowest pairs. Never asserts; ctest smoke-runs it on one pair of each kind pair.
//
//   bench_intersect_property [--pairs 3000] [--seed 1000] [--min-band-alpha 0.2] [--verbose]
//   bench_intersect_property --only SEED KIND_A KIND_B    (one pair: its model file and outcome)
//
// Pair i of a run has the kinds kindPairs()[i % 28] and the seed `seed + i`, as in the test.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "geometry/heap_reuse.h"
#include "../core/intersect_pair_generator.h"

using namespace shellforge;
using namespace shellforge::property;

namespace {

struct Tally {
    int pairs = 0, success = 0, noCurve = 0, lowBand = 0, refused = 0, internal = 0, violation = 0;
    std::array<int, 5> bandCauses{};  // by PairOutcome::BandCause
    void add(const PairOutcome& o) {
        ++pairs;
        switch (o.status) {
        case PairOutcome::Status::Success:
            ++success;
            if (o.curves == 0) ++noCurve;
            if (o.bandBelowFloor) ++lowBand;
            ++bandCauses[std::size_t(o.bandCause)];
            break;
        case PairOutcome::Status::Refused: ++refused; break;
        case PairOutcome::Status::Internal: ++internal; break;
        case PairOutcome::Status::Violation: ++violation; break;
        }
    }
};

const char* statusName(PairOutcome::Status s) {
    switch (s) {
    case PairOutcome::Status::Success: return "success";
    case PairOutcome::Status::Refused: return "refused";
    case PairOutcome::Status::Internal: return "internal failure";
    case PairOutcome::Status::Violation: return "invariant violated";
    }
    return "?";
}

int kindIndex(const std::string& name) {
    for (int k = 0; k < kKindCount; ++k)
        if (name == kKinds[std::size_t(k)]) return k;
    std::fprintf(stderr, "unknown kind %s\n", name.c_str());
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    int pairs = 3000;
    std::uint64_t seed = 1000;
    double minBandAlpha = 0.2;
    bool verbose = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--pairs" && i + 1 < argc) {
            pairs = std::atoi(argv[++i]);
        } else if (arg == "--seed" && i + 1 < argc) {
            seed = std::strtoull(argv[++i], nullptr, 10);
        } else if (arg == "--min-band-alpha" && i + 1 < argc) {
            minBandAlpha = std::atof(argv[++i]);
        } else if (arg == "--verbose") {
            verbose = true;
        } else if (arg == "--only" && i + 3 < argc) {
            const std::uint64_t s = std::strtoull(argv[i + 1], nullptr, 10);
            const PairCase pair = makePair(kindIndex(argv[i + 2]), kindIndex(argv[i + 3]), s);
            std::printf("%s\n", pair.json.c_str());
            const PairOutcome o = runPair(pair, minBandAlpha);
            std::printf("%s: %s%s%s (%d curves, band min alpha %.3f (input %.3f, node to kept "
                        "%.3f), %.3f s)\n",
                        pair.label().c_str(), statusName(o.status), o.family.empty() ? "" : ", ",
                        o.family.c_str(), o.curves, o.bandMinAlpha, o.bandInputMin,
                        o.bandNodeToKept, o.seconds);
            if (!o.message.empty()) std::printf("%s\n", o.message.c_str());
            return 0;
        } else {
            std::fprintf(stderr,
                         "usage: %s [--pairs N] [--seed S] [--min-band-alpha A] [--verbose] | "
                         "--only SEED KIND_A KIND_B\n",
                         argv[0]);
            return 2;
        }
    }
    const auto kinds = kindPairs();
    std::map<std::pair<int, int>, Tally> perKind;
    std::map<std::string, int> refusedFamilies, internalFamilies;
    Tally total;
    struct Timed {
        double seconds;
        std::string label;
        std::size_t faces;
    };
    std::vector<Timed> times;
    std::vector<std::string> lowBands;  // each band below the floor, with its cause
    double seconds = 0.0;
    for (int i = 0; i < pairs; ++i) {
        const auto kp = kinds[std::size_t(i) % kinds.size()];
        const PairCase pair = makePair(kp.first, kp.second, seed + std::uint64_t(i));
        const PairOutcome o = runPair(pair, minBandAlpha);
        perKind[kp].add(o);
        if (o.bandCause != PairOutcome::BandCause::Good) {
            char line[256];
            std::snprintf(line, sizeof line, "%s: band min alpha %.4f, input %.4f, node to kept %.3f, smallest fixed wedge %.1f deg: (%c)",
                          pair.label().c_str(), o.bandMinAlpha, o.bandInputMin, o.bandNodeToKept,
                          o.wedgeDegrees, char('a' + int(o.bandCause) - 1));
            lowBands.push_back(line);
        }
        total.add(o);
        seconds += o.seconds;
        times.push_back({o.seconds, pair.label(), o.faces});
        if (o.status == PairOutcome::Status::Refused) ++refusedFamilies[o.family];
        if (o.status == PairOutcome::Status::Internal) ++internalFamilies[o.family];
        if (o.status == PairOutcome::Status::Violation) ++internalFamilies["invariant violated"];
        // Refusals by label only (their models come from --only): what the next fix takes.
        if (verbose && o.status == PairOutcome::Status::Refused)
            std::printf("%s: refused, %s\n", pair.label().c_str(), o.family.c_str());
        if (verbose && (o.status == PairOutcome::Status::Internal ||
                        o.status == PairOutcome::Status::Violation))
            std::printf("%s: %s: %s\n%s\n", pair.label().c_str(), statusName(o.status),
                        o.message.c_str(), pair.json.c_str());
    }
    std::printf("%-22s %6s %8s %8s %8s %8s %8s %9s\n", "kinds", "pairs", "success", "%",
                "band<min", "refused", "internal", "violation");
    const auto row = [](const std::string& name, const Tally& t) {
        std::printf("%-22s %6d %8d %7.1f%% %8d %8d %8d %9d\n", name.c_str(), t.pairs, t.success,
                    100.0 * t.success / std::max(1, t.pairs), t.lowBand, t.refused, t.internal,
                    t.violation);
    };
    for (const auto& [kp, t] : perKind)
        row(std::string(kKinds[std::size_t(kp.first)]) + " x " + kKinds[std::size_t(kp.second)], t);
    row("all", total);
    std::printf("successes without a curve (surfaces apart): %d; with a band min alpha below %.2f "
                "(band<min): %d\n",
                total.noCurve, minBandAlpha, total.lowBand);
    std::printf("bands below %.2f by cause:\n", minBandAlpha);
    std::printf("  (a) no worse than the faces it took out or moved %5d\n",
                total.bandCauses[std::size_t(PairOutcome::BandCause::NoWorseThanInput)]);
    std::printf("  (b) a curve node within %.2f edge of a fixed node%6d\n", kNearKeptFraction,
                total.bandCauses[std::size_t(PairOutcome::BandCause::CurveByKeptNode)]);
    std::printf("  (c) the band's own meshing                       %6d\n",
                total.bandCauses[std::size_t(PairOutcome::BandCause::OwnMeshing)]);
    std::printf("  (d) bound by a wedge under 6.7 deg between fixed edges%6d\n",
                total.bandCauses[std::size_t(PairOutcome::BandCause::WedgeBound)]);
    if (verbose)
        for (const auto& l : lowBands) std::printf("  %s\n", l.c_str());
    std::printf("refusals (documented):\n");
    for (const auto& [f, n] : refusedFamilies) std::printf("  %-34s %6d\n", f.c_str(), n);
    std::printf("internal failures and invariant violations:\n");
    for (const auto& [f, n] : internalFamilies) std::printf("  %-34s %6d\n", f.c_str(), n);
    std::sort(times.begin(), times.end(), [](const Timed& a, const Timed& b) { return a.seconds > b.seconds; });
    std::printf("intersect time: %.2f s in all, %.2f ms per pair; slowest:\n", seconds,
                1e3 * seconds / std::max(1, pairs));
    for (std::size_t i = 0; i < std::min<std::size_t>(8, times.size()); ++i)
        std::printf("  %8.1f ms  %6zu faces  %s\n", 1e3 * times[i].seconds, times[i].faces,
                    times[i].label.c_str());
    return 0;
}
