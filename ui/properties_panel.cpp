#include "properties_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QVBoxLayout>
#include <functional>
#include <limits>

#include "analysis_text.h"
#include "document_session.h"
#include "size_field_rows.h"
#include "mesh/mesh_centre.h"

namespace shellforge {

namespace {

// Points of long lists beyond this are not shown (a NURBS net can have hundreds); they are
// still draggable in the viewport.
constexpr int kMaxPointRows = 64;
constexpr double kRange = 1e9;

QDoubleSpinBox* numberBox(QWidget* parent, double value, double minimum = -kRange) {
    auto* box = new QDoubleSpinBox(parent);
    box->setDecimals(6);
    box->setRange(minimum, kRange);
    box->setValue(value);
    box->setKeyboardTracking(false);
    box->setAccelerated(true);
    box->setMinimumWidth(70);
    return box;
}

QString qs(const std::string& s) { return QString::fromStdString(s); }
QString qs(std::string_view s) { return QString::fromUtf8(s.data(), qsizetype(s.size())); }

QString pointText(const Vec3& p) { return QString("(%1, %2, %3)").arg(p.x()).arg(p.y()).arg(p.z()); }

}  // namespace

PropertiesPanel::PropertiesPanel(DocumentSession* session, QWidget* parent)
    : QWidget(parent), m_session(session) {
    setObjectName("propertiesPanel");
    m_scroll = new QScrollArea(this);
    m_scroll->setWidgetResizable(true);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_scroll);
    rebuild();
}

void PropertiesPanel::showSelection(const Selection& selection) {
    m_selection = selection;
    rebuild();
}

void PropertiesPanel::rebuild() {
    // A new content widget each time: deleting the old one later keeps a spin box that is
    // emitting editingFinished (and so caused this rebuild) alive until it returns.
    if (m_content) m_content->deleteLater();
    m_content = new QWidget;
    m_form = new QFormLayout(m_content);
    m_form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    const Model& model = m_session->document().model();
    switch (m_selection.kind) {
        case Selection::Kind::Curve:
        case Selection::Kind::CurvePoint:
            if (model.findCurve(m_selection.name)) addCurveFields(m_selection.name);
            break;
        case Selection::Kind::Surface:
            if (model.findSurface(m_selection.name))
                addSurfaceFields(m_selection.name);
            else if (const auto op = booleanProducing(model, m_selection.name))
                addResultSurfaceFields(m_selection.name, *op);
            break;
        case Selection::Kind::Region:
            if (modelHasSurface(model, m_selection.name))
                addRegionFields(m_selection.name, m_selection.region);
            break;
        case Selection::Kind::Operation:
            if (m_selection.index >= 0 && std::size_t(m_selection.index) < model.operations.size())
                addOperationFields(m_selection.index);
            break;
        case Selection::Kind::Support:
            if (model.analysis && m_selection.index >= 0 && std::size_t(m_selection.index) < model.analysis->supports.size())
                addSupportFields(m_selection.index);
            break;
        case Selection::Kind::Load:
            if (model.analysis && m_selection.loadCase >= 0 &&
                std::size_t(m_selection.loadCase) < model.analysis->cases.size() && m_selection.index >= 0 &&
                std::size_t(m_selection.index) < model.analysis->cases[std::size_t(m_selection.loadCase)].loads.size())
                addLoadFields(m_selection.loadCase, m_selection.index);
            break;
        case Selection::Kind::Analysis:
            addAnalysisFields();
            break;
        case Selection::Kind::None:
            break;
    }
    if (m_form->rowCount() == 0) {
        const std::size_t results = allSurfaceNames(model).size() - model.surfaces.size();
        const QString surfaces = results ? tr("%1 surfaces (and %2 Boolean results)").arg(model.surfaces.size()).arg(results)
                                         : tr("%1 surfaces").arg(model.surfaces.size());
        auto* summary = new QLabel(tr("Model %1: %2 curves, %3, %4 operations. "
                                      "Select an entity in the tree or the viewport.")
                                       .arg(qs(model.name))
                                       .arg(model.curves.size())
                                       .arg(surfaces)
                                       .arg(model.operations.size()),
                                   m_content);
        summary->setWordWrap(true);
        m_form->addRow(summary);
        // The equilibrium check at a glance: the report's analysis totals.
        if (model.analysis) addAnalysisFields();
    }
    m_scroll->setWidget(m_content);
}

