#include "analysis_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <limits>

#include "analysis_text.h"
#include "document_session.h"
#include "load_dialog.h"
#include "number_boxes.h"
#include "support_dialog.h"

namespace shellforge {

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

QFormLayout* addGroup(QWidget* content, QVBoxLayout* layout, const QString& title) {
    auto* box = new QGroupBox(title, content);
    auto* form = new QFormLayout(box);
    layout->addWidget(box);
    return form;
}

QPushButton* namedButton(QWidget* parent, const QString& text, const QString& name) {
    auto* b = new QPushButton(text, parent);
    b->setObjectName(name);
    return b;
}

}  // namespace

AnalysisPanel::AnalysisPanel(DocumentSession* session, QWidget* parent) : QWidget(parent), m_session(session) {
    setObjectName("analysisPanel");
    auto* content = new QWidget;
    auto* layout = new QVBoxLayout(content);
    auto* caseForm = new QFormLayout;
    m_case = new QComboBox(content);
    m_case->setObjectName("loadCase");
    m_case->setEditable(true);
    m_case->setToolTip(tr("The load case new loads go to and the viewport shows; type a name for a new one"));
    caseForm->addRow(tr("Load case"), m_case);
    m_show = new QCheckBox(tr("Show supports, pressure and water"), content);
    m_show->setObjectName("showAnalysis");
    m_show->setChecked(true);
    caseForm->addRow(m_show);
    layout->addLayout(caseForm);
    addPickedGroups(content, layout);
    addTypedGroups(content, layout);
    layout->addStretch(1);

    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    scroll->setWidget(content);
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(scroll);

    connect(m_case, &QComboBox::currentTextChanged, this, [this] { emit caseChanged(caseIndex()); });
    connect(m_show, &QCheckBox::toggled, this, &AnalysisPanel::analysisShownChanged);
    connect(session, &DocumentSession::evaluated, this, &AnalysisPanel::rebuild);
    // Another model: its own first case, not the name chosen for the last one.
    connect(session, &DocumentSession::documentReset, this, [this] { m_case->setCurrentText(QString()); });
    rebuild();
}

// Support and pressure: their values here, their place by a click in the viewport.
void AnalysisPanel::addPickedGroups(QWidget* content, QVBoxLayout* layout) {
    QFormLayout* support = addGroup(content, layout, tr("Support"));
    m_supportKind = new QComboBox(content);
    m_supportKind->setObjectName("supportKind");
    m_supportKind->addItems({tr("fixed"), tr("pinned"), tr("degrees of freedom"), tr("symmetry")});
    m_dofs = new QLineEdit("1 2 3", content);
    m_dofs->setObjectName("supportDofs");
    m_dofs->setToolTip(tr("The degrees of freedom held, 1-6 (1-3 translations, 4-6 rotations)"));
    m_dofs->setEnabled(false);
    m_supportPlace = new QComboBox(content);
    m_supportPlace->setObjectName("supportPlace");
    m_supportPlace->addItems({tr("the curve clicked"), tr("a plane (through a clicked point, or typed)")});
    m_pickSupport = namedButton(content, tr("Pick a curve..."), "pickSupport");
    auto* planeSupport = namedButton(content, tr("On a plane..."), "planeSupport");
    planeSupport->setToolTip(tr("Type the plane's point and normal"));
    support->addRow(tr("Holds"), m_supportKind);
    support->addRow(tr("Degrees of freedom"), m_dofs);
    support->addRow(tr("On"), m_supportPlace);
    support->addRow(m_pickSupport);
    support->addRow(planeSupport);
    connect(m_supportKind, &QComboBox::currentIndexChanged, this, [this](int i) {
        m_dofs->setEnabled(i == 2);
        // Symmetry is a plane's (the reader takes it no other way).
        if (i == 3) m_supportPlace->setCurrentIndex(1);
        m_supportPlace->setEnabled(i != 3);
    });
    connect(m_supportPlace, &QComboBox::currentIndexChanged, this, [this](int i) {
        m_pickSupport->setText(i == 1 ? tr("Pick a point of the plane...") : tr("Pick a curve..."));
        emit supportPlaceChanged(i == 1);
    });
    connect(m_pickSupport, &QPushButton::clicked, this, [this] { emit pickRequested(Pick::Support); });
    connect(planeSupport, &QPushButton::clicked, this, [this] { addSupportOnPlane(std::nullopt); });

    QFormLayout* pressure = addGroup(content, layout, tr("Pressure"));
    m_pressure = numberBox(content, "pressureValue", 1e5, -kNumberBoxRange, 70);
    m_pressureWhole = new QCheckBox(tr("Whole surface (all its kept regions)"), content);
    m_pressureWhole->setObjectName("pressureWhole");
    m_pressureWhole->setToolTip(tr("Unchecked: the region clicked only"));
    auto* pickPressure = namedButton(content, tr("Pick a region..."), "pickPressure");
    pressure->addRow(tr("Value (along S_u x S_v)"), m_pressure);
    pressure->addRow(m_pressureWhole);
    pressure->addRow(pickPressure);
    connect(m_pressureWhole, &QCheckBox::toggled, this, [pickPressure](bool whole) {
        pickPressure->setText(whole ? tr("Pick a surface...") : tr("Pick a region..."));
    });
    connect(pickPressure, &QPushButton::clicked, this, [this] { emit pickRequested(Pick::Pressure); });
}

