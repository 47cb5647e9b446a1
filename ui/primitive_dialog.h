#pragma once
// The dialog that places a primitive surface (plane, cylinder, cone, sphere, torus) by typed
// values, prefilled from the work plane (axis along its normal, plane spanned by its axes) and
// the last point clicked or typed (the centre). What it gives is a SurfaceSpec the window adds
// through EditableDocument::addSurface, checked there as the reader checks a file.
#include <QDialog>
#include <array>

#include "model/model.h"
#include "model/work_plane.h"

class QDoubleSpinBox;
class QLineEdit;
class QSpinBox;

namespace shellforge {

class PrimitiveDialog : public QDialog {
    Q_OBJECT

public:
    // kind: Plane, Cylinder, Cone, Sphere or Torus. `size`: the prefilled radius (plane: side).
    PrimitiveDialog(SurfaceKind kind, const WorkPlane& plane, const Vec3& centre, double size,
                    const std::string& name, QWidget* parent = nullptr);

    // A primitive placed by clicks (CreationPanel::primitivePlaced): its values in the fields,
    // for typed correction before it is added.
    explicit PrimitiveDialog(const SurfaceSpec& placed, QWidget* parent = nullptr);

    // The surface as typed (not checked: addSurface checks it).
    SurfaceSpec surface() const;

private:
    void fill(const SurfaceSpec& s);

    SurfaceKind m_kind;
    std::string m_name;
    QLineEdit* m_nameEdit = nullptr;  // prefilled with m_name; addSurface checks it is new
    std::array<QDoubleSpinBox*, 3> m_centre{}, m_axis{}, m_u{}, m_v{};
    QDoubleSpinBox* m_radius = nullptr;   // cylinder, sphere, cone base, torus major
    QDoubleSpinBox* m_radius2 = nullptr;  // cone top, torus minor
    QDoubleSpinBox* m_height = nullptr;   // cylinder, cone
    QSpinBox* m_segmentsU = nullptr;
    QSpinBox* m_segmentsV = nullptr;
};

}  // namespace shellforge