void PropertiesPanel::addCurveFields(const std::string& name) {
    const CurveSpec& c = *m_session->document().model().findCurve(name);
    m_form->addRow(tr("Curve"), new QLabel(qs(name), m_content));
    m_form->addRow(tr("Type"), new QLabel(qs(kindName(c.kind)), m_content));

    auto* segments = new QSpinBox(m_content);
    segments->setObjectName("curveSegments");
    segments->setRange(1, 1000000);
    segments->setValue(curveSegmentCount(c));
    segments->setKeyboardTracking(false);
    connect(segments, &QSpinBox::editingFinished, this, [this, name, segments] {
        const int n = segments->value();
        m_session->edit(tr("Set segments of %1").arg(qs(name)),
                        [&](EditableDocument& d) { d.setCurveSegments(name, n); });
    });
    m_form->addRow(tr("Segments"), segments);
    if (c.grading)
        m_form->addRow(tr("Grading"), new QLabel(QString::number(*c.grading), m_content));

    // One row per point field: three boxes, edited together.
    auto addPoint = [&](const QString& label, const std::string& key, int index, const Vec3& p) {
        auto* row = new QWidget(m_content);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        std::array<QDoubleSpinBox*, 3> boxes{};
        for (int k = 0; k < 3; ++k) {
            boxes[std::size_t(k)] = numberBox(row, p[k]);
            h->addWidget(boxes[std::size_t(k)]);
        }
        for (auto* box : boxes) {
            connect(box, &QDoubleSpinBox::editingFinished, this,
                    [this, name, key, index, boxes, label] {
                        const Vec3 q(boxes[0]->value(), boxes[1]->value(), boxes[2]->value());
                        m_session->edit(
                            tr("Set %1 of %2").arg(label, qs(name)),
                            [&](EditableDocument& d) { d.setCurvePoint(name, key, index, q); });
                    });
        }
        const bool highlighted = m_selection.kind == Selection::Kind::CurvePoint &&
                                 m_selection.key == key && m_selection.index == index;
        auto* caption = new QLabel(highlighted ? "<b>" + label + "</b>" : label, m_content);
        m_form->addRow(caption, row);
    };
    if (c.kind == CurveKind::Arc) {
        addPoint(tr("start"), "start", 0, c.start);
        addPoint(tr("end"), "end", 0, c.end);
        addPoint(tr("center"), "center", 0, c.center);
        if (c.normal) addPoint(tr("normal"), "normal", 0, *c.normal);
        if (c.sweepDeg)
            m_form->addRow(tr("Sweep"), new QLabel(tr("%1 deg").arg(*c.sweepDeg), m_content));
    } else {
        const bool control = c.kind == CurveKind::Bezier || c.kind == CurveKind::Nurbs;
        const auto& points = control ? c.control : c.points;
        const std::string key = control ? "control" : "points";
        for (int i = 0; i < int(points.size()) && i < kMaxPointRows; ++i)
            addPoint(QString("%1[%2]").arg(qs(key)).arg(i), key, i, points[std::size_t(i)]);
        if (int(points.size()) > kMaxPointRows)
            m_form->addRow(
                new QLabel(tr("... %1 more points").arg(points.size() - kMaxPointRows), m_content));
    }
}

