#include "mesh/internal/facet_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace shellforge::internal {
namespace {

constexpr int kUnset = -3;

// The edge of t joining a and b (either direction), or -1.
int edgeIndex(const Triangle& t, int a, int b) {
    for (int j = 0; j < 3; ++j) {
        const int u = t[j], w = t[(j + 1) % 3];
        if ((u == a && w == b) || (u == b && w == a)) return j;
    }
    return -1;
}

void buildStars(const std::vector<Triangle>& triangles, int vertexCount, FacetTopology& topo) {
    topo.starOffsets.assign(std::size_t(vertexCount) + 1, 0);
    for (const Triangle& t : triangles)
        for (int v : t) ++topo.starOffsets[std::size_t(v) + 1];
    std::partial_sum(topo.starOffsets.begin(), topo.starOffsets.end(), topo.starOffsets.begin());
    topo.starFaces.resize(triangles.size() * 3);
    std::vector<int> fill(topo.starOffsets.begin(), topo.starOffsets.end() - 1);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int v : triangles[f]) topo.starFaces[std::size_t(fill[std::size_t(v)]++)] = int(f);
}

}  // namespace

FacetTopology buildTopology(const std::vector<Triangle>& triangles, int vertexCount) {
    FacetTopology topo;
    buildStars(triangles, vertexCount, topo);
    topo.across.assign(triangles.size(), {kUnset, kUnset, kUnset});
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        for (int i = 0; i < 3; ++i) {
            if (topo.across[f][i] != kUnset) continue;  // set from a lower face
            const int a = triangles[f][i], b = triangles[f][(i + 1) % 3];
            int other = -1, count = 0;
            topo.forEachFaceOfEdge(triangles, a, b, [&](int g) {
                if (g != int(f)) other = g, ++count;
            });
            if (count == 0) {
                topo.across[f][i] = kBoundaryEdge;
            } else if (count == 1) {
                topo.across[f][i] = other;
                topo.across[std::size_t(other)][edgeIndex(triangles[std::size_t(other)], a, b)] =
                    int(f);
            } else {
                topo.forEachFaceOfEdge(triangles, a, b, [&](int g) {
                    topo.across[std::size_t(g)][edgeIndex(triangles[std::size_t(g)], a, b)] =
                        kNonManifoldEdge;
                });
                topo.nonManifoldEdges.push_back({a, b, int(f)});
            }
        }
    }
    return topo;
}

namespace {

// Breadth-first over manifold edges: component ids and flips relative to each component's
// lowest face. Returns the number of components; marks those found non-orientable.
int walkComponents(const std::vector<Triangle>& triangles, const FacetTopology& topo,
                   std::vector<int>& component, std::vector<std::uint8_t>& flip,
                   std::vector<std::uint8_t>& nonOrientable) {
    const std::size_t n = triangles.size();
    component.assign(n, -1);
    flip.assign(n, 0);
    std::vector<int> queue;
    queue.reserve(n);
    int count = 0;
    for (std::size_t root = 0; root < n; ++root) {
        if (component[root] >= 0) continue;
        const int c = count++;
        nonOrientable.push_back(0);
        component[root] = c;
        queue.assign(1, int(root));
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const int f = queue[head];
            for (int i = 0; i < 3; ++i) {
                const int g = topo.across[std::size_t(f)][i];
                if (g < 0) continue;
                const int a = triangles[std::size_t(f)][i];
                const Triangle& tg = triangles[std::size_t(g)];
                const int j = edgeIndex(tg, a, triangles[std::size_t(f)][(i + 1) % 3]);
                const bool sameDirection = tg[j] == a;  // a->b in both: one must turn over
                const std::uint8_t want = flip[std::size_t(f)] ^ std::uint8_t(sameDirection);
                if (component[std::size_t(g)] < 0) {
                    component[std::size_t(g)] = c;
                    flip[std::size_t(g)] = want;
                    queue.push_back(g);
                } else if (flip[std::size_t(g)] != want) {
                    nonOrientable[std::size_t(c)] = 1;
                }
            }
        }
    }
    return count;
}

// Components with a boundary edge, or a non-manifold edge not used by exactly two of their faces.
std::vector<std::uint8_t> openComponents(const std::vector<Triangle>& triangles,
                                         const FacetTopology& topo,
                                         const std::vector<int>& component, int count) {
    std::vector<std::uint8_t> open(std::size_t(count), 0);
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        for (int g : topo.across[f]) {
            if (g == kBoundaryEdge) open[std::size_t(component[f])] = 1;
        }
    }
    std::vector<int> faces;
    for (const FacetTopology::Edge& e : topo.nonManifoldEdges) {
        faces.clear();
        topo.forEachFaceOfEdge(triangles, e.a, e.b, [&](int g) { faces.push_back(g); });
        for (int g : faces) {
            const int c = component[std::size_t(g)];
            const auto same = std::count_if(faces.begin(), faces.end(),
                                            [&](int h) { return component[std::size_t(h)] == c; });
            if (same != 2) open[std::size_t(c)] = 1;
        }
    }
    return open;
}

void turnOver(Triangle& t, std::array<int, 3>& across) {
    std::swap(t[1], t[2]);
    std::swap(across[0], across[2]);  // edges 0 1 2 become the old 2 1 0, reversed
}

}  // namespace

