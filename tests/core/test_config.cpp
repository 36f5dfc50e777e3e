// Scene loader: errors must name file, line, key and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/json.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "core/scene.hpp"

using namespace tidalfrag;

namespace {
std::string error_of(const std::string& yaml, const std::function<void(ConfigNode&)>& read) {
  try {
    ConfigNode root = ConfigNode::load_string(yaml, "scene.yaml");
    read(root);
    root.check_all_used();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
const std::vector<std::string> kStages = {"aggregate", "flyby", "thermal", "drift", "outgassing"};
const char* kGood =
    "name: demo\n"
    "stages: [thermal]\n"
    "star:\n"
    "  mass: 0.5 M_sun\n"
    "orbit:\n"
    "  periastron_distance: 3.5e8 m\n"
    "  eccentricity: 1\n";
}  // namespace

TEST(Config, ReadsAValidHeader) {
  ConfigNode root = ConfigNode::load_string(kGood, "scene.yaml");
  SceneHeader h = read_scene_header(root, kStages);
  root.check_all_used();
  EXPECT_EQ(h.name, "demo");
  EXPECT_EQ(h.stages, std::vector<std::string>{"thermal"});
  EXPECT_DOUBLE_EQ(h.star.mass, 0.5 * constants::M_sun);
  EXPECT_NEAR(h.star.flux_1AU, 120.8, 0.1);  // 1367 * 0.5^3.5
  EXPECT_NEAR(h.star.radius, 0.5 * constants::R_sun, 1.0);
  EXPECT_EQ(h.output_dir, "out/demo");
  // Resolved YAML holds SI numbers and defaults.
  std::string resolved = root.resolved_yaml();
  EXPECT_NE(resolved.find("impact_allowed: false"), std::string::npos);
  EXPECT_NE(resolved.find("periastron_distance: 3.5e+08"), std::string::npos) << resolved;
}

TEST(Config, ResolvedNumbersReadBackExactlyInTheirShortestForm) {
  ConfigNode root = ConfigNode::load_string("f: 0.95\ng: 1e-10\nd: 2.5 km\n", "scene.yaml");
  EXPECT_EQ(root.quantity("f", dim::dimensionless, 0.0), 0.95);
  root.quantity("g", dim::dimensionless, 0.0);
  root.quantity("d", dim::length, 0.0);
  const std::string resolved = root.resolved_yaml();
  EXPECT_NE(resolved.find("f: 0.95\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("g: 1e-10\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("d: 2500"), std::string::npos) << resolved;
  EXPECT_EQ(ConfigNode::load_string(resolved, "resolved.yaml").quantity("f", dim::dimensionless, 0.0), 0.95);
}

TEST(Progress, EtaCountsOnlyTheWorkDoneSinceTheFirstUpdate) {
  // A fresh run: 10% in 60 s leaves 540 s.
  EXPECT_NEAR(estimate_remaining(60.0, 0.0, 0.1), 540.0, 1e-9);
  // Resumed at 40%: 10% more in 60 s leaves 300 s, not the 60 * 0.5 / 0.5 = 60 s a
  // fraction counted from zero would claim.
  EXPECT_NEAR(estimate_remaining(60.0, 0.4, 0.5), 300.0, 1e-9);
  EXPECT_TRUE(std::isnan(estimate_remaining(5.0, 0.4, 0.4)));
}

namespace {
enum class Fruit { apple, pear };
}  // namespace
template <>
struct tidalfrag::ChoiceTable<Fruit> {
  static constexpr std::pair<Fruit, const char*> entries[] = {{Fruit::apple, "apple"}, {Fruit::pear, "pear"}};
};

TEST(Config, TypedChoiceReadsTheTableAndNamesTheAllowedValues) {
  ConfigNode root = ConfigNode::load_string("basket:\n  first: pear\n  second: plum\n", "fruit.yaml");
  ConfigNode basket = root.child("basket");
  EXPECT_EQ(basket.choice<Fruit>("first"), Fruit::pear);
  EXPECT_EQ(basket.choice<Fruit>("third", Fruit::apple), Fruit::apple);  // absent: the fallback
  try {
    basket.choice<Fruit>("second");
    FAIL() << "plum is not a fruit of the table";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fruit.yaml:3:11"), std::string::npos) << what;
    EXPECT_NE(what.find("apple, pear"), std::string::npos) << what;
  }
  EXPECT_EQ(choice_name(Fruit::pear), "pear");
  EXPECT_EQ(choice_names<Fruit>(), (std::vector<std::string>{"apple", "pear"}));
}

TEST(Config, TypedChoiceWithASubsetAcceptsAndNamesOnlyThatSubset) {
  ConfigNode root = ConfigNode::load_string("basket:\n  first: pear\n  second: apple\n", "fruit.yaml");
  ConfigNode basket = root.child("basket");
  EXPECT_EQ(basket.choice<Fruit>("first", std::nullopt, {Fruit::pear}), Fruit::pear);
  EXPECT_EQ(basket.choice<Fruit>("third", Fruit::pear, {Fruit::pear}), Fruit::pear);  // absent: the fallback
  try {
    basket.choice<Fruit>("second", std::nullopt, {Fruit::pear});
    FAIL() << "apple is in the table but not in the subset";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fruit.yaml:3:11"), std::string::npos) << what;
    EXPECT_NE(what.find("\"apple\" is not allowed; allowed: pear"), std::string::npos) << what;
  }
}

TEST(Config, ASectionOfAnEffectThatIsOffIsAnError) {
  ConfigNode root = ConfigNode::load_string("flyby:\n  planet: {mass: 1 M_jupiter}\n", "fx.yaml");
  ConfigNode flyby = root.child("flyby");
  EXPECT_FALSE(effect_section(flyby, "sintering", false, "flyby.effects"));  // off and absent
  const auto on = effect_section(flyby, "sintering", true, "flyby.effects");  // on, absent: defaults
  ASSERT_TRUE(on);
  EXPECT_FALSE(on->defined());
  ASSERT_TRUE(effect_section(flyby, "planet", true, "flyby.effects"));
  try {
    effect_section(flyby, "planet", false, "flyby.effects");
    FAIL() << "a planet section with the planet effect off must be refused";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "flyby.planet");
    EXPECT_NE(std::string(e.what()).find("not in flyby.effects"), std::string::npos) << e.what();
  }
}

TEST(Json, PrintsValuesEscapesStringsAndNullsNonFiniteNumbers) {
  Json j = Json::object();
  j["name"] = "a \"quoted\"\nline";
  j["k_N"] = Json::object();
  j["k_N"]["value"] = 2e7;
  j["k_N"]["units"] = "N/m";
  j["shape"] = Json(std::vector<double>{3, 0.95});
  j["nan"] = std::nan("");
  j["count"] = std::int64_t{20000};
  j["ok"] = true;
  j["name"] = "replaced";  // a key keeps its place
  EXPECT_EQ(j.dump(-1),
            "{\"name\": \"replaced\", \"k_N\": {\"value\": 2e+07, \"units\": \"N/m\"}, "
            "\"shape\": [3, 0.95], \"nan\": null, \"count\": 20000, \"ok\": true}");
  EXPECT_EQ(json_quote("tab\there \x01"), "\"tab\\there \\u0001\"");
  EXPECT_EQ(Json::array().dump(), "[]");
}

TEST(NumberFormat, ShortestAndReadable) {
  EXPECT_EQ(shortest_number(0.95), "0.95");
  EXPECT_EQ(shortest_number(0.1 + 0.2), "0.30000000000000004");  // not 0.3: it must read back exactly
  EXPECT_EQ(readable_number(3.2e-11), "3.2e-11");
  EXPECT_EQ(readable_number(100.0), "100");
  EXPECT_EQ(readable_number(1485.397590), "1485");
  EXPECT_EQ(readable_number(0.973641, 3), "0.974");
}

TEST(Config, TypoIsReportedWithLineAndSuggestion) {
  std::string yaml = std::string(kGood) + "  eccentricty: 1\n";
  std::string msg = error_of(yaml, [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("scene.yaml:8:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("orbit.eccentricty"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'eccentricity'"), std::string::npos) << msg;
}

TEST(Config, WrongUnitIsReportedWithLine) {
  std::string yaml = "stages: [thermal]\nstar:\n  mass: 0.5 M_sun\norbit:\n  periastron_distance: 3.5e8 kg\n";
  std::string msg = error_of(yaml, [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("scene.yaml:5:24"), std::string::npos) << msg;
  EXPECT_NE(msg.find("orbit.periastron_distance"), std::string::npos) << msg;
  EXPECT_NE(msg.find("m"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeIsReportedWithAllowedRange) {
  std::string yaml = "stages: [thermal]\nstar:\n  mass: 0.5 M_sun\norbit:\n  periastron_distance: 3.5e8 m\n  eccentricity: -0.5\n";
  std::string msg = error_of(yaml, [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("scene.yaml:6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("orbit.eccentricity"), std::string::npos) << msg;
  EXPECT_NE(msg.find(">= 0"), std::string::npos) << msg;
}

TEST(Config, PeriastronInsideTheStarNeedsImpactAllowed) {
  std::string yaml = "stages: [thermal]\nstar:\n  mass: 0.5 M_sun\norbit:\n  periastron_distance: 1e8 m\n";
  std::string msg = error_of(yaml, [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("inside the star"), std::string::npos) << msg;
  std::string ok = yaml + "  impact_allowed: true\n";
  EXPECT_EQ(error_of(ok, [](ConfigNode& r) { read_scene_header(r, kStages); }), "");
}

TEST(Config, UnknownStageAndMissingKeys) {
  std::string msg = error_of("stages: [thermall]\n", [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("did you mean 'thermal'"), std::string::npos) << msg;
  msg = error_of("stages: [thermal]\n", [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("star"), std::string::npos) << msg;
}

TEST(Config, RangesAndTypes) {
  auto get = [](const std::string& yaml, const std::function<void(ConfigNode&)>& f) { return error_of(yaml, f); };
  const std::string albedo =
      get("albedo: 1.5\n", [](ConfigNode& r) { r.quantity("albedo", dim::dimensionless, 0.0, Range::half_open(0, 1)); });
  EXPECT_NE(albedo.find("value 1.5 is out of range; allowed: [0, 1)"), std::string::npos) << albedo;
  EXPECT_EQ(albedo.find("[0, 1) 1"), std::string::npos) << albedo;  // no unit "1" for a pure number
  EXPECT_NE(get("n: 2.5\n", [](ConfigNode& r) { r.integer("n", 1); }).find("integer"), std::string::npos);
  EXPECT_EQ(get("n: 2e4\n", [](ConfigNode& r) { EXPECT_EQ(r.integer("n", 1), 20000); }), "");
  EXPECT_NE(get("flag: maybe\n", [](ConfigNode& r) { r.boolean("flag", false); }).find("true or false"),
            std::string::npos);
  EXPECT_NE(get("mode: fastt\n", [](ConfigNode& r) { r.string("mode", "fast", {"fast", "slow"}); })
                .find("did you mean 'fast'"),
            std::string::npos);
  EXPECT_NE(get("a: [1, 2]\n", [](ConfigNode& r) { r.quantity("a", dim::length, 1.0); }).find("list"),
            std::string::npos);
  EXPECT_NE(get("angle: 35\n", [](ConfigNode& r) { r.quantity("angle", dim::angle, 0.5, Range::open(0, 1.5708)); })
                .find("deg"),
            std::string::npos);
}

TEST(Config, NestedSectionsListsAndDefaults) {
  ConfigNode root = ConfigNode::load_string(
      "drift:\n  phases:\n    - {density: 1e6 m^-3, fraction: 0.9}\n    - {density: 1e10 m^-3, fraction: 0.1}\n"
      "  depths: [0.1 m, 20 cm]\n",
      "s.yaml");
  ConfigNode drift = root.child("drift");
  auto phases = drift.child_list("phases");
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_DOUBLE_EQ(phases[1].quantity("density", dim::number_density), 1e10);
  EXPECT_DOUBLE_EQ(phases[0].quantity("fraction", dim::dimensionless), 0.9);
  // phases[1].fraction never read -> unknown
  auto depths = drift.quantity_list("depths", dim::length);
  EXPECT_DOUBLE_EQ(depths[1], 0.2);
  EXPECT_THROW(root.check_all_used(), ConfigError);
  phases[1].quantity("fraction", dim::dimensionless);
  EXPECT_THROW(root.check_all_used(), ConfigError);  // phases[0].density still unread
  phases[0].quantity("density", dim::number_density);
  EXPECT_NO_THROW(root.check_all_used());
  // Absent section: getters take fallbacks.
  ConfigNode absent = root.child("thermal");
  EXPECT_FALSE(absent.defined());
  EXPECT_DOUBLE_EQ(absent.quantity("x", dim::length, 3.0), 3.0);
}

TEST(Config, YamlSyntaxErrorHasPosition) {
  try {
    ConfigNode::load_string("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_GT(e.line(), 0);
  }
  EXPECT_THROW(ConfigNode::load_file("/nonexistent/scene.yaml"), ConfigError);
}

TEST(Config, WhiteDwarfNeedsLuminosity) {
  std::string msg = error_of("stages: [thermal]\nstar: {kind: white_dwarf, mass: 0.6 M_sun, radius: 0.01 R_sun}\n"
                             "orbit: {periastron_distance: 1e8 m}\n",
                             [](ConfigNode& r) { read_scene_header(r, kStages); });
  EXPECT_NE(msg.find("luminosity"), std::string::npos) << msg;
}

TEST(Config, CommandLineOverrides) {
  ConfigNode root = ConfigNode::load_string("aggregate:\n  count: 20000\n", "s.yaml");
  root.apply_override("aggregate.count", "2000");
  root.apply_override("flyby.material.preset", "phi27");
  EXPECT_EQ(root.child("aggregate").integer("count"), 2000);
  EXPECT_EQ(root.child("flyby").child("material").string("preset"), "phi27");
  EXPECT_THROW(root.apply_override("a..b", "1"), ConfigError);
}

TEST(Config, UnsetRemovesAKeyOrSectionAndNamesAMissingOne) {
  ConfigNode root = ConfigNode::load_string(
      "flyby:\n  end_time: converged\n  convergence: {window: 4 h}\n  material: {preset: phi35}\n", "s.yaml");
  root.remove_key("flyby.convergence");
  root.remove_key("flyby.material.preset");
  ConfigNode flyby = root.child("flyby");
  EXPECT_FALSE(flyby.has("convergence"));
  EXPECT_TRUE(flyby.has("material"));
  EXPECT_FALSE(flyby.child("material").has("preset"));
  EXPECT_EQ(flyby.string("end_time"), "converged");  // its neighbours stay
  try {
    root.remove_key("flyby.convergence");
    FAIL() << "removing an absent key must fail";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--unset flyby.convergence"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no such key"), std::string::npos) << msg;
  }
  EXPECT_THROW(root.remove_key("nowhere.at.all"), ConfigError);
  EXPECT_THROW(root.remove_key("flyby..x"), ConfigError);
}
