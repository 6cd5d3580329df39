// Must compile: hydroarc::sim links both layers (the positive control of the
// two probes beside it, which must fail only for the include they make).
#include "hydroarc/control/controller.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
int main() {
  return 0;
}
