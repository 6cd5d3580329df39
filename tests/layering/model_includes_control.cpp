// Must NOT compile: hydroarc::model (the physics) cannot see a controller.
#include "hydroarc/control/controller.hpp"
int main() {
  return 0;
}
