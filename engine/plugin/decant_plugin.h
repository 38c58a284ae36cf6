/* Decant plugin ABI: the C interface between the decant host and skill / effect-model
 * plugins (shared libraries loaded at run time). Only C types cross this boundary. */
#ifndef DECANT_PLUGIN_H
#define DECANT_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped on any incompatible change of a struct below. The host refuses a plugin whose
 * decant_plugin_abi_version() differs, and any struct whose struct_size is smaller than
 * the host's sizeof (fields are only ever appended). */
#define DECANT_PLUGIN_ABI_VERSION 1u

#if defined(_WIN32)
#define DECANT_PLUGIN_EXPORT __declspec(dllexport)
#else
#define DECANT_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* Every callback returns a status and never lets an exception escape. */
typedef enum decant_status {
  DECANT_OK = 0,
  DECANT_ERROR = 1,            /* failure; the message says why */
  DECANT_INVALID_ARGUMENT = 2  /* bad parameters, bad file, bad data */
} decant_status;

/* A host-owned buffer a failing callback writes its message into (NUL-terminated). */
#define DECANT_ERROR_MESSAGE_SIZE 1024
typedef struct decant_error {
  char message[DECANT_ERROR_MESSAGE_SIZE];
} decant_error;

/* The paper's high-level state s = [x, z, theta, w_cc, w_tc]: the controllable container's
 * pose (metres, radians) and the fractions of all water in it and in the target. */
typedef struct decant_state {
  double x, z, theta, w_cc, w_tc;
} decant_state;

/* Read-only facts of the scene a skill may use (all in metres and seconds). */
typedef struct decant_scene_info {
  uint32_t struct_size;
  double time_step;               /* seconds per control step */
  double max_step_translation;    /* metres per step the pose may move (the scene's speed limit) */
  double max_step_rotation;       /* radians per step (the scene's angular speed limit) */
  double start_pose[3];           /* controllable container's x, z, theta at scene start */
  double pourer_inner_size[3];    /* x, y, z inner extent of the controllable container */
  double pourer_wall_thickness;
  double target_position[3];      /* centre of the target's inner floor */
  double target_inner_size[3];
  double target_wall_thickness;
  double bounds_min[3], bounds_max[3];
} decant_scene_info;

/* One named, bounded parameter of a skill (e.g. "x_d" in [-0.3, 0.6]). */
typedef struct decant_param_spec {
  const char* name;
  double lower, upper;
  const char* description;
} decant_param_spec;

/* A skill: a closed-loop option with a precondition, a controller and a termination
 * condition. The host copies this struct; the strings and the param array must stay
 * valid while the library is loaded (static storage is the norm). */
typedef struct decant_skill {
  uint32_t abi_version;   /* DECANT_PLUGIN_ABI_VERSION */
  uint32_t struct_size;   /* sizeof(decant_skill) */
  const char* name;       /* unique, e.g. "move_pourer" */
  const char* version;    /* the skill's own version, e.g. "1.0.0" */
  const char* description;
  uint32_t num_params;
  const decant_param_spec* params;
  uint32_t max_steps;     /* step limit: the host stops the controller after this many steps */
  void* user_data;        /* passed back to the callbacks below */

  /* Writes `count` parameter vectors (count * num_params doubles, row-major) sampled for
   * state s; the same seed gives the same samples. */
  decant_status (*sample_params)(void* user_data, const decant_scene_info* scene, const decant_state* s,
                                 uint64_t seed, uint32_t count, double* out_params, decant_error* error);
  /* Sets *out_holds to 1 when the skill may run from s with these parameters. */
  decant_status (*precondition)(void* user_data, const decant_scene_info* scene, const decant_state* s,
                                const double* params, int* out_holds, decant_error* error);
  /* Makes a controller for one execution from s0; the plugin allocates it and frees it
   * in controller_destroy. */
  decant_status (*controller_create)(void* user_data, const decant_scene_info* scene, const decant_state* s0,
                                     const double* params, void** out_controller, decant_error* error);
  /* Each control step: reads the measured state s (step_index counts from 0), writes the
   * pose increment (dx, dz, dtheta) for this step, and sets *out_done to 1 when the
   * termination condition holds (the increment of that call is still applied). */
  decant_status (*controller_step)(void* controller, const decant_state* s, uint32_t step_index,
                                   double out_increment[3], int* out_done, decant_error* error);
  void (*controller_destroy)(void* controller);
} decant_skill;

