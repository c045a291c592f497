/*
 * c_joint_pd - a forcelab controller plugin in C99 on the `forcelab new-controller` template.
 *
 * <law>
 * Joint PD with gravity compensation from the host's model services, holding the pose
 * measured at the first step (tick 0):
 *     tau = kp * (q_hold - q) - kd * qd + g(q)
 * qd by one-step differencing. Parameters (PARAMS): kp (N*m/rad, default 200), kd
 * (N*m*s/rad, default 20), one number for all joints, >= 0. Gravity compensation is always
 * on: it needs the host's model services. Log channel: q_err_0 (rad), the error of the first
 * joint.
 * </law>
 *
 * The control law is the code between the <law> and </law> comments. The rest is the
 * template's frame, the same in every C plugin `forcelab new-controller` writes and in
 * forcelab's example plugin controllers/c_joint_pd, which is this template with a law of its
 * own. PARAMS is the static table of declared parameters: the host checks the scene against
 * it before create and passes the defaults of those the scene leaves out, so create reads
 * values without defaults or range checks of its own. No globals: all state is in the
 * instance, malloc'd in create, freed in destroy. forcelab_controller.h (include/) states the
 * whole contract.
 */
#include "forcelab_controller.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct instance {
    size_t n;             /* joints */
    size_t n_channels;    /* log channels, declared at create */
    double period_s;      /* control period */
    fl_model model;       /* the host's services, copied (struct_size 0: none) */
    char message[256];    /* the text of the last step's status */
    /* <law> */
    double kp;            /* N*m/rad */
    double kd;            /* N*m*s/rad */
    double *q_hold;       /* n, measured at the first step */
    double *q_prev;       /* n */
    double *tau_g;        /* n, g(q) */
    int started;          /* q_hold and q_prev are measured */
    fl_channel channel;
    /* </law> */
} instance;

/* <law> */
/* The declared parameters: name, kind, flags, unit, doc, min, max, default (number, text,
 * array, array length). */
static const fl_param_decl PARAMS[] = {
    {"kp", FL_PARAM_NUMBER, 0u, "N*m/rad", "joint stiffness", 0.0, INFINITY, 200.0, NULL, NULL, 0},
    {"kd", FL_PARAM_NUMBER, 0u, "N*m*s/rad", "joint damping", 0.0, INFINITY, 20.0, NULL, NULL,
     0},
};
/* </law> */

static fl_status fail(char *message, size_t capacity, const char *text) {
    if (message != NULL && capacity > 0) {
        snprintf(message, capacity, "%s", text);
    }
    return FL_ERROR;
}

/* The parameter `name` as the host passed it to create (the scene's or the default), or NULL. */
static const fl_param *find_param(const fl_create_args *args, const char *name) {
    size_t i;
    for (i = 0; i < args->n_params; ++i) {
        if (strcmp(args->params[i].name, name) == 0) {
            return &args->params[i];
        }
    }
    return NULL;
}

/* <law> */
/* The number parameter `name` into *out; 0 when it is missing or not a number. */
static int read_number(const fl_create_args *args, const char *name, double *out) {
    const fl_param *p = find_param(args, name);
    if (p == NULL || p->kind != FL_PARAM_NUMBER) {
        return 0;
    }
    *out = p->number;
    return 1;
}
/* </law> */

static void destroy(void *handle) {
    instance *inst = (instance *)handle;
    if (inst == NULL) {
        return;
    }
    /* <law> */
    free(inst->q_hold);
    free(inst->q_prev);
    free(inst->tau_g);
    /* </law> */
    free(inst);
}