// Hydrostatic, gravity and force: added from their values (a force's point may be picked).
void AnalysisPanel::addTypedGroups(QWidget* content, QVBoxLayout* layout) {
    QFormLayout* water = addGroup(content, layout, tr("Hydrostatic"));
    m_waterLevel = numberBox(content, "waterLevel", 0.0, -kNumberBoxRange, 70);
    m_waterDensity = numberBox(content, "waterDensity", 1025.0, 0.0, 70);
    m_waterG = numberBox(content, "waterG", 9.81, 0.0, 70);
    auto* addWater = namedButton(content, tr("Add hydrostatic"), "addHydrostatic");
    water->addRow(tr("Water level z"), m_waterLevel);
    water->addRow(tr("Density"), m_waterDensity);
    water->addRow(tr("g"), m_waterG);
    water->addRow(addWater);
    connect(addWater, &QPushButton::clicked, this, &AnalysisPanel::addHydrostatic);

    QFormLayout* gravity = addGroup(content, layout, tr("Gravity"));
    gravity->addRow(tr("Acceleration"), vectorBoxes(content, m_gravity, "gravity", Vec3(0, 0, -9.81), 70));
    auto* addGravityButton = namedButton(content, tr("Add gravity"), "addGravity");
    gravity->addRow(addGravityButton);
    connect(addGravityButton, &QPushButton::clicked, this, &AnalysisPanel::addGravity);

    QFormLayout* force = addGroup(content, layout, tr("Force"));
    force->addRow(tr("Point"), vectorBoxes(content, m_forcePoint, "forcePoint", Vec3::Zero(), 70));
    force->addRow(tr("Force"), vectorBoxes(content, m_force, "force", Vec3(0, 0, -1000), 70));
    auto* addForceButton = namedButton(content, tr("Add at the point"), "addForce");
    auto* pickForce = namedButton(content, tr("Pick a point..."), "pickForce");
    force->addRow(addForceButton);
    force->addRow(pickForce);
    connect(addForceButton, &QPushButton::clicked, this, [this] {
        addForceAt(Vec3(m_forcePoint[0]->value(), m_forcePoint[1]->value(), m_forcePoint[2]->value()));
    });
    connect(pickForce, &QPushButton::clicked, this, [this] { emit pickRequested(Pick::Force); });
}

