/*
 * Checks that forcelab_controller.hpp compiles as C++11 (build.rs compiles this file with
 * -std=c++11 -fsyntax-only): the header's example class, with the C++11 out-of-class
 * definition of its params table and every optional member.
 */
#include "forcelab_controller.hpp"

#include <string>
#include <vector>

class Damper {
public:
    static constexpr fl_param_decl params[] = {
        forcelab::per_joint_decl("kd_nm_s_rad", "N*m*s/rad", 5.0, "joint damping", 0.0),
        forcelab::text_decl("mode", "plain", "a string parameter"),
    };

    explicit Damper(const fl_create_args &args)
        : kd_(forcelab::per_joint_param(args, "kd_nm_s_rad", args.robot->n_joints)),
          mode_(forcelab::text_param(args, "mode")) {}

    fl_status step(const fl_inputs &in, fl_outputs &out) {
        for (size_t j = 0; j < in.n_joints; ++j) {
            out.commands[j] = -kd_[j] * in.q[j];
        }
        return FL_OK;
    }
    void reset() {}
    std::vector<forcelab::Channel> channels() const {
        return {forcelab::Channel("regime", "", FL_ROLE_REGIME)};
    }
    std::vector<std::string> routines() const { return {"pd"}; }
    std::vector<double> velocity_windows() const { return std::vector<double>(kd_.size(), 1.0); }
    std::string message() const { return mode_; }

private:
    std::vector<double> kd_;
    std::string mode_;
};
constexpr fl_param_decl Damper::params[];

FORCELAB_CPP_CONTROLLER(Damper, "damper", "0.1.0")
