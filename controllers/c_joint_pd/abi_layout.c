/*
 * abi_layout.c - sizes, field offsets and constants of forcelab_controller.h, as the C compiler
 * sees them. A test of the c_joint_pd crate compares them with the Rust mirror
 * (forcelab_sdk::abi), so the header and the mirror cannot drift apart.
 */
#include "../include/forcelab_controller.h"

typedef struct fl_layout_entry {
    const char *name;  /* "sizeof(fl_param)", "offsetof(fl_param, kind)", "FL_OK", ... */
    int64_t value;
} fl_layout_entry;

#define SIZE(T) {"sizeof(" #T ")", (int64_t)sizeof(T)}
#define OFF(T, F) {"offsetof(" #T ", " #F ")", (int64_t)offsetof(T, F)}
#define CONST(C) {#C, (int64_t)(C)}

static const fl_layout_entry ENTRIES[] = {
    SIZE(fl_param), OFF(fl_param, name), OFF(fl_param, kind), OFF(fl_param, number),
    OFF(fl_param, text), OFF(fl_param, array), OFF(fl_param, array_len),

    SIZE(fl_robot), OFF(fl_robot, struct_size), OFF(fl_robot, command_kind),
    OFF(fl_robot, n_joints), OFF(fl_robot, joint_names), OFF(fl_robot, q_min),
    OFF(fl_robot, q_max), OFF(fl_robot, effort_max), OFF(fl_robot, velocity_max),
    OFF(fl_robot, n_links), OFF(fl_robot, link_names), OFF(fl_robot, tool_link),
    OFF(fl_robot, sensor_link), OFF(fl_robot, urdf_path),

    SIZE(fl_model), OFF(fl_model, struct_size), OFF(fl_model, ctx), OFF(fl_model, link_pose),
    OFF(fl_model, jacobian), OFF(fl_model, jdot_qdot), OFF(fl_model, mass_matrix),
    OFF(fl_model, gravity), OFF(fl_model, coriolis), OFF(fl_model, inverse_dynamics),

    SIZE(fl_create_args), OFF(fl_create_args, struct_size), OFF(fl_create_args, abi_major),
    OFF(fl_create_args, abi_minor), OFF(fl_create_args, control_period_s),
    OFF(fl_create_args, seed), OFF(fl_create_args, robot), OFF(fl_create_args, params),
    OFF(fl_create_args, n_params), OFF(fl_create_args, reference_names),
    OFF(fl_create_args, n_references), OFF(fl_create_args, model),

    SIZE(fl_channel), OFF(fl_channel, name), OFF(fl_channel, unit),

    SIZE(fl_instance_info), OFF(fl_instance_info, struct_size), OFF(fl_instance_info, channels),
    OFF(fl_instance_info, n_channels), OFF(fl_instance_info, routines),
    OFF(fl_instance_info, n_routines),

    SIZE(fl_inputs), OFF(fl_inputs, struct_size), OFF(fl_inputs, wrench_valid),
    OFF(fl_inputs, tick), OFF(fl_inputs, time_s), OFF(fl_inputs, q), OFF(fl_inputs, n_joints),
    OFF(fl_inputs, wrench), OFF(fl_inputs, references), OFF(fl_inputs, n_references),
    OFF(fl_inputs, qd_est), OFF(fl_inputs, wrench_age_s), OFF(fl_inputs, gauges_valid),
    OFF(fl_inputs, reserved), OFF(fl_inputs, gauges),

    SIZE(fl_outputs), OFF(fl_outputs, commands), OFF(fl_outputs, n_commands),
    OFF(fl_outputs, channels), OFF(fl_outputs, n_channels),

    SIZE(fl_descriptor), OFF(fl_descriptor, struct_size), OFF(fl_descriptor, abi_major),
    OFF(fl_descriptor, abi_minor), OFF(fl_descriptor, name), OFF(fl_descriptor, version),
    OFF(fl_descriptor, create), OFF(fl_descriptor, step), OFF(fl_descriptor, reset),
    OFF(fl_descriptor, destroy), OFF(fl_descriptor, message),

    SIZE(fl_status),
    CONST(FL_ABI_MAJOR), CONST(FL_ABI_MINOR),
    CONST(FL_OK), CONST(FL_WARNING), CONST(FL_DISCARD), CONST(FL_ERROR), CONST(FL_FATAL),
    CONST(FL_PARAM_NUMBER), CONST(FL_PARAM_BOOL), CONST(FL_PARAM_STRING),
    CONST(FL_PARAM_NUMBER_ARRAY), CONST(FL_COMMAND_JOINT_TORQUE), CONST(FL_COMMAND_JOINT_RATE),
};

/* Writes the table's address into *entries and returns its length. */
size_t forcelab_abi_layout(const fl_layout_entry **entries) {
    *entries = ENTRIES;
    return sizeof ENTRIES / sizeof ENTRIES[0];
}
