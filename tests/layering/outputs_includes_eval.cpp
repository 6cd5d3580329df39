// Must NOT compile: hydroarc::outputs (run directories, writers) cannot see the
// tuner or the comparison above it.
#include "hydroarc/eval/tuning.hpp"
int main() {
  return 0;
}