void PropertiesPanel::addSurfaceFields(const std::string& name) {
    const SurfaceSpec& s = *m_session->document().model().findSurface(name);
    m_form->addRow(tr("Surface"), new QLabel(qs(name), m_content));
    m_form->addRow(tr("Type"), new QLabel(qs(kindName(s.kind)), m_content));
    if (s.kind == SurfaceKind::Coons) {
        const char* sides[] = {"v = 0", "u = 1", "v = 1", "u = 0"};
        for (int k = 0; k < 4; ++k)
            m_form->addRow(tr("Boundary %1").arg(sides[k]),
                           new QLabel(qs(s.boundary[std::size_t(k)]), m_content));
    }
    if (s.kind != SurfaceKind::Mesh) addMesherFields(name);
    if (s.kind != SurfaceKind::Coons && s.kind != SurfaceKind::Mesh && s.mesh.type == MesherKind::Structured) {
        auto* row = new QWidget(m_content);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        auto* nu = new QSpinBox(row);
        auto* nv = new QSpinBox(row);
        nu->setObjectName("segmentsU");
        nv->setObjectName("segmentsV");
        for (auto* box : {nu, nv}) {
            box->setRange(1, 100000);
            box->setKeyboardTracking(false);
            h->addWidget(box);
        }
        nu->setValue(s.segments[0]);
        nv->setValue(s.segments[1]);
        for (auto* box : {nu, nv}) {
            connect(box, &QSpinBox::editingFinished, this, [this, name, nu, nv] {
                const int a = nu->value(), b = nv->value();
                m_session->edit(tr("Set segments of %1").arg(qs(name)),
                                [&](EditableDocument& d) { d.setSurfaceSegments(name, a, b); });
            });
        }
        m_form->addRow(tr("Segments (u, v)"), row);
    }

    auto addScalar = [&](const QString& label, const std::string& key, double value,
                         double minimum) {
        auto* box = numberBox(m_content, value, minimum);
        box->setObjectName(qs(key));
        connect(box, &QDoubleSpinBox::editingFinished, this, [this, name, key, box, label] {
            const double v = box->value();
            m_session->edit(tr("Set %1 of %2").arg(label, qs(name)),
                            [&](EditableDocument& d) { d.setSurfaceParameter(name, key, v); });
        });
        m_form->addRow(label, box);
    };
    auto addVector = [&](const QString& label, const std::string& key, const Vec3& p) {
        auto* row = new QWidget(m_content);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        std::array<QDoubleSpinBox*, 3> boxes{};
        for (int k = 0; k < 3; ++k) {
            boxes[std::size_t(k)] = numberBox(row, p[k]);
            h->addWidget(boxes[std::size_t(k)]);
        }
        for (auto* box : boxes) {
            connect(box, &QDoubleSpinBox::editingFinished, this, [this, name, key, boxes, label] {
                const Vec3 q(boxes[0]->value(), boxes[1]->value(), boxes[2]->value());
                m_session->edit(tr("Set %1 of %2").arg(label, qs(name)),
                                [&](EditableDocument& d) { d.setSurfaceVector(name, key, q); });
            });
        }
        m_form->addRow(label, row);
    };
    const double tiny = 1e-9;
    switch (s.kind) {
        case SurfaceKind::Coons: break;  // its curves carry its shape
        case SurfaceKind::Plane:
            addVector(tr("origin"), "origin", s.origin);
            addVector(tr("u"), "u", s.u);
            addVector(tr("v"), "v", s.v);
            break;
        case SurfaceKind::Cylinder:
        case SurfaceKind::Cone:
        case SurfaceKind::Sphere:
        case SurfaceKind::Torus:
            addVector(tr("center"), "center", s.center);
            addVector(tr("axis"), "axis", s.axis);
            if (s.kind == SurfaceKind::Cylinder || s.kind == SurfaceKind::Sphere)
                addScalar(tr("radius"), "radius", s.radius, tiny);
            if (s.kind == SurfaceKind::Cone) {
                addScalar(tr("base radius"), "radius_base", s.coneRadius[0], 0.0);
                addScalar(tr("top radius"), "radius_top", s.coneRadius[1], 0.0);
            }
            if (s.kind == SurfaceKind::Cylinder || s.kind == SurfaceKind::Cone)
                addScalar(tr("height"), "height", s.height, tiny);
            if (s.kind == SurfaceKind::Torus) {
                addScalar(tr("major radius"), "major_radius", s.majorRadius, tiny);
                addScalar(tr("minor radius"), "minor_radius", s.minorRadius, tiny);
            }
            break;
        case SurfaceKind::Mesh: {
            const MeshTransform t = s.transform.value_or(MeshTransform{});
            m_form->addRow(tr("File"), new QLabel(qs(s.file), m_content));
            addVector(tr("translate"), "translate", t.translate);
            addScalar(tr("scale"), "scale", t.scale, tiny);
            addScalar(tr("rotation (deg)"), "rotate_deg", t.rotateDeg, -360.0);
            addVector(tr("rotation axis"), "rotate_axis", t.rotateAxis);
            addVector(tr("rotation centre"), "rotate_center", t.rotateCenter);
            break;
        }
        case SurfaceKind::Nurbs:
            m_form->addRow(tr("Degree"),
                           new QLabel(tr("%1 x %2").arg(s.degree[0]).arg(s.degree[1]), m_content));
            m_form->addRow(tr("Control net"),
                           new QLabel(tr("%1 x %2 points (drag them in the viewport)")
                                          .arg(s.control.size())
                                          .arg(s.control.empty() ? 0 : s.control[0].size()),
                                      m_content));
            break;
    }

    addMeshCountRows(name);
    if (s.kind == SurfaceKind::Mesh) {
        addImportRows(name);
        return;  // no (u, v): no parameter space to show
    }
    auto* uv = new QPushButton(tr("Show parameter space"), m_content);
    connect(uv, &QPushButton::clicked, this, [this, name] { emit parameterSpaceRequested(name); });
    m_form->addRow(uv);
}

