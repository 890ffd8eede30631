#pragma once
// Small building blocks the station's panels share.

#include <QColor>
#include <QStringList>

class QLabel;
class QTableWidget;
class QWidget;

namespace apscr::app {

/// A table the operator reads and never edits: no row numbers, no selection; the column
/// `stretch` takes the room left.
[[nodiscard]] QTableWidget* readOnlyTable(QWidget* parent, const QStringList& headers, int stretch);
/// Sets row `row`'s cells (creating them the first time) and its background (an invalid
/// colour: the table's own).
void setTableRow(QTableWidget* table, int row, const QStringList& cells, const QColor& background);
/// A panel's summary line on top: wrapped, with a margin for its coloured background.
[[nodiscard]] QLabel* summaryLabel(const QString& text, QWidget* parent);

}  // namespace apscr::app
