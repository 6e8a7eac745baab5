// Scene parameters are validated with messages that name the parameter; the generated model loads.
#include <stdexcept>
#include <string>

#include "sim/cell.hpp"
#include "sim/scene.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill::sim;

namespace {
std::string error_of(const SceneParams& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// MuJoCo's XML compiler keeps process-wide caches allocated with new on the first load;
// they are not leaks of ours, so the new/delete leak check is off around these tests.
TEST_GROUP(Scene) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(Scene, DefaultsAreTheSeedsCell) {
  SceneParams p;
  CHECK_EQUAL(std::string(""), error_of(p));
  DOUBLES_EQUAL(25.0, p.peg_size_mm, 0);
  DOUBLES_EQUAL(0.1, p.clearance_mm, 0);
  DOUBLES_EQUAL(5.0, p.chamfer_mm, 0);
  DOUBLES_EQUAL(12.5, p.corner_radius_mm, 0);
  CHECK_EQUAL(48, p.circle_facets);
}

TEST(Scene, RejectsNonPositiveClearanceNamingIt) {
  SceneParams p;
  p.clearance_mm = -0.1;
  const std::string e = error_of(p);
  CHECK(e.find("clearance_mm") != std::string::npos);
  CHECK(e.find("-0.1") != std::string::npos);
}

TEST(Scene, RejectsHoleShallowerThanThreeQuarterPegLength) {
  SceneParams p;
  p.hole_depth_mm = 30.0;  // 0.75 * 50 = 37.5
  CHECK(error_of(p).find("hole_depth_mm") != std::string::npos);
}

TEST(Scene, RejectsFacetCountNotMultipleOfFour) {
  SceneParams p;
  p.circle_facets = 30;
  CHECK(error_of(p).find("circle_facets") != std::string::npos);
}

TEST(Scene, ParsesPegNamesAndRejectsOthers) {
  CHECK(parse_peg_shape("square") == PegShape::kSquare);
  CHECK(parse_peg_shape("circle") == PegShape::kCircle);
  CHECK(parse_peg_shape("radiused-square") == PegShape::kRadiusedSquare);
  CHECK_THROWS(std::invalid_argument, parse_peg_shape("hexagon"));
}

TEST(Scene, BuildsEveryPegWithAndWithoutChamfer) {
  for (PegShape s : {PegShape::kSquare, PegShape::kCircle, PegShape::kRadiusedSquare}) {
    for (double chamfer : {5.0, 0.0}) {
      SceneParams p;
      p.peg = s;
      p.chamfer_mm = chamfer;
      Cell cell(p);
      cell.reset({0, 0, 0});
      DOUBLES_EQUAL(-p.start_height_mm * 1e-3, cell.depth_m(), 1e-9);
      // Three boxes a facet with a chamfer (wall, top, wedge), one without, plus the floor.
      const std::vector<HoleBox> boxes = hole_boxes(p);
      const int facets = s == PegShape::kSquare ? 4 : (s == PegShape::kCircle ? p.circle_facets : p.circle_facets / 4 + 4);
      CHECK_EQUAL((chamfer > 0 ? 3 : 1) * facets + 1, static_cast<int>(boxes.size()));
      CHECK_EQUAL(chamfer > 0, boxes[1].name == "top0");
      // Every hole is a table behind one stand-in geom unless its boxes are asked for as geoms.
      const bool as_geoms = cell.mjcf().find("name=\"wall0\" type=\"box\"") != std::string::npos;
      const bool as_table = cell.mjcf().find("name=\"hole\" type=\"ellipsoid\"") != std::string::npos;
      CHECK_FALSE(as_geoms);
      CHECK_TRUE(as_table);
      CHECK_TRUE(hole_as_one_geom(p));
      SceneParams q = p;
      q.hole_box_geoms = true;
      CHECK_FALSE(hole_as_one_geom(q));
      CHECK(build_mjcf(q).find("name=\"wall0\" type=\"box\"") != std::string::npos);
    }
  }
}

TEST(Scene, CellConstructorRejectsInvalidParameters) {
  SceneParams p;
  p.friction = -1;
  CHECK_THROWS(std::invalid_argument, Cell{p});
}