OrientationSummary orientComponents(std::vector<Triangle>& triangles, FacetTopology& topo,
                                    const std::vector<Vec3>& points, const Vec3& reference) {
    OrientationSummary out;
    std::vector<std::uint8_t> flip, nonOrientable;
    out.components = walkComponents(triangles, topo, out.component, flip, nonOrientable);
    const std::vector<std::uint8_t> open =
        openComponents(triangles, topo, out.component, out.components);
    const std::size_t nc = std::size_t(out.components);
    std::vector<double> volume(nc, 0.0);
    std::vector<int> size(nc, 0), flipped(nc, 0);
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const Triangle& t = triangles[f];
        const Vec3 a = points[std::size_t(t[0])] - reference,
                   b = points[std::size_t(t[1])] - reference,
                   c = points[std::size_t(t[2])] - reference;
        const double v = a.dot(b.cross(c)) / 6.0;
        const std::size_t k = std::size_t(out.component[f]);
        volume[k] += flip[f] ? -v : v;
        ++size[k];
        flipped[k] += flip[f];
    }
    std::vector<std::uint8_t> invert(nc, 0);
    for (std::size_t k = 0; k < nc; ++k) {
        const bool closed = !open[k] && !nonOrientable[k];
        invert[k] = closed ? volume[k] < 0.0 : 2 * flipped[k] > size[k];
        if (closed) out.closedVolume += std::fabs(volume[k]);
        out.openComponents += open[k];
        out.nonOrientableComponents += nonOrientable[k];
    }
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        if (flip[f] ^ invert[std::size_t(out.component[f])]) {
            turnOver(triangles[f], topo.across[f]);
            ++out.facesFlipped;
        }
    }
    return out;
}

int findNonManifoldVertices(const std::vector<Triangle>& triangles, const FacetTopology& topo,
                            const std::function<void(int, int)>& onDefect) {
    std::vector<std::array<int, 2>> others;  // (other vertex, local face), reused
    std::vector<int> parent;
    auto root = [&](int x) {
        while (parent[std::size_t(x)] != x)
            x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
        return x;
    };
    int count = 0;
    const int vertexCount = int(topo.starOffsets.size()) - 1;
    for (int v = 0; v < vertexCount; ++v) {
        const int begin = topo.starOffsets[std::size_t(v)],
                  k = topo.starOffsets[std::size_t(v) + 1] - begin;
        if (k < 2) continue;
        others.clear();
        for (int l = 0; l < k; ++l) {
            for (int w : triangles[std::size_t(topo.starFaces[std::size_t(begin + l)])]) {
                if (w != v) others.push_back({w, l});
            }
        }
        std::sort(others.begin(), others.end());
        parent.resize(std::size_t(k));
        std::iota(parent.begin(), parent.end(), 0);
        int groups = k;
        for (std::size_t i = 1; i < others.size(); ++i) {
            if (others[i][0] != others[i - 1][0]) continue;  // faces sharing edge v w are joined
            const int r1 = root(others[i][1]), r2 = root(others[i - 1][1]);
            if (r1 != r2) parent[std::size_t(r1)] = r2, --groups;
        }
        if (groups > 1) {
            ++count;
            onDefect(v, topo.starFaces[std::size_t(begin)]);
        }
    }
    return count;
}

BoundarySummary findBoundaryLoops(const std::vector<Triangle>& triangles, const FacetTopology& topo,
                                  int vertexCount) {
    std::vector<std::array<int, 2>> edges;
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int i = 0; i < 3; ++i)
            if (topo.across[f][i] == kBoundaryEdge)
                edges.push_back({triangles[f][i], triangles[f][(i + 1) % 3]});
    // Edges at each vertex (compressed rows), and a cursor past the used ones.
    std::vector<int> offsets(std::size_t(vertexCount) + 1, 0), incident(edges.size() * 2);
    for (const auto& e : edges) ++offsets[std::size_t(e[0]) + 1], ++offsets[std::size_t(e[1]) + 1];
    std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
    std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
    for (std::size_t e = 0; e < edges.size(); ++e)
        for (int v : edges[e]) incident[std::size_t(cursor[std::size_t(v)]++)] = int(e);
    std::copy(offsets.begin(), offsets.end() - 1, cursor.begin());
    std::vector<std::uint8_t> used(edges.size(), 0);
    BoundarySummary out;
    out.edges = int(edges.size());
    for (std::size_t e0 = 0; e0 < edges.size(); ++e0) {
        if (used[e0]) continue;
        ++out.loops;
        used[e0] = 1;
        const int start = edges[e0][0];
        int at = edges[e0][1];
        while (at != start) {  // each step uses an edge: at most edges.size() steps in all
            int& c = cursor[std::size_t(at)];
            while (c < offsets[std::size_t(at) + 1] && used[std::size_t(incident[std::size_t(c)])])
                ++c;
            if (c == offsets[std::size_t(at) + 1]) break;  // an open chain
            const auto& e = edges[std::size_t(incident[std::size_t(c)])];
            used[std::size_t(incident[std::size_t(c)])] = 1;
            at = e[0] == at ? e[1] : e[0];
        }
    }
    return out;
}

}  // namespace shellforge::internal
