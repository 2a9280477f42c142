// The settings visitors on a struct with every field kind and a nested section: YAML round
// trip bit for bit, --set by dotted name, and every bad value an InputError naming the key.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <functional>

#include <gtest/gtest.h>

#include "core/settings.hpp"

namespace trotlab {
namespace {

struct Inner {
  double gain = 0.1;
  int count = 3;
  template <class V>
  void visit(V& v) {
    v.field("gain", gain, "1/s", Range::closed(0.0, 10.0), "a gain");
    v.field("count", count, "-", Range::closed(1, 100), "a count");
  }
};

struct Outer {
  double mass = 1.0 / 3.0;  // not a short decimal: the round trip must keep its bits
  bool enabled = true;
  std::string mode = "fast";
  std::string path = "models/a b.urdf";
  std::vector<std::string> names{"C1", "C5"};
  Inner inner;
  template <class V>
  void visit(V& v) {
    v.field("mass", mass, "kg", Range::openLow(0.0, 1e3), "a mass");
    v.flag("enabled", enabled, "a switch");
    v.choice("mode", mode, {"fast", "exact"}, "a mode");
    v.text("path", path, "a path");
    v.list("names", names, "names");
    v.section("inner", inner);
  }
};

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Settings, YamlRoundTripIsExact) {
  Outer a;
  a.mass = 0.1 + 0.2;
  a.enabled = false;
  a.mode = "exact";
  a.path = "x: 'quoted' #not a comment";
  a.names = {"a,b", "c"};
  a.inner.gain = std::nextafter(2.0, 3.0);
  a.inner.count = 7;
  const std::string text = writeSettingsYaml(a);
  Outer b;
  readSettings(YAML::Load(text), "settings.yaml:", b);
  EXPECT_TRUE(sameBits(b.mass, a.mass));
  EXPECT_EQ(b.enabled, false);
  EXPECT_EQ(b.mode, "exact");
  EXPECT_EQ(b.path, a.path);
  EXPECT_EQ(b.names, a.names);
  EXPECT_TRUE(sameBits(b.inner.gain, a.inner.gain));
  EXPECT_EQ(b.inner.count, 7);
  EXPECT_EQ(writeSettingsYaml(b), text);
  // Units, ranges and meanings travel as comments.
  EXPECT_NE(text.find("mass: 0.30000000000000004  # [kg] (0, 1000] a mass"), std::string::npos)
      << text;
  EXPECT_NE(text.find("inner:\n  gain: "), std::string::npos) << text;
}

TEST(Settings, SetByDottedNameForEveryKind) {
  Outer s;
  setSetting(s, "mass=2.5", "--set");
  setSetting(s, "enabled=false", "--set");
  setSetting(s, "mode=exact", "--set");
  setSetting(s, "path=/tmp/r.urdf", "--set");
  setSetting(s, "names=[C2, C3]", "--set");
  setSetting(s, "inner.gain=4", "--set");
  setSetting(s, "inner.count=9", "--set");
  EXPECT_EQ(s.mass, 2.5);
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.mode, "exact");
  EXPECT_EQ(s.path, "/tmp/r.urdf");
  EXPECT_EQ(s.names, (std::vector<std::string>{"C2", "C3"}));
  EXPECT_EQ(s.inner.gain, 4.0);
  EXPECT_EQ(s.inner.count, 9);
  setSetting(s, "names=", "--set");
  EXPECT_TRUE(s.names.empty());
}

TEST(Settings, BadSetsNameTheKeyAndWhatIsAllowed) {
  Outer s;
  const Outer before = s;
  auto expect = [&](const std::string& assignment, const std::string& fragment) {
    const std::string e = errorOf([&] { setSetting(s, assignment, "--set"); });
    EXPECT_NE(e.find(fragment), std::string::npos) << assignment << " -> '" << e << "'";
  };
  expect("inner.gian=1", "keys of inner: inner.gain, inner.count");
  expect("iner.gain=1", "sections and keys:");
  expect("mass=abc", "--set mass: 'abc' is not a number");
  expect("mass=0", "mass = 0 kg is outside the allowed range (0, 1000]");
  expect("mass=nan", "not a finite number");
  expect("inner.count=2.5", "is not an integer");
  expect("inner.count=2147483648", "outside the allowed range [1, 100]");
  expect("enabled=maybe", "is not a boolean");
  expect("mode=slow", "'slow' is not one of fast, exact");
  expect("mass", "expected KEY=VALUE");
  expect("=3", "expected KEY=VALUE");
  EXPECT_EQ(s.mass, before.mass);  // nothing changed by a rejected value
  EXPECT_EQ(s.inner.count, before.inner.count);
}

