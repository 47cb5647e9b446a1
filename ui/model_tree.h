#pragma once
// The model tree: curves, surfaces with their regions (from the evaluation shown; the
// Booleans' results listed after the model's surfaces, "(boolean result)"), the
// operations in order, and the analysis section (supports; load cases with their loads). Selecting an item selects that entity everywhere; the window keeps the
// tree in step with selections made in the viewport.
#include <QTreeWidget>

#include "selection.h"

namespace shellforge {

struct Model;
struct Evaluation;
struct EvaluatedSurface;

class ModelTree : public QTreeWidget {
    Q_OBJECT

public:
    explicit ModelTree(QWidget* parent = nullptr);

    // Rebuilds the items (keeping which groups and rows are expanded, and the scroll position)
    // and re-selects `selection` without emitting selectionChangedByUser. Face counts are
    // faceCounts()'s (document.h), the report's. `evaluation` may be null.
    void rebuild(const Model& model, const Evaluation* evaluation, const Selection& selection);
    // Shows `selection` as the current item (none: clears), without emitting; scrolls to it
    // unless `scroll` is false.
    void showSelection(const Selection& selection, bool scroll = true);
    // The entity of the current item.
    Selection currentSelection() const;
    // The item standing for `selection`, or null.
    QTreeWidgetItem* itemFor(const Selection& selection) const;

signals:
    void selectionChangedByUser(const Selection& selection);

private:
    static Selection selectionOf(const QTreeWidgetItem* item);
    void addAnalysisRows(const Model& model);
    // A surface's row (`detail`: its kind) with its face count and a row per region.
    void addSurfaceRow(const std::string& name, QString detail, const EvaluatedSurface* es);
    // Identifies a row across rebuilds: its entity kind, name and number.
    static QString rowKey(const QTreeWidgetItem* item);

    QTreeWidgetItem* m_curves = nullptr;
    QTreeWidgetItem* m_surfaces = nullptr;
    QTreeWidgetItem* m_operations = nullptr;
    QTreeWidgetItem* m_analysis = nullptr;  // supports, then one row per load case with its loads
    bool m_updating = false;
};

}  // namespace shellforge
