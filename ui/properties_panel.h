#pragma once
// The properties panel: the fields of the selected entity (segments, radii, points, ...),
// each editable; every change goes through the DocumentSession as one undoable edit. The
// panel is rebuilt from the model after each change, so it always shows what the model holds.
// A Boolean's result (no SurfaceSpec) and a faceted surface's import report are read-only rows
// of the evaluation shown, with the numbers and names the CLI's report gives.
#include <QWidget>
#include <cstddef>
#include <string>

#include "selection.h"

class QFormLayout;
class QScrollArea;

namespace shellforge {

class DocumentSession;
struct AnalysisSummary;
struct SizeFieldRows;

class PropertiesPanel : public QWidget {
    Q_OBJECT

public:
    explicit PropertiesPanel(DocumentSession* session, QWidget* parent = nullptr);

    // Shows `selection` (rebuilds the fields from the current model and evaluation).
    void showSelection(const Selection& selection);
    const Selection& selection() const { return m_selection; }

signals:
    // Buttons of a region: the window runs the matching tool on it.
    void setAttributesRequested(const std::string& surface, int region);
    void removeRegionRequested(const std::string& surface, int region);
    void parameterSpaceRequested(const std::string& surface);
    // Edit... of a support: the window opens the support dialog with its values.
    void editSupportRequested(int index);
    void editLoadRequested(int loadCase, int index);

private:
    void rebuild();
    void addCurveFields(const std::string& name);
    void addSurfaceFields(const std::string& name);
    // The mesher combo box and, for a frontal surface, its size field's editors (default,
    // growth, passes, then addSizeFieldRows: clamps, curvature, attractors, zones) and the
    // read-only quality rows of EvaluatedSurface::frontal (the report's "mesh" block).
    void addMesherFields(const std::string& name);
    // What addSizeFieldRows needs for the frontal surface `name`: its size field, the model's
    // curves, its middle point, and an edit that applies a change through setFrontalSize as one
    // undoable step (refused: the reader's message reported, the model and the rows as before).
    SizeFieldRows sizeFieldRows(const std::string& name);
    // A Boolean's result: no SurfaceSpec; its counts, the operation that made it and what
    // that operation reported (OperationResult::boolean).
    void addResultSurfaceFields(const std::string& name, std::size_t operation);
    // Vertices, faces, regions and kept area of an evaluated surface, as the report counts.
    void addMeshCountRows(const std::string& name);
    // What was read from a faceted surface's file and repaired (the report's "import").
    void addImportRows(const std::string& name);
    void addRegionFields(const std::string& name, int region);
    void addOperationFields(int index);
    // A remesh operation's size field, passes included, edited as a frontal surface's is, each
    // change one undoable setRemeshSize.
    void addRemeshSizeFields(int index);
    void addSupportFields(int index);
    void addLoadFields(int loadCase, int index);
    void addAnalysisFields();
    // The report's numbers (summarizeAnalysis), or a row saying why there are none; null then.
    const AnalysisSummary* analysisSummaryRow();

    DocumentSession* m_session;
    Selection m_selection;
    QScrollArea* m_scroll = nullptr;
    QWidget* m_content = nullptr;
    QFormLayout* m_form = nullptr;
};

}  // namespace shellforge