void PropertiesPanel::addMesherFields(const std::string& name) {
    const SurfaceSpec& s = *m_session->document().model().findSurface(name);
    auto* mesher = new QComboBox(m_content);
    mesher->setObjectName("mesherKind");
    for (MesherKind kind : {MesherKind::Structured, MesherKind::Frontal})
        mesher->addItem(qs(kindName(kind)), int(kind));
    mesher->setCurrentIndex(mesher->findData(int(s.mesh.type)));
    connect(mesher, &QComboBox::currentIndexChanged, this, [this, name, mesher] {
        const auto kind = MesherKind(mesher->currentData().toInt());
        // Refused (a trimmed surface to structured): the model and so the panel stay as they
        // were, and the box shows the mesher the model has again.
        if (!m_session->edit(tr("Set mesher of %1").arg(qs(name)),
                             [&](EditableDocument& d) { d.setSurfaceMesher(name, kind); }))
            QMetaObject::invokeMethod(this, [this] { rebuild(); }, Qt::QueuedConnection);
    });
    m_form->addRow(tr("Mesher"), mesher);
    if (s.mesh.type != MesherKind::Frontal) return;

    // The size field: default and growth here, the rest (clamps, curvature, attractors, zones) in
    // sizeFieldRows. The point attractors are also dragged as handles in the viewport.
    auto sizeBox = [&](const QString& label, const char* objectName, double value, double minimum,
                       std::function<void(SizeFieldSpec&, double)> set) {
        auto* box = numberBox(m_content, value, minimum);
        box->setObjectName(objectName);
        connect(box, &QDoubleSpinBox::editingFinished, this, [this, name, box, label, set] {
            SizeFieldSpec size = m_session->document().model().findSurface(name)->mesh.size;
            set(size, box->value());
            m_session->edit(tr("Set %1 of %2").arg(label, qs(name)),
                            [&](EditableDocument& d) { d.setFrontalSize(name, size); });
        });
        m_form->addRow(label, box);
    };
    sizeBox(tr("Element size"), "frontalSize", s.mesh.size.defaultSize, 0.0,
            [](SizeFieldSpec& size, double v) { size.defaultSize = v; });
    sizeBox(tr("Growth"), "frontalGrowth", s.mesh.size.growth, 1.0,
            [](SizeFieldSpec& size, double v) { size.growth = v; });
    auto* passes = new QSpinBox(m_content);
    passes->setObjectName("frontalPasses");
    passes->setRange(0, 1000);  // the reader's bound (10) is the model's to state
    passes->setValue(s.mesh.passes);
    passes->setKeyboardTracking(false);
    connect(passes, &QSpinBox::editingFinished, this, [this, name, passes] {
        const int n = passes->value();
        m_session->edit(tr("Set adaptive passes of %1").arg(qs(name)),
                        [&](EditableDocument& d) { d.setFrontalPasses(name, n); });
    });
    m_form->addRow(tr("Adaptive passes"), passes);
    addSizeFieldRows(m_form, m_content, sizeFieldRows(name));

    // What the mesher did, as the report's "mesh" block states it.
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* es = ev ? ev->findSurface(name) : nullptr;
    if (!es || !es->frontal) return;
    const FrontalSurfaceReport& r = *es->frontal;
    auto row = [&](const QString& caption, const QString& text, const char* objectName) {
        auto* label = new QLabel(text, m_content);
        label->setObjectName(objectName);
        m_form->addRow(caption, label);
    };
    auto number = [](double x) { return QString::number(x, 'f', 3); };
    row(tr("Elements"), QString::number(r.elements), "frontalElements");
    row(tr("Alpha mean / min"), number(r.quality.alpha.mean) + " / " + number(r.quality.alpha.min), "frontalAlpha");
    row(tr("Metric alpha mean / min"), number(r.quality.metricAlphaMean) + " / " + number(r.quality.metricAlphaMin),
        "frontalMetricAlpha");
    row(tr("Edges in [0.7, 1.3]"), tr("%1 % of %2").arg(100.0 * r.quality.edgesNearUnit, 0, 'f', 1).arg(r.quality.edges),
        "frontalEdgesNearUnit");
}

SizeFieldRows PropertiesPanel::sizeFieldRows(const std::string& name) {
    const Model& model = m_session->document().model();
    SizeFieldRows rows;
    rows.size = model.findSurface(name)->mesh.size;
    for (const auto& curve : model.curves) rows.curves.push_back(curve.name);
    // A new attractor or zone box goes on the mesh, near the middle of its area (the middle of
    // the parameter square can be in a hole or outside the trimmed domain).
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* es = ev ? ev->findSurface(name) : nullptr;
    if (const auto onMesh = es ? vertexNearestAreaCentroid(es->mesh) : std::nullopt)
        rows.centre = *onMesh;
    else if (es && es->surface)
        rows.centre = es->surface->point(0.5, 0.5);
    rows.edit = [this, name](const QString& text, const std::function<void(SizeFieldSpec&)>& change) {
        const SurfaceSpec* s = m_session->document().model().findSurface(name);
        if (!s) return;
        SizeFieldSpec size = s->mesh.size;
        change(size);
        if (size == s->mesh.size) return;  // a box left unchanged
        // Refused (the reader's message is in Messages): the rows show the model's values again.
        if (!m_session->edit(tr("%1 of %2").arg(text, qs(name)),
                             [&](EditableDocument& d) { d.setFrontalSize(name, size); }))
            QMetaObject::invokeMethod(this, [this] { rebuild(); }, Qt::QueuedConnection);
    };
    return rows;
}

