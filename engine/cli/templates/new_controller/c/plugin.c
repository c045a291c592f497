/*
 * {{name}} - a forcelab controller plugin in C99 on the `forcelab new-controller` template.
 *
 * <law>
 * Joint PD with gravity compensation from the host's model services, holding the pose
 * measured at the first step (tick 0):
 *     tau = kp * (q_hold - q) - kd * qd + g(q)
 * qd by one-step differencing. Parameters (PARAMS): kp_nm_rad, kd_nm_s_rad (a number for
 * every joint or one per joint, >= 0), gravity_compensation (bool). Log channel: q_err_max
 * (rad), the largest |q_hold - q| over the joints.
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
    double *kp;           /* n, N*m/rad */
    double *kd;           /* n, N*m*s/rad */
    double *q_hold;       /* n, measured at the first step */
    double *q_prev;       /* n */
    double *tau_g;        /* n, g(q) or zeros */
    int gravity;          /* gravity compensation on */
    int started;          /* q_hold and q_prev are measured */
    fl_channel channel;
    /* </law> */
} instance;

/* <law> */
/* The declared parameters: name, kind, flags, unit, doc, min, max, default (number, text,
 * array, array length). */
static const fl_param_decl PARAMS[] = {
    {"kp_nm_rad", FL_PARAM_PER_JOINT, 0u, "N*m/rad", "joint stiffness", 0.0, INFINITY, 50.0, NULL,
     NULL, 0},
    {"kd_nm_s_rad", FL_PARAM_PER_JOINT, 0u, "N*m*s/rad", "joint damping", 0.0, INFINITY, 1.0, NULL,
     NULL, 0},
    {"gravity_compensation", FL_PARAM_BOOL, 0u, "", "add g(q) from the model services",
     -INFINITY, INFINITY, 1.0, NULL, NULL, 0},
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
/* A per-joint parameter into out[n]: a number for every joint, or an array of n. */
static int read_per_joint(const fl_create_args *args, const char *name, double *out, size_t n) {
    const fl_param *p = find_param(args, name);
    size_t j;
    if (p != NULL && p->kind == FL_PARAM_NUMBER) {
        for (j = 0; j < n; ++j) {
            out[j] = p->number;
        }
        return 1;
    }
    if (p != NULL && p->kind == FL_PARAM_NUMBER_ARRAY && p->array_len == n) {
        memcpy(out, p->array, n * sizeof(double));
        return 1;
    }
    return 0;
}
/* </law> */

static void destroy(void *handle) {
    instance *inst = (instance *)handle;
    if (inst == NULL) {
        return;
    }
    /* <law> */
    free(inst->kp);
    free(inst->kd);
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
    inst->kp = (double *)calloc(n, sizeof(double));
    inst->kd = (double *)calloc(n, sizeof(double));
    inst->q_hold = (double *)calloc(n, sizeof(double));
    inst->q_prev = (double *)calloc(n, sizeof(double));
    inst->tau_g = (double *)calloc(n, sizeof(double));
    if (inst->kp == NULL || inst->kd == NULL || inst->q_hold == NULL || inst->q_prev == NULL ||
        inst->tau_g == NULL) {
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
                    "{{name}} commands joint torques, but the scene's actuators take joint rates");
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
    if (!read_per_joint(args, "kp_nm_rad", inst->kp, inst->n) ||
        !read_per_joint(args, "kd_nm_s_rad", inst->kd, inst->n)) {
        destroy(inst);
        return fail(message, capacity,
                    "kp_nm_rad and kd_nm_s_rad: expected a number or one per joint");
    }
    const fl_param *gravity = find_param(args, "gravity_compensation");
    inst->gravity = gravity == NULL || gravity->number != 0.0;
    if (inst->gravity && inst->model.struct_size == 0) {
        destroy(inst);
        return fail(message, capacity,
                    "gravity_compensation = true needs the host's model services");
    }
    inst->channel.name = "q_err_max";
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
    if (inst->gravity && inst->model.gravity(inst->model.ctx, in->q, inst->tau_g) != FL_OK) {
        return step_error(inst, "model service `gravity` failed");
    }
    double err_max = 0.0;
    for (size_t j = 0; j < inst->n; ++j) {
        double err = inst->q_hold[j] - in->q[j];
        double qd = (in->q[j] - inst->q_prev[j]) / inst->period_s;
        out->commands[j] = inst->kp[j] * err - inst->kd[j] * qd + inst->tau_g[j];
        inst->q_prev[j] = in->q[j];
        err_max = fmax(err_max, fabs(err));
    }
    out->channels[0] = err_max;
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
    sizeof(fl_descriptor), FL_ABI_MAJOR, FL_ABI_MINOR, "{{name}}", "0.1.0",
    create, step, reset, destroy, message,
    PARAMS, sizeof(PARAMS) / sizeof(PARAMS[0]),
    NULL, /* set_param (ABI 1.3): no parameter changes during a run */
};

FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void) {
    return &DESCRIPTOR;
}
