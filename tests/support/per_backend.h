#pragma once
/// Test suites run once per backend of app::backend_kinds(); a backend that cannot be had
/// here (no EGL/OpenGL 4.5 context for gl) skips with the reason.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "backends.h"

namespace exitance::testing {

/// Every backend's name, in the table's order: the values of a PerBackend suite.
inline std::vector<std::string> backend_names() {
    std::vector<std::string> names;
    for (const app::BackendKind& k : app::backend_kinds()) names.emplace_back(k.name);
    return names;
}

/// A test run once per backend name; it skips where that backend cannot be had.
class PerBackend : public ::testing::TestWithParam<std::string> {
protected:
    void SetUp() override {
        const app::BackendKind* kind = app::find_backend(GetParam());
        ASSERT_NE(kind, nullptr) << GetParam();
        try {
            kind->describe();
        } catch (const solver::BackendError& e) {
            GTEST_SKIP() << GetParam() << " cannot be had here: " << e.what();
        }
    }
    [[nodiscard]] bool gl() const { return GetParam() == "gl"; }
};

}  // namespace exitance::testing
