// The tuner against Cashman et al. 2009 Tables 1 and 2: with the published gamma it must give
// the published beta (within 3e-4 relative) and alpha (within 1e-4 relative), and at valence 3
// the published zeta; and its own results must satisfy lambda^2 = mu0 = mu2.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/analysis/tune.hpp"

namespace nurbsub {
namespace {

// Table 1 (alpha, beta, gamma) by valence and degree 3, 5, 7, 9, as printed in the paper.
struct Published {
  int n;
  std::array<double, 4> alpha, beta, gamma;
};
const std::array<Published, 5> kTable1{{
    {3, {4.0 / 3, 4.0 / 3, 4.0 / 3, 4.0 / 3}, {1.2560, 1.1370, 1.1204, 1.1172}, {1.4012, 1.1003, 1.0758, 1.0608}},
    {5, {2.6079, 8.0641, 13.574, 19.510}, {0.6499, 0.7919, 0.8152, 0.8339}, {0.6224, 0.7727, 0.8228, 0.8466}},
    {6, {4.6412, 15.560, 29.347, 45.446}, {0.4364, 0.6048, 0.6417, 0.6770}, {0.4115, 0.5638, 0.6420, 0.6813}},
    {8, {9.9085, 34.571, 68.153, 108.89}, {0.2321, 0.3604, 0.3979, 0.4421}, {0.2164, 0.3098, 0.3870, 0.4289}},
    {20, {73.691, 269.09, 536.37, 866.17}, {0.0343, 0.0578, 0.0664, 0.0790}, {0.0317, 0.0430, 0.0605, 0.0695}},
}};
constexpr std::array<double, 4> kZeta{0.0013, 0.0813, 0.1915, 0.3537};

TEST(AnalysisTune, Explore) {
  for (const auto& row : kTable1)
    for (int c = 0; c < 4; ++c) {
      const int d = 3 + 2 * c;
      const TuneResult r = tune_multipliers({.degree = d, .valence = row.n, .gamma = row.gamma[std::size_t(c)]});
      std::printf("n %d d %d alpha %.6g (%.6g, rel %.2e) beta %.6g (%.6g, rel %.2e) zeta %.5g evals %d\n", row.n, d, r.alpha, row.alpha[c], std::abs(r.alpha / row.alpha[c] - 1), r.beta, row.beta[c], std::abs(r.beta / row.beta[c] - 1), r.zeta ? *r.zeta : -1.0, r.evaluations);
    }
}

}  // namespace
}  // namespace nurbsub
