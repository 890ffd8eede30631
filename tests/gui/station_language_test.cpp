// The station in each language it ships, at the two desk sizes of a control room: every text
// fits its widget (nothing cut), no two widgets of a layout overlap, and every character has a
// glyph. The real window under a real X server, against a real apscr-onboard process.
#include "apscr/link/link_config.hpp"
#include "find_named.hpp"
#include "main_window.hpp"
#include "test_support.hpp"
#include "translations.hpp"
#include "wait_for.hpp"

#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QDockWidget>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QLayout>
#include <QPushButton>
#include <QRegularExpression>
#include <QScreen>
#include <QScrollArea>
#include <QStackedWidget>
#include <QTableWidget>
#include <QTest>
#include <QTextDocument>
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace apscr {
namespace {

using app::ui;

using test::waitFor;

QString describe(const QWidget* w) {
  QString name = w->objectName();
  for (const QWidget* p = w->parentWidget(); name.isEmpty() && p != nullptr; p = p->parentWidget())
    if (!p->objectName().isEmpty()) name = "in " + p->objectName();
  return QString("%1 (%2)").arg(QString::fromLatin1(w->metaObject()->className()), name);
}

// A character the widget's font (or Qt's fallback for it) has no glyph for would be drawn as a
// box: a text the operator cannot read.
void checkGlyphs(const QWidget* w, const QString& text, std::vector<std::string>* problems) {
  const QFontMetrics fm(w->font());
  for (const uint c : text.toUcs4()) {
    if (QChar::isSpace(c) || QChar::category(c) == QChar::Other_Format) continue;
    if (!fm.inFontUcs4(c)) {
      problems->push_back(QString("%1: no glyph for U+%2 in \"%3\"")
                              .arg(describe(w))
                              .arg(c, 4, 16, QLatin1Char('0'))
                              .arg(text)
                              .toStdString());
      return;
    }
  }
}

// The width a label's text needs, line by line (rich text through Qt's own document layout).
int neededWidth(const QLabel* label) {
  const QString text = label->text();
  if (Qt::mightBeRichText(text) && label->textFormat() != Qt::PlainText) {
    QTextDocument doc;
    doc.setDefaultFont(label->font());
    doc.setDocumentMargin(0);
    doc.setHtml(text);
    return static_cast<int>(std::ceil(doc.idealWidth()));
  }
  int widest = 0;
  for (const QString& line : text.split(QLatin1Char('\n')))
    widest = std::max(widest, label->fontMetrics().horizontalAdvance(line));
  return widest;
}

void checkLabel(const QLabel* label, std::vector<std::string>* problems) {
  if (label->text().isEmpty() || !label->pixmap(Qt::ReturnByValue).isNull()) return;
  checkGlyphs(label, label->text(), problems);
  const int room =
      label->contentsRect().width() - 2 * label->margin() - std::max(0, label->indent());
  if (label->wordWrap()) {
    if (label->heightForWidth(label->width()) > label->height() + 1)
      problems->push_back(QString("%1: \"%2\" needs %3 px of height at its width %4, has %5")
                              .arg(describe(label), label->text())
                              .arg(label->heightForWidth(label->width()))
                              .arg(label->width())
                              .arg(label->height())
                              .toStdString());
    return;
  }
  const int need = neededWidth(label);
  if (need > room + 1)
    problems->push_back(QString("%1: \"%2\" needs %3 px, has %4")
                            .arg(describe(label), label->text())
                            .arg(need)
                            .arg(room)
                            .toStdString());
}

void checkButton(const QAbstractButton* button, std::vector<std::string>* problems) {
  if (button->text().isEmpty()) return;
  checkGlyphs(button, button->text(), problems);
  const QSize hint = button->sizeHint();
  if (button->width() + 1 < hint.width() || button->height() + 1 < hint.height())
    problems->push_back(QString("%1: \"%2\" needs %3 x %4 px, has %5 x %6")
                            .arg(describe(button), button->text())
                            .arg(hint.width())
                            .arg(hint.height())
                            .arg(button->width())
                            .arg(button->height())
                            .toStdString());
}

void checkHeader(const QHeaderView* header, std::vector<std::string>* problems) {
  const QAbstractItemModel* model = header->model();
  if (model == nullptr || header->orientation() != Qt::Horizontal) return;
  for (int i = 0; i < header->count(); ++i) {
    if (header->isSectionHidden(i)) continue;
    const QString text = model->headerData(i, Qt::Horizontal).toString();
    if (text.isEmpty()) continue;
    checkGlyphs(header, text, problems);
    const int need = header->fontMetrics().horizontalAdvance(text) + 4;  // 2 px a side
    if (header->sectionSize(i) < need && header->sectionResizeMode(i) != QHeaderView::Interactive)
      problems->push_back(QString("%1: column \"%2\" needs %3 px, has %4")
                              .arg(describe(header), text)
                              .arg(need)
                              .arg(header->sectionSize(i))
                              .toStdString());
  }
}

// The widgets a layout places (not those inside a nested layout's own widgets).
void layoutWidgets(const QLayout* layout, std::vector<const QWidget*>* out) {
  for (int i = 0; i < layout->count(); ++i) {
    QLayoutItem* item = layout->itemAt(i);
    if (const QWidget* w = item->widget(); w != nullptr && w->isVisible()) out->push_back(w);
    if (const QLayout* inner = item->layout()) layoutWidgets(inner, out);
  }
}

// No two widgets of one layout overlap, and none sticks out of the widget that holds it.
void checkLayout(const QWidget* holder, std::vector<std::string>* problems) {
  const QLayout* layout = holder->layout();
  if (layout == nullptr || qobject_cast<const QStackedWidget*>(holder) != nullptr) return;
  std::vector<const QWidget*> placed;
  layoutWidgets(layout, &placed);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const QRect a = placed[i]->geometry();
    if (!holder->rect().contains(a))
      problems->push_back(QString("%1: at %2,%3 %4 x %5, outside %6 (%7 x %8)")
                              .arg(describe(placed[i]))
                              .arg(a.x())
                              .arg(a.y())
                              .arg(a.width())
                              .arg(a.height())
                              .arg(describe(holder))
                              .arg(holder->width())
                              .arg(holder->height())
                              .toStdString());
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      if (a.intersects(placed[j]->geometry()))
        problems->push_back(
            QString("%1 overlaps %2").arg(describe(placed[i]), describe(placed[j])).toStdString());
    }
  }
}

