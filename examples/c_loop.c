/* Runs the NNARC controller against the simulated swing cylinder through the C
 * API, the way a C driver loop on the arm's computer would call it.
 *   c_loop [SCENARIO.toml]   (default: the built-in paper scenario)
 * Prints the RMS tracking error over the second half of a 10 s run; exits 0 if
 * every command was finite and within the valve limit, 2 on bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hydroarc/hydroarc.h"

static char* read_file(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  const long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s) s[n] = '\0';
  fclose(f);
  return s;
}

int main(int argc, char** argv) {
  char* text = argc > 1 ? read_file(argv[1]) : NULL;
  if (argc > 1 && !text) {
    fprintf(stderr, "c_loop: cannot read %s\n", argv[1]);
    return 2;
  }
  const char* toml = text ? text : "";
  char err[512];
  hydroarc_controller* c = hydroarc_controller_create(toml, err, sizeof err);
  if (!c) {
    fprintf(stderr, "c_loop: %s\n", err);
    free(text);
    return 2;
  }
  hydroarc_plant* p = hydroarc_plant_create(toml, err, sizeof err);
  if (!p) {
    fprintf(stderr, "c_loop: %s\n", err);
    hydroarc_controller_destroy(c);
    free(text);
    return 2;
  }
  const double period = hydroarc_controller_period(c);
  const long n = lround(10.0 / period);
  hydroarc_measurement m;
  hydroarc_reference r;
  hydroarc_command u;
  hydroarc_plant_measure(p, &m);
  hydroarc_controller_reset(c, &m);
  double sq = 0.0;
  long counted = 0, bad = 0;
  for (long k = 0; k < n; ++k) {
    hydroarc_plant_measure(p, &m);
    hydroarc_plant_reference(p, &r);
    hydroarc_controller_step(c, &m, &r, &u);
    if (!isfinite(u.u_V) || fabs(u.u_V) > 1.5) ++bad;
    if (k >= n / 2) {
      sq += (m.theta_rad - r.theta) * (m.theta_rad - r.theta);
      ++counted;
    }
    hydroarc_plant_advance(p, u.u_V);
  }
  hydroarc_estimates e;
  hydroarc_controller_estimates(c, &e);
  printf("c_loop: hydroarc %s, %ld steps, RMS error %.3e rad, b2_hat %.1f, bad commands %ld\n",
         hydroarc_version(), n, sqrt(sq / (double)counted), e.b2_hat, bad);
  hydroarc_controller_destroy(c);
  hydroarc_plant_destroy(p);
  free(text);
  return bad == 0 ? 0 : 1;
}
