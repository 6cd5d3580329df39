#pragma once
// The controllers the closed loop can run (scenario key controller.type).

#include <array>
#include <optional>
#include <string_view>

namespace hydroarc {

enum class ControllerType {
  kNnarc,       ///< observer-based NNARC (the paper's controller)
  kDrc,         ///< the same structure with adaptation off (deterministic robust control)
  kNnarcState,  ///< UPPER BOUND: NNARC with the true rate (a sensor the paper lacks)
  kPid,         ///< PID + nominal velocity feed-forward (industrial default)
  kArc,         ///< model-based adaptive robust control (Yao et al.)
  kNnarcDc,     ///< desired-compensation NNARC with integral action (ours)
};

inline constexpr std::array<ControllerType, 6> kAllControllerTypes = {
    ControllerType::kNnarc, ControllerType::kDrc, ControllerType::kNnarcState,
    ControllerType::kPid,   ControllerType::kArc, ControllerType::kNnarcDc};

constexpr std::string_view controllerName(ControllerType t) {
  switch (t) {
    case ControllerType::kNnarc:
      return "nnarc";
    case ControllerType::kDrc:
      return "drc";
    case ControllerType::kNnarcState:
      return "nnarc_state";
    case ControllerType::kPid:
      return "pid";
    case ControllerType::kArc:
      return "arc";
    case ControllerType::kNnarcDc:
      return "nnarc_dc";
  }
  return "nnarc";
}

inline std::optional<ControllerType> parseControllerName(std::string_view name) {
  for (ControllerType t : kAllControllerTypes) {
    if (controllerName(t) == name) return t;
  }
  return std::nullopt;
}

/// True for controllers that read something a real arm does not measure.
constexpr bool isUpperBound(ControllerType t) {
  return t == ControllerType::kNnarcState;
}

}  // namespace hydroarc
