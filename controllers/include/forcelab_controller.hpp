/*
 * forcelab_controller.hpp - header-only C++ helper for forcelab controller plugins (C++11 or
 * later), on top of the C ABI in forcelab_controller.h (which states the contract).
 *
 * Write a class, let FORCELAB_CPP_CONTROLLER make the descriptor:
 *
 *     #include "forcelab_controller.hpp"
 *
 *     class Damper {
 *     public:
 *         // The declared parameters (ABI 1.2): the host checks the scene against them and
 *         // passes the defaults of those it leaves out. Optional member; without it the
 *         // parameters are undeclared (passed on unchecked). C++17 lets it live in the class as
 *         // below; in C++11/14 also define it once in the .cpp: `constexpr fl_param_decl
 *         // Damper::params[];`.
 *         static constexpr fl_param_decl params[] = {
 *             forcelab::per_joint_decl("kd_nm_s_rad", "N*m*s/rad", 5.0, "joint damping", 0.0),
 *         };
 *
 *         // create: throw to refuse (the host shows what()).
 *         explicit Damper(const fl_create_args &args)
 *             : kd_(forcelab::per_joint_param(args, "kd_nm_s_rad", args.robot->n_joints)) {}
 *
 *         fl_status step(const fl_inputs &in, fl_outputs &out) { ...; return FL_OK; }
 *         void reset() { ... }
 *
 *         // Optional: log channels (one CSV column each, with an FL_ROLE_*), routines of the
 *         // processor model, the eq. 27 windows behind an FL_ROLE_AXIS_VELOCITY channel (one
 *         // per joint), and the message the host reads after step returns FL_WARNING or
 *         // FL_DISCARD.
 *         std::vector<forcelab::Channel> channels() const { return {{"qd_0", "rad/s"}}; }
 *         std::vector<std::string> routines() const { return {"pd"}; }
 *         std::vector<double> velocity_windows() const { return windows_; }
 *         std::string message() const { return note_; }
 *     };
 *
 *     FORCELAB_CPP_CONTROLLER(Damper, "damper", "0.1.0")
 *
 * What the glue does:
 * - create: checks the host's arguments (sizes, ABI major), constructs the class from
 *   fl_create_args (valid during the constructor only: copy what you need; args.model stays
 *   valid until destroy), then hands its channels, roles, routines and velocity windows to
 *   the host (each within the info's struct_size); the instance owns them until destroy.
 * - Exceptions never cross the boundary: every entry point catches them. forcelab::Fatal
 *   becomes FL_FATAL, any other std::exception FL_ERROR, each with what() as the message; an
 *   exception of another type becomes FL_ERROR "unknown exception (not a std::exception) in
 *   step". Destructors must not throw (destroy cannot report it).
 * - The instance owns its message buffer; nothing is global or mutable (the descriptor is a
 *   function-local const static, initialised thread-safely on first use), so instances may
 *   run on different threads at once.
 * - step's fl_inputs and fl_outputs are the host's (valid during the call); step is called
 *   only with n_commands = n_joints and n_channels = the number of declared channels.
 */
#ifndef FORCELAB_CONTROLLER_HPP
#define FORCELAB_CONTROLLER_HPP

#include "forcelab_controller.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace forcelab {

/* Thrown from create, step or reset: the run stops and the host calls nothing else on the
 * instance (FL_FATAL). Any other std::exception is FL_ERROR. */
class Fatal : public std::runtime_error {
public:
    explicit Fatal(const std::string &message) : std::runtime_error(message) {}
};

/* A log channel: CSV column ctl_<name>_<unit suffix>, with what it means to the host's
 * metrics (FL_ROLE_*). */
struct Channel {
    std::string name;             /* [A-Za-z0-9_]+ */
    std::string unit;             /* "N", "rad", "m/s", "" ... */
    uint32_t role = FL_ROLE_NONE; /* FL_ROLE_* */

    Channel(std::string channel_name, std::string channel_unit,
            uint32_t channel_role = FL_ROLE_NONE)
        : name(std::move(channel_name)), unit(std::move(channel_unit)), role(channel_role) {}
};

/* ---- Declaring parameters (fl_param_decl builders, usable in constexpr tables) ---- */

/* No bound / no default. */
constexpr double unbounded() { return std::numeric_limits<double>::infinity(); }
constexpr double no_default() { return std::numeric_limits<double>::quiet_NaN(); }

