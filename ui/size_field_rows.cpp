#include "size_field_rows.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QObject>
#include <QPushButton>
#include <algorithm>
#include <array>
#include <memory>

namespace shellforge {

namespace {

// Every number is accepted: a negative radius or a zero size goes to the reader, whose message
// says what the model file would be told.
constexpr double kRange = 1e9;

QString qs(const std::string& s) { return QString::fromStdString(s); }

QDoubleSpinBox* valueBox(QWidget* parent, const QString& name, double value) {
    auto* box = new QDoubleSpinBox(parent);
    box->setObjectName(name);
    box->setDecimals(6);
    box->setRange(-kRange, kRange);
    box->setValue(value);
    box->setKeyboardTracking(false);
    box->setAccelerated(true);
    box->setMinimumWidth(70);
    return box;
}

using Change = std::function<void(SizeFieldSpec&)>;
using Edit = std::function<void(const QString&, const Change&)>;

// Adds the rows for one size field; the lambdas capture copies of what they need, since the
// widgets (and these connections) outlive this call.
class RowBuilder {
public:
    RowBuilder(QFormLayout* form, QWidget* parent, const SizeFieldRows& rows)
        : m_form(form), m_parent(parent), m_rows(rows) {}

    // A number that may be absent: an on/off box and the value (disabled when off). `initial`
    // is the value given when it is switched on. `caption` heads the row, `label` names the
    // field in the undo text.
    void optionalNumber(QFormLayout* form, const QString& caption, const QString& label,
                        const QString& name, const QString& onName, std::optional<double> value,
                        double initial,
                        std::function<std::optional<double>&(SizeFieldSpec&)> field) {
        auto* row = new QWidget(m_parent);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        auto* on = new QCheckBox(row);
        on->setObjectName(onName);
        on->setChecked(value.has_value());
        auto* box = valueBox(row, name, value.value_or(initial));
        box->setEnabled(value.has_value());
        h->addWidget(on);
        h->addWidget(box, 1);
        const Edit edit = m_rows.edit;
        QObject::connect(
            on, &QCheckBox::toggled, m_parent, [edit, label, box, field](bool checked) {
                const double v = box->value();
                edit(
                    checked ? QObject::tr("Set %1").arg(label) : QObject::tr("Clear %1").arg(label),
                    [&](SizeFieldSpec& s) {
                        field(s) = checked ? std::optional<double>(v) : std::nullopt;
                    });
            });
        QObject::connect(
            box, &QDoubleSpinBox::editingFinished, m_parent, [edit, label, box, field] {
                const double v = box->value();
                edit(QObject::tr("Set %1").arg(label), [&](SizeFieldSpec& s) { field(s) = v; });
            });
        form->addRow(caption, row);
    }

    void number(QFormLayout* form, const QString& caption, const QString& label,
                const QString& name, double value, std::function<double&(SizeFieldSpec&)> field) {
        auto* box = valueBox(m_parent, name, value);
        const Edit edit = m_rows.edit;
        QObject::connect(
            box, &QDoubleSpinBox::editingFinished, m_parent, [edit, label, box, field] {
                const double v = box->value();
                edit(QObject::tr("Set %1").arg(label), [&](SizeFieldSpec& s) { field(s) = v; });
            });
        form->addRow(caption, box);
    }

    void vector(QFormLayout* form, const QString& caption, const QString& label,
                const QString& name, const Vec3& value,
                std::function<Vec3&(SizeFieldSpec&)> field) {
        auto* row = new QWidget(m_parent);
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        std::array<QDoubleSpinBox*, 3> boxes{};
        const char* axes[] = {"X", "Y", "Z"};
        for (int k = 0; k < 3; ++k) {
            boxes[std::size_t(k)] = valueBox(row, name + axes[k], value[k]);
            h->addWidget(boxes[std::size_t(k)]);
        }
        const Edit edit = m_rows.edit;
        for (auto* box : boxes)
            QObject::connect(
                box, &QDoubleSpinBox::editingFinished, m_parent, [edit, label, boxes, field] {
                    edit(QObject::tr("Set %1").arg(label), [&](SizeFieldSpec& s) {
                        // A box shows its coordinate rounded to its decimals (as QDoubleSpinBox
                        // rounds): only a box whose value differs from that was edited, so the
                        // other coordinates keep their full precision (a dragged handle's).
                        Vec3& p = field(s);
                        for (int k = 0; k < 3; ++k) {
                            const QDoubleSpinBox* b = boxes[std::size_t(k)];
                            if (b->value() != QString::number(p[k], 'f', b->decimals()).toDouble()) p[k] = b->value();
                        }
                    });
                });
        form->addRow(caption, row);
    }

