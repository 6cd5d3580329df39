// The campaign spec's schema (issue 18): its keys are one X-list each for
// [campaign] and [[draw]]; the parser's refusals list exactly them, the
// resolved spec.toml writes no other, and docs/campaigns.md's key tables are
// rendered from them (the test prints the tables to paste when they differ).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "campaign_support.hpp"
#include "hydroarc/campaign/spec.hpp"

namespace hydroarc {
namespace {

using namespace campaign_test;

std::string kindName(SpecValue v) {
  switch (v) {
    case SpecValue::kString:
      return "string";
    case SpecValue::kStrings:
      return "strings";
    case SpecValue::kInteger:
      return "integer";
    case SpecValue::kNumber:
      return "number";
    case SpecValue::kNumbers:
      return "number(s)";
    case SpecValue::kBool:
      return "bool";
    case SpecValue::kValues:
      return "values";
  }
  return "?";
}

template <std::size_t N>
std::string table(const char* title, const SpecKey (&keys)[N]) {
  std::string t = std::string("| ") + title + " | holds | default | meaning |\n|---|---|---|---|\n";
  for (const SpecKey& k : keys) {
    t += "| `" + std::string(k.name) + "` | " + kindName(k.value) + " | " +
         std::string(k.default_text) + " | " + std::string(k.description) + " |\n";
  }
  return t;
}

TEST(CampaignSchema, DocsTablesAreRenderedFromTheSchema) {
  std::ifstream in(kSrc + "/docs/campaigns.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string tables = table("key of `[campaign]`", kCampaignSpecKeys) + "\n" +
                             table("key of each `[[draw]]`", kDrawSpecKeys);
  EXPECT_NE(doc.find(tables), std::string::npos)
      << "docs/campaigns.md should hold these tables (from spec.hpp's X-lists):\n"
      << tables;
}

template <std::size_t N>
void expectRefusalListsEveryKey(const std::string& text, const SpecKey (&keys)[N]) {
  const ConfigError e = specError(text);
  for (const SpecKey& k : keys) {
    EXPECT_NE(std::string(e.what()).find(std::string(k.name)), std::string::npos) << k.name;
  }
}

TEST(CampaignSchema, RefusalsListTheSchemasKeysAndSpecTomlWritesNoOther) {
  expectRefusalListsEveryKey(specText("") + "bogus = 1\n", kCampaignSpecKeys);
  expectRefusalListsEveryKey(
      specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.9\nhigh = "
               "1.1\nbogus = 2\n"),
      kDrawSpecKeys);
  const CampaignPlan p =
      plan(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"normal\"\nmean = 0.02\nstd = "
                    "0.001\nlow = 0.01\n"));
  std::set<std::string> names;
  for (const SpecKey& k : kCampaignSpecKeys) names.insert(std::string(k.name));
  for (const SpecKey& k : kDrawSpecKeys) names.insert(std::string(k.name));
  std::istringstream lines(p.spec_toml);
  std::size_t written = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find(" = ");
    if (line.empty() || line[0] == '#' || line[0] == '[' || eq == std::string::npos) continue;
    EXPECT_TRUE(names.count(line.substr(0, eq))) << line;
    ++written;
  }
  EXPECT_GE(written, 9u + 8u);  // every [campaign] key, and the draw's
}

// A value is shown on one line, told from its quotes: '"', '\\' and control
// characters escaped (before, the spec printed a newline in a value as is).
TEST(CampaignSchema, RefusedStringsAreShownOnOneLine) {
  const ConfigError e =
      specError(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = "
                         "\"0.9\\n\\\"\"\nhigh = 1.1\n"));
  const std::string m = e.what();
  EXPECT_EQ(e.key(), "draw.0.low");
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_NE(m.find("\"0.9\\u000A\\\"\""), std::string::npos) << m;
}

}  // namespace
}  // namespace hydroarc
