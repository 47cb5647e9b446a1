#pragma once
// Strokes drawn by hand (the sketch tool's base ring and silhouette): whether one closes on
// itself, the ring it stands for, and the conditioning that turns a hand's stroke (jitter of a
// few pixels, uneven mouse speed, an overshoot or a small loop where it closes) into the even,
// smooth polyline the extrusion needs. The model stores strokes raw; the extrusion conditions
// them when it is evaluated, so the GUI and the CLI make the same mesh from the same file.
#include <vector>

#include "geometry/types.h"

namespace shellforge {

// How far a stroke's end is from its start, compared with its length.
struct StrokeClosure {
    double gap = 0.0;     // distance from the first point to the nearest of the last quarter
                          // of the points (the last one, unless the end overshoots the start)
    double length = 0.0;  // length of the polyline through the points
    bool closed = false;  // gap <= max(minGap, relativeGap * length)
};

// Whether the polyline `points` (pixels on screen, or any plane points) ends where it began:
// a hand-drawn ring never closes exactly, so a gap of up to `minGap` (the default 15 suits
// pixels) or `relativeGap` of the stroke's length, whichever is larger, counts as closed.
// Fewer than two points give gap 0, length 0 and closed (the caller decides what is too
// short). Never throws; O(n).
StrokeClosure strokeClosure(const std::vector<Vec2>& points, double minGap = 15.0,
                            double relativeGap = 0.1);

// A closed stroke's points as a ring whose closing segment is implied: the trailing points that
// lie on top of the first one (closer to it than 1e-3 of the first segment's length) are
// dropped, keeping at least three points. Never throws; O(n).
void dropClosingPoints(std::vector<Vec3>& ring);

// --- conditioning -----------------------------------------------------------------------------

// The polyline `points` resampled by arc length to pieces of equal length, about `spacing`
// (at least `minPieces` of them): closed, the ring through the points (last joined to first)
// gives round(perimeter / spacing) points from points[0] on; open, the ends are kept and
// round(length / spacing) pieces lie between them. Points closer than 1e-12 of the length are
// one. Precondition: spacing > 0 and finite. Never throws; O(n + output).
std::vector<Vec3> resampleEvenly(const std::vector<Vec3>& points, bool closed, double spacing,
                                 int minPieces = 3);
std::vector<Vec2> resampleEvenly(const std::vector<Vec2>& points, bool closed, double spacing,
                                 int minPieces = 1);

// A low-pass filter: `passes` rounds of a Laplacian step of 0.5 (each point halfway to the
// midpoint of its neighbours), each followed, with `keepSize`, by Taubin's inflating step of
// -0.53, which undoes the shrinking of the low frequencies (a closed ring keeps its size; its
// pass band is wavelengths above ~10 samples). Without it, the filter is a diffusion that also
// flattens wiggles of several samples, which a piece between fixed corners needs. Points with
// fixed[i] set do not move; an open polyline's ends never do; `fixed` may be empty. Expects an
// evenly sampled polyline (resampleEvenly). Never throws; O(passes x n).
template <class Point>
void smoothPolyline(std::vector<Point>& points, bool closed, const std::vector<char>& fixed,
                    int passes, bool keepSize = true);

// A closed stroke's points with the mess a hand leaves where it closes trimmed: an overshoot
// past its start (the end runs on over the first points) or a small loop drawn there. Looks
// at the segments within `reach` (arc length) of the closing point, in the plane of the points
// (their least-squares plane), and cuts, until nothing is left to cut (at most 16 rounds):
// - two drawn segments that cross: the loop between them, the smallest first, replaced by the
//   crossing point (the closing segment last-first, which nobody drew, counts only when no
//   drawn segments cross);
// - else a curl that comes back within `touchDistance` of itself without crossing, or a loop
//   drawn so fast it is a spike out and back (more than 3 times their distance and more than
//   2 x touchDistance of stroke between the two points): cut between them, the largest first;
// - else an end that ran on beside the start without crossing it: cut where the end comes
//   nearest to the start, if that is less than half the gap the stroke ends with.
// Returns the ring without a repeated closing point; `trimmed` (if given) says whether anything
// was cut. Fewer than 6 points are returned as they are. Never throws; O(k^2) per round for
// the k points within `reach`.
std::vector<Vec3> trimClosingLoop(const std::vector<Vec3>& points, double reach,
                                  double touchDistance, bool* trimmed = nullptr);

// Whether a closed stroke is already even and smooth, as a scripted one is (it is then used as
// it is, so scripted models keep their meshes): its segments differ by at most a factor
// `maxSpacingRatio` and no point deviates from the smooth curve through its neighbours (the
// fourth difference) by more than `maxJitter` times the mean segment. Never throws; O(n).
bool isEvenAndSmooth(const std::vector<Vec3>& ring, double maxSpacingRatio = 1.5,
                     double maxJitter = 0.05);

// The conditioning of a closed base stroke drawn by hand: the closing overshoot or loop
// trimmed (trimClosingLoop within 15% of its length, touching within spacing / 2: a loop the
// mesh cannot resolve), and unless the rest isEvenAndSmooth,
// resampled to pieces of a quarter of `spacing`, smoothed (4 passes, so jitter up to about
// `spacing` is removed) and resampled to pieces of about `spacing` (at least 8 points).
// `spacing` is the mesh's local edge length, or the stroke's length / 32 when none is known
// (<= 0). Points closer than `tolerance` are one. Never throws; O(n^2) at worst near the close,
// O(n + length / spacing) otherwise.
struct ConditionedStroke {
    std::vector<Vec3> trimmed;  // the distinct points with the close trimmed (for "is it open?")
    std::vector<Vec3> points;   // the ring to use, without a repeated closing point
    bool trimmedClose = false;  // an overshoot or loop was cut
    bool resampled = false;     // it was not even and smooth: resampled and smoothed
};
ConditionedStroke conditionClosedStroke(const std::vector<Vec3>& points, double spacing,
                                        double tolerance);

// The sharp corners of an open polyline: interior points where the direction turns by at least
// `angleDeg` between the stroke `reach` (arc length) before and `reach` after them, the sharpest
// within `reach`, and farther than reach / 2 from either end; each then moved to the knee, the
// point within reach / 2 farthest from the chord across it (a drawn corner is rounded). Measured over `reach` so that
// jitter shorter than that does not read as corners. Returns their indices in order. Never
// throws; O(n^2) at worst (O(n k) for k points within reach).
std::vector<std::size_t> strokeCorners(const std::vector<Vec2>& points, double reach,
                                       double angleDeg);

// The conditioning of an open stroke drawn by hand (a silhouette): split at its strokeCorners
// (reach 2 x spacing, `cornerAngleDeg`), each piece drawn with more than one segment resampled
// to pieces of about spacing / 2 and smoothed with its ends, the corners, fixed (6 diffusion
// passes: wiggles of two spacings are damped to ~3%, of four to ~40%), and made exactly
// straight if no point is farther than 4% of its length from its chord; a
// piece of one segment (a scripted profile's) is kept as it is. Returns the points and, in
// `corner`, which of them are the corners found; `smoothed` (if given) says whether any piece
// was resampled. Precondition: spacing > 0. Never throws; O(n^2) at worst (the corners),
// O(n + length / spacing) otherwise.
std::vector<Vec2> conditionOpenStroke(const std::vector<Vec2>& points, double spacing,
                                      double cornerAngleDeg, std::vector<char>& corner,
                                      bool* smoothed = nullptr);

}  // namespace shellforge
