/* A skill plugin written in C against the FIRST release of ABI 1: its decant_skill is a
 * copy of that layout (without the fields appended since, e.g. controller_observe), so it
 * stands for every plugin built before the ABI grew. The struct sits at the start of a
 * larger buffer whose tail is garbage: a host that read beyond struct_size would call it.
 * Skill "old_layout": moves the pourer by dx along x in 10 equal steps. */
#include <stdlib.h>
#include <string.h>

#include "decant_plugin.h"

typedef struct decant_skill_first_release {
  uint32_t abi_version;
  uint32_t struct_size;
  const char* name;
  const char* version;
  const char* description;
  uint32_t num_params;
  const decant_param_spec* params;
  uint32_t max_steps;
  void* user_data;
  decant_status (*sample_params)(void*, const decant_scene_info*, const decant_state*, uint64_t, uint32_t, double*,
                                 decant_error*);
  decant_status (*precondition)(void*, const decant_scene_info*, const decant_state*, const double*, int*,
                                decant_error*);
  decant_status (*controller_create)(void*, const decant_scene_info*, const decant_state*, const double*, void**,
                                     decant_error*);
  decant_status (*controller_step)(void*, const decant_state*, uint32_t, double[3], int*, decant_error*);
  void (*controller_destroy)(void*);
} decant_skill_first_release;

static const decant_param_spec kParams[] = {{"dx", 0.0, 0.05, "m along x"}};

static decant_status sample(void* user, const decant_scene_info* scene, const decant_state* s, uint64_t seed,
                            uint32_t count, double* out, decant_error* error) {
  uint32_t i;
  (void)user, (void)scene, (void)s, (void)error;
  for (i = 0; i < count; ++i) out[i] = 0.05 * (double)((seed + i) % 11) / 10.0;
  return DECANT_OK;
}

static decant_status precondition(void* user, const decant_scene_info* scene, const decant_state* s,
                                  const double* params, int* holds, decant_error* error) {
  (void)user, (void)scene, (void)s, (void)params, (void)error;
  *holds = 1;
  return DECANT_OK;
}

static decant_status create(void* user, const decant_scene_info* scene, const decant_state* s0, const double* params,
                            void** out, decant_error* error) {
  double* step = malloc(sizeof *step);
  (void)user, (void)scene, (void)s0;
  if (!step) {
    strcpy(error->message, "out of memory");
    return DECANT_ERROR;
  }
  *step = params[0] / 10.0;
  *out = step;
  return DECANT_OK;
}

static decant_status step(void* controller, const decant_state* s, uint32_t k, double increment[3], int* done,
                          decant_error* error) {
  (void)s, (void)error;
  increment[0] = *(double*)controller;
  increment[1] = increment[2] = 0.0;
  *done = k + 1 >= 10;
  return DECANT_OK;
}

static void destroy(void* controller) { free(controller); }

DECANT_PLUGIN_EXPORT uint32_t decant_plugin_abi_version(void) { return 1u; }

DECANT_PLUGIN_EXPORT decant_status decant_plugin_register(const decant_registrar* registrar, decant_error* error) {
  static unsigned char buffer[sizeof(decant_skill_first_release) + 64];
  decant_skill_first_release skill;
  memset(buffer, 0xAB, sizeof buffer); /* what follows the struct is not a field */
  skill.abi_version = 1u;
  skill.struct_size = sizeof skill;
  skill.name = "old_layout";
  skill.version = "1.0.0";
  skill.description = "moves the pourer by dx along x (a plugin of the first ABI-1 layout)";
  skill.num_params = 1;
  skill.params = kParams;
  skill.max_steps = 20;
  skill.user_data = NULL;
  skill.sample_params = sample;
  skill.precondition = precondition;
  skill.controller_create = create;
  skill.controller_step = step;
  skill.controller_destroy = destroy;
  memcpy(buffer, &skill, sizeof skill);
  return registrar->register_skill(registrar->host, (const decant_skill*)(const void*)buffer, error);
}
