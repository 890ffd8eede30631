#pragma once
// The GUI tests' wait: processes the window's events until a condition holds.

#include <QElapsedTimer>
#include <QTest>

namespace apscr::test {

/// Processes events until `done()` or `timeout_ms`; true when done.
template <typename F>
bool waitFor(F&& done, int timeout_ms) {
  QElapsedTimer timer;
  timer.start();
  while (!done() && timer.elapsed() < timeout_ms) QTest::qWait(20);
  return done();
}

}  // namespace apscr::test
