#include "messages_panel.h"

#include <QApplication>
#include <QDateTime>
#include <QHBoxLayout>
#include <QListWidget>
#include <QPushButton>
#include <QStyle>
#include <QVBoxLayout>

namespace shellforge {

namespace {
// A long session must not grow the list without bound.
constexpr int kMaxMessages = 500;
}  // namespace

MessagesPanel::MessagesPanel(QWidget* parent) : QWidget(parent) {
    setObjectName("messagesPanel");
    m_list = new QListWidget(this);
    m_list->setObjectName("messagesList");
    m_list->setWordWrap(true);
    m_list->setAlternatingRowColors(true);
    m_list->setToolTip(tr("Click a message to frame the place it names"));
    const auto activated = [this](QListWidgetItem* item) {
        if (item) emit messageActivated(item->data(Qt::UserRole + 1).toString());
    };
    connect(m_list, &QListWidget::itemClicked, this, activated);
    connect(m_list, &QListWidget::itemActivated, this, activated);
    auto* clearButton = new QPushButton(tr("Clear"), this);
    connect(clearButton, &QPushButton::clicked, this, &MessagesPanel::clear);
    auto* buttons = new QHBoxLayout;
    buttons->addStretch();
    buttons->addWidget(clearButton);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_list);
    layout->addLayout(buttons);
}

void MessagesPanel::addMessage(MessageLevel level, const QString& text) {
    const QString stamp = QDateTime::currentDateTime().toString("HH:mm:ss");
    if (text == m_lastText && m_list->count() > 0) {
        // The same message again (a drag that keeps failing the same way): count it.
        ++m_repeats;
        m_list->item(m_list->count() - 1)
            ->setText(QString("%1  %2  (x%3)").arg(stamp, text).arg(m_repeats + 1));
        return;
    }
    m_lastText = text;
    m_repeats = 0;
    QStyle* style = QApplication::style();
    QIcon icon =
        style->standardIcon(level == MessageLevel::Error     ? QStyle::SP_MessageBoxCritical
                            : level == MessageLevel::Warning ? QStyle::SP_MessageBoxWarning
                                                             : QStyle::SP_MessageBoxInformation);
    auto* item = new QListWidgetItem(icon, QString("%1  %2").arg(stamp, text));
    item->setData(Qt::UserRole, int(level));
    item->setData(Qt::UserRole + 1, text);
    item->setToolTip(text);
    if (level == MessageLevel::Error) item->setForeground(QColor(200, 30, 40));
    m_list->addItem(item);
    while (m_list->count() > kMaxMessages) delete m_list->takeItem(0);
    m_list->scrollToBottom();
    if (level == MessageLevel::Error) {
        m_lastError = text;
        emit errorAdded(text);
    }
}

void MessagesPanel::updateLastMessage(MessageLevel level, const QString& text) {
    if (m_list->count() == 0) {
        addMessage(level, text);
        return;
    }
    delete m_list->takeItem(m_list->count() - 1);
    m_lastText.clear();
    addMessage(level, text);
}

void MessagesPanel::clear() {
    m_list->clear();
    m_lastText.clear();
    m_repeats = 0;
}

int MessagesPanel::count() const { return m_list->count(); }

QString MessagesPanel::text(int row) const {
    const QListWidgetItem* item = m_list->item(row);
    return item ? item->toolTip() : QString();
}

QString MessagesPanel::lastError() const { return m_lastError; }

}  // namespace shellforge