    QPushButton* button(const QString& text, const QString& name, const QString& undoText,
                        Change change) {
        auto* b = new QPushButton(text, m_parent);
        b->setObjectName(name);
        const Edit edit = m_rows.edit;
        QObject::connect(b, &QPushButton::clicked, m_parent,
                         [edit, undoText, change] { edit(undoText, change); });
        return b;
    }

    // A titled box holding its own form, added as one row of the panel.
    QFormLayout* group(const QString& title) {
        auto* box = new QGroupBox(title, m_parent);
        auto* form = new QFormLayout(box);
        form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
        m_form->addRow(box);
        return form;
    }

    void clamps() {
        const SizeFieldSpec& s = m_rows.size;
        const double h = s.defaultSize > 0.0 ? s.defaultSize : 1.0;
        // Starting values that keep min <= default <= max.
        optionalNumber(m_form, QObject::tr("Minimum size"), QObject::tr("minimum size"),
                       "frontalMin", "frontalMinOn", s.min, s.max ? std::min(h / 2, *s.max) : h / 2,
                       [](SizeFieldSpec& f) -> std::optional<double>& { return f.min; });
        optionalNumber(m_form, QObject::tr("Maximum size"), QObject::tr("maximum size"),
                       "frontalMax", "frontalMaxOn", s.max, s.min ? std::max(2 * h, *s.min) : 2 * h,
                       [](SizeFieldSpec& f) -> std::optional<double>& { return f.max; });
        optionalNumber(m_form, QObject::tr("Curvature chord"), QObject::tr("curvature chord"),
                       "frontalChord", "frontalChordOn", s.chord, h / 10,
                       [](SizeFieldSpec& f) -> std::optional<double>& { return f.chord; });
    }

