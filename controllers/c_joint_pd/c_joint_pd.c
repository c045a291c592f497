/*
 * c_joint_pd - a forcelab controller plugin in plain C99, written against the header only.
 *
 * Joint PD with gravity compensation from the host's model services:
 *     tau = kp * (q_hold - q) - kd * qd + g(q)
 * q_hold is the position measured at the first step (tick 0), qd is one-step differencing.
 * Parameters: kp (N*m/rad, default 200), kd (N*m*s/rad, default 20), both scalars >= 0,
 * declared in the static table PARAMS (ABI 1.2): the host checks the scene against it and
 * passes the defaults of those the scene leaves out.
 * Log channel: q_err_0 (rad), the error of the first joint. No globals: all state is in the
 * instance, malloc'd in create and freed in destroy.
 */
#include "../include/forcelab_controller.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct instance {
    double kp;
    double kd;
    double period_s;
    size_t n;
    int started;          /* q_hold and q_prev are measured */
    double *q_hold;       /* n */
    double *q_prev;       /* n */
    double *tau_g;        /* n */
    fl_model model;       /* copy of the host's services, valid until destroy */
    fl_channel channel;
    char message[256];
} instance;

/* The declared parameters: name, kind, flags, unit, doc, min, max, default (number, text,
 * array, array length). */
static const fl_param_decl PARAMS[] = {
    {"kp", FL_PARAM_NUMBER, 0u, "N*m/rad", "joint stiffness", 0.0, INFINITY, 200.0, NULL, NULL, 0},
    {"kd", FL_PARAM_NUMBER, 0u, "N*m*s/rad", "joint damping", 0.0, INFINITY, 20.0, NULL, NULL,
     0},
};

static fl_status fail(char *message, size_t capacity, const char *text, const char *detail) {
    if (message != NULL && capacity > 0) {
        snprintf(message, capacity, "%s%s", text, detail);
    }
    return FL_ERROR;
}

/* Reads kp and kd (the host has checked them against PARAMS; an older host may not have). */
static fl_status read_params(const fl_create_args *args, double *kp, double *kd, char *message,
                             size_t capacity) {
    size_t i;
    for (i = 0; i < args->n_params; ++i) {
        const fl_param *p = &args->params[i];
        double *target = NULL;
        if (strcmp(p->name, "kp") == 0) {
            target = kp;
        } else if (strcmp(p->name, "kd") == 0) {
            target = kd;
        } else {
            if (message != NULL && capacity > 0) {
                snprintf(message, capacity,
                         "unknown parameter `%s` for controller c_joint_pd (known: kp, kd)",
                         p->name);
            }
            return FL_ERROR;
        }
        if (p->kind != FL_PARAM_NUMBER) {
            return fail(message, capacity, "expected a number for parameter ", p->name);
        }
        *target = p->number;
    }
    return FL_OK;
}

static fl_status check_args(const fl_create_args *args, char *message, size_t capacity) {
    if (args == NULL || args->struct_size < sizeof(fl_create_args)) {
        return fail(message, capacity, "create args missing or older than ABI 1.0", "");
    }
    if (args->abi_major != FL_ABI_MAJOR) {
        return fail(message, capacity, "the host's ABI major version is not 1", "");
    }
    if (args->robot == NULL || args->robot->struct_size < sizeof(fl_robot) ||
        args->robot->n_joints == 0) {
        return fail(message, capacity, "c_joint_pd needs a robot with at least one joint", "");
    }
    if (args->robot->command_kind != FL_COMMAND_JOINT_TORQUE) {
        return fail(message, capacity, "c_joint_pd commands joint torques", "");
    }
    if (args->model == NULL || args->model->struct_size < sizeof(fl_model)) {
        return fail(message, capacity,
                    "c_joint_pd needs the host's model services (gravity compensation)", "");
    }
    return FL_OK;
}

