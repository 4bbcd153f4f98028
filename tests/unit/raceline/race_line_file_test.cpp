// Race line files as `pitwall lto` writes them come back unchanged; broken files are rejected
// with the line (TUM) or point (JSON) at fault.
#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fsg_race_line.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/race_line_file.hpp"

namespace pitwall {
namespace {

double angleDifference(double a, double b) {
  return std::remainder(a - b, 2.0 * M_PI);
}

// A valid TUM file of a circle of radius 20 m at 10 m/s, `count` points plus the repeated start.
std::string tumCircle(int count) {
  std::ostringstream out;
  out.precision(12);
  out << "# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\n";
  const double radius = 20.0;
  for (int i = 0; i <= count; ++i) {
    const double a = 2.0 * M_PI * i / count;
    // Counter-clockwise: heading a + pi/2 in atan2 terms, a in TUM's north-based terms.
    out << radius * a << "; " << radius * std::cos(a) << "; " << radius * std::sin(a) << "; "
        << std::remainder(a, 2.0 * M_PI) << "; " << 1.0 / radius << "; 10.0; 0.0\n";
  }
  return out.str();
}

// Replaces data row `row` (0-based, after the 1 header line) of the text.
std::string replaceRow(const std::string& text, int row, const std::string& replacement) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  int data_row = -1;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') ++data_row;
    out << (data_row == row && line[0] != '#' ? replacement : line) << "\n";
  }
  return out.str();
}

void expectRejected(const std::string& text, const std::string& name, const std::string& what,
                    std::optional<int> line) {
  try {
    parseRaceLine(text, name);
    FAIL() << "accepted a file that should fail with '" << what << "'";
  } catch (const RaceLineError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    if (line) {
      EXPECT_NE(std::string(e.what()).find("line " + std::to_string(*line)), std::string::npos)
          << e.what();
    }
  }
}

TEST(RaceLineFile, TumExportRoundTrips) {
  const LtoResult& lto = test::fsgLto();
  ASSERT_TRUE(lto.solved()) << lto.message;
  std::ostringstream out;
  writeTumRaceLine(out, lto);
  const RaceLine line = parseRaceLine(out.str(), "traj_race_cl.csv");
  ASSERT_EQ(line.size(), lto.points.size());  // the repeated last row is dropped
  for (std::size_t i = 0; i < line.size(); ++i) {
    const RaceLinePoint& p = lto.points[i];
    EXPECT_NEAR(line.s[i], p.s_line, 1e-6) << i;
    EXPECT_NEAR(line.x[i], p.x, 1e-6) << i;
    EXPECT_NEAR(line.y[i], p.y, 1e-6) << i;
    EXPECT_NEAR(angleDifference(line.psi[i], p.psi), 0.0, 1e-6) << i;
    EXPECT_NEAR(line.kappa[i], p.kappa, 1e-6) << i;
    EXPECT_NEAR(line.vx[i], p.vx, 1e-6) << i;
  }
  const RaceLine direct = raceLineFromResult(lto);
  EXPECT_NEAR(line.length_m, direct.length_m, 1e-6);
  EXPECT_NEAR(line.lap_time_s, lto.lap_time_s, 1e-4);  // the comment keeps 6 digits
  // The header says which model planned the line, and says it for either model.
  ASSERT_TRUE(line.model.has_value());
  EXPECT_EQ(*line.model, lto.model);
  LtoResult car = lto;
  car.model = ModelKind::Car;
  std::ostringstream car_out;
  writeTumRaceLine(car_out, car);
  EXPECT_NE(car_out.str().find("\n# model: car\n"), std::string::npos);
  EXPECT_EQ(parseRaceLine(car_out.str(), "traj_race_cl.csv").model, ModelKind::Car);
}

TEST(RaceLineFile, JsonExportRoundTripsExactly) {
  const LtoResult& lto = test::fsgLto();
  ASSERT_TRUE(lto.solved()) << lto.message;
  const RaceLine direct = raceLineFromResult(lto);
  // No ".json" name: the content alone identifies the format.
  const RaceLine line = parseRaceLine(raceLineToJson(lto).dump(1), "race_line");
  ASSERT_EQ(line.size(), direct.size());
  EXPECT_EQ(line.s, direct.s);
  EXPECT_EQ(line.x, direct.x);
  EXPECT_EQ(line.y, direct.y);
  EXPECT_EQ(line.psi, direct.psi);
  EXPECT_EQ(line.kappa, direct.kappa);
  EXPECT_EQ(line.vx, direct.vx);
  EXPECT_EQ(line.ax, direct.ax);
  EXPECT_DOUBLE_EQ(line.length_m, direct.length_m);
  EXPECT_DOUBLE_EQ(line.lap_time_s, lto.lap_time_s);
  EXPECT_EQ(line.model, lto.model);
}