std::string AnalysisPanel::caseName() const {
    const std::string name = m_case->currentText().trimmed().toStdString();
    return name.empty() ? std::string("LOAD1") : name;
}

std::size_t AnalysisPanel::caseIndex() const {
    const auto& analysis = m_session->document().model().analysis;
    const std::string name = caseName();
    std::size_t i = 0;
    if (analysis)
        while (i < analysis->cases.size() && analysis->cases[i].name != name) ++i;
    return analysis && i < analysis->cases.size() ? i : std::numeric_limits<std::size_t>::max();
}

void AnalysisPanel::setCaseName(const QString& name) { m_case->setCurrentText(name); }

bool AnalysisPanel::analysisShown() const { return m_show->isChecked(); }

void AnalysisPanel::rebuild() {
    const QString current = m_case->currentText();
    const QSignalBlocker blocker(m_case);
    m_case->clear();
    const auto& analysis = m_session->document().model().analysis;
    if (analysis)
        for (const auto& c : analysis->cases) m_case->addItem(qs(c.name));
    if (m_case->count() == 0) m_case->addItem("LOAD1");
    // The chosen name stays, also one with no load yet (a case an undo took away included:
    // the next load recreates it).
    m_case->setCurrentText(current.isEmpty() ? m_case->itemText(0) : current);
    emit caseChanged(caseIndex());
}

std::optional<SupportSpec> AnalysisPanel::supportKind() {
    SupportSpec s;
    switch (m_supportKind->currentIndex()) {
        case 0:
            s.kind = SupportKind::Fixed;
            s.dofs = {true, true, true, true, true, true};
            return s;
        case 1:
            s.kind = SupportKind::Pinned;
            s.dofs = {true, true, true, false, false, false};
            return s;
        case 3:
            s.kind = SupportKind::Symmetry;
            return s;
        default: break;
    }
    s.kind = SupportKind::Dofs;
    QString bad;
    const auto dofs = dofsFromText(m_dofs->text(), &bad);
    if (!dofs) {
        m_session->report(MessageLevel::Error, tr("Add support: \"%1\" is not a degree of freedom 1-6").arg(bad));
        return std::nullopt;
    }
    s.dofs = *dofs;
    return s;  // none listed: the reader says so
}

bool AnalysisPanel::addSupport(const SupportSpec& support, const QString& where) {
    const bool added = m_session->editAnalysis(tr("Add %1 support %2").arg(supportKindText(support), where),
                                               [&](EditableDocument& d) { d.addSupport(support); });
    if (added) emit supportAdded(int(m_session->document().model().analysis->supports.size()) - 1);
    return added;
}

bool AnalysisPanel::addSupportAt(const std::string& surface, const Vec3& near) {
    std::optional<SupportSpec> s = supportKind();
    if (!s) return false;
    s->surface = surface;
    s->near = near;
    return addSupport(*s, tr("on %1").arg(qs(surface)));
}

bool AnalysisPanel::supportsOnPlane() const { return m_supportPlace->currentIndex() == 1; }

int AnalysisPanel::runDialog(QDialog& dialog) { return m_dialogRunner ? m_dialogRunner(dialog) : dialog.exec(); }

std::vector<std::string> AnalysisPanel::supportSurfaceNames() const {
    return allSurfaceNames(m_session->document().model());  // a Boolean's result too
}

bool AnalysisPanel::addSupportOnPlane(const std::optional<Vec3>& picked) {
    std::optional<SupportSpec> initial = supportKind();
    if (!initial) return false;
    initial->onPlane = true;
    initial->planePoint = picked.value_or(m_planePoint);
    initial->planeNormal = m_planeNormal;
    SupportDialog dialog(tr("Add support on a plane"), *initial, supportSurfaceNames(), this);
    if (runDialog(dialog) != QDialog::Accepted) return false;
    QString error;
    const std::optional<SupportSpec> s = dialog.support(&error);
    if (!s) {
        m_session->report(MessageLevel::Error, tr("Add support: %1").arg(error));
        return false;
    }
    // Kept even if the edit is refused: the next dialog starts from what was typed, to correct it.
    if (s->onPlane) {
        m_planePoint = s->planePoint;
        m_planeNormal = s->planeNormal;
    }
    return addSupport(*s, s->onPlane ? tr("on a plane") : tr("on %1").arg(qs(s->surface)));
}