/* A number in [min, max] (flags may add FL_PARAM_MIN_EXCLUSIVE, FL_PARAM_MAX_EXCLUSIVE or
 * FL_PARAM_REQUIRED); default no_default(): optional, passed only when the scene sets it. */
constexpr fl_param_decl number_decl(const char *name, const char *unit, double default_value,
                                    const char *doc, double min = -unbounded(),
                                    double max = unbounded(), uint32_t flags = 0u) {
    return fl_param_decl{name,  FL_PARAM_NUMBER, flags,   unit,    doc, min,
                         max,   default_value,   nullptr, nullptr, 0u};
}

/* A number for every joint, or an array of one per joint, each in [min, max]. */
constexpr fl_param_decl per_joint_decl(const char *name, const char *unit, double default_value,
                                       const char *doc, double min = -unbounded(),
                                       double max = unbounded(), uint32_t flags = 0u) {
    return fl_param_decl{name, FL_PARAM_PER_JOINT, flags,   unit,    doc, min,
                         max,  default_value,      nullptr, nullptr, 0u};
}

/* A boolean. */
constexpr fl_param_decl bool_decl(const char *name, bool default_value, const char *doc) {
    return fl_param_decl{name,        FL_PARAM_BOOL, 0u,  "", doc, -unbounded(), unbounded(),
                         default_value ? 1.0 : 0.0, nullptr, nullptr, 0u};
}

/* A string; default nullptr: optional, passed only when the scene sets it. */
constexpr fl_param_decl text_decl(const char *name, const char *default_text, const char *doc) {
    return fl_param_decl{name,         FL_PARAM_STRING, 0u, "", doc, -unbounded(), unbounded(),
                         no_default(), default_text,    nullptr, 0u};
}

/* ---- Reading parameters in the constructor (throw std::invalid_argument when wrong) ---- */

/* The scene's parameter `name` (or its declared default), nullptr when it has no value. */
inline const fl_param *find_param(const fl_create_args &args, const char *name) {
    for (size_t i = 0; i < args.n_params; ++i) {
        if (std::strcmp(args.params[i].name, name) == 0) {
            return &args.params[i];
        }
    }
    return nullptr;
}

namespace detail {

inline const fl_param &require_param(const fl_create_args &args, const char *name,
                                     uint32_t kind, const char *expected) {
    const fl_param *p = find_param(args, name);
    if (p == nullptr) {
        throw std::invalid_argument(std::string("parameter `") + name +
                                    "` has no value: the scene does not set it");
    }
    if (p->kind != kind) {
        throw std::invalid_argument(std::string("parameter `") + name + "`: expected " +
                                    expected);
    }
    return *p;
}

} // namespace detail

/* A number. */
inline double number_param(const fl_create_args &args, const char *name) {
    return detail::require_param(args, name, FL_PARAM_NUMBER, "a number").number;
}

/* A boolean. */
inline bool bool_param(const fl_create_args &args, const char *name) {
    return detail::require_param(args, name, FL_PARAM_BOOL, "a boolean").number != 0.0;
}

/* A string. */
inline std::string text_param(const fl_create_args &args, const char *name) {
    return detail::require_param(args, name, FL_PARAM_STRING, "a string").text;
}

/* An array of numbers. */
inline std::vector<double> numbers_param(const fl_create_args &args, const char *name) {
    const fl_param &p =
        detail::require_param(args, name, FL_PARAM_NUMBER_ARRAY, "an array of numbers");
    return std::vector<double>(p.array, p.array + p.array_len);
}

/* A number for every joint (broadcast) or an array of exactly n_joints numbers. */
inline std::vector<double> per_joint_param(const fl_create_args &args, const char *name,
                                           size_t n_joints) {
    const fl_param *p = find_param(args, name);
    if (p != nullptr && p->kind == FL_PARAM_NUMBER) {
        return std::vector<double>(n_joints, p->number);
    }
    if (p != nullptr && p->kind == FL_PARAM_NUMBER_ARRAY && p->array_len == n_joints) {
        return std::vector<double>(p->array, p->array + p->array_len);
    }
    throw std::invalid_argument(std::string("parameter `") + name +
                                "`: expected a number or an array of " +
                                std::to_string(n_joints) + " numbers");
}

/* ---- The glue (not called by plugin code) ---- */

