#include "panel_table.hpp"

#include <QFontMetrics>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>

#include <algorithm>

namespace apscr::app {

QTableWidget* readOnlyTable(QWidget* parent, const QStringList& headers, int stretch) {
  auto* t = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  t->setHorizontalHeaderLabels(headers);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionMode(QAbstractItemView::NoSelection);
  t->setWordWrap(true);
  t->horizontalHeader()->setSectionResizeMode(stretch, QHeaderView::Stretch);
  // The other columns start as wide as their heading (in the operator's language) and a little
  // more, so a narrow panel leaves the stretching column its room; the operator may widen any.
  const QFontMetrics fm(t->horizontalHeader()->font());
  for (int c = 0; c < headers.size(); ++c) {
    if (c != stretch)
      t->horizontalHeader()->resizeSection(c, std::max(64, fm.horizontalAdvance(headers[c]) + 24));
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
