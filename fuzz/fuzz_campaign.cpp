// libFuzzer target: the campaign spec loader on arbitrary bytes (parsing and
// checking only; no base scenario is read). Any input must end in a spec or a
// ConfigError; anything else (a crash, another exception, a sanitizer report)
// is a bug. A spec that loads must render and load back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/params/param.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hydroarc::CampaignSpec s = hydroarc::parseCampaignSpec(text, "fuzz.toml", "/nonexistent");
    const std::string once = hydroarc::renderCampaignSpec(s);
    const std::string twice = hydroarc::renderCampaignSpec(
        hydroarc::parseCampaignSpec(once, "fuzz.toml", "/nonexistent"));
    if (once != twice) __builtin_trap();
  } catch (const hydroarc::ConfigError&) {
  }
  return 0;
}
