// Internal checks (base/check.h): a broken invariant throws InternalError naming the line.

#include <string>

#include <gtest/gtest.h>

#include "exitance/base/check.h"

namespace exitance {
namespace {

TEST(Check, ABrokenInvariantThrowsWithTheFileLineAndWhatBroke) {
    EXPECT_NO_THROW(EXITANCE_CHECK(1 + 1 == 2, "arithmetic"));
    const int line = __LINE__ + 2;
    try {
        EXITANCE_CHECK(1 + 1 == 3, "one and one make two");
        FAIL() << "no throw";
    } catch (const InternalError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("check_test.cpp:" + std::to_string(line)), std::string::npos) << what;
        EXPECT_NE(what.find("one and one make two"), std::string::npos) << what;
    }
}

TEST(Check, ExpensiveChecksRunOnlyWhereTheBuildAsksForThem) {
    int evaluated = 0;
    [[maybe_unused]] const auto probe = [&] { return ++evaluated > 0; };
    EXITANCE_EXPENSIVE_CHECK(probe(), "counted");
    EXPECT_EQ(evaluated, kExitanceExpensiveChecks ? 1 : 0);
}

}  // namespace
}  // namespace exitance
