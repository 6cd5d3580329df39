// libFuzzer target: the scenario loader on arbitrary bytes. Any input must end
// in a Scenario or a ConfigError; anything else (a crash, another exception, a
// sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hydroarc/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hydroarc::Scenario sc = hydroarc::loadScenarioString(text, "fuzz");
    // A loaded scenario must serialise and load back to the same text.
    const std::string once = hydroarc::toToml(sc);
    if (hydroarc::toToml(hydroarc::loadScenarioString(once)) != once) __builtin_trap();
  } catch (const hydroarc::ConfigError&) {
  }
  return 0;
}
