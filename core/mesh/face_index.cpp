#include "mesh/face_index.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <boost/iterator/transform_iterator.hpp>

namespace shellforge {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

namespace {
using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using Entry = std::pair<BgBox, int>;
// The packed tree: R* parameters, nodes of 4..16 entries (the paper used 4..10; 16 packs 1M
// faces shallower). It is only read after the bulk load.
using PackedTree = bgi::rtree<Entry, bgi::rstar<16, 4>>;
// Faces added by local edits. Quadratic splitting: an R* insert (forced reinsertion) cost
// ~2.5 us a face, which made the tree updates the largest part of a small intersection.
using EditTree = bgi::rtree<Entry, bgi::quadratic<16, 4>>;

BgBox toBg(const Box3& b) {
    return BgBox(BgPoint(b.min.x(), b.min.y(), b.min.z()), BgPoint(b.max.x(), b.max.y(), b.max.z()));
}

enum FaceState : std::uint8_t { Absent = 0, InPacked = 1, InEdits = 2 };
}  // namespace

// Two trees: the packed one from the last build, whose entries for removed faces stay in place
// but are marked dead (state), and a small one with the faces inserted since. When the dead
// and edited entries reach a third of the live ones, everything is packed again, so queries
// stay as fast as on a fresh build and a local edit costs a small tree's insert.
struct FaceIndex::Tree {
    PackedTree packed;
    EditTree edits;
    std::vector<std::uint8_t> state;  // by face id
    std::size_t packedLive = 0;
    struct LoggedEdit {
        int face;
        Box3 box;
        bool inserted;
    };
    bool recording = false;
    std::vector<LoggedEdit> log;

