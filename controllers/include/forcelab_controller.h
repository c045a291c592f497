/*
 * forcelab_controller.h - the forcelab controller plugin ABI, version 1.3.
 *
 * controllers/ABI.md is the full contract (lifecycle, versioning, status ladder, what the host
 * guarantees); this header states it field by field.
 *
 * History (minor versions only append, see "Versioning"):
 * - 1.1 appended fl_inputs.qd_est, wrench_age_s, gauges_valid and gauges (the host's velocity
 *   service and the raw strain gauges, Volpe & Khosla sections 5-6), and fl_instance_info.routines
 *   (the cost-table routines a controller runs per tick, for the processor model).
 * - 1.2 appended fl_descriptor.params / n_params (declared parameters, checked by the host
 *   against the scene before create), fl_instance_info.channel_roles and velocity_windows (what a
 *   channel means, so the host's metrics never depend on channel names), and the kinds
 *   FL_PARAM_PER_JOINT and FL_PARAM_NUMBER_OR_ARRAY for declarations.
 * - 1.3 appended fl_descriptor.set_param (a declared parameter changed between two ticks, by a
 *   program driving the run through forcelab_runtime::Simulation::set_param).
 *
 * A controller plugin is a shared library that exports one symbol (declared at the end of
 * this header; define it with FL_EXPORT):
 *
 *     FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void);
 *
 * Lifecycle. The host calls the descriptor function once after loading the library, checks
 * `struct_size`, `abi_major` and `abi_minor` before it reads any other field, validates the
 * scene's [controller.params] against `params` (1.2), then:
 *
 *     create -> step (tick 0, 1, 2, ...) -> destroy
 *
 * `reset` returns an instance to its just-created state, as if create had just returned. The
 * host may call it between two runs that reuse an instance; no forcelab command does so today
 * (each run creates its own instance), but implement it: hosts to come will.
 *
 * Threading. All calls on one instance come from one thread and never overlap. Several
 * instances (of one plugin or several) may live in one process and be called from different
 * threads at once, so a plugin keeps no mutable global state. Model services (fl_model) may be
 * called only from inside create, step or reset, on the calling thread.
 *
 * Memory. Nothing is allocated across the boundary.
 * - Everything create receives (fl_create_args and all it points to: robot, names, limits,
 *   params and their strings and arrays, reference names) is valid only during create: copy
 *   what you need. The exception is `model` (the fl_model table and its ctx), valid until
 *   destroy returns.
 * - fl_inputs and what it points to are valid during that step call only; fl_outputs points at
 *   host-owned buffers of the stated lengths, valid during that call.
 * - What the plugin hands back is owned by the plugin: the descriptor and its `params` table are
 *   static (valid while the library is loaded); channel declarations, channel roles and routine
 *   names are owned by the instance and must stay valid until destroy; `message()`'s string must
 *   stay valid until the next call on the instance.
 *
 * Sizes. Every struct that may grow starts with `struct_size`, set by whoever fills it; a reader
 * only reads fields that lie inside `struct_size`. Arrays of structs that have no struct_size
 * (fl_param, fl_channel, fl_param_decl) never grow: a new minor version adds parallel arrays or
 * new structs instead.
 *
 * Units: SI everywhere (m, rad, s, N, N*m, kg); strings are NUL-terminated UTF-8.
 *
 * Frames. World frame = the robot's base frame (the URDF root link), z up. A pose is a 4x4
 * homogeneous matrix stored column-major: pose[0..2] is the x axis, pose[4..6] y, pose[8..10] z
 * and pose[12..14] the origin (translation, m); pose[15] = 1. Jacobians are 6 x n_joints,
 * column-major (column j at jac[6*j .. 6*j+5]), rows vx vy vz wx wy wz of the link frame origin
 * in the world frame.
 *
 * Status codes follow FMI: OK, WARNING (result usable, message worth logging), DISCARD (result
 * not usable this tick: the host holds the previous command), ERROR (the run stops; the instance
 * may still be destroyed), FATAL (the run stops; the host reads `message` once and calls
 * nothing else on the instance, not even destroy). The host reads `message()` only after a
 * status other than OK.
 */
