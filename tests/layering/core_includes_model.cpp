// Must NOT compile: hydroarc::core (the controllers) cannot see the plant.
#include "hydroarc/model/swing_cylinder.hpp"
int main() {
  return 0;
}
