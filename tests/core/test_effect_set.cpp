// Typed effect sets (core/effect_set.hpp) and their scene reader, ConfigNode::effect_list:
// table order, names, and errors that name file, line, key and the allowed names.
#include <gtest/gtest.h>

#include "core/config.hpp"
#include "core/effect_set.hpp"

using namespace tidalfrag;

namespace {
enum class Spice { salt, pepper, cumin, saffron };
}  // namespace
template <>
struct tidalfrag::ChoiceTable<Spice> {
  static constexpr std::pair<Spice, const char*> entries[] = {
      {Spice::salt, "salt"}, {Spice::pepper, "pepper"}, {Spice::cumin, "cumin"}, {Spice::saffron, "saffron"}};
};

namespace {
using Spices = EffectSet<Spice>;

std::string error_of(const std::string& yaml, const Spices& fallback, const Spices& allowed = Spices::all()) {
  try {
    ConfigNode root = ConfigNode::load_string(yaml, "kitchen.yaml");
    root.child("dish").effect_list<Spice>("effects", fallback, allowed);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EffectSet, AddsRemovesAndIteratesInTableOrder) {
  Spices s{Spice::cumin, Spice::salt};
  EXPECT_TRUE(s.has(Spice::salt));
  EXPECT_TRUE(s.has(Spice::cumin));
  EXPECT_FALSE(s.has(Spice::pepper));
  EXPECT_EQ(s.size(), 2u);
  s.add(Spice::saffron);
  s.add(Spice::saffron);  // already in: no change
  s.remove(Spice::salt);
  s.remove(Spice::pepper);  // not in: no change
  std::vector<Spice> seen(s.begin(), s.end());
  EXPECT_EQ(seen, (std::vector<Spice>{Spice::cumin, Spice::saffron}));
  EXPECT_EQ(s.values(), seen);
  EXPECT_EQ(s.names(), (std::vector<std::string>{"cumin", "saffron"}));
  EXPECT_EQ(s.joined(), "cumin,saffron");
  EXPECT_TRUE(Spices().empty());
  EXPECT_EQ(Spices().joined(), "");
  EXPECT_EQ(Spices::all().names(), choice_names<Spice>());
}

TEST(EffectSet, NamesRoundTripAndSetOperations) {
  const Spices s{Spice::saffron, Spice::pepper};
  EXPECT_EQ(Spices::from_names(s.names()), s);
  EXPECT_EQ(Spices::from_names({"saffron", "pepper"}), s);
  EXPECT_THROW(Spices::from_names({"paprika"}), std::invalid_argument);
  EXPECT_EQ((s & Spices{Spice::pepper, Spice::salt}), Spices{Spice::pepper});
  EXPECT_EQ(s | Spices{Spice::salt}, (Spices{Spice::salt, Spice::pepper, Spice::saffron}));
  EXPECT_TRUE(Spices::all().contains(s));
  EXPECT_FALSE(s.contains(Spices{Spice::salt}));
  EXPECT_NE(s, Spices{});
}

TEST(EffectList, ReadsAListOrOneNameAndRecordsItAsWritten) {
  ConfigNode root = ConfigNode::load_string("dish:\n  effects: [saffron, salt]\nside:\n  effects: pepper\n",
                                            "kitchen.yaml");
  ConfigNode dish = root.child("dish");
  EXPECT_EQ(dish.effect_list<Spice>("effects", {}), (Spices{Spice::salt, Spice::saffron}));
  ConfigNode side = root.child("side");
  EXPECT_EQ(side.effect_list<Spice>("effects", {}), Spices{Spice::pepper});
  // The resolved scene keeps the order the scene gave.
  EXPECT_NE(root.resolved_yaml().find("- saffron\n    - salt"), std::string::npos) << root.resolved_yaml();
}

TEST(EffectList, AnAbsentKeyTakesTheDefaultsInTableOrder) {
  ConfigNode root = ConfigNode::load_string("dish: {}\n", "kitchen.yaml");
  ConfigNode dish = root.child("dish");
  EXPECT_EQ(dish.effect_list<Spice>("effects", {Spice::cumin, Spice::salt}), (Spices{Spice::salt, Spice::cumin}));
  EXPECT_NE(root.resolved_yaml().find("- salt\n    - cumin"), std::string::npos) << root.resolved_yaml();
  ConfigNode none = ConfigNode::load_string("dish: {effects: []}\n", "kitchen.yaml");
  EXPECT_TRUE(none.child("dish").effect_list<Spice>("effects", Spices::all()).empty());
}

TEST(EffectList, AnUnknownNameIsAnErrorAtTheKeyNamingTheAllowedOnes) {
  const std::string what = error_of("dish:\n  effects: [salt, papper]\n", {});
  EXPECT_NE(what.find("kitchen.yaml:2:"), std::string::npos) << what;
  EXPECT_NE(what.find("dish.effects"), std::string::npos) << what;
  EXPECT_NE(what.find("\"papper\" is not known here; allowed: salt, pepper, cumin, saffron"), std::string::npos)
      << what;
  EXPECT_NE(what.find("did you mean 'pepper'?"), std::string::npos) << what;
}

TEST(EffectList, ANameOutsideTheAllowedSubsetIsAnError) {
  const std::string what = error_of("dish:\n  effects: [saffron]\n", {}, {Spice::salt, Spice::pepper});
  EXPECT_NE(what.find("dish.effects"), std::string::npos) << what;
  EXPECT_NE(what.find("\"saffron\" is not known here; allowed: salt, pepper"), std::string::npos) << what;
}

TEST(EffectList, ANameGivenTwiceIsAnError) {
  const std::string what = error_of("dish:\n  effects: [cumin, salt, cumin]\n", {});
  EXPECT_NE(what.find("kitchen.yaml:2:"), std::string::npos) << what;
  EXPECT_NE(what.find("dish.effects"), std::string::npos) << what;
  EXPECT_NE(what.find("\"cumin\" is listed twice"), std::string::npos) << what;
}

TEST(EffectList, TheSectionOfAnEffectIsReadOnlyWhileItIsOn) {
  ConfigNode root = ConfigNode::load_string("dish:\n  effects: [salt]\n  saffron: {}\n", "kitchen.yaml");
  ConfigNode dish = root.child("dish");
  const Spices on = dish.effect_list<Spice>("effects", {});
  EXPECT_TRUE(effect_section(dish, Spice::salt, on, "dish.effects"));
  EXPECT_FALSE(effect_section(dish, Spice::pepper, on, "dish.effects"));
  try {
    effect_section(dish, Spice::saffron, on, "dish.effects");
    FAIL() << "a saffron section with saffron off must be refused";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "dish.saffron");
  }
}