namespace detail {

template <class...> struct voider { typedef void type; };

/* The class's static `params` table (C array or std::array), if it has one. Trailing entries
 * with a NULL name are not counted, so `params[] = {{}}` declares "no parameters". */
template <class T, class = void> struct ParamTable {
    static const fl_param_decl *data() { return nullptr; }
    static size_t size() { return 0; }
};
template <class T> struct ParamTable<T, typename voider<decltype(T::params)>::type> {
    static const fl_param_decl *data() { return &*std::begin(T::params); }
    static size_t size() {
        size_t n = static_cast<size_t>(std::end(T::params) - std::begin(T::params));
        while (n > 0 && data()[n - 1].name == nullptr) {
            --n;
        }
        return n;
    }
};

/* Optional members, found by overload priority (int beats long). */
template <class T> auto channels_of(const T &c, int) -> decltype(c.channels()) {
    return c.channels();
}
template <class T> std::vector<Channel> channels_of(const T &, long) { return {}; }
template <class T> auto routines_of(const T &c, int) -> decltype(c.routines()) {
    return c.routines();
}
template <class T> std::vector<std::string> routines_of(const T &, long) { return {}; }
template <class T> auto message_of(const T &c, int) -> decltype(std::string(c.message())) {
    return std::string(c.message());
}
template <class T> std::string message_of(const T &, long) { return std::string(); }
template <class T> auto windows_of(const T &c, int) -> decltype(c.velocity_windows()) {
    return c.velocity_windows();
}
template <class T> std::vector<double> windows_of(const T &, long) { return {}; }

/* Whether info (of the size the host set) covers the field that ends `end` bytes in. */
inline bool covers(const fl_instance_info &info, size_t end) { return info.struct_size >= end; }

/* One live instance: the controller and everything handed to the host. */
template <class T> struct Instance {
    T controller;
    std::vector<Channel> channels;
    std::vector<fl_channel> channel_table;
    std::vector<uint32_t> roles;
    std::vector<std::string> routine_names;
    std::vector<const char *> routine_table;
    std::vector<double> velocity_windows;
    std::string message;

    explicit Instance(const fl_create_args &args) : controller(args) {
        channels = channels_of(controller, 0);
        for (const Channel &c : channels) {
            channel_table.push_back(fl_channel{c.name.c_str(), c.unit.c_str()});
            roles.push_back(c.role);
        }
        routine_names = routines_of(controller, 0);
        for (const std::string &r : routine_names) {
            routine_table.push_back(r.c_str());
        }
        velocity_windows = windows_of(controller, 0);
        if (!velocity_windows.empty() && velocity_windows.size() != args.robot->n_joints) {
            throw std::invalid_argument("velocity_windows() must give one window per joint");
        }
    }

    /* Tells the host what the instance declares, within info's struct_size. */
    void describe(fl_instance_info &info) const {
        info.channels = channel_table.empty() ? nullptr : channel_table.data();
        info.n_channels = channel_table.size();
        if (covers(info, offsetof(fl_instance_info, n_routines) + sizeof info.n_routines)) {
            info.routines = routine_table.empty() ? nullptr : routine_table.data();
            info.n_routines = routine_table.size();
        }
        if (covers(info, offsetof(fl_instance_info, channel_roles) + sizeof info.channel_roles)) {
            info.channel_roles = roles.empty() ? nullptr : roles.data();
        }
        if (covers(info,
                   offsetof(fl_instance_info, velocity_windows) + sizeof info.velocity_windows)) {
            info.velocity_windows = velocity_windows.empty() ? nullptr : velocity_windows.data();
        }
    }
};

/* Runs f, turning exceptions into a status and their what() into `sink(text)`. */
template <class F, class Sink> fl_status guarded(const char *call, F f, Sink sink) {
    try {
        return f();
    } catch (const Fatal &e) {
        sink(e.what());
        return FL_FATAL;
    } catch (const std::exception &e) {
        sink(e.what());
        return FL_ERROR;
    } catch (...) {
        sink((std::string("unknown exception (not a std::exception) in ") + call).c_str());
        return FL_ERROR;
    }
}

/* Copies text into the host's create message buffer (NUL-terminated, truncated). */
inline void write_message(char *buffer, size_t capacity, const char *text) {
    if (buffer == nullptr || capacity == 0) {
        return;
    }
    size_t n = std::strlen(text);
    n = n < capacity - 1 ? n : capacity - 1;
    std::memcpy(buffer, text, n);
    buffer[n] = '\0';
}

inline std::string status_text(fl_status s) {
    switch (s) {
    case FL_WARNING: return "step returned FL_WARNING";
    case FL_DISCARD: return "step returned FL_DISCARD";
    case FL_ERROR: return "step returned FL_ERROR";
    case FL_FATAL: return "step returned FL_FATAL";
    default: return "step returned status " + std::to_string(s);
    }
}

/* The C entry points of controller class T. */
template <class T> struct Glue {
    static fl_status create(const fl_create_args *args, void **instance, fl_instance_info *info,
                            char *message, size_t capacity) {
        auto sink = [&](const char *text) { write_message(message, capacity, text); };
        return guarded("create", [&]() -> fl_status {
            if (args == nullptr || args->struct_size < sizeof(fl_create_args) ||
                args->robot == nullptr || args->robot->struct_size < sizeof(fl_robot)) {
                throw std::invalid_argument("create: the host's arguments are missing or too small");
            }
            if (args->abi_major != FL_ABI_MAJOR) {
                throw std::invalid_argument("create: the host's ABI major version is " +
                                            std::to_string(args->abi_major) + ", the plugin's " +
                                            std::to_string(FL_ABI_MAJOR));
            }
            if (instance == nullptr || info == nullptr ||
                !covers(*info, offsetof(fl_instance_info, n_channels) + sizeof info->n_channels)) {
                throw std::invalid_argument("create: bad instance or info pointer");
            }
            std::unique_ptr<Instance<T>> created(new Instance<T>(*args));
            created->describe(*info);
            *instance = created.release();
            return FL_OK;
        }, sink);
    }

    static fl_status step(void *handle, const fl_inputs *inputs, fl_outputs *outputs) {
        Instance<T> *inst = static_cast<Instance<T> *>(handle);
        if (inst == nullptr) {
            return FL_ERROR;
        }
        auto sink = [inst](const char *text) { inst->message = text; };
        return guarded("step", [&]() -> fl_status {
            inst->message.clear();
            if (inputs == nullptr || outputs == nullptr ||
                inputs->struct_size < sizeof(fl_inputs) ||
                outputs->n_commands != inputs->n_joints ||
                outputs->n_channels != inst->channels.size()) {
                throw std::invalid_argument("step: inputs or outputs do not match the instance");
            }
            fl_status status = inst->controller.step(*inputs, *outputs);
            if (status != FL_OK) {
                inst->message = message_of(inst->controller, 0);
                if (inst->message.empty()) {
                    inst->message = status_text(status);
                }
            }
            return status;
        }, sink);
    }

    static fl_status reset(void *handle) {
        Instance<T> *inst = static_cast<Instance<T> *>(handle);
        if (inst == nullptr) {
            return FL_ERROR;
        }
        auto sink = [inst](const char *text) { inst->message = text; };
        return guarded("reset", [&]() -> fl_status {
            inst->message.clear();
            inst->controller.reset();
            return FL_OK;
        }, sink);
    }

    static void destroy(void *handle) { delete static_cast<Instance<T> *>(handle); }

    static const char *message(void *handle) {
        const Instance<T> *inst = static_cast<const Instance<T> *>(handle);
        return inst == nullptr ? "" : inst->message.c_str();
    }
};

} // namespace detail

