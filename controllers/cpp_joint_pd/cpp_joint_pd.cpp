/*
 * cpp_joint_pd - a forcelab controller plugin in C++17 on forcelab_controller.hpp.
 *
 * Joint PD with gravity compensation from the host's model services, holding the pose
 * measured at the first step (tick 0):
 *     tau = kp * (q_hold - q) - kd * qd + g(q)
 * qd by one-step differencing. Parameters (declared in `params`, checked by the host):
 * kp_nm_rad and kd_nm_s_rad (a number for every joint or one per joint, >= 0),
 * gravity_compensation (bool), fail_at_tick (optional: step throws std::runtime_error at that
 * tick, to see how an exception ends a run). Log channel: q_err_max (rad), the largest
 * |q_hold - q| over the joints.
 */
#include "forcelab_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

class JointPd {
public:
    static constexpr fl_param_decl params[] = {
        forcelab::per_joint_decl("kp_nm_rad", "N*m/rad", 50.0, "joint stiffness", 0.0),
        forcelab::per_joint_decl("kd_nm_s_rad", "N*m*s/rad", 1.0, "joint damping", 0.0),
        forcelab::bool_decl("gravity_compensation", true, "add g(q) from the model services"),
        forcelab::number_decl("fail_at_tick", "", forcelab::no_default(),
                              "test hook: step throws at this tick (unset: never)", 0.0),
    };

    explicit JointPd(const fl_create_args &args)
        : n_(joints(args)),
          kp_(forcelab::per_joint_param(args, "kp_nm_rad", n_)),
          kd_(forcelab::per_joint_param(args, "kd_nm_s_rad", n_)),
          gravity_(forcelab::bool_param(args, "gravity_compensation")),
          period_s_(args.control_period_s),
          model_(args.model), q_hold_(n_), q_prev_(n_), tau_g_(n_, 0.0) {
        if (gravity_ && (model_ == nullptr || model_->struct_size < sizeof(fl_model))) {
            throw std::invalid_argument(
                "gravity_compensation = true needs the host's model services");
        }
        if (const fl_param *fail = forcelab::find_param(args, "fail_at_tick")) {
            fail_at_tick_ = static_cast<long long>(fail->number);
        }
    }

    std::vector<forcelab::Channel> channels() const { return {{"q_err_max", "rad"}}; }

    fl_status step(const fl_inputs &in, fl_outputs &out) {
        if (static_cast<long long>(in.tick) == fail_at_tick_) {
            throw std::runtime_error("fail_at_tick: the test hook threw at tick " +
                                     std::to_string(in.tick));
        }
        if (!started_) {
            q_hold_.assign(in.q, in.q + n_);
            q_prev_ = q_hold_;
            started_ = true;
        }
        if (gravity_ && model_->gravity(model_->ctx, in.q, tau_g_.data()) != FL_OK) {
            throw std::runtime_error("model service `gravity` failed");
        }
        double err_max = 0.0;
        for (size_t j = 0; j < n_; ++j) {
            const double err = q_hold_[j] - in.q[j];
            const double qd = (in.q[j] - q_prev_[j]) / period_s_;
            out.commands[j] = kp_[j] * err - kd_[j] * qd + tau_g_[j];
            q_prev_[j] = in.q[j];
            err_max = std::max(err_max, std::fabs(err));
        }
        out.channels[0] = err_max;
        return FL_OK;
    }

    void reset() { started_ = false; }

private:
    static size_t joints(const fl_create_args &args) {
        if (args.robot == nullptr || args.robot->n_joints == 0) {
            throw std::invalid_argument("cpp_joint_pd needs a robot with at least one joint");
        }
        if (args.robot->command_kind != FL_COMMAND_JOINT_TORQUE) {
            throw std::invalid_argument("cpp_joint_pd commands joint torques, but the scene's "
                                        "actuators take joint rates");
        }
        return args.robot->n_joints;
    }

    size_t n_;
    std::vector<double> kp_, kd_;
    bool gravity_;
    double period_s_;
    const fl_model *model_; /* valid until destroy */
    long long fail_at_tick_ = -1;
    bool started_ = false;
    std::vector<double> q_hold_, q_prev_, tau_g_;
};

FORCELAB_CPP_CONTROLLER(JointPd, "cpp_joint_pd", "0.1.0")
