#pragma once
/// Compensated summation (Neumaier 1974, "Rundungsfehleranalyse einiger Verfahren zur Summation
/// endlicher Summen", ZAMM 54): the one used wherever energy is totalled, photometry and solver.

#include <cmath>

namespace exitance::scene {

/// Neumaier-compensated sum: the rounding error of each addition is kept in a second term and
/// added back at the end, so the total's error does not grow with the number of terms (to first
/// order), whatever their magnitudes. The result depends on the order of the add() calls: sum in
/// a fixed order for results independent of the thread count.
class CompensatedSum {
public:
    /// Adds `x`: the error of sum + x is recovered from whichever operand is larger.
    void add(double x) {
        const double t = sum_ + x;
        c_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
        sum_ = t;
    }
    /// The sum so far, with its accumulated correction.
    [[nodiscard]] double value() const { return sum_ + c_; }

private:
    double sum_ = 0.0, c_ = 0.0;
};

}  // namespace exitance::scene
