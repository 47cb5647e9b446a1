// Self-intersections: candidate pairs from a hashed uniform grid of face boxes, exact tests.
//
// The grid's cells are about as wide as the median face box, so an ordinary face covers a few
// cells and a cell holds a few faces. A pair of faces is examined in one cell only: the one
// holding the lowest corner of the intersection of their boxes, so nothing is tested twice and
// nothing needs a set of seen pairs. Faces much larger than the cells (more than kMaxCells cells)
// are not put in the grid; they are tested against everything through a packed R-tree, built
// only when there are such faces.
#include "mesh/internal/self_intersections.h"

#include <algorithm>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <cstdint>
#include <utility>

#include "geometry/triangle_intersection.h"
#include "mesh/internal/id_hash_table.h"

namespace shellforge::internal {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using Entry = std::pair<BgBox, int>;

constexpr std::int64_t kMaxCells = 64;

struct Box {
    Vec3 lo, hi;
    bool touches(const Box& o) const {
        return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
    }
};

using Cell = std::array<int, 3>;

bool sameCell(const Cell& a, const Cell& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

struct Grid {
    Vec3 origin;
    double width = 1.0;
    Cell cellOf(const Vec3& p) const {
        Cell c;
        for (int k = 0; k < 3; ++k) {
            constexpr double limit = 0x1p30;  // far cells share an index: slower, never wrong
            c[k] = int(std::clamp(std::floor((p[k] - origin[k]) / width), -limit, limit));
        }
        return c;
    }
    static std::int64_t cellsIn(const Cell& lo, const Cell& hi) {
        std::int64_t n = 1;
        for (int k = 0; k < 3; ++k) n *= std::int64_t(hi[k]) - lo[k] + 1;
        return n;
    }
};

std::uint64_t cellHash(const Cell& c) {
    return std::uint32_t(c[0]) ^
           mixBits((std::uint64_t(std::uint32_t(c[1])) << 32) ^ std::uint32_t(c[2]));
}

std::vector<Box> faceBoxes(const std::vector<Vec3>& points,
                           const std::vector<Triangle>& triangles) {
    std::vector<Box> boxes(triangles.size());
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const Vec3 &a = points[std::size_t(triangles[f][0])],
                   &b = points[std::size_t(triangles[f][1])],
                   &c = points[std::size_t(triangles[f][2])];
        boxes[f] = {a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)};
    }
    return boxes;
}

// Cells as wide as the median box: the mean would let a few huge faces make every cell hold
// everything (quadratic); with the median they are the "large" faces handled apart.
Grid makeGrid(const std::vector<Box>& boxes) {
    Grid grid;
    grid.origin = boxes.empty() ? Vec3::Zero() : boxes[0].lo;
    std::vector<double> extents(boxes.size());
    for (std::size_t f = 0; f < boxes.size(); ++f) {
        grid.origin = grid.origin.cwiseMin(boxes[f].lo);
        extents[f] = (boxes[f].hi - boxes[f].lo).maxCoeff();
    }
    double extent = 0.0;
    if (!extents.empty()) {
        const auto middle = extents.begin() + std::ptrdiff_t(extents.size() / 2);
        std::nth_element(extents.begin(), middle, extents.end());
        extent = *middle;
    }
    grid.width = std::isfinite(extent) && extent > 0.0 ? extent : 1.0;
    return grid;
}

// The faces of each occupied cell (compressed rows), and the faces left out as too large.
struct CellLists {
    std::vector<Cell> cells;
    std::vector<Cell> lowCell;  // per face, the cell of its box's low corner
    std::vector<int> offsets, faces, large;
};