typedef enum decant_model_kind {
  DECANT_MODEL_EFFECT = 1,    /* skill effect model: (s, params) -> s' */
  DECANT_MODEL_DEVIATION = 2  /* model deviation estimator: (s, params) -> (mu, sigma) of d */
} decant_model_kind;

/* Rows of executed transitions (s, params, s') of one skill, handed to fit(). For a
 * deviation estimator, `targets` holds the deviation d(s', M(s, params)) of the model it
 * assesses, one per row; it is NULL for effect models. Host-owned, valid during fit. */
typedef struct decant_dataset {
  uint32_t struct_size;
  uint32_t rows;
  uint32_t num_params;
  const decant_state* s;       /* rows */
  const double* params;        /* rows * num_params, row-major */
  const decant_state* s_next;  /* rows */
  const double* targets;       /* rows, or NULL */
} decant_dataset;

/* A kind of effect model. Instances are created per (skill, role) by the host. */
typedef struct decant_model_type {
  uint32_t abi_version;   /* DECANT_PLUGIN_ABI_VERSION */
  uint32_t struct_size;   /* sizeof(decant_model_type) */
  const char* name;       /* unique, e.g. "kinematic_move_pourer", "random_forest" */
  const char* version;
  const char* description;
  decant_model_kind kind;
  /* The skill this model serves, or "*" for any skill (a generic learner). */
  const char* skill;
  /* Relative cost of one prediction (the planner prefers the cheapest valid model). */
  double cost;
  /* 1 if predictions need fit() or load() first, 0 if usable at once (analytic models). */
  int needs_fit;
  void* user_data;

  /* options_json: a JSON object of model options (may be "{}"), e.g. {"trees": 100}. */
  decant_status (*create)(void* user_data, const char* skill, uint32_t num_params, const char* options_json,
                          void** out_instance, decant_error* error);
  void (*destroy)(void* instance);
  /* May be NULL when needs_fit is 0. */
  decant_status (*fit)(void* instance, const decant_dataset* data, uint64_t seed, decant_error* error);
  /* Effect models: n successor states from n (s, params) rows. NULL for deviation estimators. */
  decant_status (*predict)(void* instance, uint32_t n, const decant_state* s, const double* params,
                           decant_state* out_next, decant_error* error);
  /* Deviation estimators: mean and standard deviation of d for n rows. NULL for effect models. */
  decant_status (*predict_deviation)(void* instance, uint32_t n, const decant_state* s, const double* params,
                                     double* out_mean, double* out_std, decant_error* error);
  /* Persist a fitted instance; load() restores it into a fresh instance of this type.
   * May be NULL for models with no state. Files are written atomically. */
  decant_status (*save)(void* instance, const char* path, decant_error* error);
  decant_status (*load)(void* instance, const char* path, decant_error* error);
} decant_model_type;

/* What the host hands to a library's registration entry point. */
typedef struct decant_registrar {
  uint32_t abi_version;
  uint32_t struct_size;
  void* host;
  decant_status (*register_skill)(void* host, const decant_skill* skill, decant_error* error);
  decant_status (*register_model)(void* host, const decant_model_type* model, decant_error* error);
} decant_registrar;

/* The two symbols every plugin library exports. The host calls the first, checks it, and
 * only then calls the second, which registers the library's skills and models. */
#define DECANT_PLUGIN_ABI_VERSION_SYMBOL "decant_plugin_abi_version"
#define DECANT_PLUGIN_REGISTER_SYMBOL "decant_plugin_register"
typedef uint32_t (*decant_plugin_abi_version_fn)(void);
typedef decant_status (*decant_plugin_register_fn)(const decant_registrar* registrar, decant_error* error);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* DECANT_PLUGIN_H */