// Every visible widget under `root`, except what scrolls (a scroll area's content may be larger
// than its view by design).
std::vector<std::string> layoutProblems(const QWidget* root) {
  std::vector<std::string> problems;
  std::vector<const QWidget*> todo{root};
  while (!todo.empty()) {
    const QWidget* w = todo.back();
    todo.pop_back();
    if (!w->isVisible()) continue;
    // A docked panel behind another's tab is "visible" but parked outside the window: it is
    // checked when its own tab is raised.
    if (!w->window()->rect().intersects(QRect(w->mapTo(w->window(), QPoint(0, 0)), w->size())))
      continue;
    if (const auto* label = qobject_cast<const QLabel*>(w)) checkLabel(label, &problems);
    if (const auto* button = qobject_cast<const QAbstractButton*>(w))
      checkButton(button, &problems);
    if (const auto* header = qobject_cast<const QHeaderView*>(w)) checkHeader(header, &problems);
    if (const auto* box = qobject_cast<const QGroupBox*>(w);
        box != nullptr && !box->title().isEmpty())
      checkGlyphs(box, box->title(), &problems);
    checkLayout(w, &problems);
    if (qobject_cast<const QScrollArea*>(w) != nullptr) continue;
    for (const QObject* child : w->children()) {
      if (const auto* cw = qobject_cast<const QWidget*>(child); cw != nullptr && !cw->isWindow())
        todo.push_back(cw);
    }
  }
  return problems;
}

int hangulTexts(const QWidget* root) {
  static const QRegularExpression hangul(QStringLiteral("[\\x{AC00}-\\x{D7A3}]"));
  int n = 0;
  for (const QLabel* l : root->findChildren<QLabel*>())
    n += l->isVisible() && l->text().contains(hangul) ? 1 : 0;
  for (const QAbstractButton* b : root->findChildren<QAbstractButton*>())
    n += b->isVisible() && b->text().contains(hangul) ? 1 : 0;
  return n;
}

TEST(StationLanguage, NothingIsCutOrOverlapsInEnglishAndKoreanAt1280x800And1920x1080) {
  QScreen* screen = QGuiApplication::primaryScreen();
  ASSERT_NE(screen, nullptr);
  ASSERT_GE(screen->size().width(), 1920) << "run under an X screen of at least 1920 x 1080";
  ASSERT_GE(screen->size().height(), 1080) << "run under an X screen of at least 1920 x 1080";
  const link::LinkConfig config = test::isolatedLinkConfig("station-language");
  auto args = test::linkArgs(config);
  args.insert(args.begin(), {"--sim", "--speed-mps", "0.5"});
  test::ChildProcess onboard(APSCR_ONBOARD_EXE, args);
  QApplication* app = qApp;
  for (const QString& language : {QStringLiteral("en"), QStringLiteral("ko")}) {
    ASSERT_TRUE(app::installTranslations(*app, language)) << language.toStdString();
    for (const QSize size : {QSize(1280, 800), QSize(1920, 1080)}) {
      SCOPED_TRACE(QString("%1 at %2 x %3")
                       .arg(language)
                       .arg(size.width())
                       .arg(size.height())
                       .toStdString());
      app::MainWindow window(config);
      window.resize(size);
      window.show();
      ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
      ASSERT_TRUE(waitFor([&] { return window.robotState().has_value(); }, 20000));
      QTest::qWait(1500);  // the panels filled from the robot's state, sensors and camera
      EXPECT_EQ(window.size(), size) << "the window needs more than the desk's screen";
      if (language == QLatin1String("ko")) {
        EXPECT_GE(hangulTexts(&window), 20) << "the window is in Korean";
        EXPECT_TRUE(ui<QPushButton>(window, "start")
                        ->text()
                        .contains(QRegularExpression(QStringLiteral("[\\x{AC00}-\\x{D7A3}]"))))
            << ui<QPushButton>(window, "start")->text().toStdString();
      }
      if (const char* shots = std::getenv("APSCR_LAYOUT_SHOTS"))  // for a person to look at
        window.grab().save(
            QString("%1/%2-%3x%4.png").arg(shots, language).arg(size.width()).arg(size.height()));
      std::vector<std::string> problems = layoutProblems(&window);
      // Each docked panel in turn on top of its tab group.
      for (QDockWidget* dock : window.findChildren<QDockWidget*>()) {
        if (dock->isHidden()) continue;
        dock->raise();
        QTest::qWait(100);
        for (std::string& p : layoutProblems(dock))
          if (std::find(problems.begin(), problems.end(), p) == problems.end())
            problems.push_back(std::move(p));
      }
      for (const std::string& p : problems) ADD_FAILURE() << p;
    }
    app::removeTranslations(*app);
  }
}

}  // namespace
}  // namespace apscr
