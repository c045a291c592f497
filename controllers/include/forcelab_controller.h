/*
 * forcelab_controller.h - the forcelab controller plugin ABI, version 1.1.
 *
 * 1.1 added (at the ends of their structs): fl_inputs.qd_est, wrench_age_s, gauges_valid and
 * gauges (the host's velocity service and the raw strain gauges, Volpe & Khosla §5-6), and
 * fl_instance_info.routines (the cost-table routines a controller runs per tick, for the
 * processor model).
 *
 * A controller plugin is a shared library that exports one symbol (declared at the end of
 * this header; define it with FL_EXPORT):
 *
 *     FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void);
 *
 * The host calls it once, checks `struct_size`, `abi_major` and `abi_minor` before it reads any
 * other field, then drives the lifecycle create -> step* (-> reset -> step*)* -> destroy.
 *
 * Rules of the boundary:
 * - Everything is plain C: fixed-width integers, doubles, NUL-terminated UTF-8 strings.
 * - Nothing is allocated across the boundary. Inputs are owned by the host and valid for the
 *   duration of the call; outputs are written into host-owned buffers of the stated length.
 *   What a plugin hands back (channel declarations, messages) is owned by the plugin instance and
 *   valid until the next call on that instance (messages) or until destroy (channels).
 * - Every struct that may grow starts with `struct_size`, set by whoever fills it; a reader only
 *   reads fields that lie inside `struct_size`. Minor versions only append fields.
 * - Plugins keep no global state: several instances may run in one process at once, each called
 *   from one thread at a time.
 * - SI units everywhere: m, rad, s, N, N*m, kg.
 * - Status codes follow FMI: OK, WARNING (result usable, message worth logging), DISCARD (result
 *   not usable this tick: the host holds the previous command), ERROR (the run stops; the instance
 *   may still be destroyed), FATAL (the run stops; the host reads `message` once and calls
 *   nothing else on the instance, not even destroy).
 */
#ifndef FORCELAB_CONTROLLER_H
#define FORCELAB_CONTROLLER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FL_ABI_MAJOR 1u
#define FL_ABI_MINOR 1u
#define FL_DESCRIPTOR_SYMBOL "forcelab_controller_descriptor"

typedef int32_t fl_status;
#define FL_OK 0
#define FL_WARNING 1
#define FL_DISCARD 2
#define FL_ERROR 3
#define FL_FATAL 4

/* Kinds of scene parameter (fl_param.kind). Integers arrive as FL_PARAM_NUMBER. */
#define FL_PARAM_NUMBER 0u
#define FL_PARAM_BOOL 1u
#define FL_PARAM_STRING 2u
#define FL_PARAM_NUMBER_ARRAY 3u

/* What the plugin's commands mean (fl_robot.command_kind): set by the scene's actuator model. */
#define FL_COMMAND_JOINT_TORQUE 0u /* joint torque, N*m (revolute) or N (prismatic) */
#define FL_COMMAND_JOINT_RATE 1u   /* joint rate to a rate servo, rad/s or m/s */

/* One typed parameter from the scene's [controller.params] table. */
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

/* Arguments of create. */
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
} fl_instance_info;

/* Inputs of one control tick: what the controller's sensors give, never ground truth. */
typedef struct fl_inputs {
    uint32_t struct_size;
    uint32_t wrench_valid;    /* 0 when the robot has no F/T sensor */
    uint64_t tick;            /* 0, 1, 2, ... */
    double time_s;            /* tick * control_period_s */
    const double *q;          /* measured joint positions, n_joints */
    size_t n_joints;
    /* Measured wrench in the sensor frame: the force (N) and torque (N*m) that the robot side of
       the sensor applies to the tool side (pressing on a surface along +x reads fx > 0). */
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

/* Outputs of one control tick, host-owned. commands is pre-filled with the previous command. */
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
       message of at most message_capacity bytes into message. */
    fl_status (*create)(const fl_create_args *args, void **instance, fl_instance_info *info,
                        char *message, size_t message_capacity);
    fl_status (*step)(void *instance, const fl_inputs *inputs, fl_outputs *outputs);
    fl_status (*reset)(void *instance);
    void (*destroy)(void *instance);
    /* The message of the last call on this instance ("" if none), already formatted. */
    const char *(*message)(void *instance);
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

#ifdef __cplusplus
}
#endif

#endif /* FORCELAB_CONTROLLER_H */
