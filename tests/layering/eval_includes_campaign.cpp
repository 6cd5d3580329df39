// Must NOT compile: hydroarc::eval (tuner, compare) cannot see the campaign
// engine above it.
#include "hydroarc/campaign/engine.hpp"
int main() {
  return 0;
}
