// ScenarioList: the scenarios omni-view offers, with the one that runs selected.

#include "omni/view/scenario_list.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace omni::view {
namespace {

namespace fs = std::filesystem;

// A folder of shipped scenarios a.yaml and b.yaml, and a user's file beside it.
struct Files {
  std::string dir = ::testing::TempDir() + "omni_scenario_list";
  std::string shipped = dir + "/scenarios";
  std::string mine = dir + "/my-square.yaml";
  Files() {
    fs::create_directories(shipped);
    std::ofstream(shipped + "/a.yaml") << "name: a\n";
    std::ofstream(shipped + "/b.yaml") << "name: b\n";
    std::ofstream(mine) << "name: square\n";
  }
};

TEST(ScenarioListTest, NothingIsSelectedAtFirst) {
  const Files f;
  const ScenarioList dut({"a", "b"}, f.shipped);
  EXPECT_EQ(dut.selected(), -1);
  EXPECT_EQ(dut.selected_choice(), nullptr);
  ASSERT_EQ(dut.choices().size(), 2u);
  EXPECT_EQ(dut.choices()[1].path, f.shipped + "/b.yaml");
}

TEST(ScenarioListTest, AUsersFileIsAddedFirstAndSelected) {
  // Found by a new user: the list kept showing a shipped scenario while the user's own ran.
  const Files f;
  ScenarioList dut({"a", "b"}, f.shipped);
  EXPECT_EQ(dut.select_file(f.mine, "square (my-square.yaml)"), 0);
  ASSERT_EQ(dut.choices().size(), 3u);
  EXPECT_EQ(dut.selected_choice()->label, "square (my-square.yaml)");
  EXPECT_EQ(dut.selected_choice()->path, f.mine);
  EXPECT_EQ(dut.select_file(f.mine, "again"), 0);  // once only
  EXPECT_EQ(dut.choices().size(), 3u);
}

TEST(ScenarioListTest, AShippedScenarioGivenByAnyPathKeepsItsNameAndPlace) {
  const Files f;
  ScenarioList dut({"a", "b"}, f.shipped);
  EXPECT_EQ(dut.select_file(f.dir + "/scenarios/../scenarios/b.yaml", "b (a path)"), 1);
  EXPECT_EQ(dut.choices().size(), 2u);
  EXPECT_EQ(dut.selected_choice()->label, "b");
}

TEST(ScenarioListTest, AnIndexOutsideTheListSelectsNone) {
  const Files f;
  ScenarioList dut({"a", "b"}, f.shipped);
  dut.select(1);
  EXPECT_EQ(dut.selected(), 1);
  dut.select(2);
  EXPECT_EQ(dut.selected(), -1);
  dut.select(-3);
  EXPECT_EQ(dut.selected(), -1);
}

}  // namespace
}  // namespace omni::view