void PropertiesPanel::addRemeshSizeFields(int index) {
    const Model& model = m_session->document().model();
    const auto& op = std::get<RemeshSpec>(model.operations[std::size_t(index)]);
    SizeFieldRows rows;
    rows.size = op.size;
    rows.centre = op.near;  // in the region that is re-meshed
    for (const auto& curve : model.curves) rows.curves.push_back(curve.name);
    // The operation as the model holds it when the edit happens, changed by `change`.
    auto apply = [this, index](const QString& text, const std::function<void(RemeshSpec&)>& change) {
        const auto& ops = m_session->document().model().operations;
        if (std::size_t(index) >= ops.size() || !std::holds_alternative<RemeshSpec>(ops[std::size_t(index)])) return;
        const RemeshSpec& now = std::get<RemeshSpec>(ops[std::size_t(index)]);
        RemeshSpec changed = now;
        change(changed);
        if (changed == now) return;
        if (!m_session->edit(tr("%1 of operation %2").arg(text).arg(index + 1), [&](EditableDocument& d) {
                d.setRemeshSize(std::size_t(index), changed.size, changed.passes);
            }))
            QMetaObject::invokeMethod(this, [this] { rebuild(); }, Qt::QueuedConnection);
    };
    rows.edit = [apply](const QString& text, const std::function<void(SizeFieldSpec&)>& change) {
        apply(text, [&](RemeshSpec& op) { change(op.size); });
    };
    auto sizeBox = [&](const QString& caption, const QString& what, const char* objectName, double value,
                       double SizeFieldSpec::*field) {
        auto* box = numberBox(m_content, value, -kRange);  // the reader checks the value
        box->setObjectName(objectName);
        connect(box, &QDoubleSpinBox::editingFinished, this, [apply, box, what, field] {
            const double v = box->value();
            apply(tr("Set %1").arg(what), [&](RemeshSpec& op) { op.size.*field = v; });
        });
        m_form->addRow(caption, box);
    };
    sizeBox(tr("Element size"), tr("element size"), "frontalSize", op.size.defaultSize, &SizeFieldSpec::defaultSize);
    sizeBox(tr("Growth"), tr("growth"), "frontalGrowth", op.size.growth, &SizeFieldSpec::growth);
    auto* passes = new QSpinBox(m_content);
    passes->setObjectName("frontalPasses");
    passes->setRange(0, 1000);  // the reader's bound (10) is the model's to state
    passes->setValue(op.passes);
    passes->setKeyboardTracking(false);
    connect(passes, &QSpinBox::editingFinished, this, [apply, passes] {
        const int n = passes->value();
        apply(tr("Set adaptive passes"), [&](RemeshSpec& op) { op.passes = n; });
    });
    m_form->addRow(tr("Adaptive passes"), passes);
    addSizeFieldRows(m_form, m_content, rows);
}

void PropertiesPanel::addMeshCountRows(const std::string& name) {
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* es = ev ? ev->findSurface(name) : nullptr;
    if (!es) return;
    // The counts the report gives: live elements; faces of the kept regions.
    const FaceCounts counts = faceCounts(es->mesh);
    auto* mesh = new QLabel(tr("%1 vertices, %2 faces, %3 regions")
                                .arg(es->mesh.vertexCount())
                                .arg(counts.kept)
                                .arg(es->mesh.regions().size()),
                            m_content);
    mesh->setObjectName("meshCounts");
    m_form->addRow(tr("Mesh"), mesh);
    if (counts.removed > 0) {
        auto* removed = new QLabel(tr("%1 faces (not counted above)").arg(counts.removed), m_content);
        removed->setObjectName("removedFaces");
        m_form->addRow(tr("In removed regions"), removed);
    }
    m_form->addRow(tr("Kept area"), new QLabel(QString::number(counts.keptArea, 'g', 8), m_content));
}

