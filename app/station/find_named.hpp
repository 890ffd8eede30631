#pragma once
// A widget found as an operator's tool or a GUI test finds it: by its object name in a
// window's tree, not through an accessor.

#include <QList>
#include <QObject>
#include <QString>

#include <stdexcept>
#include <string>

namespace apscr::app {

/// The one child of `root` named `name` and of type W; throws std::logic_error naming the
/// type and the name when there is none, or more than one.
template <typename W>
W* ui(const QObject& root, const char* name) {
  const QList<W*> found = root.findChildren<W*>(QString::fromLatin1(name));
  if (found.size() != 1) {
    throw std::logic_error(std::string(found.empty() ? "no " : "more than one ") +
                           W::staticMetaObject.className() + " named \"" + name + "\" in " +
                           root.metaObject()->className());
  }
  return found.front();
}

}  // namespace apscr::app