bool AnalysisPanel::editSupport(std::size_t index) {
    const auto& analysis = m_session->document().model().analysis;
    if (!analysis || index >= analysis->supports.size()) return false;
    SupportDialog dialog(tr("Support %1").arg(index + 1), analysis->supports[index], supportSurfaceNames(), this);
    if (runDialog(dialog) != QDialog::Accepted) return false;
    QString error;
    const std::optional<SupportSpec> s = dialog.support(&error);
    if (!s) {
        m_session->report(MessageLevel::Error, tr("Edit support %1: %2").arg(index + 1).arg(error));
        return false;
    }
    return m_session->editAnalysis(tr("Edit support %1").arg(index + 1),
                                   [&](EditableDocument& d) { d.replaceSupport(index, *s); });
}

bool AnalysisPanel::editLoad(std::size_t caseIndex, std::size_t loadIndex) {
    const auto& analysis = m_session->document().model().analysis;
    if (!analysis || caseIndex >= analysis->cases.size() || loadIndex >= analysis->cases[caseIndex].loads.size())
        return false;
    const LoadCaseSpec& c = analysis->cases[caseIndex];
    const QString text = tr("Edit load %1 of %2").arg(loadIndex + 1).arg(qs(c.name));
    LoadDialog dialog(text, c.loads[loadIndex], supportSurfaceNames(), this);
    if (runDialog(dialog) != QDialog::Accepted) return false;
    const LoadSpec load = dialog.load();
    return m_session->editAnalysis(text, [&](EditableDocument& d) { d.replaceLoad(caseIndex, loadIndex, load); });
}

bool AnalysisPanel::addLoad(const QString& text, const LoadSpec& load) {
    const std::string name = caseName();
    return m_session->editAnalysis(tr("%1 (case %2)").arg(text, qs(name)),
                                   [&](EditableDocument& d) { d.addLoad(name, load); });
}

bool AnalysisPanel::addPressureAt(const std::string& surface, const Vec3& near) {
    LoadSpec l;
    l.kind = LoadKind::Pressure;
    l.surface = surface;
    l.value = m_pressure->value();
    if (m_pressureWhole->isChecked()) return addLoad(tr("Add pressure on all of %1").arg(qs(surface)), l);
    l.near = near;
    return addLoad(tr("Add pressure on %1").arg(qs(surface)), l);
}

bool AnalysisPanel::addForceAt(const Vec3& point) {
    // A picked point shows in the boxes, so the next typed force can start from it.
    for (int k = 0; k < 3; ++k) m_forcePoint[std::size_t(k)]->setValue(point[k]);
    LoadSpec l;
    l.kind = LoadKind::Force;
    l.point = point;
    l.force = Vec3(m_force[0]->value(), m_force[1]->value(), m_force[2]->value());
    return addLoad(tr("Add force"), l);
}

bool AnalysisPanel::addHydrostatic() {
    LoadSpec l;
    l.kind = LoadKind::Hydrostatic;
    l.waterLevel = m_waterLevel->value();
    l.density = m_waterDensity->value();
    l.g = m_waterG->value();
    return addLoad(tr("Add hydrostatic"), l);
}

bool AnalysisPanel::addGravity() {
    LoadSpec l;
    l.kind = LoadKind::Gravity;
    l.acceleration = Vec3(m_gravity[0]->value(), m_gravity[1]->value(), m_gravity[2]->value());
    return addLoad(tr("Add gravity"), l);
}

}  // namespace shellforge
