// test_faults' `cpp_exception` mode: a C++ exception thrown through the C ABI into the Rust
// plugin, which cannot catch it (built by build.rs with the cc crate).
#include <stdexcept>
#include <string>

extern "C" void test_faults_throw(unsigned long long tick) {
    throw std::runtime_error("test_faults: deliberate C++ exception at tick " +
                             std::to_string(tick));
}
