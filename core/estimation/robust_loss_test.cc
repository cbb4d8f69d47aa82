#include "core/estimation/robust_loss.h"

#include <doctest/doctest.h>

#include <initializer_list>

namespace whiteout::estimation {
namespace {

TEST_CASE("IRLS weight is rho'(r)/r for every loss") {
  for (const RobustLoss loss :
       {RobustLoss::L2(), RobustLoss::Huber(1.0), RobustLoss::Cauchy(0.5),
        RobustLoss::GemanMcClure(0.8), RobustLoss::TruncatedLeastSquares(1.5)}) {
    for (double r : {0.05, 0.3, 0.7, 1.2, 2.5, 6.0}) {
      const double h = 1e-6;
      const double drho = (loss.Rho(r + h) - loss.Rho(r - h)) / (2 * h);
      CHECK(loss.Weight(r) * r == doctest::Approx(drho).epsilon(1e-6));
    }
  }
}

TEST_CASE("robust losses down-weight large residuals, L2 does not") {
  CHECK(RobustLoss::L2().Weight(10.0) == 1.0);
  CHECK(RobustLoss::Huber(1.0).Weight(0.5) == 1.0);
  CHECK(RobustLoss::Huber(1.0).Weight(4.0) == doctest::Approx(0.25));
  CHECK(RobustLoss::Cauchy(0.5).Weight(0.5) == doctest::Approx(0.5));
  CHECK(RobustLoss::GemanMcClure(1.0).Weight(1.0) == doctest::Approx(0.25));
  CHECK(RobustLoss::TruncatedLeastSquares(1.0).Weight(1.01) == 0.0);
  CHECK(RobustLoss::TruncatedLeastSquares(1.0).Weight(0.99) == 1.0);
}

}  // namespace
}  // namespace whiteout::estimation
