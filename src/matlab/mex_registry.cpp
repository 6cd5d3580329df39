#include "mex_registry.hpp"

#include <chrono>
#include <random>

namespace hydroarc::mex {

namespace {

constexpr int kKindShift = 56;
constexpr std::uint64_t kSerialMask = (std::uint64_t{1} << kKindShift) - 1;

// 64 bits that differ from one load to the next: the OS's entropy, mixed with
// the clock (in case random_device is deterministic on some platform) through
// splitmix64's finaliser. Never 0, so an all-zero array is never a handle.
std::uint64_t drawNonce() {
  std::random_device rd;
  std::uint64_t x = (std::uint64_t{rd()} << 32) ^ std::uint64_t{rd()};
  x ^= static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x == 0 ? 1 : x;
}

}  // namespace

const char* kindName(Kind k) {
  return k == Kind::kController ? "controller" : "plant";
}

Registry::Registry() : nonce_(drawNonce()) {}

Handle Registry::make(Kind k) {
  const std::uint64_t serial = next_serial_++;
  return Handle{nonce_, (std::uint64_t{static_cast<std::uint8_t>(k)} << kKindShift) | serial};
}

Handle Registry::add(std::unique_ptr<ControllerObject> c) {
  const Handle h = make(Kind::kController);
  controllers_.emplace(h.tag & kSerialMask, std::move(c));
  return h;
}

Handle Registry::add(std::unique_ptr<PlantObject> p) {
  const Handle h = make(Kind::kPlant);
  plants_.emplace(h.tag & kSerialMask, std::move(p));
  return h;
}

Kind Registry::check(const Handle& h, const std::string& what) const {
  if (h.nonce != nonce_) {
    throw HandleError(what +
                      " is not a handle of this session of hydroarc_mex: a stale handle (made "
                      "before the MEX file was cleared, which frees every object: `clear "
                      "hydroarc_mex`, `clear functions`, MATLAB's `clear mex`) or never a handle");
  }
  const std::uint64_t kind = h.tag >> kKindShift;
  const std::uint64_t serial = h.tag & kSerialMask;
  if ((kind != static_cast<std::uint8_t>(Kind::kController) &&
       kind != static_cast<std::uint8_t>(Kind::kPlant)) ||
      serial == 0 || serial >= next_serial_) {
    throw HandleError(what + " is not a handle: its second word was never issued");
  }
  return static_cast<Kind>(kind);
}

void Registry::wrongKind(const Handle& h, Kind want, const std::string& what) const {
  throw HandleError(what + " is a " + kindName(static_cast<Kind>(h.tag >> kKindShift)) +
                    " handle; expected a " + kindName(want) + " handle");
}

Kind Registry::kindOf(const Handle& h, const std::string& what) const {
  const Kind k = check(h, what);
  const std::uint64_t serial = h.tag & kSerialMask;
  const bool live =
      k == Kind::kController ? controllers_.count(serial) != 0 : plants_.count(serial) != 0;
  if (!live) {
    throw HandleError(what + " is a destroyed " + kindName(k) + " handle (#" +
                      std::to_string(serial) + ")");
  }
  return k;
}

ControllerObject& Registry::controller(const Handle& h, const std::string& what) const {
  if (kindOf(h, what) != Kind::kController) wrongKind(h, Kind::kController, what);
  return *controllers_.at(h.tag & kSerialMask);
}

PlantObject& Registry::plant(const Handle& h, const std::string& what) const {
  if (kindOf(h, what) != Kind::kPlant) wrongKind(h, Kind::kPlant, what);
  return *plants_.at(h.tag & kSerialMask);
}

void Registry::destroy(const Handle& h, const std::string& what) {
  const std::uint64_t serial = h.tag & kSerialMask;
  if (kindOf(h, what) == Kind::kController) {
    controllers_.erase(serial);
  } else {
    plants_.erase(serial);
  }
}

}  // namespace hydroarc::mex
