#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "geometry/surface.h"
#include "mesh/face_index.h"
#include "mesh/structured_mesh.h"

using namespace shellforge;

TEST(FaceIndex, QueryMatchesBruteForce) {
    auto cyl = makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, 1e-9);
    const ShellMesh m = meshStructured(*cyl, SideParameters::uniform(40, 20), 1e-9);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coord(-1.2, 1.2), height(-0.2, 2.2);
    for (int q = 0; q < 50; ++q) {
        const Vec3 c(coord(rng), coord(rng), height(rng));
        Box3 box{c - Vec3::Constant(0.15), c + Vec3::Constant(0.15)};
        auto found = m.faceIndex().query(box);
        std::sort(found.begin(), found.end());
        std::vector<int> expected;
        for (auto f : m.mesh().faces()) {
            const Box3 b = m.faceBox(f);
            if ((b.min.array() <= box.max.array()).all() && (b.max.array() >= box.min.array()).all()) expected.push_back(f.idx());
        }
        EXPECT_EQ(found, expected);
    }
}

TEST(FaceIndex, InsertAndRemoveForLocalEdits) {
    FaceIndex index;
    index.build({Box3{Vec3(0, 0, 0), Vec3(1, 1, 1)}, Box3{Vec3(2, 2, 2), Vec3(3, 3, 3)}});
    EXPECT_EQ(index.size(), 2u);
    const Box3 moved{Vec3(5, 5, 5), Vec3(6, 6, 6)};
    EXPECT_TRUE(index.remove(1, Box3{Vec3(2, 2, 2), Vec3(3, 3, 3)}));
    EXPECT_FALSE(index.remove(1, Box3{Vec3(2, 2, 2), Vec3(3, 3, 3)}));
    index.insert(1, moved);
    EXPECT_EQ(index.query(Box3{Vec3(5.5, 5.5, 5.5), Vec3(5.6, 5.6, 5.6)}), std::vector<int>{1});
    EXPECT_TRUE(index.query(Box3{Vec3(2.5, 2.5, 2.5), Vec3(2.6, 2.6, 2.6)}).empty());
}

TEST(FaceIndex, NearestFaceIsExact) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0), 1e-9);
    const ShellMesh m = meshStructured(*plane, SideParameters::uniform(10, 10), 1e-9);
    double distance = 0;
    const auto f = m.nearestFace(Vec3(3.2, 7.7, 0.5), &distance);
    ASSERT_TRUE(f.is_valid());
    EXPECT_NEAR(distance, 0.5, 1e-12);
    for (auto v : m.mesh().fv_range(f)) {
        const Vec3 p = m.position(v);
        EXPECT_GE(p.x(), 3.0 - 1e-12);
        EXPECT_LE(p.x(), 4.0 + 1e-12);
        EXPECT_GE(p.y(), 7.0 - 1e-12);
        EXPECT_LE(p.y(), 8.0 + 1e-12);
    }
    // Far outside: the nearest face is at the corner.
    m.nearestFace(Vec3(-3, -4, 0), &distance);
    EXPECT_NEAR(distance, 5.0, 1e-12);
}