// A file that records no model (older exports) has none; one that records another is refused.
TEST(RaceLineFile, ModelIsReadWhenRecordedAndCheckedWhenPresent) {
  const LtoResult& lto = test::fsgLto();
  ASSERT_TRUE(lto.solved()) << lto.message;
  nlohmann::json doc = raceLineToJson(lto);
  doc["model"] = "car";
  EXPECT_EQ(parseRaceLine(doc.dump(), "a.json").model, ModelKind::Car);
  doc.erase("model");
  EXPECT_FALSE(parseRaceLine(doc.dump(), "a.json").model.has_value());
  doc["model"] = "bicycle";
  expectRejected(doc.dump(), "a.json", "\"model\" must be \"car\" or \"paper\"", std::nullopt);
  doc["model"] = 3;
  expectRejected(doc.dump(), "a.json", "\"model\" must be", std::nullopt);
  std::ostringstream out;
  writeTumRaceLine(out, lto);
  std::string text = out.str();
  const std::string recorded = std::string("# model: ") + toString(lto.model) + "\n";
  ASSERT_NE(text.find(recorded), std::string::npos);
  text.erase(text.find(recorded), recorded.size());
  EXPECT_FALSE(parseRaceLine(text, "traj_race_cl.csv").model.has_value());
}

TEST(RaceLineFile, TumHeadingIsConvertedFromNorth) {
  const RaceLine line = parseRaceLine(tumCircle(40), "traj_race_cl.csv");
  ASSERT_EQ(line.size(), 40u);
  // At (20, 0) a counter-clockwise car heads north: atan2 heading pi/2.
  EXPECT_NEAR(line.psi[0], 0.5 * M_PI, 1e-9);
  EXPECT_NEAR(line.psi[10], M_PI, 1e-9);
  EXPECT_NEAR(line.length_m, 2.0 * M_PI * 20.0, 1e-9);
  EXPECT_NEAR(line.lap_time_s, line.length_m / 10.0, 1e-9);
}

TEST(RaceLineFile, AcceptsCommasCrlfAndNoRepeatedRow) {
  std::string text = tumCircle(40);
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c == ';' ? ',' : c;
  }
  const RaceLine line = parseRaceLine(crlf, "line.csv");
  EXPECT_EQ(line.size(), 40u);
  // Without the repeated row the closing segment is the chord back to the start.
  const std::string without_last = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  const RaceLine open = parseRaceLine(without_last, "line.csv");
  EXPECT_EQ(open.size(), 40u);
  const double step = 2.0 * M_PI / 40.0;
  EXPECT_NEAR(open.length_m, 20.0 * 39.0 * step + 2.0 * 20.0 * std::sin(0.5 * step), 1e-9);
}

TEST(RaceLineFile, BadTumFilesNameTheLine) {
  const std::string good = tumCircle(40);
  // Row 5 is on file line 7 (one header line, 1-based lines).
  expectRejected(replaceRow(good, 5, "6.28; nan; 1.0; 0.1; 0.05; 10.0; 0.0"), "a.csv", "x is NaN",
                 7);
  expectRejected(replaceRow(good, 5, "1.0; 20.0; 1.0; 0.1; 0.05; 10.0; 0.0"), "a.csv",
                 "does not increase", 7);
  expectRejected(replaceRow(good, 5, "15.7; 20.0; 1.0; 0.1; 0.05; 0.0; 0.0"), "a.csv", "vx = 0", 7);
  expectRejected(replaceRow(good, 5, "15.7; 20.0; 1.0; 0.1; 0.05; -3.0; 0.0"), "a.csv",
                 "must be > 0", 7);
  expectRejected(replaceRow(good, 5, "15.7; 20.0; 1.0; 0.1; 0.05"), "a.csv", "expected 7 fields",
                 7);
  expectRejected(replaceRow(good, 5, "15.7; 20.0; abc; 0.1; 0.05; 10.0; 0.0"), "a.csv",
                 "column 3 (y_m): 'abc' is not a number", 7);
  expectRejected(
      "# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\n"
      "0; 0; 0; 0; 0; 5; 0\n1; 0; 1; 0; 0; 5; 0\n",
      "a.csv", "at least 10", std::nullopt);
  expectRejected("s_m,n_m,mu_rad,vx_mps\n0,0,0,1\n", "a.csv", "--format tum", 1);
}

TEST(RaceLineFile, BadJsonFilesNameThePoint) {
  const LtoResult& lto = test::fsgLto();
  ASSERT_TRUE(lto.solved()) << lto.message;
  nlohmann::json doc = raceLineToJson(lto);
  nlohmann::json missing = doc;
  missing["points"][3].erase("vx");
  expectRejected(missing.dump(), "a.json", "point 3: field \"vx\" is missing", std::nullopt);
  nlohmann::json null_value = doc;
  null_value["points"][4]["x"] = nullptr;
  expectRejected(null_value.dump(), "a.json", "point 4: field \"x\" is null", std::nullopt);
  nlohmann::json slow = doc;
  slow["points"][7]["vx"] = -1.0;
  expectRejected(slow.dump(), "a.json", "point 7: vx = -1", std::nullopt);
  expectRejected("{\"points\": [1, 2", "a.json", "does not parse", std::nullopt);
  expectRejected("{\"lap_time_s\": 3}", "a.json", "\"points\" array", std::nullopt);
  try {
    parseRaceLine(slow.dump(), "a.json");
  } catch (const RaceLineError& e) {
    EXPECT_EQ(e.index(), 7);
  }
}

TEST(RaceLineFile, MissingFileIsAnError) {
  EXPECT_THROW(loadRaceLineFile("/nonexistent/race_line.csv"), RaceLineError);
}

}  // namespace
}  // namespace pitwall
