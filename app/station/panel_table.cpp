#include "panel_table.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>

namespace apscr::app {

QTableWidget* readOnlyTable(QWidget* parent, const QStringList& headers, int stretch) {
  auto* t = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  t->setHorizontalHeaderLabels(headers);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionMode(QAbstractItemView::NoSelection);
  t->setWordWrap(true);
  t->horizontalHeader()->setSectionResizeMode(stretch, QHeaderView::Stretch);
  // The other columns as wide as their heading and cells (in the operator's language), so a
  // narrow panel leaves the stretching column the rest, and no value is cut.
  for (int c = 0; c < headers.size(); ++c) {
    if (c != stretch) t->horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
  }
  return t;
}

void setTableRow(QTableWidget* t, int row, const QStringList& cells, const QColor& background) {
  for (int c = 0; c < cells.size(); ++c) {
    QTableWidgetItem* item = t->item(row, c);
    if (item == nullptr) {
      item = new QTableWidgetItem();
      t->setItem(row, c, item);
    }
    item->setText(cells[c]);
    item->setBackground(background.isValid() ? QBrush(background) : QBrush());
  }
}

QLabel* summaryLabel(const QString& text, QWidget* parent) {
  auto* l = new QLabel(text, parent);
  l->setWordWrap(true);
  l->setMargin(4);
  return l;
}

}  // namespace apscr::app
