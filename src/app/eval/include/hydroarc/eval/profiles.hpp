#pragma once
// Tuned profiles: one folder per tuning scenario, configs/tuned/<profile>/, the
// profile being the tuning file's stem (configs/tuning/1khz.toml -> 1khz). It
// holds profile.toml (the tuning scenario's control period and declared
// nominal model, written by `hydroarc tune`) and <controller>.toml (the tuned
// gains). A scenario runs with the gains of the one profile whose control
// period and declared nominal values (every controller.* key of NominalModel:
// b2/b3 nominal and min, A K_theta, K_q K_v, P_s, u_max, S_c, pressure floor)
// equal its own exactly. Not matched: observer.* (epsilon_s is tuned) and the
// run-time guard (controller.guard.*), which are not knowledge of the plant.

#include <string>
#include <utility>
#include <vector>

#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// The file of a profile folder that declares what the profile was tuned for.
inline constexpr const char* kProfileFile = "profile.toml";

struct TunedProfile {
  std::string name;      ///< the folder's name (the tuning file's stem)
  std::string dir;       ///< tuned_root/name
  NominalModel nominal;  ///< as profile.toml declares it
};

/// The matched values of a nominal model, as (key, value): every controller.*
/// key of NominalModel's list, then simulation.control_period_s.
std::vector<std::pair<std::string, double>> profileKeys(const NominalModel& n);

/// The profiles of tuned_root (its sub-folders holding profile.toml), sorted by
/// name. Throws ConfigError (key --tuned) if it holds none.
std::vector<TunedProfile> tunedProfiles(const std::string& tuned_root);

/// The profile among `profiles` for a scenario (its nominal model after every
/// override): the one named by scenario.profile if set (refused if absent or
/// tuned for another control period or declared model), otherwise the one
/// whose control period and declared model match. Throws ConfigError naming
/// `source` (the scenario file), its control period and the profiles
/// available (with the first value in which each differs) when none matches,
/// and when more than one does.
const TunedProfile& pickProfile(const Scenario& sc, const std::vector<TunedProfile>& profiles,
                                const std::string& source);

/// The name of the profile of tuned_root for the scenario (tunedProfiles then
/// pickProfile): its gains are tuned_root/<name>/<controller>.toml. `source`
/// names the scenario in errors (default: its scenario.name).
std::string tunedProfileFor(const Scenario& sc, const std::string& tuned_root,
                            const std::string& source = "");

/// Refuses (ConfigError, key --with) a gains fragment tuned for another loop:
/// when its folder holds a profile.toml (hydroarc tune's) whose control period
/// or declared nominal model differs from the scenario's (after every
/// override), naming the first key that differs and both values. Gains tuned
/// at 1 kHz run at 10 kHz give errors orders of magnitude off. A fragment
/// without profile.toml beside it is not checked.
void checkGainsFitScenario(const Scenario& sc, const std::string& fragment);

/// profile.toml for the profile `profile` tuned on `tuning` (from the file
/// tuning_source): a TOML fragment of the matched keys, with a header.
std::string renderProfileToml(const Scenario& tuning, const std::string& tuning_source,
                              const std::string& profile);

}  // namespace hydroarc
