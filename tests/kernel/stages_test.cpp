// The stages as a public API: inspect, apply one by one, replace, export as a matrix.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/stencil.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

Direction sample_direction(int d, bool periodic = false) {
  std::mt19937_64 rng(std::uint64_t(d) * 13 + periodic);
  RandomKnots rk;
  rk.degree = d;
  rk.points = d + 6;
  rk.periodic = periodic;
  rk.min_interval = 0.1;
  rk.max_interval = 3;
  return random_direction(rng, rk);
}

TEST(KernelStages, Figure3Plan_HasRefineThenOneSmoothingStagePerLambda) {
  for (int d = 1; d <= 9; ++d) {
    auto plan = plan_level(sample_direction(d));
    ASSERT_EQ(plan.stages.size(), std::size_t((d - 1) / 2 + (d % 2 ? 0 : 1) + 2));
    EXPECT_EQ(plan.stages.front().name, "refine");
    EXPECT_EQ(plan.stages.back().name, "output");
    for (std::size_t s = 1; s + 1 < plan.stages.size(); ++s)
      EXPECT_EQ(plan.stages[s].name, "smooth " + std::to_string(s));
  }
}

TEST(KernelStages, EveryRow_IsAnAffineCombination) {
  for (int d = 1; d <= 9; ++d)
    for (auto var : {Variant::three_point, Variant::two_point, Variant::in_place, Variant::two_stage}) {
      LevelOptions o;
      o.variant = var;
      o.ratio = 0.3;
      auto plan = plan_level(sample_direction(d), o);
      for (const Stage& s : plan.stages)
        for (Index r = 0; r < s.output_size(); ++r) {
          double sum = 0;
          for (double w : s.weights(r)) {
            sum += w;
            EXPECT_GE(w, 0.0);
            EXPECT_LE(w, 1.0);
          }
          EXPECT_NEAR(sum, 1.0, 1e-14) << s.name << " row " << r;
        }
    }
}

TEST(KernelStages, StagesAppliedOneByOne_EqualTheCombinedMatrixAndTheStencil) {
  for (int d = 1; d <= 9; ++d)
    for (bool periodic : {false, true}) {
      LevelOptions o;
      o.variant = d % 2 ? Variant::two_point : Variant::two_stage;
      auto plan = plan_level(sample_direction(d, periodic), o);
      const Index n = plan.input_points();
      std::vector<Eigen::Vector2d> pts(static_cast<std::size_t>(n));
      for (Index i = 0; i < n; ++i) pts[std::size_t(i)] = {std::sin(double(i)), double(i * i)};
      std::vector<Eigen::Vector2d> cur = pts;
      for (const Stage& s : plan.stages) {
        ASSERT_EQ(s.input_size, Index(cur.size())) << s.name;
        cur = apply_stage<Eigen::Vector2d>(s, cur);
      }
      ASSERT_EQ(Index(cur.size()), plan.output_points());
      Eigen::MatrixXd P(n, 2);
      for (Index i = 0; i < n; ++i) P.row(i) = pts[std::size_t(i)].transpose();
      Eigen::MatrixXd M = Eigen::MatrixXd(combined_matrix(plan)) * P;
      Stencil st = compile_stencil(plan);
      std::vector<double> out(std::size_t(st.output_size * 2));
      Eigen::MatrixXd interleaved = P.transpose();  // column-major: x0 y0 x1 y1 ...
      apply_stencil(st, interleaved.data(), 2, out.data(), 2, 2);
      for (Index i = 0; i < plan.output_points(); ++i)
        for (int k = 0; k < 2; ++k) {
          double scale = 1.0 + std::abs(cur[std::size_t(i)][k]);
          EXPECT_NEAR(M(i, k), cur[std::size_t(i)][k], 1e-13 * scale);
          EXPECT_NEAR(out[std::size_t(2 * i + k)], cur[std::size_t(i)][k], 1e-13 * scale);
        }
    }
}