void PropertiesPanel::addResultSurfaceFields(const std::string& name, std::size_t operation) {
    const Model& model = m_session->document().model();
    const auto& spec = std::get<BooleanSpec>(model.operations[operation]);
    auto row = [&](const QString& caption, const QString& text, const char* objectName) {
        auto* label = new QLabel(text, m_content);
        label->setObjectName(objectName);
        label->setWordWrap(true);
        m_form->addRow(caption, label);
    };
    m_form->addRow(tr("Surface"), new QLabel(qs(name), m_content));
    row(tr("Type"), tr("mesh (boolean result)"), "surfaceType");
    row(tr("Made by"),
        tr("operation %1: boolean %2 of %3 and %4 (delete that operation to remove it)")
            .arg(operation + 1)
            .arg(qs(kindName(spec.operation)), qs(spec.surfaces[0]), qs(spec.surfaces[1])),
        "resultOperation");
    const Evaluation* ev = m_session->document().displayEvaluation();
    const BooleanResult* result = ev && operation < ev->operations.size() && ev->operations[operation].boolean
                                      ? &*ev->operations[operation].boolean
                                      : nullptr;
    if (!result || !ev->findSurface(name)) {
        row(tr("Result"), tr("not evaluated (the model fails before this operation)"), "resultMissing");
        return;
    }
    addMeshCountRows(name);
    row(tr("Closed"), result->closed ? tr("yes") : tr("no"), "booleanClosed");
    // The report gives a volume for a closed result only: an open one encloses none.
    row(tr("Volume"), result->closed ? QString::number(result->volume, 'g', 8) : tr("- (open)"), "booleanVolume");
    row(tr("Components"), QString::number(result->components), "booleanComponents");
    row(tr("Curves"), QString::number(result->curves), "booleanCurves");
    row(tr("Regions kept"),
        tr("%1 of %2 from %3, %4 of %5 from %6")
            .arg(result->keptRegionsA).arg(result->regionsA).arg(qs(spec.surfaces[0]))
            .arg(result->keptRegionsB).arg(result->regionsB).arg(qs(spec.surfaces[1])),
        "booleanRegionsKept");
}

void PropertiesPanel::addImportRows(const std::string& name) {
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* es = ev ? ev->findSurface(name) : nullptr;
    if (!es || !es->import) return;
    const FacetImportReport& r = *es->import;
    // Object names are the report's keys (report.json "import"), for tests and scripts.
    auto row = [&](const QString& caption, const QString& text, const char* key) {
        auto* label = new QLabel(text, m_content);
        label->setObjectName(QString("import_") + key);
        m_form->addRow(caption, label);
    };
    auto count = [](int n) { return QString::number(n); };
    row(tr("Format"), qs(r.format), "format");
    row(tr("Points read"), tr("%1 (%2 polygons)").arg(r.pointsRead).arg(r.polygonsRead), "points_read");
    row(tr("Welded"), count(r.verticesWelded), "vertices_welded");
    row(tr("Faces flipped"), count(r.facesFlipped), "faces_flipped");
    row(tr("Dropped"), tr("%1 degenerate, %2 duplicate").arg(r.degenerateFacesDropped).arg(r.duplicateFacesDropped),
        "faces_dropped");
    row(tr("Non-manifold"), tr("%1 edges, %2 vertices").arg(r.nonManifoldEdges).arg(r.nonManifoldVertices),
        "non_manifold");
    row(tr("Boundary loops"), count(r.boundaryLoops), "boundary_loops");
    row(tr("Self-intersections"), count(r.selfIntersections), "self_intersections");
    row(tr("Touching faces"), count(r.touchingFaces), "touching_faces");
    row(tr("Closed"), r.closed ? tr("yes") : tr("no"), "closed");
    row(tr("Volume"), r.volume ? QString::number(*r.volume, 'g', 8) : tr("- (not closed)"), "volume");
}

void PropertiesPanel::addRegionFields(const std::string& name, int region) {
    m_form->addRow(tr("Surface"), new QLabel(qs(name), m_content));
    m_form->addRow(tr("Region"), new QLabel(QString::number(region), m_content));
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* es = ev ? ev->findSurface(name) : nullptr;
    if (es && region >= 0 && std::size_t(region) < es->mesh.regions().size()) {
        const Region& r = es->mesh.regions()[std::size_t(region)];
        const FaceCounts counts = faceCounts(es->mesh);
        auto* faces = new QLabel(QString::number(counts.regionFaces[std::size_t(region)]), m_content);
        faces->setObjectName("regionFaces");
        m_form->addRow(tr("Faces"), faces);
        m_form->addRow(tr("Area"), new QLabel(QString::number(counts.regionArea[std::size_t(region)], 'g', 8),
                                              m_content));
        m_form->addRow(tr("Material"),
                       new QLabel(qs(r.attributes.material.value_or("-")), m_content));
        m_form->addRow(tr("Thickness"),
                       new QLabel(r.attributes.thickness ? QString::number(*r.attributes.thickness)
                                                         : QString("-"),
                                  m_content));
        m_form->addRow(tr("Offset"), new QLabel(r.attributes.offset ? QString::number(*r.attributes.offset) : QString("-"),
                                                m_content));
        m_form->addRow(tr("Wetted side"), new QLabel(!r.attributes.wetted ? tr("default")
                                                     : *r.attributes.wetted == WettedSide::Normal ? tr("normal")
                                                                                                  : tr("opposite"),
                                                     m_content));
        m_form->addRow(tr("Removed"), new QLabel(r.removed ? tr("yes") : tr("no"), m_content));
    }
    auto* attributes = new QPushButton(tr("Set attributes..."), m_content);
    connect(attributes, &QPushButton::clicked, this,
            [this, name, region] { emit setAttributesRequested(name, region); });
    auto* remove = new QPushButton(tr("Remove region"), m_content);
    connect(remove, &QPushButton::clicked, this,
            [this, name, region] { emit removeRegionRequested(name, region); });
    m_form->addRow(attributes);
    m_form->addRow(remove);
}