    void attractors() {
        const SizeFieldSpec& s = m_rows.size;
        const double h = s.defaultSize > 0.0 ? s.defaultSize : 1.0;
        const std::size_t points = s.points.size();
        for (std::size_t i = 0; i < points + s.curves.size(); ++i) {
            const bool isPoint = i < points;
            const std::size_t c = i - points;  // index among the curve attractors
            const QString n = QString::number(i);
            QFormLayout* form = group(QObject::tr("Attractor %1").arg(i + 1));

            // The kind and the curve in one box: "point" or one of the model's curves.
            auto* kind = new QComboBox(m_parent);
            kind->setObjectName("attractorKind" + n);
            kind->addItem(QObject::tr("point"), QString());
            for (const auto& curve : m_rows.curves)
                kind->addItem(QObject::tr("curve %1").arg(qs(curve)), qs(curve));
            kind->setCurrentIndex(isPoint ? 0 : std::max(0, kind->findData(qs(s.curves[c].curve))));
            const Edit edit = m_rows.edit;
            const Vec3 centre = m_rows.centre;
            QObject::connect(
                kind, &QComboBox::activated, m_parent, [edit, kind, isPoint, i, c, centre] {
                    const std::string curve = kind->currentData().toString().toStdString();
                    edit(QObject::tr("Set attractor %1 kind").arg(i + 1), [&](SizeFieldSpec& f) {
                        if (isPoint && !curve.empty()) {  // point -> curve: size and radius kept
                            const PointAttractor p = f.points.at(i);
                            f.points.erase(f.points.begin() + std::ptrdiff_t(i));
                            f.curves.push_back(
                                CurveAttractor{curve, p.size, p.radius, std::nullopt});
                        } else if (!isPoint && curve.empty()) {  // curve -> point at the centre
                            const CurveAttractor a = f.curves.at(c);
                            f.curves.erase(f.curves.begin() + std::ptrdiff_t(c));
                            f.points.push_back(PointAttractor{centre, a.size, a.radius});
                        } else if (!isPoint) {
                            f.curves.at(c).curve = curve;
                        }
                    });
                });
            auto* remove = button(QObject::tr("Remove"), "removeAttractor" + n,
                                  QObject::tr("Remove attractor %1").arg(i + 1),
                                  [isPoint, i, c](SizeFieldSpec& f) {
                                      if (isPoint)
                                          f.points.erase(f.points.begin() + std::ptrdiff_t(i));
                                      else
                                          f.curves.erase(f.curves.begin() + std::ptrdiff_t(c));
                                  });
            auto* head = new QWidget(m_parent);
            auto* hl = new QHBoxLayout(head);
            hl->setContentsMargins(0, 0, 0, 0);
            hl->addWidget(kind, 1);
            hl->addWidget(remove);
            form->addRow(QObject::tr("Kind"), head);

            const QString what = QObject::tr("attractor %1 ").arg(i + 1);
            if (isPoint) {
                vector(form, QObject::tr("Point"), what + QObject::tr("point"),
                       "attractorPoint" + n, s.points[i].point,
                       [i](SizeFieldSpec& f) -> Vec3& { return f.points.at(i).point; });
                number(form, QObject::tr("Size"), what + QObject::tr("size"), "attractorSize" + n,
                       s.points[i].size,
                       [i](SizeFieldSpec& f) -> double& { return f.points.at(i).size; });
                number(form, QObject::tr("Radius"), what + QObject::tr("radius"),
                       "attractorRadius" + n, s.points[i].radius,
                       [i](SizeFieldSpec& f) -> double& { return f.points.at(i).radius; });
            } else {
                number(form, QObject::tr("Size"), what + QObject::tr("size"), "attractorSize" + n,
                       s.curves[c].size,
                       [c](SizeFieldSpec& f) -> double& { return f.curves.at(c).size; });
                number(form, QObject::tr("Radius"), what + QObject::tr("radius"),
                       "attractorRadius" + n, s.curves[c].radius,
                       [c](SizeFieldSpec& f) -> double& { return f.curves.at(c).radius; });
                optionalNumber(form, QObject::tr("Along"), what + QObject::tr("along"),
                               "attractorAlong" + n, "attractorAlongOn" + n, s.curves[c].along,
                               2 * s.curves[c].size,
                               [c](SizeFieldSpec& f) -> std::optional<double>& {
                                   return f.curves.at(c).along;
                               });
            }
        }

        // Adding: a point at the centre (size a quarter of the default, radius twice the default),
        // or one of the model's curves.
        auto* addPoint = button(QObject::tr("Add point attractor"), "addPointAttractor",
                                QObject::tr("Add point attractor"),
                                [centre = m_rows.centre, h](SizeFieldSpec& f) {
                                    f.points.push_back(PointAttractor{centre, h / 4, 2 * h});
                                });
        m_form->addRow(addPoint);
        if (m_rows.curves.empty()) return;
        auto* row = new QWidget(m_parent);
        auto* hl = new QHBoxLayout(row);
        hl->setContentsMargins(0, 0, 0, 0);
        auto* choice = new QComboBox(row);
        choice->setObjectName("attractorCurveChoice");
        for (const auto& curve : m_rows.curves) choice->addItem(qs(curve));
        auto* addCurve = new QPushButton(QObject::tr("Add curve attractor"), row);
        addCurve->setObjectName("addCurveAttractor");
        const Edit edit = m_rows.edit;
        QObject::connect(addCurve, &QPushButton::clicked, m_parent, [edit, choice, h] {
            const std::string curve = choice->currentText().toStdString();
            edit(QObject::tr("Add curve attractor"), [&](SizeFieldSpec& f) {
                f.curves.push_back(CurveAttractor{curve, h / 4, 2 * h, std::nullopt});
            });
        });
        hl->addWidget(choice, 1);
        hl->addWidget(addCurve);
        m_form->addRow(row);
    }