#ifndef FORCELAB_CONTROLLER_H
#define FORCELAB_CONTROLLER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FL_ABI_MAJOR 1u
#define FL_ABI_MINOR 3u
#define FL_DESCRIPTOR_SYMBOL "forcelab_controller_descriptor"

typedef int32_t fl_status;
#define FL_OK 0
#define FL_WARNING 1
#define FL_DISCARD 2
#define FL_ERROR 3
#define FL_FATAL 4

/* Kinds of scene parameter (fl_param.kind, fl_param_decl.kind). Integers arrive as
 * FL_PARAM_NUMBER. */
#define FL_PARAM_NUMBER 0u
#define FL_PARAM_BOOL 1u
#define FL_PARAM_STRING 2u
#define FL_PARAM_NUMBER_ARRAY 3u
/* ABI 1.2, declarations only: a number (for every joint) or an array of one number per joint.
 * Arrives as FL_PARAM_NUMBER or FL_PARAM_NUMBER_ARRAY. */
#define FL_PARAM_PER_JOINT 4u
/* ABI 1.2, declarations only: a number or an array of numbers of any length, which the plugin
 * checks (e.g. x y z axis gains: a scalar for all three, or three numbers). Arrives as
 * FL_PARAM_NUMBER or FL_PARAM_NUMBER_ARRAY; its default is default_array when set, else
 * default_number. */
#define FL_PARAM_NUMBER_OR_ARRAY 5u

/* ABI 1.2: flags of a declared parameter (fl_param_decl.flags). */
#define FL_PARAM_REQUIRED 1u      /* the scene must set it; no default */
#define FL_PARAM_MIN_EXCLUSIVE 2u /* value > min (else value >= min) */
#define FL_PARAM_MAX_EXCLUSIVE 4u /* value < max (else value <= max) */

/* ABI 1.2: what a declared log channel means (fl_instance_info.channel_roles). The host's
 * metrics find their inputs by role, never by channel name. */
#define FL_ROLE_NONE 0u           /* just logged */
#define FL_ROLE_REGIME 1u         /* regime flag: 1 in contact / force control, 0 free / position */
#define FL_ROLE_AXIS_FORCE 2u     /* measured force along the force axis, N */
#define FL_ROLE_FILTERED_FORCE 3u /* the force the law acts on after filtering, N */
#define FL_ROLE_AXIS_VELOCITY 4u  /* measured velocity along the force axis, m/s (see
                                     fl_instance_info.velocity_windows) */
#define FL_ROLE_COUNT 5u          /* roles known to this header: 0 .. FL_ROLE_COUNT-1 */

/* What the plugin's commands mean (fl_robot.command_kind): set by the scene's actuator model. */
#define FL_COMMAND_JOINT_TORQUE 0u /* joint torque, N*m (revolute) or N (prismatic) */
#define FL_COMMAND_JOINT_RATE 1u   /* joint rate to a rate servo, rad/s or m/s */

/* One typed parameter from the scene's [controller.params] table. They arrive sorted by name
 * (byte order), each name once; a plugin that declares its parameters (fl_descriptor.params)
 * receives only declared names, each of its declared kind and inside its declared range, plus
 * the declared default of every parameter the scene leaves out. Valid during create only. */
typedef struct fl_param {
    const char *name;     /* key, NUL-terminated */
    uint32_t kind;        /* FL_PARAM_* */
    double number;        /* FL_PARAM_NUMBER; FL_PARAM_BOOL as 0.0 or 1.0 */
    const char *text;     /* FL_PARAM_STRING, else NULL */
    const double *array;  /* FL_PARAM_NUMBER_ARRAY, else NULL */
    size_t array_len;     /* length of array */
} fl_param;

