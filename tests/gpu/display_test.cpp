// linea view's overlay layout (CPU only): text inside its panel, a panel that grows with the
// text, nothing for no text.
#include "gpu/display.h"

#include <gtest/gtest.h>

namespace linea::gpu {
namespace {

TEST(Overlay, TextSitsInsideItsPanelAndThePanelFitsTheText) {
  glm::vec2 small, large;
  const auto one = layoutOverlay({"frame 12.3 ms"}, 1.0f, &small);
  const auto three = layoutOverlay(
      {"frame 12.3 ms", "method analytic   shadows on", "view: picture"}, 2.0f, &large);
  ASSERT_GT(one.size(), 6u);
  EXPECT_EQ(one.size() % 3, 0u);  // triangles
  EXPECT_GT(large.x, small.x);
  EXPECT_GT(large.y, 2.5f * small.y);
  for (const auto* v : {&one, &three}) {
    const glm::vec2 lo = (*v)[0].pixel, hi = (*v)[2].pixel;  // the panel comes first
    EXPECT_LT((*v)[0].color.a, 1.0f);
    for (std::size_t i = 6; i < v->size(); ++i) {
      EXPECT_GE((*v)[i].pixel.x, lo.x);
      EXPECT_GE((*v)[i].pixel.y, lo.y);
      EXPECT_LE((*v)[i].pixel.x, hi.x);
      EXPECT_LE((*v)[i].pixel.y, hi.y);
      EXPECT_EQ((*v)[i].color.a, 1.0f);
    }
  }
  EXPECT_TRUE(layoutOverlay({}, 1.0f).empty());
}

TEST(DebugViews, EachHasAName) {
  for (int v = 0; v < int(DebugView::count); ++v)
    EXPECT_STRNE(debugViewName(DebugView(v)), "?") << v;
}

}  // namespace
}  // namespace linea::gpu