    void zones() {
        const SizeFieldSpec& s = m_rows.size;
        const double h = s.defaultSize > 0.0 ? s.defaultSize : 1.0;
        for (std::size_t i = 0; i < s.anisotropic.size(); ++i) {
            const AnisotropicZone& z = s.anisotropic[i];
            const QString n = QString::number(i);
            QFormLayout* form = group(QObject::tr("Anisotropic zone %1").arg(i + 1));
            const QString what = QObject::tr("zone %1 ").arg(i + 1);
            vector(form, QObject::tr("Direction"), what + QObject::tr("direction"),
                   "zoneDirection" + n, z.direction,
                   [i](SizeFieldSpec& f) -> Vec3& { return f.anisotropic.at(i).direction; });
            number(form, QObject::tr("Size"), what + QObject::tr("size"), "zoneSize" + n, z.size,
                   [i](SizeFieldSpec& f) -> double& { return f.anisotropic.at(i).size; });
            number(form, QObject::tr("Across"), what + QObject::tr("across"), "zoneAcross" + n,
                   z.across,
                   [i](SizeFieldSpec& f) -> double& { return f.anisotropic.at(i).across; });

            // The box: off means everywhere; switched on it starts as a cube round the centre.
            const Box3 box = z.region.value_or(Box3{m_rows.centre - Vec3::Constant(2.5 * h),
                                                    m_rows.centre + Vec3::Constant(2.5 * h)});
            auto* on =
                new QCheckBox(QObject::tr("only inside the box (else everywhere)"), m_parent);
            on->setObjectName("zoneBoxOn" + n);
            on->setChecked(z.region.has_value());
            const Edit edit = m_rows.edit;
            QObject::connect(on, &QCheckBox::toggled, m_parent, [edit, i, box](bool checked) {
                edit(checked ? QObject::tr("Set zone %1 box").arg(i + 1)
                             : QObject::tr("Clear zone %1 box").arg(i + 1),
                     [&](SizeFieldSpec& f) {
                         f.anisotropic.at(i).region =
                             checked ? std::optional<Box3>(box) : std::nullopt;
                     });
            });
            form->addRow(QObject::tr("Region"), on);
            if (z.region) {
                vector(form, QObject::tr("Box min"), what + QObject::tr("box min"),
                       "zoneBoxMin" + n, z.region->min,
                       [i](SizeFieldSpec& f) -> Vec3& { return f.anisotropic.at(i).region->min; });
                vector(form, QObject::tr("Box max"), what + QObject::tr("box max"),
                       "zoneBoxMax" + n, z.region->max,
                       [i](SizeFieldSpec& f) -> Vec3& { return f.anisotropic.at(i).region->max; });
            }
            auto* remove =
                button(QObject::tr("Remove zone"), "removeZone" + n,
                       QObject::tr("Remove zone %1").arg(i + 1), [i](SizeFieldSpec& f) {
                           f.anisotropic.erase(f.anisotropic.begin() + std::ptrdiff_t(i));
                       });
            form->addRow(remove);
        }
        // A new zone: stretched along x (twice the default along, the default across), everywhere.
        m_form->addRow(button(
            QObject::tr("Add anisotropic zone"), "addZone", QObject::tr("Add anisotropic zone"),
            [h](SizeFieldSpec& f) {
                f.anisotropic.push_back(AnisotropicZone{Vec3(1, 0, 0), 2 * h, h, std::nullopt});
            }));
    }

private:
    QFormLayout* m_form;
    QWidget* m_parent;
    const SizeFieldRows& m_rows;
};

}  // namespace

void addSizeFieldRows(QFormLayout* form, QWidget* parent, const SizeFieldRows& rows) {
    RowBuilder builder(form, parent, rows);
    builder.clamps();
    builder.attractors();
    builder.zones();
}

}  // namespace shellforge
