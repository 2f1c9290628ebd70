// The importers' built-in category roles (io/roles.hpp) and the Objaverse category names.
#include <gtest/gtest.h>

#include <set>

#include "csg/io/json.hpp"
#include "csg/io/procthor.hpp"
#include "csg/io/roles.hpp"
#include "csg/words.hpp"
#include "csg_test.hpp"

namespace {

using csg::Role;

TEST(IoRoles, DefaultListIsTheShippedKnowledgeBase) {
  const auto kb = csg::io::read_json_file((csg::test::source_dir() / "data/knowledge/categories.json").string());
  std::set<std::string> expected;
  std::size_t with_role = 0;
  for (const auto& [key, c] : kb.at("categories").items()) {
    if (!c.contains("role")) continue;
    ++with_role;
    if (c["role"] != "movable") continue;
    expected.insert(key);
    for (const auto& a : c.value("aliases", csg::io::json::array())) expected.insert(a.get<std::string>());
  }
  EXPECT_EQ(with_role, kb.at("categories").size()) << "every shipped category states its role";
  const auto& list = csg::io::default_pickup_categories();
  EXPECT_TRUE(std::is_sorted(list.begin(), list.end()));
  EXPECT_EQ(std::set<std::string>(list.begin(), list.end()), expected);
  EXPECT_EQ(list.size(), expected.size());  // no duplicates
}

TEST(IoRoles, DefaultRuleSpellsNamesAsTheKnowledgeBase) {
  using csg::io::default_category_role;
  EXPECT_EQ(default_category_role("Mug"), Role::movable);
  EXPECT_EQ(default_category_role("CellPhone"), Role::movable);  // "cell phone"
  EXPECT_EQ(default_category_role("butter_knife"), Role::movable);
  EXPECT_EQ(default_category_role("books"), Role::movable);     // an alias
  EXPECT_EQ(default_category_role("Spatulas"), Role::movable);  // plural "s" dropped
  EXPECT_EQ(default_category_role("mugs"), Role::movable);
  EXPECT_EQ(default_category_role("Dish_Sponges"), Role::movable);
  EXPECT_EQ(default_category_role("Ladles"), Role::movable);
  EXPECT_EQ(default_category_role("ToiletBrushes"), Role::movable);  // plural "es" dropped
  EXPECT_EQ(default_category_role("watches"), Role::movable);
  EXPECT_EQ(default_category_role("DiningTable"), std::nullopt);  // the list names only movable ones
  EXPECT_EQ(default_category_role("Painting"), std::nullopt);
  EXPECT_EQ(default_category_role(""), std::nullopt);
  EXPECT_EQ(default_category_role("!!"), std::nullopt);
  // An injected rule wins.
  const csg::io::CategoryRole never = [](std::string_view) { return std::optional<Role>(Role::stationary); };
  EXPECT_EQ(csg::io::category_role(never, "Mug"), Role::stationary);
  EXPECT_EQ(csg::io::category_role({}, "Mug"), Role::movable);
}

TEST(IoRoles, ObjaverseCategories) {
  using csg::io::unknown_asset_category;
  EXPECT_EQ(unknown_asset_category("ObjaHeadboard"), "headboard");
  EXPECT_EQ(unknown_asset_category("ObjaMouseComputerEquipment"), "mouse computer equipment");
  EXPECT_EQ(unknown_asset_category("ObjaTV"), "tv");
  EXPECT_EQ(unknown_asset_category("Objaverse"), "objaverse");  // no "Obja" + capital: a word of its own
  EXPECT_EQ(unknown_asset_category("ArmChair"), "arm chair");
  EXPECT_EQ(unknown_asset_category("Obja"), "obja");
  EXPECT_EQ(csg::words_of("TVStand"), "tv stand");
  EXPECT_EQ(csg::words_of("coffee machine's spout"), "coffee machine spout");
}

}  // namespace