void PropertiesPanel::addOperationFields(int index) {
    const OperationSpec& spec = m_session->document().model().operations[std::size_t(index)];
    m_form->addRow(tr("Operation"),
                   new QLabel(tr("%1. %2").arg(index + 1).arg(qs(operationName(spec))), m_content));
    auto label = [&](const QString& caption, const QString& text) {
        m_form->addRow(caption, new QLabel(text, m_content));
    };
    auto addAttributes = [&](const RegionAttributes& attributes) {
        if (attributes.material) label(tr("Material"), qs(*attributes.material));
        if (attributes.thickness) label(tr("Thickness"), QString::number(*attributes.thickness));
        if (attributes.offset) label(tr("Offset"), QString::number(*attributes.offset));
        if (attributes.wetted)
            label(tr("Wetted side"), *attributes.wetted == WettedSide::Normal ? tr("normal") : tr("opposite"));
    };
    std::visit(Overloaded{
                   [&](const IntersectSpec& op) {
                       label(tr("Surfaces"), qs(op.surfaces[0]) + ", " + qs(op.surfaces[1]));
                       if (op.spacing) label(tr("Spacing"), QString::number(*op.spacing));
                       if (op.smooth) label(tr("Smooth"), *op.smooth ? tr("yes") : tr("no"));
                   },
                   [&](const RemoveRegionSpec& op) {
                       label(tr("Surface"), qs(op.surface));
                       label(tr("Near"), pointText(op.near));
                   },
                   [&](const KeepRegionSpec& op) {
                       label(tr("Surface"), qs(op.surface));
                       label(tr("Near"), pointText(op.near));
                   },
                   [&](const BooleanSpec& op) {
                       label(tr("Boolean"), qs(kindName(op.operation)));
                       label(tr("Surfaces"), qs(op.surfaces[0]) + ", " + qs(op.surfaces[1]));
                       label(tr("Result"), qs(op.result));
                   },
                   [&](const SetAttributesSpec& op) {
                       label(tr("Surface"), qs(op.surface));
                       label(tr("Near"), pointText(op.near));
                       addAttributes(op.attributes);
                   },
                   [&](const ExtrudeSpec& op) {
                       label(tr("Surface"), qs(op.surface));
                       label(tr("Direction"), op.direction == ExtrudeDirection::In ? tr("in (a cavity)")
                                                                                   : tr("out (a boss)"));
                       label(tr("Base"), tr("%1 points").arg(op.base.size()));
                       label(tr("Profile"), op.profilePoints.empty()
                                                ? tr("screen stroke, %1 points").arg(op.profileStroke.size())
                                                : tr("%1 points in 3D").arg(op.profilePoints.size()));
                       if (op.edgeLength) label(tr("Edge length"), QString::number(*op.edgeLength));
                   },
                   [&](const RemeshSpec& op) {
                       label(tr("Surface"), qs(op.surface));
                       label(tr("Near"), pointText(op.near));
                       addRemeshSizeFields(index);
                   },
               },
               spec);
    auto* remove = new QPushButton(tr("Delete operation"), m_content);
    remove->setObjectName("deleteOperation");
    connect(remove, &QPushButton::clicked, this, [this, index] {
        m_session->edit(tr("Delete operation %1").arg(index + 1),
                        [&](EditableDocument& d) { d.removeOperation(std::size_t(index)); });
    });
    m_form->addRow(remove);
}

}  // namespace shellforge

