// Links only hydroarc::core of an installed hydroarc: a network and the
// observer, stepped, then the numbers the install test checks.
#include <array>
#include <cstdio>

#include "hydroarc/estimation/high_gain_observer.hpp"
#include "hydroarc/nn/rbf_network.hpp"
#include "hydroarc/version.hpp"

int main() {
  // Fitted to the constant 0.5, the network outputs 0.5 at a centre.
  hydroarc::RbfNetworkParams<1> p;
  p.axes[0] = {-1.0, 1.0, 5};
  p.initial_output = 0.5;
  hydroarc::RbfNetwork<1> net(p);
  net.fitConstant(0.5);
  const double at_centre = net.evaluate({0.0}).value;

  // On the ramp y = 2 t, the observer's rate estimate converges to 2 rad/s.
  const double period = 1e-3;
  hydroarc::HighGainObserver obs(hydroarc::HighGainObserverParams{}, period);
  obs.reset(0.0);
  hydroarc::RateEstimate est;
  for (int k = 1; k <= 1000; ++k) est = obs.step(2.0 * period * k);

  std::printf("version %s\n", hydroarc::kVersion);
  std::printf("rbf %.6f\n", at_centre);
  std::printf("omega_hat %.6f\n", est.omega_hat);
  return 0;
}
