#pragma once
// A spatial index of a mesh's faces by their 3D bounding boxes: a Boost.Geometry R-tree with
// R* node splitting, bulk-loaded (packed) when built from all faces at once, and kept current
// by local insert/remove when a few faces change. Boost stays out of this header (pimpl).
#include <memory>
#include <vector>

#include "geometry/types.h"

namespace shellforge {

struct Box3 {
    Vec3 min = Vec3::Constant(0.0);
    Vec3 max = Vec3::Constant(0.0);
};

class FaceIndex {
public:
    FaceIndex();
    ~FaceIndex();
    FaceIndex(const FaceIndex& other);
    FaceIndex& operator=(const FaceIndex& other);
    FaceIndex(FaceIndex&&) noexcept;
    FaceIndex& operator=(FaceIndex&&) noexcept;

    // Replaces the contents by boxes[i] for face i (packing bulk load: O(n log n)).
    void build(const std::vector<Box3>& boxes);
    // Local edits. remove() needs the box the face was inserted with; returns false if absent.
    void insert(int face, const Box3& box);
    bool remove(int face, const Box3& box);
    // Many faces at once (a re-meshed band): packed into the small tree together with what it
    // holds when they are many next to it, which is far faster than one insert each.
    void insert(const std::vector<std::pair<int, Box3>>& faces);

    // An undo log of local edits (for MeshCheckpoint): while recording, insert() and remove()
    // are remembered; undoRecorded() reverts them, newest first, and stops recording;
    // stopRecording() forgets them. The contents after an undo are the same as before the
    // recording (the trees' shapes may differ). Not copied with the index.
    void startRecording();
    void undoRecorded();
    void stopRecording();

    // Faces whose boxes intersect `box`.
    std::vector<int> query(const Box3& box) const;
    // Faces whose boxes the segment a-b meets (ray casting: a is the eye, b far beyond).
    std::vector<int> querySegment(const Vec3& a, const Vec3& b) const;
    // Visits faces in increasing order of box distance to p until `visit` returns false.
    // visit(face, boxDistance).
    template <class Visitor>
    void visitNearest(const Vec3& p, Visitor&& visit) const;

    std::size_t size() const;
    bool empty() const { return size() == 0; }

    // Incremental nearest search behind visitNearest (type-erased to keep Boost out).
    class NearestCursor {
    public:
        virtual ~NearestCursor() = default;
        // Next face in order of box distance; false when exhausted.
        virtual bool next(int& face, double& distance) = 0;
    };
    std::unique_ptr<NearestCursor> nearestCursor(const Vec3& p) const;

    struct Tree;  // the trees (defined in face_index.cpp, to keep Boost out of this header)

private:
    std::unique_ptr<Tree> m_tree;
};

template <class Visitor>
void FaceIndex::visitNearest(const Vec3& p, Visitor&& visit) const {
    auto cursor = nearestCursor(p);
    int face = -1;
    double distance = 0.0;
    while (cursor->next(face, distance)) {
        if (!visit(face, distance)) return;
    }
}

}  // namespace shellforge
