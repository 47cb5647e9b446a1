#pragma once
// DocumentSession: the open document as the GUI sees it: an EditableDocument, the file it
// came from and its undo stack. Every edit goes through edit() or a drag, so every edit is
// one undoable step; undo and redo put back whole model states (EditableDocument keeps the
// stages that did not change, so they are cheap).
//
// Evaluation happens right after each edit, on the GUI thread: for the models this is meant
// for (tens of thousands of faces) a re-mesh of the touched patches takes milliseconds, and a
// drag needs the new mesh before the next frame anyway.
#include <QHash>
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <optional>

#include "model/analysis.h"
#include "model/editable_document.h"
#include "model/message_place.h"

class QUndoStack;

namespace shellforge {

enum class MessageLevel { Info, Warning, Error };

class DocumentSession : public QObject {
    Q_OBJECT

public:
    explicit DocumentSession(QObject* parent = nullptr);
    ~DocumentSession() override;

    EditableDocument& document() { return m_document; }
    const EditableDocument& document() const { return m_document; }
    QUndoStack* undoStack() const { return m_undo; }

    // The file the document was opened from or saved to; empty for a new document.
    QString filePath() const { return m_path; }
    // True when there are changes not saved to filePath() (or a restored recovery file).
    bool isModified() const;

    // An empty model, named "untitled".
    void newModel();
    // Reads and evaluates a model file. On a read error the document stays as it was, the
    // message is reported (message()) and returned in *error; false. A model that reads but
    // fails to evaluate is opened (true) and its evaluation error reported.
    bool open(const QString& path, QString* error = nullptr);
    // Writes the model atomically (temporary file + rename): on failure the file at path is
    // untouched, the message reported; false. On success path becomes filePath(), clean.
    bool save(const QString& path, QString* error = nullptr);
    // A model recovered from an autosave file: opened as modified, with `originalPath` (may be
    // empty) as its file so Save writes back where the user was working.
    void restore(const Model& model, const QString& originalPath);

    // Runs `change` on the document as one undoable step called `text`. A ModelError thrown by
    // it (a value a model file could not hold) is reported and nothing is recorded; an edit
    // that changes nothing records nothing. Returns whether the model changed.
    bool edit(const QString& text, const std::function<void(EditableDocument&)>& change);

    // Like edit(), but an edit whose evaluation fails is not kept: the message is reported, the
    // document goes back to the model before (nothing recorded) and false is returned. For
    // the tools that add operations (intersect, remove region, set attributes, sketch), whose
    // input may simply be wrong, where a failing operation in the document would only be in
    // the way. On a model that failed already the edit is kept, as edit() keeps it.
    bool editIfItEvaluates(const QString& text,
                           const std::function<void(EditableDocument&)>& change);
    // Like editIfItEvaluates, for the "materials" and "analysis" sections: kept only if the
    // analysis also resolves on the evaluated model (summarizeAnalysis, what the CLI's report
    // runs), else that message is reported and nothing changes. So a saved model replays
    // headless to the same result.
    bool editAnalysis(const QString& text, const std::function<void(EditableDocument&)>& change);

    // The analysis of the evaluated model: what the report lists (per support the nodes held,
    // per case each load's total force) and what the viewport draws of one load case.
    // Computed when first asked after an edit (cached by the document's revision; during a
    // drag the last result stays). Null, with the reason in *error, when the model has no
    // analysis section, fails to evaluate, or its analysis does not resolve (that message is
    // also reported, once while it lasts).
    const AnalysisSummary* analysisSummary(QString* error = nullptr);
    const AnalysisPicture* analysisPicture(std::size_t caseIndex, QString* error = nullptr);

    // Direct manipulation: beginDrag remembers the model, each dragTo applies the handle at a
    // new position and re-evaluates, endDrag records the whole drag as one undo step (nothing
    // when the model ended where it began); cancelDrag puts the model back.
    void beginDrag(const Handle& handle);
    void dragTo(const Vec3& position);
    void endDrag();
    void cancelDrag();
    bool isDragging() const { return m_drag.has_value(); }
    const Handle* dragHandle() const { return m_drag ? &m_drag->handle : nullptr; }

    // The document becomes `model` (undo/redo) and is re-evaluated.
    void applyModel(const Model& model);

    // Where a message of message() is, as a sphere to frame: a warning's place as its
    // operation kept it (locatedOperationWarnings), else the place an error's text names
    // (placeOfMessage: "near (x, y, z)", surfaces), framed on the display evaluation
    // (frameOfPlace). Nullopt when the message names no place or there is nothing shown.
    std::optional<ViewFrame> frameOfMessage(const QString& text) const;

    // Reports a message from elsewhere in the GUI through message().
    void report(MessageLevel level, const QString& text) { emit message(level, text); }

signals:
    // A different model was loaded (new, open, restore): views frame it anew.
    void documentReset();
    // The document was re-evaluated (after any edit, undo, redo, open). document().error()
    // tells whether it failed; document().displayEvaluation() is what to show.
    void evaluated();
    void filePathChanged(const QString& path);
    void modifiedChanged(bool modified);
    // Also every warning the CLI prints (operationWarnings, document.h) as
    // "<file>: operations[i]: ...", once per evaluation that re-ran operation i (a drag: once,
    // for where it ended).
    void message(MessageLevel level, const QString& text);
    // Replaces the text of the last message(): during a drag every evaluation report after
    // the first updates that one line, so a drag through failing shapes is one message.
    void lastMessageChanged(MessageLevel level, const QString& text);

private:
    enum class Keep { Always, IfItEvaluates, IfTheAnalysisResolves };
    bool applyEdit(const QString& text, const std::function<void(EditableDocument&)>& change, Keep keep);
    // Fills m_analysis for the current revision if it is older; false when there is nothing
    // (m_analysis.error says why).
    bool updateAnalysis();
    void evaluate();
    // m_document.evaluate(), keeping the warnings of the operations it ran in m_newWarnings.
    bool evaluateDocument();
    // Forgets the drag without recording it (the document's drag ends too).
    void dropDrag();
    void reportNewWarnings();
    // Queues a warning for reportNewWarnings and remembers its place for frameOfMessage.
    void keepWarning(const LocatedWarning& warning);
    void setPath(const QString& path);
    void setForcedModified(bool modified);

    EditableDocument m_document;
    QUndoStack* m_undo = nullptr;
    QString m_path;
    bool m_forcedModified = false;
    std::string m_lastError;      // reported once per distinct failure, not once per drag step
    bool m_dragReported = false;  // this drag has its message line already
    QStringList m_newWarnings;    // of the last evaluation that ran operations, not yet reported
    static constexpr qsizetype kMaxWarningPlaces = 2000;
    QHash<QString, MessagePlace> m_warningPlaces;  // by the text message() gave the warning
    struct Drag {
        Handle handle;
        Model before;
    };
    std::optional<Drag> m_drag;
    struct AnalysisCache {
        std::uint64_t revision = 0;  // of the document; 0: never computed
        ResolvedAnalysis resolved;  // the summary's and the picture's one resolution
        std::optional<AnalysisSummary> summary;
        std::optional<std::size_t> pictureCase;
        AnalysisPicture picture;
        QString error;
        bool resolutionFailed = false;  // error is summarizeAnalysis's message
    };
    AnalysisCache m_analysis;
    QString m_reportedAnalysisError;
};

}  // namespace shellforge
