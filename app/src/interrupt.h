#pragma once
/// SIGINT and SIGTERM during a run: the handler only records the signal; the shooting loops
/// poll it through their progress callback and stop at the next shot, and each stage of a
/// command checks it before the next begins. Nothing is written after a stop, and every file
/// already written is whole (report::write_file_atomic), so a stop leaves no partial file
/// under a final name. docs/format.md, "Interrupted runs".

#include <stdexcept>
#include <string>

namespace exitance::app {

/// Installs the handlers (without SA_RESTART, so a blocking wait returns with EINTR). A
/// process started by `batch` (EXITANCE_BATCH_PARENT in its environment) also asks to get
/// SIGTERM when its parent dies, so that a `kill -9` of the batch stops its cases too.
void install_interrupt_handlers();

/// The signal that asked the run to stop, or 0.
int interrupt_signal();
inline bool interrupted() {
    return interrupt_signal() != 0;
}

/// What main reports when a run stops on a signal: the stage it stopped in and what was
/// kept. Exit status 128 + signal (130 for SIGINT, 143 for SIGTERM).
class Interrupted : public std::runtime_error {
public:
    Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
    [[nodiscard]] int signal() const { return signal_; }

private:
    int signal_;
};

/// Throws Interrupted where a signal arrived: "interrupted by SIGINT <during>; <kept>".
void throw_if_interrupted(const std::string& during, const std::string& kept);

/// The environment variable a batch sets for its cases (its own pid).
inline constexpr const char* kBatchParentEnv = "EXITANCE_BATCH_PARENT";

}  // namespace exitance::app