namespace shellforge {

const AnalysisSummary* PropertiesPanel::analysisSummaryRow() {
    QString error;
    const AnalysisSummary* summary = m_session->analysisSummary(&error);
    if (!summary) {
        auto* why = new QLabel(error, m_content);
        why->setObjectName("analysisError");
        why->setWordWrap(true);
        m_form->addRow(tr("Totals"), why);
    }
    return summary;
}

void PropertiesPanel::addSupportFields(int index) {
    const SupportSpec& spec = m_session->document().model().analysis->supports[std::size_t(index)];
    m_form->addRow(tr("Support"), new QLabel(tr("support %1 (SUPPORT%1 in the decks)").arg(index + 1), m_content));
    m_form->addRow(tr("Holds"), new QLabel(supportKindText(spec), m_content));
    if (spec.onPlane || spec.kind == SupportKind::Symmetry) {
        m_form->addRow(tr("Plane point"), new QLabel(vectorText(spec.planePoint), m_content));
        m_form->addRow(tr("Plane normal"), new QLabel(vectorText(spec.planeNormal), m_content));
    } else {
        m_form->addRow(tr("Surface"), new QLabel(qs(spec.surface), m_content));
        m_form->addRow(tr("Near"), new QLabel(vectorText(spec.near), m_content));
    }
    if (const AnalysisSummary* summary = analysisSummaryRow(); summary && std::size_t(index) < summary->supports.size()) {
        auto* nodes = new QLabel(QString::number(summary->supports[std::size_t(index)].nodes), m_content);
        nodes->setObjectName("supportNodes");
        m_form->addRow(tr("Nodes held"), nodes);
    }
    auto* edit = new QPushButton(tr("Edit support..."), m_content);
    edit->setObjectName("editSupport");
    connect(edit, &QPushButton::clicked, this, [this, index] { emit editSupportRequested(index); });
    m_form->addRow(edit);
    auto* remove = new QPushButton(tr("Delete support"), m_content);
    remove->setObjectName("deleteSupport");
    connect(remove, &QPushButton::clicked, this, [this, index] {
        m_session->editAnalysis(tr("Delete support %1").arg(index + 1),
                                [&](EditableDocument& d) { d.removeSupport(std::size_t(index)); });
    });
    m_form->addRow(remove);
}

void PropertiesPanel::addLoadFields(int loadCase, int index) {
    const LoadCaseSpec& c = m_session->document().model().analysis->cases[std::size_t(loadCase)];
    const LoadSpec& spec = c.loads[std::size_t(index)];
    m_form->addRow(tr("Load"), new QLabel(tr("%1. %2").arg(index + 1).arg(loadKindText(spec)), m_content));
    m_form->addRow(tr("Load case"), new QLabel(qs(c.name), m_content));
    m_form->addRow(tr("Value"), new QLabel(loadText(spec), m_content));
    if (const AnalysisSummary* summary = analysisSummaryRow()) {
        const auto& cases = summary->cases;
        if (std::size_t(loadCase) < cases.size() && std::size_t(index) < cases[std::size_t(loadCase)].loadTotals.size()) {
            auto* total = new QLabel(vectorText(cases[std::size_t(loadCase)].loadTotals[std::size_t(index)]), m_content);
            total->setObjectName("loadTotal");
            total->setTextInteractionFlags(Qt::TextSelectableByMouse);
            m_form->addRow(tr("Total force"), total);
        }
    }
    auto* edit = new QPushButton(tr("Edit load..."), m_content);
    edit->setObjectName("editLoad");
    connect(edit, &QPushButton::clicked, this, [this, loadCase, index] { emit editLoadRequested(loadCase, index); });
    m_form->addRow(edit);
    auto* remove = new QPushButton(tr("Delete load"), m_content);
    remove->setObjectName("deleteLoad");
    connect(remove, &QPushButton::clicked, this, [this, loadCase, index, name = c.name] {
        m_session->editAnalysis(tr("Delete load %1 of %2").arg(index + 1).arg(qs(name)), [&](EditableDocument& d) {
            d.removeLoad(std::size_t(loadCase), std::size_t(index));
        });
    });
    m_form->addRow(remove);
}

// The numbers the CLI's report.json lists under "analysis", for the equilibrium check.
void PropertiesPanel::addAnalysisFields() {
    const auto& analysis = m_session->document().model().analysis;
    m_form->addRow(tr("Analysis"), new QLabel(analysis ? tr("%1 supports, %2 load cases")
                                                             .arg(analysis->supports.size())
                                                             .arg(analysis->cases.size())
                                                       : tr("none (add supports and loads with the Analysis panel)"),
                                              m_content));
    if (!analysis) return;
    const AnalysisSummary* summary = analysisSummaryRow();
    if (!summary) return;
    for (std::size_t i = 0; i < summary->supports.size(); ++i) {
        auto* nodes = new QLabel(tr("%1 nodes").arg(summary->supports[i].nodes), m_content);
        nodes->setObjectName(QString("supportNodes%1").arg(i));
        m_form->addRow(qs(summary->supports[i].name), nodes);
    }
    for (std::size_t c = 0; c < summary->cases.size(); ++c) {
        auto* total = new QLabel(vectorText(summary->cases[c].total), m_content);
        total->setObjectName(QString("caseTotal%1").arg(c));
        total->setTextInteractionFlags(Qt::TextSelectableByMouse);
        m_form->addRow(tr("%1 total force").arg(qs(summary->cases[c].name)), total);
    }
}

}  // namespace shellforge
