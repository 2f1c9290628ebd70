// The one SVG canvas: escaping, number formatting and the world -> pixel mapping, worked by hand.
#include <gtest/gtest.h>

#include "csg/viz/svg.hpp"

using namespace csg;

TEST(Svg, EscapesMarkupAndDropsWhatXmlCannotCarry) {
  EXPECT_EQ(viz::xml_escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  EXPECT_EQ(viz::xml_escape("tab\there\nnew"), "tab here new");
  EXPECT_EQ(viz::xml_escape(std::string("nul\0esc\x1b del\x7f", 13)), "nulesc del");
  EXPECT_EQ(viz::xml_escape("kaffeebecher · ü"), "kaffeebecher · ü");  // UTF-8 passes through
}

TEST(Svg, NumbersHaveTheCanvasDecimals) {
  EXPECT_EQ(viz::svg_number(1.25, 1), "1.2");  // printf rounding: 1.25 is 1.25 exactly, ties to even
  EXPECT_EQ(viz::svg_number(-0.456, 2), "-0.46");
  EXPECT_EQ(viz::svg_number(3.0, 0), "3");
}

TEST(Svg, MapsTheWorldRectangleWithYUp) {
  // World [1, 5] x [2, 4] m at 10 px/m, 30 px margin left, 50 px above.
  const viz::SvgCanvas c(Vec2(1, 2), Vec2(5, 4), 10.0, Vec2(30, 50), 2);
  EXPECT_DOUBLE_EQ(c.x(1), 30.0);
  EXPECT_DOUBLE_EQ(c.x(5), 70.0);
  EXPECT_DOUBLE_EQ(c.y(4), 50.0);  // the top of the world is the top of the drawing
  EXPECT_DOUBLE_EQ(c.y(2), 70.0);
  EXPECT_DOUBLE_EQ(c.length(0.5), 5.0);
  EXPECT_EQ(c.points({Vec2(1, 4), Vec2(5, 2)}), "30.00,50.00 70.00,70.00 ");
}

TEST(Svg, FinishWrapsTheElementsInOneDocument) {
  viz::SvgCanvas c(Vec2(0, 0), Vec2(2, 1), 10.0);
  c += "<circle r=\"1\"/>\n";
  const std::string doc = c.finish();
  EXPECT_EQ(doc.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ", 0), 0u);
  // The drawing's own size when none is given: 2 x 1 m at 10 px/m.
  EXPECT_NE(doc.find("width=\"20.0\" height=\"10.0\" viewBox=\"0 0 20.0 10.0\""), std::string::npos) << doc;
  EXPECT_NE(doc.find("<circle r=\"1\"/>\n</svg>\n"), std::string::npos);
  EXPECT_NE(c.finish(520, 300).find("width=\"520.0\" height=\"300.0\""), std::string::npos);
}