/* The robot as the controller may know it: its actuated joints, in command order. */
typedef struct fl_robot {
    uint32_t struct_size;
    uint32_t command_kind;            /* FL_COMMAND_* */
    size_t n_joints;                  /* actuated joints = length of q and of the commands */
    const char *const *joint_names;   /* n_joints names */
    const double *q_min;              /* lower limits, rad or m; -INFINITY where unlimited */
    const double *q_max;              /* upper limits, rad or m; +INFINITY where unlimited */
    const double *effort_max;         /* torque/force limits, N*m or N (URDF effort) */
    const double *velocity_max;       /* rad/s or m/s (URDF velocity) */
    size_t n_links;                   /* links of the nominal model, for the model services */
    const char *const *link_names;    /* n_links names */
    int32_t tool_link;                /* index of the tool frame (e.g. "tcp"), -1 if none */
    int32_t sensor_link;              /* index of the F/T sensor frame, -1 if none */
    const char *urdf_path;            /* the URDF the nominal model was loaded from */
} fl_robot;
/* About fl_robot (valid during create only; copy what you need):
 * - Joints are the actuated ones in command order (the URDF's order, mimic followers left out).
 * - sensor_link is the child link of the scene's F/T sensor joint: the wrench is expressed in
 *   its frame. tool_link is the scene's robot.tool_link (e.g. "tcp"). */

/*
 * Model services on the controller's nominal model (the scene may perturb it from the plant).
 * Independent of the physics engine. Each returns FL_OK, or FL_ERROR for a bad link index or a
 * call made re-entrantly. q, qd, qdd and tau have n_joints entries. Matrices are column-major.
 * World frame = the robot's base frame. Jacobian rows: vx vy vz wx wy wz of the link frame origin.
 */
typedef struct fl_model {
    uint32_t struct_size;
    void *ctx;
    fl_status (*link_pose)(void *ctx, const double *q, size_t link, double pose[16]);
    fl_status (*jacobian)(void *ctx, const double *q, size_t link, double *jac_6xn);
    fl_status (*jdot_qdot)(void *ctx, const double *q, const double *qd, size_t link,
                           double out[6]);
    fl_status (*mass_matrix)(void *ctx, const double *q, double *m_nxn);
    fl_status (*gravity)(void *ctx, const double *q, double *tau);
    fl_status (*coriolis)(void *ctx, const double *q, const double *qd, double *tau);
    fl_status (*inverse_dynamics)(void *ctx, const double *q, const double *qd,
                                  const double *qdd, double *tau);
} fl_model;

/* Arguments of create: valid during create only, except `model` (valid until destroy). */
typedef struct fl_create_args {
    uint32_t struct_size;
    uint16_t abi_major;
    uint16_t abi_minor;
    double control_period_s;              /* time between two step calls */
    uint64_t seed;                        /* the scene's seed, for plugins that draw numbers */
    const fl_robot *robot;
    const fl_param *params;
    size_t n_params;
    const char *const *reference_names;   /* names of the scene's reference channels */
    size_t n_references;
    const fl_model *model;                /* valid until destroy */
} fl_create_args;

/* A log channel the plugin declares at create: one CSV column, ctl_<name>_<unit suffix>.
 * The host refuses the instance (create fails with a scene error) when a name is empty, has a
 * character outside [A-Za-z0-9_] or is declared twice, or when a unit has a space, a comma, a
 * quote or a character outside printable ASCII. */
typedef struct fl_channel {
    const char *name;  /* [A-Za-z0-9_]+, unique among the instance's channels */
    const char *unit;  /* "N", "N*m", "m", "m/s", "rad", "rad/s", "s", "" ... */
} fl_channel;

/* ABI 1.2: one parameter the plugin declares in its static table (fl_descriptor.params). The
 * host checks the scene's [controller.params] against the table before create: an unknown
 * name, a wrong kind, a number outside [min, max] (each element of an array) or a missing
 * required parameter is a scene error naming the file, line and parameter; create is not
 * called. The host then passes every declared parameter that has a value: the scene's, else
 * the default. An optional parameter whose default is NaN (numbers) or NULL (strings, arrays)
 * has none and is passed only when the scene sets it. `forcelab plugin info LIB` prints the
 * table. */
typedef struct fl_param_decl {
    const char *name;            /* [A-Za-z0-9_]+, unique; SI unit suffix by convention */
    uint32_t kind;               /* FL_PARAM_NUMBER, _BOOL, _STRING, _NUMBER_ARRAY, _PER_JOINT,
                                    _NUMBER_OR_ARRAY */
    uint32_t flags;              /* FL_PARAM_REQUIRED | FL_PARAM_MIN_EXCLUSIVE | ... */
    const char *unit;            /* "N/m", "rad", "" ...; for numbers and arrays */
    const char *doc;             /* one line */
    double min;                  /* bounds of a number (each element of an array), inclusive */
    double max;                  /* unless flagged exclusive; -INFINITY / +INFINITY for none */
    double default_number;       /* default of NUMBER, PER_JOINT (one value), NUMBER_OR_ARRAY
                                    (one value) or BOOL (0 or 1); NaN: none */
    const char *default_text;    /* default of STRING, else NULL */
    const double *default_array; /* default of NUMBER_ARRAY or NUMBER_OR_ARRAY, else NULL */
    size_t default_array_len;    /* its length */
} fl_param_decl;

