// The viewport's screen layout (no display needed): marker labels moved apart.
#include "ui/viewport.hpp"

#include <gtest/gtest.h>

namespace sinew::ui {
namespace {

bool overlap(const Eigen::Vector2f& p, const Eigen::Vector2f& ps, const Eigen::Vector2f& q, const Eigen::Vector2f& qs) {
  return p.x() < q.x() + qs.x() && q.x() < p.x() + ps.x() && p.y() < q.y() + qs.y() && q.y() < p.y() + ps.y();
}

TEST(SpreadLabels, LabelsApartStayBesideTheirPoints) {
  const std::vector<ScreenLabel> labels = {{{100, 100}, {60, 14}}, {{400, 300}, {60, 14}}};
  const auto at = spread_labels(labels);
  ASSERT_EQ(at.size(), 2u);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(at[i], labels[i].anchor + Eigen::Vector2f(7, -7));
}

// the calibration scenario's three markers a few pixels apart, with errors in their names:
// drawn where they were, they covered each other
TEST(SpreadLabels, CrowdedLabelsDoNotCoverEachOther) {
  std::vector<ScreenLabel> labels;
  for (int i = 0; i < 5; ++i) labels.push_back({{550.0f + 20 * i, 350.0f + 5 * i}, {70, 14}});
  const auto at = spread_labels(labels);
  ASSERT_EQ(at.size(), labels.size());
  EXPECT_EQ(at[0], labels[0].anchor + Eigen::Vector2f(7, -7));  // the first keeps its place
  for (size_t i = 0; i < at.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      EXPECT_FALSE(overlap(at[i], labels[i].size, at[j], labels[j].size)) << "labels " << j << " and " << i;
    EXPECT_LE((at[i] - labels[i].anchor).norm(), 8 * 14 + 10) << "label " << i << " stays near its point";
  }
}

}  // namespace
}  // namespace sinew::ui
