// The key listing (hydroarc keys, docs/parameters.md), a key's domain and
// current value, and which controllers read it.
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "registry.hpp"

namespace hydroarc {

using config_detail::currentValue;
using config_detail::noSuchKey;
using config_detail::registry;
using config_detail::Spec;

std::vector<KeyInfo> schema() {
  static const char* kTypes[] = {"real", "integer", "bool", "string", "choice"};
  const Scenario defaults;
  std::vector<KeyInfo> out;
  for (const Spec& s : registry().specs()) {
    out.push_back(KeyInfo{s.key, kTypes[static_cast<int>(s.type)], s.allowed, s.info.unit,
                          s.info.source, s.info.doc, currentValue(s, defaults)});
  }
  return out;
}

std::string renamedKey(std::string_view old, bool prefix) {
  return config_detail::renamedKey(old, prefix);
}

KeyDomain keyDomain(std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(a drawn key)", noSuchKey(key));
  }
  return KeyDomain{spec->type, spec->info.range, spec->allowed};
}

std::vector<ControllerType> controllersReadingKey(std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(a key)", noSuchKey(key));
  }
  // Where the key's value lives says which controller reads it.
  static Scenario probe;
  const void* field = spec->address(probe);
  std::vector<ControllerType> out;
  for (ControllerType t : kAllControllerTypes) {
    if (controllerReadsField(probe.controller, t, field)) out.push_back(t);
  }
  return out;
}

std::string keyValue(const Scenario& sc, std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(read)", noSuchKey(key));
  }
  return currentValue(*spec, sc);
}

KeyValue typedKeyValue(const Scenario& sc_in, std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(read)", noSuchKey(key));
  }
  Scenario& sc = const_cast<Scenario&>(sc_in);  // the accessors are shared by get and set
  if (spec->real) return spec->real(sc);
  if (spec->integer) return spec->integer(sc);
  if (spec->boolean) return spec->boolean(sc);
  if (spec->text) return spec->text(sc);
  return spec->get_choice(sc);
}

}  // namespace hydroarc