TEST(KernelStages, ReplacingAStage_ChangesOnlyWhatItComputes) {
  // A research rule replaces the weights of the first smoothing stage: here with copies, which
  // leaves the refine stage's points; the rest of the pipeline runs unchanged.
  auto plan = plan_level(sample_direction(3));
  Stage& smooth = plan.stages[1];
  Stage copies;
  copies.name = "my rule";
  copies.input_size = smooth.input_size;
  for (Index r = 0; r < smooth.output_size(); ++r) copies.add_copy(r);
  smooth = copies;
  std::vector<double> pts;
  for (Index i = 0; i < plan.input_points(); ++i) pts.push_back(double(i * i));
  auto refined = apply_stage<double>(plan.stages[0], pts);
  auto out = apply_stages<double>(plan.stages, pts);
  for (Index i = 0; i < Index(out.size()); ++i) EXPECT_EQ(out[std::size_t(i)], refined[std::size_t(i + 1)]);
}

TEST(KernelStages, InPlaceVariant_MarksItsStagesInPlace) {
  auto plan = plan_level(sample_direction(4), {0.5, {}, Multiplicity::preserve, Variant::in_place});
  int in_place = 0;
  for (const Stage& s : plan.stages) in_place += s.in_place;
  EXPECT_EQ(in_place, 2);
  // Applied out of place, the table would read stale values: it must differ.
  std::vector<double> pts;
  for (Index i = 0; i < plan.input_points(); ++i) pts.push_back(double(i * i * i));
  auto good = apply_stages<double>(plan.stages, pts);
  for (Stage& s : plan.stages) s.in_place = false;
  auto wrong = apply_stages<double>(plan.stages, pts);
  EXPECT_NE(good, wrong);
}

TEST(KernelOptions, BadRatios_AreRejectedWithTheirValue) {
  Direction dir = sample_direction(3);
  for (double r : {0.0, 1.0, -0.5, 2.0, std::nan("")}) {
    LevelOptions o;
    o.ratio = r;
    EXPECT_THROW(plan_level(dir, o), InputError);
  }
  LevelOptions o;
  o.ratios = {0.5, 0.5};
  EXPECT_THROW(plan_level(dir, o), InputError);
}

TEST(KernelOptions, PerIntervalRatios_PlaceEachNewKnot) {
  std::mt19937_64 rng(4);
  Direction dir = sample_direction(3);
  Curve c;
  c.knots = dir;
  c.points = random_points(rng, dir.point_count(), 2);
  SubdivideOptions opt;
  for (std::size_t i = 0; i < dir.intervals.size(); ++i) opt.level.ratios.push_back(0.1 + 0.8 * double(i % 5) / 4);
  Curve out = subdivide(c, opt);
  // Every interval inside the output is one of the two pieces of an input interval.
  for (std::size_t i = 1; i + 1 < out.knots.intervals.size(); ++i) {
    bool found = false;
    for (std::size_t c2 = 0; c2 < dir.intervals.size(); ++c2) {
      double left = opt.level.ratios[c2] * dir.intervals[c2];
      found |= out.knots.intervals[i] == left || out.knots.intervals[i] == dir.intervals[c2] - left;
    }
    EXPECT_TRUE(found) << i;
  }
}

TEST(KernelValidation, BadKnots_NameWhatIsWrong) {
  auto message = [](Direction d) {
    try {
      validate(d, "u");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Direction d = Direction::uniform(3, 6, false, true);
  d.intervals[4] = -1;
  EXPECT_NE(message(d).find("decrease"), std::string::npos);
  d.intervals[4] = std::nan("");
  EXPECT_NE(message(d).find("not finite"), std::string::npos);
  d = Direction::uniform(3, 3, false, true);
  EXPECT_NE(message(d).find("needs at least 4"), std::string::npos);
  d = Direction::uniform(3, 9, false, true);
  d.intervals[4] = d.intervals[5] = d.intervals[6] = 0;
  EXPECT_NE(message(d).find("multiplicity 4"), std::string::npos);
  d = Direction::uniform(2, 9, false, true);
  d.intervals[0] = 1;
  d.intervals[1] = d.intervals[2] = d.intervals[3] = 0;  // d + 1 copies not at the very end
  EXPECT_NE(message(d).find("multiplicity"), std::string::npos);
  d = Direction::uniform(0, 5, false);
  EXPECT_NE(message(d).find("degree"), std::string::npos);
}

}  // namespace
}  // namespace nurbsub::test