// Local edits go to a second tree and dead entries of the packed one are skipped; many edits
// repack. Queries and the nearest order must match brute force through all of that.
TEST(FaceIndex, ManyEditsKeepQueriesAndNearestOrderExact) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coord(0.0, 10.0), size(0.01, 0.3);
    const auto randomBox = [&] {
        const Vec3 c(coord(rng), coord(rng), coord(rng));
        const Vec3 h(size(rng), size(rng), size(rng));
        return Box3{c - h, c + h};
    };
    std::vector<Box3> boxes(3000);
    for (Box3& b : boxes) b = randomBox();
    FaceIndex index;
    index.build(boxes);
    std::vector<bool> alive(boxes.size(), true);
    for (int round = 0; round < 6; ++round) {
        // Move 400 faces, delete 100, add 100 new ones.
        for (int k = 0; k < 600; ++k) {
            const std::size_t f = std::size_t(rng() % boxes.size());
            if (!alive[f]) continue;
            ASSERT_TRUE(index.remove(int(f), boxes[f]));
            if (k < 500) {
                boxes[f] = randomBox();
                index.insert(int(f), boxes[f]);
            } else {
                alive[f] = false;
            }
        }
        for (int k = 0; k < 100; ++k) {
            boxes.push_back(randomBox());
            alive.push_back(true);
            index.insert(int(boxes.size() - 1), boxes.back());
        }
        std::size_t live = 0;
        for (bool a : alive) live += a;
        ASSERT_EQ(index.size(), live);
        for (int q = 0; q < 20; ++q) {
            const Box3 box = randomBox();
            auto found = index.query(box);
            std::sort(found.begin(), found.end());
            std::vector<int> expected;
            for (std::size_t f = 0; f < boxes.size(); ++f)
                if (alive[f] && (boxes[f].min.array() <= box.max.array()).all() &&
                    (boxes[f].max.array() >= box.min.array()).all())
                    expected.push_back(int(f));
            EXPECT_EQ(found, expected);
        }
        // Nearest: every live face once, in non-decreasing box distance.
        const Vec3 p(coord(rng), coord(rng), coord(rng));
        std::vector<int> order;
        double last = -1.0;
        bool sorted = true;
        index.visitNearest(p, [&](int face, double distance) {
            order.push_back(face);
            sorted = sorted && distance >= last;
            last = distance;
            return true;
        });
        EXPECT_TRUE(sorted);
        std::sort(order.begin(), order.end());
        std::vector<int> expected;
        for (std::size_t f = 0; f < boxes.size(); ++f)
            if (alive[f]) expected.push_back(int(f));
        EXPECT_EQ(order, expected);
    }
}

TEST(FaceIndex, BatchInsertsAndTheirUndoMatchBruteForce) {
    // Batches big enough to be packed into the small tree, and small ones inserted one by
    // one, mixed with removals; then the recorded edits undone: queries match a brute-force
    // scan of the boxes that should be there at every step.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coord(0.0, 10.0);
    auto randomBox = [&] {
        const Vec3 c(coord(rng), coord(rng), coord(rng));
        return Box3{c, c + Vec3::Constant(0.3)};
    };
    std::vector<Box3> boxes;
    for (int i = 0; i < 3000; ++i) boxes.push_back(randomBox());
    FaceIndex index;
    index.build(boxes);
    std::map<int, Box3> live;
    for (int i = 0; i < 3000; ++i) live[i] = boxes[std::size_t(i)];
    const std::map<int, Box3> before = live;
    auto expectMatches = [&](const char* when) {
        EXPECT_EQ(index.size(), live.size()) << when;
        for (int q = 0; q < 40; ++q) {
            const Box3 box = randomBox();
            const Box3 query{box.min - Vec3::Constant(0.5), box.max + Vec3::Constant(0.5)};
            auto found = index.query(query);
            std::sort(found.begin(), found.end());
            std::vector<int> expected;
            for (const auto& [f, b] : live)
                if ((b.min.array() <= query.max.array()).all() && (b.max.array() >= query.min.array()).all())
                    expected.push_back(f);
            ASSERT_EQ(found, expected) << when;
        }
    };
    index.startRecording();
    int next = 3000;
    for (int round = 0; round < 6; ++round) {
        for (int k = 0; k < 200; ++k) {
            const int f = int(rng() % 3000u);
            if (live.count(f) && index.remove(f, live[f])) live.erase(f);
        }
        std::vector<std::pair<int, Box3>> batch;
        const int count = round % 2 ? 30 : 900;  // one by one, then packed
        for (int k = 0; k < count; ++k) batch.emplace_back(next++, randomBox());
        index.insert(batch);
        for (const auto& [f, b] : batch) live[f] = b;
        expectMatches("after a batch");
    }
    index.undoRecorded();
    live = before;
    expectMatches("after the undo");
}