/* What create tells the host about the new instance. The host sets struct_size. */
typedef struct fl_instance_info {
    uint32_t struct_size;
    const fl_channel *channels;  /* owned by the instance, valid until destroy */
    size_t n_channels;
    /* ABI 1.1: names of the routines of the processor model's cost table (e.g. "xg", "sgtoft")
       the controller runs every tick; owned by the instance, valid until destroy. Write these
       only when struct_size covers them. */
    const char *const *routines;
    size_t n_routines;
    /* ABI 1.2 (write only when struct_size covers them): the role of each channel, n_channels
       FL_ROLE_* values parallel to `channels` (NULL: all FL_ROLE_NONE), owned by the instance,
       valid until destroy. At most one channel per role other than FL_ROLE_NONE. */
    const uint32_t *channel_roles;
    /* The eq. 27 differencing windows (Volpe & Khosla; samples, 1 = plain backward difference)
       of the joint velocities behind the FL_ROLE_AXIS_VELOCITY channel: n_joints values owned
       by the instance, valid until destroy; NULL when unknown (the host then assumes its own
       [sensors.velocity] window, else 1). The velocity-lag metric predicts the lag from them. */
    const double *velocity_windows;
} fl_instance_info;

/* Inputs of one control tick: what the controller's sensors give, never ground truth. */
typedef struct fl_inputs {
    uint32_t struct_size;
    uint32_t wrench_valid;    /* 0 when the robot has no F/T sensor */
    uint64_t tick;            /* 0, 1, 2, ... */
    double time_s;            /* tick * control_period_s */
    const double *q;          /* measured joint positions, n_joints */
    size_t n_joints;
    /* Measured wrench in the sensor frame (fl_robot.sensor_link): the force (N) and torque
       (N*m) that the robot side of the sensor applies to the tool side (pressing on a surface
       along +x reads fx > 0). It is what the sensor joint carries, so it includes the weight and
       inertia of everything beyond the sensor (the tool), as a real sensor does; an ideal
       sensor reads 0 at tick 0 (no physics step has run yet); a modelled Lord sensor delivers
       samples at its own rate (see wrench_age_s). All zeros when wrench_valid is 0. */
    double wrench[6];
    const double *references; /* values of the reference channels at time_s, n_references */
    size_t n_references;
    /* ABI 1.1 (read only when struct_size covers them): */
    const double *qd_est;     /* host velocity service, eq. 27 of Volpe & Khosla (n_joints
                                 values, rad/s or m/s), NULL unless the scene enables it */
    double wrench_age_s;      /* age of the F/T sample behind `wrench`, s (0 for an ideal sensor) */
    uint32_t gauges_valid;    /* 1 when `gauges` holds the raw strain gauges of that sample */
    uint32_t reserved;        /* 0 */
    double gauges[8];         /* raw strain-gauge values, ADC counts (the Lord sensor's eight) */
} fl_inputs;

/* Outputs of one control tick, host-owned. The host pre-fills `commands` with the previous
 * tick's commands (zeros at tick 0) and `channels` with the previous tick's channel values
 * (zeros at tick 0), so a plugin may write only what changes. Non-finite commands end the run
 * with an error; a non-finite channel value is logged and reported once per channel (with its
 * tick) in summary.json's controller_messages; the run goes on. */
typedef struct fl_outputs {
    double *commands;   /* n_commands = n_joints, meaning set by fl_robot.command_kind */
    size_t n_commands;
    double *channels;   /* the declared log channels, n_channels */
    size_t n_channels;
} fl_outputs;