TEST(Settings, BadYamlNamesTheKey) {
  auto expect = [](const std::string& yaml, const std::string& fragment) {
    Outer s;
    const std::string e = errorOf([&] { readSettings(YAML::Load(yaml), "c.yaml:", s); });
    EXPECT_NE(e.find(fragment), std::string::npos) << yaml << " -> '" << e << "'";
  };
  expect("mass: [1, 2]", "c.yaml: mass: expected a number, not a list");
  expect("inner: {gain: {a: 1}}", "c.yaml: inner.gain: expected a number, not a map");
  expect("inner: 3", "c.yaml: inner: expected a map of settings");
  expect("names: C1", "c.yaml: names: expected a list");
  expect("names: [[C1]]", "names item 1: expected a single value");
  expect("mode: [fast]", "c.yaml: mode: expected one of fast, exact, not a list");
  expect("mode: slow", "'slow' is not one of fast, exact");
  expect("enabled: 2", "is not a boolean");
  expect("inner: {count: 1.5}", "c.yaml: inner.count: '1.5' is not an integer");
  expect("inner: {cuont: 1}", "c.yaml: inner.cuont: unknown key (allowed here: count, gain)");
  expect("bogus: 1", "c.yaml: bogus: unknown key");
  expect("inner: {gain: 11}", "inner.gain = 11 1/s is outside the allowed range [0, 10]");
}

TEST(Settings, DocumentationListsDottedKeys) {
  Outer s;
  const std::string doc = documentSettings(s);
  EXPECT_NE(doc.find("  inner.gain [1/s] = 0.1  [0, 10]  a gain"), std::string::npos) << doc;
  EXPECT_NE(doc.find("  mode = fast  fast|exact  a mode"), std::string::npos) << doc;
  EXPECT_NE(doc.find("  names = [C1, C5]  names"), std::string::npos) << doc;
}

TEST(Settings, FlagStyleRangeMessages) {
  Inner s;
  s.gain = 20;
  const std::string e = errorOf([&] { checkSettings(s, "--"); });
  EXPECT_NE(e.find("--gain = 20"), std::string::npos) << e;
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

// A number key that may be `auto`: read, written and set as the word, range-checked
// otherwise; a key without orAuto() refuses the word.
struct Scalable {
  double k = kAuto;
  double fixed = 1.0;
  template <class V>
  void visit(V& v) {
    v.field("k", k, "N", Range::closed(0.0, 10.0).orAuto(), "a scaled key");
    v.field("fixed", fixed, "N", Range::closed(0.0, 10.0), "a plain key");
  }
};

TEST(Settings, AutoIsAWordOfScaledKeysOnly) {
  Scalable s;
  const std::string text = writeSettingsYaml(s);
  EXPECT_NE(text.find("k: auto"), std::string::npos) << text;
  Scalable r;
  r.k = 3.0;
  readSettings(YAML::Load(text), "test", r);
  EXPECT_TRUE(isAuto(r.k));
  setSetting(r, "k=2.5", "--set");
  EXPECT_EQ(r.k, 2.5);
  setSetting(r, "k=auto", "--set");
  EXPECT_TRUE(isAuto(r.k));
  EXPECT_THROW(setSetting(r, "k=11", "--set"), InputError);
  try {
    setSetting(r, "fixed=auto", "--set");
    ADD_FAILURE() << "auto accepted by a plain key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fixed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readSettings(YAML::Load("fixed: auto"), "test", r), InputError);
}

}  // namespace
}  // namespace trotlab
