// Field lists (setik/fields.hpp) and what derives from them: the YAML reading, JSON writing and
// reading, the difference of two structs and the value texts. Checked against hand-written
// YAML and JSON documents and their expected values and errors.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "setik/fields.hpp"
#include "setik/yaml/field_json.hpp"
#include "setik/yaml/field_yaml.hpp"

namespace setik {
namespace {

struct Inner {
  double gain_per_s = 1.0;
  int count = 3;
  static constexpr auto fields() {
    using C = Inner;
    return std::tuple{Field{"gain_per_s", &C::gain_per_s, "a gain [1/s]"}, Field{"count", &C::count, "a count"}};
  }
};

struct Outer {
  bool on = false;
  std::string name = "x";
  Eigen::Vector3d p_B = Eigen::Vector3d(1, 2, 3);
  long steps = 0;
  std::optional<double> first_s;
  Inner inner;
  std::vector<Inner> items;
  double run_only_s = 0.0;
  static constexpr auto fields() {
    using C = Outer;
    return std::tuple{Field{"on", &C::on, "switch"},
                      Field{"name", &C::name, "a text"},
                      Field{"point_m", &C::p_B, "a point [m]"},
                      Field{"steps", &C::steps, "a count"},
                      Field{"first_s", &C::first_s, "when [s]"},
                      Field{"inner", &C::inner, "nested"},
                      Field{"items", &C::items, "a list"},
                      Field{"run_only_s", &C::run_only_s, "one run only", true}};
  }
};

// What a configuration section holds (the types YAML reads).
struct Settings {
  bool on = false;
  std::string name = "x";
  Eigen::Vector3d p_B = Eigen::Vector3d(1, 2, 3);
  Inner inner;
  static constexpr auto fields() {
    using C = Settings;
    return std::tuple{Field{"on", &C::on, "switch"}, Field{"name", &C::name, "a text"},
                      Field{"point_m", &C::p_B, "a point [m]"}, Field{"inner", &C::inner, "nested"}};
  }
};

detail::YamlReader reader(const std::string& text) {
  return detail::YamlReader(detail::parseYamlText(text, "test.yaml"), "test.yaml", "section");
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FieldYaml, ReadsThePresentKeysByTypeAndKeepsTheDefaultsOfTheOthers) {
  Settings o;
  auto r = reader("on: true\npoint_m: [4, 5, 6]\ninner: {count: 7}\n");
  detail::readFields(r, o);
  r.finish();
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.name, "x");
  EXPECT_EQ(o.p_B, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(o.inner.count, 7);
  EXPECT_DOUBLE_EQ(o.inner.gain_per_s, 1.0);
}

TEST(FieldYaml, ErrorsNameTheFileTheKeyPathAndTheReason) {
  const std::string typo = errorOf([] { detail::readStruct<Inner>(reader("gain_per_sec: 2\n")); });
  EXPECT_NE(typo.find("test.yaml"), std::string::npos) << typo;
  EXPECT_NE(typo.find("section.gain_per_sec"), std::string::npos) << typo;
  const std::string type = errorOf([] { detail::readStruct<Inner>(reader("count: many\n")); });
  EXPECT_NE(type.find("section.count"), std::string::npos) << type;
  const std::string nested = errorOf([] {
    Settings o;
    auto r = reader("inner: {gain_per_s: 1, colour: red}\n");
    detail::readFields(r, o);
  });
  EXPECT_NE(nested.find("section.inner.colour"), std::string::npos) << nested;
}

TEST(FieldJson, WritesAndReadsBackEveryField) {
  Outer o;
  o.on = true;
  o.name = "";
  o.steps = 1L << 40;
  o.first_s = 2.5;
  o.inner.gain_per_s = std::numeric_limits<double>::infinity();
  o.items = {Inner{0.1, 1}, Inner{0.2, 2}};
  o.run_only_s = 9.0;
  const nlohmann::json j = fieldsJson(o);
  EXPECT_TRUE(j["inner"]["gain_per_s"].is_null());  // JSON has no infinity
  EXPECT_EQ(j["point_m"], nlohmann::json::parse("[1.0, 2.0, 3.0]"));
  EXPECT_EQ(j["items"].size(), 2u);
  EXPECT_FALSE(fieldsJson(o, false).contains("run_only_s"));

  Outer back;
  JsonReader("test.json").fields(nlohmann::json::parse(j.dump()), "", back);
  EXPECT_EQ(firstDifference(o, back), "");
  EXPECT_EQ(back.inner.gain_per_s, std::numeric_limits<double>::infinity());
  ASSERT_EQ(back.items.size(), 2u);
  EXPECT_EQ(back.items[1].count, 2);
}

TEST(FieldJson, ReadingIsStrict) {
  const JsonReader in("test.json");
  Inner i;
  const std::string missing = errorOf([&] { in.fields(nlohmann::json::parse(R"({"count": 1})"), "a", i); });
  EXPECT_NE(missing.find("a.gain_per_s"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing"), std::string::npos) << missing;
  const std::string wrong = errorOf([&] { in.fields(nlohmann::json::parse(R"({"gain_per_s": 1, "count": 1.5})"), "a", i); });
  EXPECT_NE(wrong.find("a.count"), std::string::npos) << wrong;
  const std::string range =
      errorOf([&] { in.fields(nlohmann::json::parse(R"({"gain_per_s": 1, "count": 3000000000})"), "a", i); });
  EXPECT_NE(range.find("out of range"), std::string::npos) << range;
}

TEST(Fields, FirstDifferenceNamesTheKeyPath) {
  Outer a, b;
  EXPECT_EQ(firstDifference(a, b), "");
  b.inner.count = 4;
  EXPECT_EQ(firstDifference(a, b), "inner.count");
  b.on = true;
  EXPECT_EQ(firstDifference(a, b), "on");
}

TEST(Fields, ValueTexts) {
  EXPECT_EQ(fieldText(0.05), "0.05");
  EXPECT_EQ(fieldText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(fieldText(true), "true");
  EXPECT_EQ(fieldText(20), "20");
  EXPECT_EQ(fieldText(std::string("ee")), "\"ee\"");
  EXPECT_EQ(fieldText(Eigen::Vector3d(-1.5, 0, 2)), "[-1.5, 0, 2]");
  EXPECT_EQ(fieldText(Inner{}), "");
}

}  // namespace
}  // namespace setik