/* The plugin's entry table. */
typedef struct fl_descriptor {
    uint32_t struct_size;   /* sizeof(fl_descriptor) as the plugin was built */
    uint16_t abi_major;     /* FL_ABI_MAJOR the plugin was built against */
    uint16_t abi_minor;     /* FL_ABI_MINOR the plugin was built against */
    const char *name;       /* plugin name */
    const char *version;    /* plugin version */
    /* Creates an instance. On failure returns FL_ERROR or FL_FATAL and writes a NUL-terminated
       message of at most message_capacity bytes (1024 today) into message. On success it sets
       *instance (any non-NULL handle) and fills info within info->struct_size (set by the host). */
    fl_status (*create)(const fl_create_args *args, void **instance, fl_instance_info *info,
                        char *message, size_t message_capacity);
    fl_status (*step)(void *instance, const fl_inputs *inputs, fl_outputs *outputs);
    fl_status (*reset)(void *instance);
    void (*destroy)(void *instance);
    /* The message of the last call on this instance ("" if none), already formatted. The host
       calls it only after a status other than FL_OK. */
    const char *(*message)(void *instance);
    /* ABI 1.2: the declared parameters, a static table (NULL: undeclared, the scene's table is
       passed on unchecked as in 1.1; a plugin without parameters points at a one-element
       static array and sets n_params = 0, so any scene parameter is an error). */
    const fl_param_decl *params;
    size_t n_params;
    /* ABI 1.3: changes one declared parameter between two ticks (never during a step). The host
       has checked the value against the declaration (kind, range, per-joint length). Return
       FL_OK to take it; FL_ERROR with a message to refuse it (the instance stays as it was and
       the run goes on); FL_FATAL if the instance is unusable. NULL: no parameter can change
       during a run. */
    fl_status (*set_param)(void *instance, const fl_param *param);
} fl_descriptor;

typedef const fl_descriptor *(*fl_descriptor_fn)(void);

/* FL_EXPORT: C linkage (in C++) and default visibility, for the one symbol a plugin exports.
 * Write the definition as
 *
 *     FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void) { ... }
 *
 * A C++ definition without C linkage is exported as `_Z30forcelab_controller_descriptorv`,
 * which the host does not load (it says so); the prototype below gives the definition C
 * linkage in any file that includes this header. */
#if defined(_WIN32)
#define FL_EXPORT_VISIBILITY __declspec(dllexport)
#elif defined(__GNUC__) || defined(__clang__)
#define FL_EXPORT_VISIBILITY __attribute__((visibility("default")))
#else
#define FL_EXPORT_VISIBILITY
#endif
#ifdef __cplusplus
#define FL_EXPORT extern "C" FL_EXPORT_VISIBILITY
#else
#define FL_EXPORT FL_EXPORT_VISIBILITY
#endif

/* The descriptor entry point (named FL_DESCRIPTOR_SYMBOL); the table it returns is static. */
FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void);

/* The layout this header promises on the 64-bit platforms forcelab supports (LP64 and LLP64):
 * a compiler that lays the structs out otherwise fails here, not at run time. */
#if UINTPTR_MAX == 0xFFFFFFFFFFFFFFFFu
#ifdef __cplusplus
#define FL_STATIC_ASSERT(c, m) static_assert(c, m)
#else
#define FL_STATIC_ASSERT(c, m) _Static_assert(c, m)
#endif
FL_STATIC_ASSERT(sizeof(fl_param) == 48, "fl_param layout");
FL_STATIC_ASSERT(sizeof(fl_robot) == 88, "fl_robot layout");
FL_STATIC_ASSERT(sizeof(fl_model) == 72, "fl_model layout");
FL_STATIC_ASSERT(sizeof(fl_create_args) == 72, "fl_create_args layout");
FL_STATIC_ASSERT(sizeof(fl_channel) == 16, "fl_channel layout");
FL_STATIC_ASSERT(sizeof(fl_param_decl) == 80, "fl_param_decl layout");
FL_STATIC_ASSERT(sizeof(fl_instance_info) == 56, "fl_instance_info layout");
FL_STATIC_ASSERT(sizeof(fl_inputs) == 192, "fl_inputs layout");
FL_STATIC_ASSERT(sizeof(fl_outputs) == 32, "fl_outputs layout");
FL_STATIC_ASSERT(sizeof(fl_descriptor) == 88, "fl_descriptor layout");
#endif

#ifdef __cplusplus
}
#endif

#endif /* FORCELAB_CONTROLLER_H */
