#include "boolean_dialog.h"

#include <QButtonGroup>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QToolButton>
#include <QVBoxLayout>

#include "colors.h"
#include "facet_preview.h"
#include "mesh/facet_shell.h"

namespace shellforge {

namespace {

constexpr QSize kPreviewSize(200, 160);

QString qs(const std::string& s) { return QString::fromStdString(s); }

QColor previewColor() {
    const Rgb c = surfaceColor(0);
    return QColor::fromRgbF(c.r, c.g, c.b);
}

}  // namespace

BooleanDialog::BooleanDialog(const Evaluation& evaluation, const Model& model, const std::string& a,
                             const std::string& b, QWidget* parent)
    : QDialog(parent), m_evaluation(evaluation), m_model(model) {
    setObjectName("booleanDialog");
    setWindowTitle(tr("Boolean"));
    auto* layout = new QVBoxLayout(this);
    auto* pick = new QFormLayout;
    m_surfaceA = new QComboBox(this);
    m_surfaceB = new QComboBox(this);
    m_surfaceA->setObjectName("booleanSurfaceA");
    m_surfaceB->setObjectName("booleanSurfaceB");
    for (const EvaluatedSurface& s : evaluation.surfaces) {
        m_surfaceA->addItem(qs(s.name));
        m_surfaceB->addItem(qs(s.name));
    }
    pick->addRow(tr("Surface A"), m_surfaceA);
    pick->addRow(tr("Surface B"), m_surfaceB);
    layout->addLayout(pick);

    auto* grid = new QGridLayout;
    m_group = new QButtonGroup(this);
    m_group->setExclusive(true);
    for (int i = 0; i < kCandidates; ++i) {
        auto* button = new QToolButton(this);
        button->setObjectName(QString("booleanCandidate%1").arg(i));
        button->setCheckable(true);
        button->setIconSize(kPreviewSize);
        button->setToolButtonStyle(Qt::ToolButtonIconOnly);
        m_group->addButton(button, i);
        auto* caption = new QLabel(this);
        caption->setObjectName(QString("booleanCaption%1").arg(i));
        caption->setAlignment(Qt::AlignHCenter | Qt::AlignTop);
        caption->setWordWrap(true);
        grid->addWidget(button, 0, i);
        grid->addWidget(caption, 1, i);
        m_buttons[std::size_t(i)] = button;
        m_captions[std::size_t(i)] = caption;
    }
    layout->addLayout(grid);
    connect(m_group, &QButtonGroup::idClicked, this, &BooleanDialog::choose);

    auto* nameRow = new QFormLayout;
    m_name = new QLineEdit(this);
    m_name->setObjectName("booleanResultName");
    nameRow->addRow(tr("Result surface"), m_name);
    layout->addLayout(nameRow);
    m_problem = new QLabel(this);
    m_problem->setObjectName("booleanProblem");
    m_problem->setWordWrap(true);
    layout->addWidget(m_problem);
    connect(m_name, &QLineEdit::textEdited, this, [this] {
        m_nameEdited = true;
        updateAcceptance();
    });
    m_box = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(m_box, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(m_box, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(m_box);

    auto surfacesChanged = [this] {
        setSurfaces(m_surfaceA->currentText().toStdString(), m_surfaceB->currentText().toStdString());
    };
    m_surfaceA->setCurrentText(qs(a));
    m_surfaceB->setCurrentText(qs(b));
    setSurfaces(a, b);
    connect(m_surfaceA, &QComboBox::currentTextChanged, this, surfacesChanged);
    connect(m_surfaceB, &QComboBox::currentTextChanged, this, surfacesChanged);
}

void BooleanDialog::setSurfaces(const std::string& a, const std::string& b) {
    m_a = a;
    m_b = b;
    for (auto [box, name] : {std::pair{m_surfaceA, &a}, std::pair{m_surfaceB, &b}}) {
        const QSignalBlocker block(box);
        box->setCurrentText(qs(*name));
    }
    computeCandidates();
    for (int i = 0; i < kCandidates; ++i) showCandidate(i);
    const int keep = m_chosen;
    m_chosen = -1;
    if (keep >= 0) choose(keep);
    updateAcceptance();
}

void BooleanDialog::computeCandidates() {
    const EvaluatedSurface* a = m_evaluation.findSurface(m_a);
    const EvaluatedSurface* b = m_evaluation.findSurface(m_b);
    const FacetMesh fa = a ? keptFacets(a->mesh) : FacetMesh{}, fb = b ? keptFacets(b->mesh) : FacetMesh{};
    const std::array<std::pair<BooleanOperation, bool>, kCandidates> kinds{
        {{BooleanOperation::Union, false}, {BooleanOperation::Intersection, false}, {BooleanOperation::Difference, false},
         {BooleanOperation::Difference, true}}};
    const QString na = qs(m_a), nb = qs(m_b);
    const QString titles[] = {na + " ∪ " + nb, na + " ∩ " + nb, na + " − " + nb, nb + " − " + na};
    // One frame for all four, the operands' box, so the candidates compare at a glance.
    glm::dvec3 lo(1.0), hi(-1.0);
    for (const FacetMesh* m : {&fa, &fb})
        for (const Vec3& p : m->points) {
            const glm::dvec3 q(p.x(), p.y(), p.z());
            if (!(lo.x <= hi.x)) lo = hi = q;
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    Camera camera;
    camera.setViewport(kPreviewSize.width(), kPreviewSize.height());
    camera.setStandardView(StandardView::Iso);
    camera.fit(lo, hi);
    for (int i = 0; i < kCandidates; ++i) {
        BooleanCandidate& c = m_candidates[std::size_t(i)];
        c = BooleanCandidate{};
        c.operation = kinds[std::size_t(i)].first;
        c.swapped = kinds[std::size_t(i)].second;
        c.title = titles[i];
        if (!a || !b) {
            c.error = tr("surface \"%1\" is not evaluated").arg(a ? nb : na);
        } else {
            try {
                c.result = c.swapped ? booleanMeshes(fb, fa, c.operation)
                                     : booleanMeshes(fa, fb, c.operation);
            } catch (const std::exception& e) {
                c.error = QString::fromStdString(e.what());
            }
        }
        m_previews[std::size_t(i)] = renderFacetPreview(c.result ? c.result->mesh : FacetMesh{}, camera,
                                                        kPreviewSize, previewColor(),
                                                        c.result && c.result->closed);
    }
}

void BooleanDialog::showCandidate(int index) {
    const BooleanCandidate& c = m_candidates[std::size_t(index)];
    QToolButton* button = m_buttons[std::size_t(index)];
    button->setIcon(QIcon(QPixmap::fromImage(m_previews[std::size_t(index)])));
    button->setEnabled(c.result.has_value());
    QString text = "<b>" + c.title.toHtmlEscaped() + "</b><br>";
    if (!c.result) {
        text += tr("cannot be computed: %1").arg(c.error.toHtmlEscaped());
    } else {
        const BooleanResult& r = *c.result;
        text += tr("%1 faces, %2").arg(r.triangles).arg(r.closed ? tr("closed") : tr("open"));
        text += "<br>" + (r.closed ? tr("volume %1").arg(r.volume, 0, 'g', 6) : tr("no volume (open)"));
        for (const std::string& w : r.warnings) text += "<br><i>" + qs(w).toHtmlEscaped() + "</i>";
    }
    m_captions[std::size_t(index)]->setText(text);
}

QImage BooleanDialog::preview(int index) const { return m_previews[std::size_t(index)]; }

std::string BooleanDialog::proposedName(int index) const {
    const BooleanCandidate& c = m_candidates[std::size_t(index)];
    const char* words[] = {"union", "intersection", "minus", "minus"};
    const std::string stem = (c.swapped ? m_b : m_a) + "_" + words[index] + "_" + (c.swapped ? m_a : m_b);
    std::string name = stem;
    for (int k = 2; modelHasSurface(m_model, name); ++k) name = stem + "_" + std::to_string(k);
    return name;
}

void BooleanDialog::choose(int index) {
    if (index < 0 || index >= kCandidates || !m_candidates[std::size_t(index)].result) return;
    m_chosen = index;
    m_buttons[std::size_t(index)]->setChecked(true);
    if (!m_nameEdited) m_name->setText(qs(proposedName(index)));
    updateAcceptance();
}

void BooleanDialog::setResultName(const QString& name) {
    m_name->setText(name);
    m_nameEdited = true;
    updateAcceptance();
}

QString BooleanDialog::resultName() const { return m_name->text().trimmed(); }

std::optional<BooleanSpec> BooleanDialog::spec() const {
    const std::string name = resultName().toStdString();
    if (m_chosen < 0 || !m_candidates[std::size_t(m_chosen)].result || name.empty() || modelHasSurface(m_model, name))
        return std::nullopt;
    const BooleanCandidate& c = m_candidates[std::size_t(m_chosen)];
    BooleanSpec spec;
    spec.operation = c.operation;
    spec.surfaces = c.swapped ? std::array{m_b, m_a} : std::array{m_a, m_b};
    spec.result = name;
    return spec;
}

// OK only with a usable choice; the reason otherwise, in the model reader's words for a name.
void BooleanDialog::updateAcceptance() {
    const std::string name = resultName().toStdString();
    QString problem;
    if (m_chosen < 0)
        problem = tr("Choose one of the results above.");
    else if (name.empty())
        problem = tr("Name the result surface.");
    else if (modelHasSurface(m_model, name))
        problem = tr("surface \"%1\" already exists: name a new surface").arg(qs(name));
    m_problem->setText(problem);
    m_box->button(QDialogButtonBox::Ok)->setEnabled(problem.isEmpty());
}

}  // namespace shellforge
