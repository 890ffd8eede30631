#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

// The words a person reads, in their language. Code below the GUI (the station's presenter and
// view models) says what it shows in English through `text::translate`; the station installs a
// translator (Qt's, over the shipped Qt Linguist files) before any other thread starts. Without
// one, the English source is the text.
//
// Qt's lupdate finds the strings: `translate("Context", "Source")` with two literals is what it
// reads, so both arguments stay literals at every call site.
namespace apscr::text {

/// Looks up `source` in `context`: its translation, or an empty string for "keep the source".
using Translator = std::string (*)(const char* context, const char* source);

/// Installs the translator (null: English). Call once at start, before other threads run.
void setTranslator(Translator translator);

/// `source` in the operator's language (the source itself without a translator or a translation).
[[nodiscard]] std::string translate(const char* context, const char* source);

/// `pattern` with %1 ... %9 replaced by `args` in order (Qt's QString::arg convention, so a
/// translation may put them in another order); "%%" is a percent sign. A %N with no argument is
/// left as written.
[[nodiscard]] std::string arg(std::string_view pattern,
                              std::initializer_list<std::string_view> args);

}  // namespace apscr::text