CellLists fillCells(const Grid& grid, const std::vector<Box>& boxes) {
    CellLists out;
    std::vector<std::pair<Cell, Cell>> range(boxes.size());
    std::size_t incidences = 0;
    for (std::size_t f = 0; f < boxes.size(); ++f) {
        range[f] = {grid.cellOf(boxes[f].lo), grid.cellOf(boxes[f].hi)};
        out.lowCell.push_back(range[f].first);
        const std::int64_t n = Grid::cellsIn(range[f].first, range[f].second);
        if (n > kMaxCells)
            out.large.push_back(int(f));
        else
            incidences += std::size_t(n);
    }
    std::vector<int> cellOfIncidence, count;
    auto forEachCell = [&](std::size_t f, auto&& visit) {
        const auto& [lo, hi] = range[f];
        if (Grid::cellsIn(lo, hi) > kMaxCells) return;
        Cell c;
        for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
            for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
                for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2]) visit(c);
    };
    // Cell ids in order of first use. The table is sized for about two cells per face (a
    // surface mesh has fewer), and made as large as the incidences only when that is not enough.
    // Faces in file order are usually near their predecessors: a small direct-mapped cache of
    // recent cells saves most probes of the (large, randomly accessed) table.
    auto numberCells = [&](std::size_t maxCells) {
        out.cells.clear(), count.clear(), cellOfIncidence.clear();
        cellOfIncidence.reserve(incidences);
        IdHashTable table(maxCells);
        std::array<int, 8192> recent;
        recent.fill(-1);
        bool fits = true;
        for (std::size_t f = 0; f < boxes.size() && fits; ++f) {
            forEachCell(f, [&](const Cell& c) {
                if (!fits) return;
                const std::uint64_t hash = cellHash(c);
                int& cached = recent[mixBits(hash) >> 51];
                int id = cached;
                if (id < 0 || !sameCell(out.cells[std::size_t(id)], c)) {
                    id = table.findOrInsert(hash, int(out.cells.size()), [&](int k) {
                        return sameCell(out.cells[std::size_t(k)], c);
                    });
                    cached = id;
                }
                if (id == int(out.cells.size())) {
                    out.cells.push_back(c), count.push_back(0);
                    fits = out.cells.size() < maxCells;
                }
                ++count[std::size_t(id)];
                cellOfIncidence.push_back(id);
            });
        }
        return fits;
    };
    if (!numberCells(std::min(incidences, 2 * boxes.size()) + 1)) numberCells(incidences + 1);
    out.offsets.assign(out.cells.size() + 1, 0);
    for (std::size_t k = 0; k < count.size(); ++k) out.offsets[k + 1] = out.offsets[k] + count[k];
    std::vector<int> fill(out.offsets.begin(), out.offsets.end() - 1);
    out.faces.resize(incidences);
    std::size_t next = 0;
    for (std::size_t f = 0; f < boxes.size(); ++f) {
        forEachCell(f, [&](const Cell&) {
            out.faces[std::size_t(fill[std::size_t(cellOfIncidence[next++])]++)] = int(f);
        });
    }
    return out;
}

