// The Qt-free translation hook the station's presenter speaks through.
#include "apscr/core/text.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace apscr::text {
namespace {

std::string toyKorean(const char* context, const char* source) {
  if (std::strcmp(context, "Torch") == 0 && std::strcmp(source, "Flame") == 0) return "불꽃";
  if (std::strcmp(context, "Torch") == 0 && std::strcmp(source, "%1 of %2 s") == 0)
    return "%2초 중 %1초";
  return {};  // not translated: the source stays
}

class Translate : public ::testing::Test {
 protected:
  void TearDown() override { setTranslator(nullptr); }
};

TEST_F(Translate, WithoutATranslatorTheEnglishSourceIsTheText) {
  EXPECT_EQ(translate("Torch", "Flame"), "Flame");
}

TEST_F(Translate, TheInstalledTranslatorAnswersAndAMissingTranslationKeepsTheSource) {
  setTranslator(&toyKorean);
  EXPECT_EQ(translate("Torch", "Flame"), "불꽃");
  EXPECT_EQ(translate("Alarms", "Flame"), "Flame") << "the context is part of the key";
  EXPECT_EQ(translate("Torch", "Backfire"), "Backfire");
  setTranslator(nullptr);
  EXPECT_EQ(translate("Torch", "Flame"), "Flame");
}

TEST_F(Translate, ATranslationMayReorderTheArguments) {
  setTranslator(&toyKorean);
  EXPECT_EQ(arg(translate("Torch", "%1 of %2 s"), {"12", "30"}), "30초 중 12초");
  setTranslator(nullptr);
  EXPECT_EQ(arg(translate("Torch", "%1 of %2 s"), {"12", "30"}), "12 of 30 s");
}

TEST(TextArg, ReplacesEachNumberedPlaceOnceAndLeavesTheRestAsWritten) {
  EXPECT_EQ(arg("%1 + %1 = %2", {"a", "b"}), "a + a = b");
  EXPECT_EQ(arg("100%% at %1", {"x"}), "100% at x");
  EXPECT_EQ(arg("%3 has no argument", {"x"}), "%3 has no argument");
  EXPECT_EQ(arg("trailing %", {"x"}), "trailing %");
  EXPECT_EQ(arg("%1", {"%2"}), "%2") << "an argument is not read again as a pattern";
  EXPECT_EQ(arg("", {}), "");
}

}  // namespace
}  // namespace apscr::text