/* The static descriptor of controller class T (what FORCELAB_CPP_CONTROLLER returns). name and
 * version must be static strings. */
template <class T> const fl_descriptor *descriptor(const char *name, const char *version) {
    static const fl_descriptor table = {
        static_cast<uint32_t>(sizeof(fl_descriptor)),
        static_cast<uint16_t>(FL_ABI_MAJOR),
        static_cast<uint16_t>(FL_ABI_MINOR),
        name,
        version,
        &detail::Glue<T>::create,
        &detail::Glue<T>::step,
        &detail::Glue<T>::reset,
        &detail::Glue<T>::destroy,
        &detail::Glue<T>::message,
        detail::ParamTable<T>::data(),
        detail::ParamTable<T>::size(),
        nullptr, // set_param (ABI 1.3): no parameter changes during a run
    };
    return &table;
}

} // namespace forcelab

/* Defines the exported forcelab_controller_descriptor for controller class Class, with the
 * plugin's name and version (string literals). Use it once per plugin, at namespace scope. */
#define FORCELAB_CPP_CONTROLLER(Class, name, version)                                           \
    FL_EXPORT const fl_descriptor *forcelab_controller_descriptor(void) {                       \
        return ::forcelab::descriptor<Class>(name, version);                                    \
    }

#endif /* FORCELAB_CONTROLLER_HPP */