    bool live(const Entry& e) const {
        const std::size_t f = std::size_t(e.second);
        return f < state.size() && state[f] == InPacked;
    }
    std::size_t size() const { return packedLive + edits.size(); }
    void setState(int face, FaceState s) {
        if (std::size_t(face) >= state.size()) state.resize(std::size_t(face) + 1, Absent);
        state[std::size_t(face)] = s;
    }
    void repackIfWorthIt() {
        const std::size_t stale = (packed.size() - packedLive) + edits.size();
        if (stale < 1024 || 3 * stale < size()) return;
        std::vector<Entry> entries;
        entries.reserve(size());
        for (const Entry& e : packed)
            if (live(e)) entries.push_back(e);
        for (const Entry& e : edits) entries.push_back(e);
        for (const Entry& e : edits) state[std::size_t(e.second)] = InPacked;
        packed = PackedTree(entries.begin(), entries.end());
        edits.clear();
        packedLive = packed.size();
    }
};

FaceIndex::FaceIndex() : m_tree(std::make_unique<Tree>()) {}
FaceIndex::~FaceIndex() = default;
FaceIndex::FaceIndex(const FaceIndex& other) : m_tree(std::make_unique<Tree>(*other.m_tree)) {
    m_tree->recording = false;
    m_tree->log.clear();
}
FaceIndex& FaceIndex::operator=(const FaceIndex& other) {
    if (this != &other) *this = FaceIndex(other);
    return *this;
}
FaceIndex::FaceIndex(FaceIndex&&) noexcept = default;
FaceIndex& FaceIndex::operator=(FaceIndex&&) noexcept = default;

void FaceIndex::build(const std::vector<Box3>& boxes) {
    // The range constructor packs the tree (bulk load), far faster than repeated inserts. The
    // entries are made on the fly from the boxes (Boost's packer supports iterators that return
    // values, not references) instead of first copying all of them into a vector: for 1M faces
    // that copy was 56 MB at the peak of meshing and a pass over memory.
    // (A struct, not a lambda: the packer assigns iterators, and lambdas are not assignable.)
    struct MakeEntry {
        const std::vector<Box3>* boxes;
        Entry operator()(std::size_t i) const { return Entry(toBg((*boxes)[i]), int(i)); }
    };
    const MakeEntry entry{&boxes};
    const auto first = boost::make_transform_iterator(boost::counting_iterator<std::size_t>(0), entry);
    const auto last = boost::make_transform_iterator(boost::counting_iterator<std::size_t>(boxes.size()), entry);
    Tree& t = *m_tree;
    t.packed = PackedTree(first, last);
    t.edits.clear();
    t.state.assign(boxes.size(), InPacked);
    t.packedLive = boxes.size();
}

void FaceIndex::insert(int face, const Box3& box) {
    Tree& t = *m_tree;
    if (t.recording) t.log.push_back({face, box, true});
    t.edits.insert(Entry(toBg(box), face));
    t.setState(face, InEdits);
    t.repackIfWorthIt();
}

void FaceIndex::insert(const std::vector<std::pair<int, Box3>>& faces) {
    Tree& t = *m_tree;
    // Packing costs about what the tree holds: worth it when the new faces are a good part.
    if (faces.size() < 64 || 4 * faces.size() < t.edits.size()) {
        for (const auto& [face, box] : faces) insert(face, box);
        return;
    }
    std::vector<Entry> entries(t.edits.begin(), t.edits.end());
    entries.reserve(entries.size() + faces.size());
    for (const auto& [face, box] : faces) {
        if (t.recording) t.log.push_back({face, box, true});
        entries.emplace_back(toBg(box), face);
        t.setState(face, InEdits);
    }
    t.edits = EditTree(entries.begin(), entries.end());
    t.repackIfWorthIt();
}

bool FaceIndex::remove(int face, const Box3& box) {
    Tree& t = *m_tree;
    if (face < 0 || std::size_t(face) >= t.state.size()) return false;
    std::uint8_t& s = t.state[std::size_t(face)];
    if (s == InPacked) {
        s = Absent;
        --t.packedLive;
        if (t.recording) t.log.push_back({face, box, false});
        t.repackIfWorthIt();
        return true;
    }
    if (s == InEdits && t.edits.remove(Entry(toBg(box), face)) > 0) {
        s = Absent;
        if (t.recording) t.log.push_back({face, box, false});
        return true;
    }
    return false;
}

void FaceIndex::startRecording() {
    m_tree->log.clear();
    m_tree->recording = true;
}

void FaceIndex::undoRecorded() {
    Tree& t = *m_tree;
    t.recording = false;
    std::vector<Tree::LoggedEdit> log = std::move(t.log);
    t.log.clear();
    for (auto it = log.rbegin(); it != log.rend(); ++it) {
        if (it->inserted)
            remove(it->face, it->box);
        else
            insert(it->face, it->box);
    }
}

void FaceIndex::stopRecording() {
    m_tree->recording = false;
    m_tree->log.clear();
}

std::vector<int> FaceIndex::query(const Box3& box) const {
    const Tree& t = *m_tree;
    std::vector<int> faces;
    const BgBox b = toBg(box);
    t.packed.query(bgi::intersects(b), boost::make_function_output_iterator([&](const Entry& e) {
                       if (t.live(e)) faces.push_back(e.second);
                   }));
    t.edits.query(bgi::intersects(b),
                  boost::make_function_output_iterator([&](const Entry& e) { faces.push_back(e.second); }));
    return faces;
}

std::vector<int> FaceIndex::querySegment(const Vec3& a, const Vec3& b) const {
    const Tree& t = *m_tree;
    using BgSegment = bg::model::segment<BgPoint>;
    const BgSegment segment(BgPoint(a.x(), a.y(), a.z()), BgPoint(b.x(), b.y(), b.z()));
    std::vector<int> faces;
    t.packed.query(bgi::intersects(segment), boost::make_function_output_iterator([&](const Entry& e) {
                       if (t.live(e)) faces.push_back(e.second);
                   }));
    t.edits.query(bgi::intersects(segment),
                  boost::make_function_output_iterator([&](const Entry& e) { faces.push_back(e.second); }));
    return faces;
}

std::size_t FaceIndex::size() const { return m_tree->size(); }

namespace {
// Nearest faces in batches: the k nearest live entries of each tree by box distance, then 4k
// when the caller wants more, skipping what was already handed out. A batch hands out only
// what is nearer than the k-th of every tree that had k, so the order is exact across both
// trees. (Boost's incremental query with k = size() keeps and re-sorts an ever growing
// candidate list: 100 ms per query on an 800k-face mesh.)
class RTreeNearestCursor final : public FaceIndex::NearestCursor {
public:
    RTreeNearestCursor(const FaceIndex::Tree& tree, const Vec3& p) : m_tree(tree), m_point(p.x(), p.y(), p.z()) {}
    bool next(int& face, double& distance) override {
        while (m_next == m_batch.size()) {
            if (m_exhausted) return false;
            refill();
        }
        face = m_batch[m_next].second;
        distance = m_batch[m_next].first;
        ++m_next;
        return true;
    }

private:
    void refill() {
        std::vector<std::pair<double, int>> found;
        double bound = std::numeric_limits<double>::infinity();
        const auto collect = [&](const auto& tree, const auto& predicate) {
            std::size_t count = 0;
            double farthest = 0.0;
            tree.query(bgi::nearest(m_point, unsigned(m_k)) && bgi::satisfies(predicate),
                       boost::make_function_output_iterator([&](const Entry& e) {
                           const double d = bg::distance(m_point, e.first);
                           found.emplace_back(d, e.second);
                           farthest = std::max(farthest, d);
                           ++count;
                       }));
            if (count == m_k) bound = std::min(bound, farthest);
        };
        collect(m_tree.packed, [this](const Entry& e) { return m_tree.live(e); });
        collect(m_tree.edits, [](const Entry&) { return true; });
        std::sort(found.begin(), found.end());
        for (const auto& f : found)
            if (f.first <= bound && m_handedOut.insert(f.second).second) m_batch.push_back(f);
        // Neither tree had k: everything live has been seen.
        m_exhausted = bound == std::numeric_limits<double>::infinity();
        m_k *= 4;
    }

    const FaceIndex::Tree& m_tree;
    BgPoint m_point;
    std::size_t m_k = 16;
    bool m_exhausted = false;
    std::vector<std::pair<double, int>> m_batch;  // handed out in this order
    std::size_t m_next = 0;
    std::unordered_set<int> m_handedOut;
};
}  // namespace

std::unique_ptr<FaceIndex::NearestCursor> FaceIndex::nearestCursor(const Vec3& p) const {
    return std::make_unique<RTreeNearestCursor>(*m_tree, p);
}

}  // namespace shellforge
