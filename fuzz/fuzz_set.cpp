// libFuzzer target: the --set parser on arbitrary "key=value" text, applied to
// the paper scenario, then validated and (if valid) used to build the
// controller. Only ConfigError may escape the loader; the controller must
// accept every scenario that validation accepted.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hydroarc::Scenario sc;
  try {
    hydroarc::applyOverride(sc, text);
    // The key read back typed, and who reads it (the warning of a --set that
    // does nothing): for every key applyOverride accepted.
    const std::string key = hydroarc::splitAssignment(text).key;
    (void)hydroarc::typedKeyValue(sc, key);
    if (hydroarc::controllersReadingKey(key).empty()) __builtin_trap();  // nobody reads it?
    hydroarc::validate(sc);
  } catch (const hydroarc::ConfigError&) {
    return 0;
  }
  // The scenario's controller (any controller.type) must build for a valid scenario.
  hydroarc::BuiltController b = hydroarc::makeController(sc);
  b.controller->reset(hydroarc::Measurement{});
  const hydroarc::ValveCommand cmd =
      b.controller->step(hydroarc::Measurement{}, hydroarc::ReferenceSample{});
  if (!(cmd.u_V == cmd.u_V)) __builtin_trap();  // NaN command
  return 0;
}
