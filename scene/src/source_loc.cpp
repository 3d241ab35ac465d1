#include "exitance/scene/source_loc.h"

#include <utility>

#include <fmt/format.h>

namespace exitance::scene {

std::string SourceLoc::str() const {
    if (line <= 0) {
        return file;
    }
    // fmt rather than operator+ chains: GCC 12 reports a false -Wrestrict on those.
    return col > 0 ? fmt::format("{}:{}:{}", file, line, col) : fmt::format("{}:{}", file, line);
}

namespace {

std::string diagnostic(const SourceLoc& loc, const std::string& message) {
    const std::string where = loc.str();
    return where.empty() ? "error: " + message : where + ": error: " + message;
}

}  // namespace

InputError::InputError(SourceLoc loc, const std::string& message)
    : std::runtime_error(diagnostic(loc, message)), loc_(std::move(loc)), message_(message) {}

}  // namespace exitance::scene