/* A zeroed instance for n joints with the law's buffers, or NULL when memory runs out. */
static instance *allocate(size_t n) {
    instance *inst = (instance *)calloc(1, sizeof(instance));
    if (inst == NULL) {
        return NULL;
    }
    inst->n = n;
    /* <law> */
    inst->q_hold = (double *)calloc(n, sizeof(double));
    inst->q_prev = (double *)calloc(n, sizeof(double));
    inst->tau_g = (double *)calloc(n, sizeof(double));
    if (inst->q_hold == NULL || inst->q_prev == NULL || inst->tau_g == NULL) {
        destroy(inst);
        return NULL;
    }
    /* </law> */
    return inst;
}

static fl_status create(const fl_create_args *args, void **handle, fl_instance_info *info,
                        char *message, size_t capacity) {
    instance *inst;
    if (args == NULL || args->struct_size < sizeof(fl_create_args) || args->robot == NULL ||
        args->robot->struct_size < sizeof(fl_robot) || args->robot->n_joints == 0 ||
        handle == NULL || info == NULL || info->struct_size < sizeof(fl_instance_info)) {
        return fail(message, capacity, "create: bad arguments");
    }
    if (args->robot->command_kind != FL_COMMAND_JOINT_TORQUE) {
        return fail(message, capacity,
                    "c_joint_pd commands joint torques, but the scene's actuators take joint rates");
    }
    inst = allocate(args->robot->n_joints);
    if (inst == NULL) {
        return fail(message, capacity, "out of memory");
    }
    inst->period_s = args->control_period_s;
    if (args->model != NULL && args->model->struct_size >= sizeof(fl_model)) {
        inst->model = *args->model;
    }
    /* <law> */
    if (inst->model.struct_size == 0) {
        destroy(inst);
        return fail(message, capacity,
                    "c_joint_pd needs the host's model services (gravity compensation)");
    }
    if (!read_number(args, "kp", &inst->kp) || !read_number(args, "kd", &inst->kd)) {
        destroy(inst);
        return fail(message, capacity, "kp and kd: expected a number each");
    }
    inst->channel.name = "q_err_0";
    inst->channel.unit = "rad";
    info->channels = &inst->channel;
    info->n_channels = 1;
    /* </law> */
    inst->n_channels = info->n_channels;
    *handle = inst;
    return FL_OK;
}

static fl_status step_error(instance *inst, const char *text) {
    snprintf(inst->message, sizeof inst->message, "%s", text);
    return FL_ERROR;
}

static fl_status step(void *handle, const fl_inputs *in, fl_outputs *out) {
    instance *inst = (instance *)handle;
    if (inst == NULL) {
        return FL_ERROR;
    }
    if (in == NULL || out == NULL || in->struct_size < sizeof(fl_inputs) ||
        in->n_joints != inst->n || out->n_commands != inst->n ||
        out->n_channels != inst->n_channels) {
        return step_error(inst, "step: inputs or outputs do not match the instance");
    }
    inst->message[0] = '\0';
    /* <law> */
    if (!inst->started) {
        memcpy(inst->q_hold, in->q, inst->n * sizeof(double));
        memcpy(inst->q_prev, in->q, inst->n * sizeof(double));
        inst->started = 1;
    }
    if (inst->model.gravity(inst->model.ctx, in->q, inst->tau_g) != FL_OK) {
        return step_error(inst, "model service `gravity` failed");
    }
    for (size_t j = 0; j < inst->n; ++j) {
        double qd = (in->q[j] - inst->q_prev[j]) / inst->period_s;
        out->commands[j] =
            inst->kp * (inst->q_hold[j] - in->q[j]) - inst->kd * qd + inst->tau_g[j];
        inst->q_prev[j] = in->q[j];
    }
    out->channels[0] = inst->q_hold[0] - in->q[0];
    /* </law> */
    return FL_OK;
}

static fl_status reset(void *handle) {
    instance *inst = (instance *)handle;
    if (inst == NULL) {
        return FL_ERROR;
    }
    inst->message[0] = '\0';
    /* <law> */
    inst->started = 0;
    /* </law> */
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
    NULL, /* set_param (ABI 1.3): no parameter changes during a run */
};

FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void) {
    return &DESCRIPTOR;
}
