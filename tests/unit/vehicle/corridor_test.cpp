// The corridor record (solver/vehicle/corridor.hpp): the vehicle's, its text and JSON forms
// both ways, and the sentence a mismatch gives an operator.
#include <gtest/gtest.h>

#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall {
namespace {

TEST(Corridor, TheDefaultCarKeepsTenCentimetresFromTheEdges) {
  const Corridor c = corridorOf(defaultVehicle());
  EXPECT_EQ(c.car_width_m, 1.5);
  EXPECT_EQ(c.car_length_m, 2.9);
  EXPECT_EQ(c.edge_margin_m, 0.10);
  EXPECT_DOUBLE_EQ(corridorWidth(c), 1.7);
}

TEST(Corridor, CommentAndJsonComeBackUnchanged) {
  const Corridor c{1.45, 2.875, 0.125};
  const std::string comment = corridorComment(c);
  EXPECT_EQ(comment, "corridor: car_width_m 1.45; car_length_m 2.875; edge_margin_m 0.125");
  const auto back = parseCorridorComment("# " + comment);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(sameCorridor(*back, c));
  EXPECT_TRUE(sameCorridor(corridorFromJson(corridorToJson(c)), c));
  EXPECT_FALSE(parseCorridorComment("# pitwall LTO race line, lap time 19.45 s").has_value());
  EXPECT_FALSE(parseCorridorComment("# corridor: car_width_m 1.5").has_value());  // incomplete
  EXPECT_THROW(corridorFromJson({{"car_width_m", 1.5}, {"car_length_m", "2.9"}}),
               std::invalid_argument);
}

TEST(Corridor, AMismatchSaysBothCorridors) {
  const Corridor line{1.5, 2.9, 0.0};
  const Corridor controller{1.5, 2.9, 0.1};
  EXPECT_FALSE(corridorMismatch(controller, controller).has_value());
  const auto why = corridorMismatch(line, controller);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("edge margin 0 m"), std::string::npos) << *why;
  EXPECT_NE(why->find("edge margin 0.1 m"), std::string::npos) << *why;
  const auto none = corridorMismatch(std::nullopt, controller);
  ASSERT_TRUE(none.has_value());
  EXPECT_NE(none->find("records no corridor"), std::string::npos) << *none;
}

TEST(Corridor, TheVehicleFileCarriesTheMarginWithItsRange) {
  EXPECT_EQ(vehicleFromJson(nlohmann::json{{"edge_margin_m", 0.2}}).edge_margin, 0.2);
  EXPECT_EQ(vehicleToJson(defaultVehicle()).at("edge_margin_m"), 0.10);
  try {
    vehicleFromJson(nlohmann::json{{"edge_margin_m", -0.1}});
    FAIL() << "a negative margin was accepted";
  } catch (const VehicleError& e) {
    EXPECT_EQ(e.key(), "edge_margin_m");
  }
}

}  // namespace
}  // namespace pitwall
