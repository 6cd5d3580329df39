/* hydroarc C API: the NNARC controller core for embedding in a fixed-rate loop
 * beside drivers written in C.
 *
 * A controller is created from a scenario TOML text or file: controller.type
 * picks it (nnarc by default; drc, pid, arc too; the upper bound nnarc_state is
 * refused), its tables and simulation.control_period_s configure it, and every
 * other table is validated too. After creation, hydroarc_controller_step performs no
 * heap allocation, throws nothing and does no I/O. Status bits are those of
 * HYDROARC_STATUS_* below.
 *
 * The plant functions are a simulator of the swing cylinder for examples and
 * tests; a real arm replaces them with its sensors and valve driver. */
#ifndef HYDROARC_HYDROARC_H
#define HYDROARC_HYDROARC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HYDROARC_STATUS_SATURATED (1u << 0)
#define HYDROARC_STATUS_ADAPTATION_FROZEN (1u << 1)
#define HYDROARC_STATUS_NONFINITE_COMMAND (1u << 2)
#define HYDROARC_STATUS_SAFE_STATE (1u << 3)
#define HYDROARC_FAULT_NONFINITE (1u << 4)
#define HYDROARC_FAULT_OUT_OF_RANGE (1u << 5)
#define HYDROARC_FAULT_FROZEN (1u << 6)
#define HYDROARC_FAULT_TIMESTAMP (1u << 7)
#define HYDROARC_STATUS_RECOVERING (1u << 8)
#define HYDROARC_STATUS_JITTER (1u << 9)
#define HYDROARC_STATUS_LOW_SUPPLY (1u << 10)
#define HYDROARC_FAULT_REFERENCE (1u << 11)

typedef struct hydroarc_controller hydroarc_controller;
typedef struct hydroarc_plant hydroarc_plant;

/* Which chamber pressures a measurement carries (hydroarc_measurement.chambers). */
#define HYDROARC_HAS_P_A (1u << 0)
#define HYDROARC_HAS_P_B (1u << 1)
/* The C ABI's revision: 2 added the chamber pressures to hydroarc_measurement
 * (0.x releases may change the ABI; code compiled against another revision must be
 * rebuilt). */
#define HYDROARC_C_ABI 2

typedef struct {
  double t_s;         /* sample time [s] */
  double theta_rad;   /* joint angle [rad] */
  double p_load_Pa;   /* load pressure [Pa] */
  double p_supply_Pa; /* supply pressure [Pa], NaN if not measured */
  /* Chamber pressures [Pa] of a two-chamber arm, read only where `chambers` has
   * their bit (so a zero-initialised measurement has none): with both, the
   * controller forms p_L = p_A - p_B from them and checks each on its own. */
  double p_A_Pa;
  double p_B_Pa;
  uint32_t chambers; /* HYDROARC_HAS_P_A | HYDROARC_HAS_P_B; 0: not measured */
} hydroarc_measurement;

typedef struct {
  double theta, dtheta, ddtheta, d3theta; /* theta_d [rad] and its derivatives */
} hydroarc_reference;

typedef struct {
  double u_V;       /* valve command after saturation [V] */
  double u_unsat_V; /* before saturation [V] */
  uint32_t status;  /* HYDROARC_STATUS_* / HYDROARC_FAULT_* bits */
} hydroarc_command;

typedef struct {
  double omega_hat, f2_hat, b2_hat, f3_hat, b3_hat;
} hydroarc_estimates;

/* What each misuse does (every function is safe to call with any argument;
 * none aborts, throws or prints):
 *  - create, create_from_file, plant_create: NULL on failure (NULL text or path,
 *    a path that is a directory, a special file or missing, TOML that does not
 *    parse, a key, value or relation that the scenario refuses, the upper bound
 *    as controller.type), with a message naming the key, the value and what is
 *    allowed written into err (if err != NULL and err_size > 0; always
 *    NUL-terminated, cut to err_size). On success err holds "".
 *  - every other function given a NULL handle or a NULL pointer argument:
 *    returns -1 (int functions), 0.0 (double functions) or does nothing
 *    (destroy), and writes nothing.
 *  - a handle used after destroy, or destroyed twice: undefined (as free()).
 *  - step before reset: the first step resets from its own measurement.
 *  - non-finite or implausible measurements, a non-finite reference, a time
 *    stamp that does not advance: not a misuse but a fault: the command is 0 V
 *    with the HYDROARC_FAULT_* and HYDROARC_STATUS_SAFE_STATE bits; control
 *    resumes after recover_samples good samples.
 *  - a handle shared by two threads at once: not supported (no locks in the
 *    step); give each loop its own. */
hydroarc_controller* hydroarc_controller_create(const char* toml_text, char* err, size_t err_size);
hydroarc_controller* hydroarc_controller_create_from_file(const char* path, char* err,
                                                          size_t err_size);
/* Re-initialises the observer, weights and fault state from a first measurement.
 * Returns 0, or -1 if an argument is NULL. */
int hydroarc_controller_reset(hydroarc_controller* c, const hydroarc_measurement* m0);
/* One sample. Returns 0, or -1 if an argument is NULL (out is then untouched). */
int hydroarc_controller_step(hydroarc_controller* c, const hydroarc_measurement* m,
                             const hydroarc_reference* r, hydroarc_command* out);
/* The controller's current estimates (NaN where it has none). 0, or -1 on NULL. */
int hydroarc_controller_estimates(const hydroarc_controller* c, hydroarc_estimates* out);
/* The control period T [s] the controller expects between steps; 0.0 for NULL. */
double hydroarc_controller_period(const hydroarc_controller* c);
/* Frees the controller; NULL is ignored. */
void hydroarc_controller_destroy(hydroarc_controller* c);

hydroarc_plant* hydroarc_plant_create(const char* toml_text, char* err, size_t err_size);
/* The scenario's sensors' reading at the current time (encoder, noise as configured;
 * p_supply_Pa = NaN). 0, or -1 on NULL. */
int hydroarc_plant_measure(const hydroarc_plant* p, hydroarc_measurement* out);
/* The scenario's reference at the plant's current time. 0, or -1 on NULL. */
int hydroarc_plant_reference(const hydroarc_plant* p, hydroarc_reference* out);
/* Passes u_V through the scenario's computation delay and holds it for one period.
 * 0; -1 on NULL or a non-finite u_V (the plant is then not advanced). */
int hydroarc_plant_advance(hydroarc_plant* p, double u_V);
/* True joint rate [rad/s] (for logging only; never give it to a controller); 0.0 for NULL. */
double hydroarc_plant_true_rate(const hydroarc_plant* p);
/* Frees the plant; NULL is ignored. */
void hydroarc_plant_destroy(hydroarc_plant* p);

/* The C ABI revision the library was built with (HYDROARC_C_ABI of its header): a
 * program can check it against the HYDROARC_C_ABI it was compiled with. */
int hydroarc_c_abi(void);
/* The library's version (project(VERSION)), a static string. */
const char* hydroarc_version(void);

#ifdef __cplusplus
}
#endif
#endif
