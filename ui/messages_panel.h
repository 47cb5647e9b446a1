#pragma once
// The messages panel: evaluation errors and warnings, file problems, notes. Never a dialog: a
// failing drag reports its message here once (repeats are counted on the same line), so a
// bad model can be worked on without being interrupted.
#include <QWidget>

#include "document_session.h"

class QListWidget;

namespace shellforge {

class MessagesPanel : public QWidget {
    Q_OBJECT

public:
    explicit MessagesPanel(QWidget* parent = nullptr);

    void addMessage(MessageLevel level, const QString& text);
    // Replaces the newest message (adds one when there is none).
    void updateLastMessage(MessageLevel level, const QString& text);
    void clear();
    int count() const;
    QString text(int row) const;
    // The newest error, or empty.
    QString lastError() const;
    QListWidget* list() const { return m_list; }

signals:
    void errorAdded(const QString& text);
    // A message clicked or activated (double-click, Enter): its text as addMessage got it,
    // for the window to frame the place it names.
    void messageActivated(const QString& text);

private:
    QListWidget* m_list = nullptr;
    QString m_lastText;
    int m_repeats = 0;
    QString m_lastError;
};

}  // namespace shellforge
