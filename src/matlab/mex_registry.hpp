#pragma once
// The objects behind the MEX gateway's handles. A handle is a 1x2 uint64
// [nonce, kind << 56 | serial]: the nonce is drawn when the registry is made
// (the first call after the MEX file is loaded, or after mexAtExit freed
// everything), so a handle from before `clear hydroarc_mex` is told apart
// from a live one; serials are never reused, so a destroyed handle stays destroyed.
// Lookups check all of it and throw HandleError; nothing is dereferenced
// before the checks pass.

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc::mex {

/// A handle that is malformed, stale, foreign, of the wrong kind or destroyed.
class HandleError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class Kind : std::uint8_t { kController = 1, kPlant = 2 };

const char* kindName(Kind k);

/// The two words of a handle as Octave/MATLAB holds them.
struct Handle {
  std::uint64_t nonce = 0;
  std::uint64_t tag = 0;  ///< kind << 56 | serial
};

struct ControllerObject {
  BuiltController built;
  double period_s = 0.0;
};

/// The plant keeps its scenario: the window and the saturation limit of the
/// metrics, and the sample count of a loop, come from it.
struct PlantObject {
  Scenario scenario;
  PlantSimulator sim;
};

class Registry {
 public:
  Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  Handle add(std::unique_ptr<ControllerObject> c);
  Handle add(std::unique_ptr<PlantObject> p);

  /// The live object of `h`; throws HandleError (`what` names the argument).
  ControllerObject& controller(const Handle& h, const std::string& what) const;
  PlantObject& plant(const Handle& h, const std::string& what) const;
  /// The kind of a live handle (throws as above).
  Kind kindOf(const Handle& h, const std::string& what) const;

  /// Frees the object; a second destroy of the same handle is a HandleError.
  void destroy(const Handle& h, const std::string& what);

  std::size_t liveCount() const { return controllers_.size() + plants_.size(); }

 private:
  Handle make(Kind k);
  // Checks nonce and serial; returns the kind the tag claims.
  Kind check(const Handle& h, const std::string& what) const;
  [[noreturn]] void wrongKind(const Handle& h, Kind want, const std::string& what) const;

  std::uint64_t nonce_;
  std::uint64_t next_serial_ = 1;
  std::map<std::uint64_t, std::unique_ptr<ControllerObject>> controllers_;
  std::map<std::uint64_t, std::unique_ptr<PlantObject>> plants_;
};

}  // namespace hydroarc::mex
