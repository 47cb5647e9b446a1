#include "document_session.h"

#include <QFileInfo>
#include <QUndoCommand>
#include <QUndoStack>

#include "io/mesh_io.h"

namespace shellforge {

namespace {

// One undo step: the model before and after. The edit has already been applied when the
// command is pushed, so its first redo() (QUndoStack::push calls it) does nothing.
class ModelCommand : public QUndoCommand {
public:
    ModelCommand(DocumentSession* session, const QString& text, Model before, Model after)
        : QUndoCommand(text),
          m_session(session),
          m_before(std::move(before)),
          m_after(std::move(after)) {}

    void undo() override { m_session->applyModel(m_before); }
    void redo() override {
        if (m_applied) {
            m_applied = false;
            return;
        }
        m_session->applyModel(m_after);
    }

private:
    DocumentSession* m_session;
    Model m_before;
    Model m_after;
    bool m_applied = true;
};

Model untitledModel() {
    Model model;
    model.name = "untitled";
    return model;
}

}  // namespace

DocumentSession::DocumentSession(QObject* parent) : QObject(parent) {
    m_undo = new QUndoStack(this);
    connect(m_undo, &QUndoStack::cleanChanged, this,
            [this] { emit modifiedChanged(isModified()); });
    m_document.setModel(untitledModel());
    m_document.setFileName("untitled");
    m_document.evaluate();
}

DocumentSession::~DocumentSession() = default;

bool DocumentSession::isModified() const { return m_forcedModified || !m_undo->isClean(); }

void DocumentSession::newModel() {
    dropDrag();
    m_undo->clear();
    m_document.setModel(untitledModel());
    m_document.setFileName("untitled");
    m_document.setModelFolder(std::string());
    setPath(QString());
    setForcedModified(false);
    m_lastError.clear();
    emit documentReset();
    evaluate();
}

bool DocumentSession::open(const QString& path, QString* error) {
    try {
        m_document.open(path.toStdString());
    } catch (const ModelError& e) {
        const QString text = QString::fromStdString(e.what());
        if (error) *error = text;
        // The reader's message names the file already.
        emit message(MessageLevel::Error, tr("Cannot open the model: %1").arg(text));
        return false;
    }
    dropDrag();
    m_undo->clear();
    setPath(QFileInfo(path).absoluteFilePath());
    setForcedModified(false);
    m_lastError.clear();
    emit message(MessageLevel::Info, tr("Opened %1").arg(path));
    emit documentReset();
    evaluate();
    return true;
}

bool DocumentSession::save(const QString& path, QString* error) {
    try {
        m_document.save(path.toStdString());
    } catch (const std::exception& e) {
        const QString text = QString::fromStdString(e.what());
        if (error) *error = text;
        emit message(MessageLevel::Error, tr("Cannot save %1: %2").arg(path, text));
        return false;
    }
    const QFileInfo info(path);
    m_document.setFileName(info.fileName().toStdString());
    setPath(info.absoluteFilePath());
    m_undo->setClean();
    setForcedModified(false);
    emit message(MessageLevel::Info, tr("Saved %1").arg(path));
    return true;
}

void DocumentSession::restore(const Model& model, const QString& originalPath) {
    dropDrag();
    m_undo->clear();
    m_document.setModel(model);
    const QFileInfo info(originalPath);
    m_document.setFileName(originalPath.isEmpty() ? "recovered" : info.fileName().toStdString());
    m_document.setModelFolder(originalPath.isEmpty() ? std::string() : info.absolutePath().toStdString());
    setPath(originalPath.isEmpty() ? QString() : info.absoluteFilePath());
    setForcedModified(true);
    m_lastError.clear();
    emit message(MessageLevel::Info,
                 tr("Restored the unsaved changes of %1")
                     .arg(originalPath.isEmpty() ? tr("an untitled model") : originalPath));
    emit documentReset();
    evaluate();
}

bool DocumentSession::edit(const QString& text,
                           const std::function<void(EditableDocument&)>& change) {
    return applyEdit(text, change, Keep::Always);
}

bool DocumentSession::editIfItEvaluates(const QString& text,
                                        const std::function<void(EditableDocument&)>& change) {
    return applyEdit(text, change, Keep::IfItEvaluates);
}

bool DocumentSession::editAnalysis(const QString& text,
                                   const std::function<void(EditableDocument&)>& change) {
    return applyEdit(text, change, Keep::IfTheAnalysisResolves);
}

bool DocumentSession::applyEdit(const QString& text,
                                const std::function<void(EditableDocument&)>& change, Keep keep) {
    if (m_drag) endDrag();
    Model before = m_document.model();
    try {
        change(m_document);
    } catch (const ModelError& e) {
        // The document's edits validate before changing anything (with the reader's messages).
        emit message(MessageLevel::Error, tr("%1: %2").arg(text, QString::fromStdString(e.what())));
        return false;
    }
    if (before == m_document.model()) return false;
    // A model that already failed cannot tell whether this edit works: it is kept, as edit()
    // keeps it, and the evaluation message says what fails.
    const bool alreadyFailing = m_document.hasError();
    QString refusal;
    if (keep != Keep::Always && !alreadyFailing) {
        if (!evaluateDocument()) {
            refusal = QString::fromStdString(m_document.error());
        } else if (keep == Keep::IfTheAnalysisResolves && !updateAnalysis() && m_document.model().analysis) {
            refusal = m_analysis.error;
        }
    }
    if (!refusal.isEmpty()) {
        emit message(MessageLevel::Error, tr("%1: %2 (nothing was changed)").arg(text, refusal));
        m_document.replaceModel(before);
        evaluate();
        return false;
    }
    m_undo->push(new ModelCommand(this, text, std::move(before), m_document.model()));
    evaluate();
    return true;
}

void DocumentSession::beginDrag(const Handle& handle) {
    if (m_drag) endDrag();
    m_drag = Drag{handle, m_document.model()};
    m_document.beginDrag();
    m_dragReported = false;
    m_newWarnings.clear();
}

void DocumentSession::dragTo(const Vec3& position) {
    if (!m_drag || !position.allFinite()) return;
    m_drag->handle.apply(position);
    evaluate();
}

void DocumentSession::endDrag() {
    if (!m_drag) return;
    Drag drag = std::move(*m_drag);
    m_drag.reset();
    // The steps were previews (Booleans without their quality pass): the final result, once.
    const bool previewed = m_document.endDrag();
    if (drag.before == m_document.model()) {
        if (previewed) {
            evaluateDocument();
            emit evaluated();
        }
        m_newWarnings.clear();  // back where it began: nothing new to say
        return;
    }
    const QString what = QString::fromUtf8(handleKindName(drag.handle.kind));
    const QString name = QString::fromStdString(drag.handle.name);
    const QString text = drag.handle.entity == HandleEntity::Operation
                             ? tr("Move %1 of operation %2 (remesh %3)").arg(what).arg(drag.handle.operation + 1).arg(name)
                             : tr("Move %1 of %2").arg(what, name);
    m_undo->push(new ModelCommand(this, text, std::move(drag.before), m_document.model()));
    // The warnings of where the drag ended, once (not once per step of the drag): evaluate()
    // reports them, outside the drag now.
    if (previewed)
        evaluate();
    else
        reportNewWarnings();
}

void DocumentSession::cancelDrag() {
    if (!m_drag) return;
    Model before = std::move(m_drag->before);
    dropDrag();
    applyModel(before);
}

void DocumentSession::dropDrag() {
    m_drag.reset();
    m_document.endDrag();  // the next evaluate() re-runs what the drag previewed
}

void DocumentSession::applyModel(const Model& model) {
    // Undo pressed in the middle of a drag: the drag is dropped, not recorded.
    dropDrag();
    m_newWarnings.clear();
    m_document.replaceModel(model);
    evaluate();
}

bool DocumentSession::evaluateDocument() {
    const bool ok = m_document.evaluate();
    const std::size_t run = std::size_t(m_document.lastStats().operationsRun);
    if (ok && m_document.lastStats().surfacesMeshed > 0) {
        // A faceted file read again: its repairs and defects, as the CLI prints them.
        m_newWarnings.clear();
        for (const LocatedWarning& w : locatedImportWarnings(*m_document.evaluation())) keepWarning(w);
    }
    if (ok && run > 0) {
        // evaluate() re-runs the operations from the first invalid one to the last: those
        // are the ones this evaluation produced warnings for.
        const Evaluation& ev = *m_document.evaluation();
        if (m_document.lastStats().surfacesMeshed == 0) m_newWarnings.clear();
        for (const LocatedWarning& w : locatedOperationWarnings(m_document.model(), ev, ev.operations.size() - run))
            keepWarning(w);
    }
    return ok;
}

void DocumentSession::keepWarning(const LocatedWarning& warning) {
    const QString text = QString::fromStdString(m_document.options().fileName + ": " + warning.text);
    m_newWarnings.push_back(text);
    // Bounded like the Messages panel's list: a long session re-evaluates thousands of times.
    if (m_warningPlaces.size() > kMaxWarningPlaces) m_warningPlaces.clear();
    m_warningPlaces.insert(text, warning.place);
}

std::optional<ViewFrame> DocumentSession::frameOfMessage(const QString& text) const {
    const Evaluation* ev = m_document.displayEvaluation();
    if (!ev) return std::nullopt;
    const auto known = m_warningPlaces.constFind(text);
    const MessagePlace place = known != m_warningPlaces.constEnd()
                                   ? *known
                                   : placeOfMessage(text.toStdString(), m_document.model());
    if (place.empty()) return std::nullopt;
    return frameOfPlace(place, *ev);
}

void DocumentSession::reportNewWarnings() {
    for (const QString& w : m_newWarnings) emit message(MessageLevel::Warning, w);
    m_newWarnings.clear();
}

void DocumentSession::evaluate() {
    evaluateDocument();
    const std::string& error = m_document.error();
    if (error != m_lastError) {
        MessageLevel level = MessageLevel::Info;
        QString text = tr("Evaluation succeeded again");
        if (!error.empty()) {
            const bool kept = m_document.evaluation() != nullptr;
            level = MessageLevel::Error;
            text = QString::fromStdString(error) +
                   (kept ? tr(" (showing the last good result)") : QString());
        }
        if (!error.empty() || !m_lastError.empty()) {
            if (m_drag && m_dragReported) {
                emit lastMessageChanged(level, text);
            } else {
                emit message(level, text);
                m_dragReported = m_drag.has_value();
            }
        }
        m_lastError = error;
    }
    if (!m_drag) reportNewWarnings();
    emit evaluated();
}

bool DocumentSession::updateAnalysis() {
    const std::uint64_t revision = m_document.revision();
    if (m_analysis.revision == revision || (m_drag && m_analysis.revision != 0)) return m_analysis.summary.has_value();
    m_analysis = AnalysisCache{};
    m_analysis.revision = revision;
    const Evaluation* ev = m_document.evaluation();
    if (!m_document.model().analysis) {
        m_analysis.error = tr("The model has no analysis section");
        return false;
    }
    if (!m_document.isEvaluated()) {
        // Asked between an edit and its evaluation: nothing to cache, the revision stays.
        m_analysis.revision = 0;
        m_analysis.error = tr("The model is not evaluated yet");
        return false;
    }
    if (!ev || m_document.hasError()) {
        m_analysis.error = tr("The model fails to evaluate: no analysis to show");
        return false;
    }
    try {
        m_analysis.resolved = resolveModelAnalysis(m_document.model(), *ev, m_document.options().fileName);
        m_analysis.summary = summarizeAnalysis(m_analysis.resolved);
    } catch (const ModelError& e) {
        m_analysis.error = QString::fromStdString(e.what());
        m_analysis.resolutionFailed = true;
        return false;
    }
    return true;
}

const AnalysisSummary* DocumentSession::analysisSummary(QString* error) {
    const bool ok = updateAnalysis();
    if (error) *error = m_analysis.error;
    // A resolution failure is the model's problem, said once (as evaluation failures are).
    const bool resolutionFailed = !ok && m_analysis.resolutionFailed;
    if (resolutionFailed && m_analysis.error != m_reportedAnalysisError)
        emit message(MessageLevel::Error, m_analysis.error);
    m_reportedAnalysisError = resolutionFailed ? m_analysis.error : QString();
    return ok ? &*m_analysis.summary : nullptr;
}

const AnalysisPicture* DocumentSession::analysisPicture(std::size_t caseIndex, QString* error) {
    if (!analysisSummary(error)) return nullptr;
    if (m_analysis.pictureCase != caseIndex) {
        // From the resolution the summary came from: nothing is resolved again.
        m_analysis.picture = shellforge::analysisPicture(m_document.model(), *m_document.evaluation(),
                                                         m_analysis.resolved, caseIndex);
        m_analysis.pictureCase = caseIndex;
    }
    return &m_analysis.picture;
}

void DocumentSession::setPath(const QString& path) {
    if (path == m_path) return;
    m_path = path;
    emit filePathChanged(path);
}

void DocumentSession::setForcedModified(bool modified) {
    const bool was = isModified();
    m_forcedModified = modified;
    if (was != isModified()) emit modifiedChanged(isModified());
}

}  // namespace shellforge