static void destroy(void *handle) {
    instance *inst = (instance *)handle;
    if (inst == NULL) {
        return;
    }
    free(inst->q_hold);
    free(inst->q_prev);
    free(inst->tau_g);
    free(inst);
}

static fl_status create(const fl_create_args *args, void **handle, fl_instance_info *info,
                        char *message, size_t capacity) {
    double kp = 200.0, kd = 20.0;
    instance *inst;
    size_t n;
    if (check_args(args, message, capacity) != FL_OK ||
        read_params(args, &kp, &kd, message, capacity) != FL_OK) {
        return FL_ERROR;
    }
    if (handle == NULL || info == NULL || info->struct_size < sizeof(fl_instance_info)) {
        return fail(message, capacity, "create: bad instance or info pointer", "");
    }
    n = args->robot->n_joints;
    inst = (instance *)calloc(1, sizeof(instance));
    if (inst == NULL) {
        return fail(message, capacity, "out of memory", "");
    }
    inst->q_hold = (double *)calloc(n, sizeof(double));
    inst->q_prev = (double *)calloc(n, sizeof(double));
    inst->tau_g = (double *)calloc(n, sizeof(double));
    if (inst->q_hold == NULL || inst->q_prev == NULL || inst->tau_g == NULL) {
        destroy(inst);
        return fail(message, capacity, "out of memory", "");
    }
    inst->kp = kp;
    inst->kd = kd;
    inst->period_s = args->control_period_s;
    inst->n = n;
    inst->model = *args->model;
    inst->channel.name = "q_err_0";
    inst->channel.unit = "rad";
    info->channels = &inst->channel;
    info->n_channels = 1;
    *handle = inst;
    return FL_OK;
}

static fl_status step_error(instance *inst, const char *text) {
    snprintf(inst->message, sizeof inst->message, "%s", text);
    return FL_ERROR;
}

static fl_status step(void *handle, const fl_inputs *in, fl_outputs *out) {
    instance *inst = (instance *)handle;
    size_t j;
    if (inst == NULL) {
        return FL_ERROR;
    }
    if (in == NULL || out == NULL || in->struct_size < sizeof(fl_inputs) ||
        in->n_joints != inst->n || out->n_commands != inst->n || out->n_channels != 1) {
        return step_error(inst, "step: inputs or outputs do not match the instance");
    }
    if (!inst->started) {
        memcpy(inst->q_hold, in->q, inst->n * sizeof(double));
        memcpy(inst->q_prev, in->q, inst->n * sizeof(double));
        inst->started = 1;
    }
    if (inst->model.gravity(inst->model.ctx, in->q, inst->tau_g) != FL_OK) {
        return step_error(inst, "model service `gravity` failed");
    }
    for (j = 0; j < inst->n; ++j) {
        double qd = (in->q[j] - inst->q_prev[j]) / inst->period_s;
        out->commands[j] = inst->kp * (inst->q_hold[j] - in->q[j]) - inst->kd * qd + inst->tau_g[j];
        inst->q_prev[j] = in->q[j];
    }
    out->channels[0] = inst->q_hold[0] - in->q[0];
    inst->message[0] = '\0';
    return FL_OK;
}

static fl_status reset(void *handle) {
    instance *inst = (instance *)handle;
    if (inst == NULL) {
        return FL_ERROR;
    }
    inst->started = 0;
    inst->message[0] = '\0';
    return FL_OK;
}

static const char *message(void *handle) {
    const instance *inst = (const instance *)handle;
    return inst == NULL ? "" : inst->message;
}

static const fl_descriptor DESCRIPTOR = {
    sizeof(fl_descriptor), FL_ABI_MAJOR, FL_ABI_MINOR, "c_joint_pd", "0.1.0",
    create, step, reset, destroy, message,
    PARAMS, sizeof(PARAMS) / sizeof(PARAMS[0]),
};

FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void) {
    return &DESCRIPTOR;
}