// Pairs of faces whose boxes touch, each once, with f < g.
template <class Visit>
void forEachCandidatePair(const std::vector<Box>& boxes, Visit&& visit) {
    const Grid grid = makeGrid(boxes);
    const CellLists lists = fillCells(grid, boxes);
    // A pair is visited in the cell of the low corner of its boxes' intersection (floor is
    // monotone, so that is the componentwise maximum of the faces' low cells): along each axis
    // one of the two faces must start in this cell.
    for (std::size_t k = 0; k < lists.cells.size(); ++k) {
        const Cell& c = lists.cells[k];
        const int begin = lists.offsets[k], end = lists.offsets[k + 1];
        for (int i = begin; i < end; ++i) {
            const int f = lists.faces[std::size_t(i)];
            const Cell& lf = lists.lowCell[std::size_t(f)];
            const Box& bf = boxes[std::size_t(f)];
            for (int j = i + 1; j < end; ++j) {
                const int g = lists.faces[std::size_t(j)];
                const Cell& lg = lists.lowCell[std::size_t(g)];
                if ((lf[0] != c[0] && lg[0] != c[0]) || (lf[1] != c[1] && lg[1] != c[1]) ||
                    (lf[2] != c[2] && lg[2] != c[2]) || !bf.touches(boxes[std::size_t(g)]))
                    continue;
                visit(std::min(f, g), std::max(f, g));
            }
        }
    }
    if (lists.large.empty()) return;
    std::vector<Entry> entries;
    entries.reserve(boxes.size());
    for (std::size_t f = 0; f < boxes.size(); ++f) {
        const Box& b = boxes[f];
        entries.emplace_back(
            BgBox(BgPoint(b.lo.x(), b.lo.y(), b.lo.z()), BgPoint(b.hi.x(), b.hi.y(), b.hi.z())),
            int(f));
    }
    const bgi::rtree<Entry, bgi::rstar<16, 4>> tree(entries.begin(), entries.end());  // packing
    std::vector<std::uint8_t> isLarge(boxes.size(), 0);
    for (int f : lists.large) isLarge[std::size_t(f)] = 1;
    for (int f : lists.large) {
        auto hit = [&](const Entry& e) {
            const int g = e.second;
            if (g != f && (!isLarge[std::size_t(g)] || f < g))
                visit(std::min(f, g), std::max(f, g));
        };
        tree.query(bgi::intersects(entries[std::size_t(f)].first),
                   boost::make_function_output_iterator(hit));
    }
}

}  // namespace

bool facesIntersect(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b) {
    // Corners of a found in b: ia[k] is the position in a, ib[k] in b.
    int ia[3], ib[3], shared = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (a[i] == b[j]) ia[shared] = i, ib[shared] = j, ++shared;
    auto P = [&](int v) -> const Vec3& { return points[std::size_t(v)]; };
    if (shared == 0) {
        return trianglesIntersect(P(a[0]), P(a[1]), P(a[2]), P(b[0]), P(b[1]), P(b[2]));
    }
    if (shared == 1) {
        const int i = ia[0], j = ib[0];
        return trianglesIntersectBesidesVertex(P(a[i]), P(a[(i + 1) % 3]), P(a[(i + 2) % 3]),
                                               P(b[(j + 1) % 3]), P(b[(j + 2) % 3]));
    }
    if (shared == 2) {
        const int p = a[3 - ia[0] - ia[1]], q = b[3 - ib[0] - ib[1]];
        return trianglesIntersectBesidesEdge(P(a[ia[0]]), P(a[ia[1]]), P(p), P(q));
    }
    return false;  // the same three vertices: a duplicate, which the repair removed
}

bool facesCross(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b) {
    auto P = [&](int v) -> const Vec3& { return points[std::size_t(v)]; };
    return trianglesCross(P(a[0]), P(a[1]), P(a[2]), P(b[0]), P(b[1]), P(b[2]));
}

SelfIntersectionCounts findSelfIntersections(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
    const std::function<void(int, int, const Vec3&, bool)>& onPair) {
    const std::vector<Box> boxes = faceBoxes(points, triangles);
    std::vector<std::pair<int, int>> found;
    forEachCandidatePair(boxes, [&](int f, int g) {
        if (facesIntersect(points, triangles[std::size_t(f)], triangles[std::size_t(g)]))
            found.emplace_back(f, g);
    });
    std::sort(found.begin(), found.end());  // the grid's order is deterministic; this one reads
    auto P = [&](int f, int i) -> const Vec3& {
        return points[std::size_t(triangles[std::size_t(f)][i])];
    };
    SelfIntersectionCounts counts;
    for (const auto& [f, g] : found) {
        const bool crosses =
            facesCross(points, triangles[std::size_t(f)], triangles[std::size_t(g)]);
        ++(crosses ? counts.crossing : counts.touching);
        const auto at =
            triangleIntersectionPoint(P(f, 0), P(f, 1), P(f, 2), P(g, 0), P(g, 1), P(g, 2));
        onPair(f, g, at.value_or(P(f, 0)), crosses);
    }
    return counts;
}

}  // namespace shellforge::internal
