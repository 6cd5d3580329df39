#pragma once
// What the campaign tests share: a short spec on the paper scenario, its plan,
// the ConfigError a spec gives, and small statistics helpers.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/io/config.hpp"

namespace hydroarc::campaign_test {

inline const std::string kSrc = HYDROARC_SOURCE_DIR;

/// A spec on the paper scenario, short runs, the given draws appended.
inline std::string specText(const std::string& draws, long samples = 10,
                            const std::string& controllers = "[\"pid\"]") {
  return "[campaign]\nname = \"t\"\nbase = \"" + kSrc +
         "/configs/paper.toml\"\ntuned = \"\"\ncontrollers = " + controllers +
         "\nsamples = " + std::to_string(samples) +
         "\nseed = 7\nset = [\"simulation.duration_s=0.2\", \"simulation.window_start_s=0.1\"]\n" +
         draws;
}

inline CampaignPlan plan(const std::string& text, const std::vector<std::string>& sets = {}) {
  return planCampaign(parseCampaignSpec(text, "test.toml", kSrc, sets));
}

/// The ConfigError of loading `text` (fails the test if none).
inline ConfigError specError(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    (void)plan(text, sets);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", "", "");
}

inline Draw drawOf(const std::string& body) {
  return plan(specText("[[draw]]\n" + body)).spec.draws.at(0);
}

inline std::vector<double> sampleMany(const Draw& d, int n, std::uint64_t seed = 11) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i)
    v.push_back(drawNumber(d, streamSeed(seed, static_cast<std::uint64_t>(i), 0)));
  return v;
}

inline double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace hydroarc::campaign_test
