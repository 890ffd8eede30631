#include "apscr/behaviors/cutting_tables.hpp"

#include <gtest/gtest.h>

namespace apscr::behaviors {
namespace {

TEST(CuttingTables, StandardTablesCoverTheSourcesRowsAndOurExtensionTo150mm) {
  const CuttingTables tables = CuttingTables::standard();
  EXPECT_DOUBLE_EQ(tables.maxThicknessM(), 0.150);
  const auto p40 = tables.lookup(0.040);
  ASSERT_TRUE(p40.ok());
  EXPECT_DOUBLE_EQ(p40->insertion.oxygen_bar, 3.0);  // Table 1: 30~50 mm
  EXPECT_DOUBLE_EQ(p40->insertion.oxygen_flow_l_per_h, 1900.0);
  EXPECT_TRUE(p40->insertion.from_source);
  const auto p140 = tables.lookup(0.140);
  ASSERT_TRUE(p140.ok());
  EXPECT_FALSE(p140->insertion.from_source);
  const auto refused = tables.lookup(0.151);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), core::ErrorCode::Refused);
}

TEST(CuttingTables, EveryThicknessCutsAcross1500mmWithin15Minutes) {
  const CuttingTables tables = CuttingTables::standard();
  for (double mm = 1.0; mm <= 150.0; mm += 1.0) {
    const auto p = tables.lookup(mm / 1000.0);
    ASSERT_TRUE(p.ok()) << mm;
    EXPECT_LE(1.6 / p->cut_speed_mps + p->preheat_s, 15.0 * 60.0) << mm << " mm";
  }
}

TEST(CuttingTables, ErrorsNameTheFileLineAndColumn) {
  const std::string header =
      "thickness_min_mm,thickness_max_mm,oxygen_bar,lpg_min_bar,lpg_max_bar,"
      "oxygen_flow_l_per_h,tip,source\n";
  try {
    (void)parseInsertionTable(
        header + "1,10,2.5,0.2,0.4,550,1,table1\n10,30,abc,0.2,0.4,1,1,table1\n", "t.csv");
    FAIL() << "no error";
  } catch (const TableFileError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:3: column 3 (oxygen_bar) 'abc'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)parseInsertionTable("a,b\n", "t.csv"), TableFileError);
  EXPECT_THROW((void)parseSpeedTable("thickness_mm,cut_speed_mm_per_min,preheat_s\n10,0,5\n", "s"),
               TableFileError);
  EXPECT_THROW(
      (void)parseSpeedTable("thickness_mm,cut_speed_mm_per_min,preheat_s\n10,5,5\n5,5,5\n", "s"),
      TableFileError);
}

}  // namespace
}  // namespace apscr::behaviors
