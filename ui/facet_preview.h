#pragma once
// A small picture of a triangle mesh for the Boolean dialog's candidates: the triangles
// projected by the viewport's camera and painted far to near with flat shading (QPainter into
// a QImage). No GL: the four previews need no context of their own next to the viewport's
// QOpenGLWidget, look the same on any display (Xvfb, a machine whose GL failed), and a few
// thousand triangles paint in milliseconds.
#include <QColor>
#include <QImage>
#include <QSize>

#include "camera.h"
#include "mesh/facet_mesh.h"

namespace shellforge {

// `camera` frames the picture (its viewport is set to `size` here). Faces seen from behind
// (the inside of an open shell) are tinted as the viewport tints them; a `closed` mesh's are
// left out. An empty mesh gives the background only.
QImage renderFacetPreview(const FacetMesh& mesh, Camera camera, QSize size, QColor color, bool closed);

}  // namespace shellforge
