// Every closed track of the shared data set loads, builds and has the length and widths the
// data sources document (shared/data/SOURCES.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "solver/track/closed_polyline.hpp"
#include "solver/track/cone_loop.hpp"
#include "solver/track/cone_map.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_source.hpp"

namespace pitwall {
namespace {

const std::string kTracks = std::string(PITWALL_DATA_DIR) + "/tracks/";

struct CenterlineCase {
  std::string path;
  double polyline_length;  // closed polyline length from SOURCES.md [m]
  bool formula_student;
};

std::vector<CenterlineCase> centerlineCases() {
  const std::string tum = "tumftm_racetrack_database/tracks/";
  const std::string gro = "tumftm_global_racetrajectory_optimization/";
  const std::string epfl = "epfl_track_database/";
  // EPFL lengths: open polyline length plus the closing gap.
  return {
      {tum + "Austin.csv", 5507.5, false},
      {tum + "BrandsHatch.csv", 3904.5, false},
      {tum + "Budapest.csv", 4376.9, false},
      {tum + "Catalunya.csv", 4649.8, false},
      {tum + "Hockenheim.csv", 4569.2, false},
      {tum + "IMS.csv", 4022.3, false},
      {tum + "Melbourne.csv", 5298.7, false},
      {tum + "MexicoCity.csv", 4297.2, false},
      {tum + "Montreal.csv", 4357.5, false},
      {tum + "MoscowRaceway.csv", 4063.3, false},
      {tum + "Norisring.csv", 2295.8, false},
      {tum + "Nuerburgring.csv", 5144.1, false},
      {tum + "Oschersleben.csv", 3692.3, false},
      {tum + "Sakhir.csv", 5405.7, false},
      {tum + "SaoPaulo.csv", 4304.6, false},
      {tum + "Sepang.csv", 5537.4, false},
      {tum + "Shanghai.csv", 5445.2, false},
      {tum + "Silverstone.csv", 5886.8, false},
      {tum + "Sochi.csv", 5841.1, false},
      {tum + "Spielberg.csv", 4315.4, false},
      {tum + "YasMarina.csv", 5546.6, false},
      {tum + "Zandvoort.csv", 4316.5, false},
      {gro + "berlin_2018.csv", 2326.9, false},
      {gro + "modena_2019.csv", 1988.1, false},
      {gro + "handling_track.csv", 623.1, false},
      {gro + "rounded_rectangle.csv", 315.0, false},
      {epfl + "fsds_competition_1/fsds_competition_1_center_line.csv", 339.1 + 0.70, true},
      {epfl + "fsds_competition_2/fsds_competition_2_center_line.csv", 457.8 + 3.68, true},
      {epfl + "fsds_default/fsds_default_center_line.csv", 382.8 + 1.66, true},
      {epfl + "track_1/track_1_center_line.csv", 293.9 + 1.56, true},
      {epfl + "track_2/track_2_center_line.csv", 339.0 + 2.01, true},
      {epfl + "track_5/track_5_center_line.csv", 315.7 + 1.65, true},
      {epfl + "autoX_Vaudoise_Sponso/autoX_Vaudoise_Sponso_center_line.csv", 78.3, true},
      {epfl + "21_05_2023/21_05_2023_center_line.csv", 126.6, true},
      {"mpcc_liniger/fullsize_track.json", 2388.8 + 1.0, false},
  };
}

std::vector<std::string> coneCases() {
  const std::string epfl = "epfl_track_database/";
  return {"amz_fssim/FSG.yaml",
          "amz_fssim/thin.yaml",
          epfl + "fsds_competition_1/fsds_competition_1_cones.csv",
          epfl + "fsds_competition_2/fsds_competition_2_cones.csv",
          epfl + "fsds_default/fsds_default_cones.csv",
          epfl + "track_1/track_1_cones.csv",
          epfl + "track_2/track_2_cones.csv",
          epfl + "track_5/track_5_cones.csv",
          epfl + "autoX_Vaudoise_Sponso/autoX_Vaudoise_Sponso_cones.csv",
          epfl + "21_05_2023/21_05_2023_cones.csv",
          "eufs_sim_qut/small_track.csv",
          "eufs_sim_qut/FSDS_Training.csv",
          "fsds/track_droneport.csv"};
}

std::string readFile(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  EXPECT_NE(file, nullptr) << path;
  std::string content;
  char buffer[4096];
  std::size_t read = 0;
  while (file && (read = std::fread(buffer, 1, sizeof buffer, file)) > 0)
    content.append(buffer, read);
  if (file) std::fclose(file);
  return content;
}

// Perimeters of the two cone boundaries, ordered independently of the file order.
std::pair<double, double> conePerimeters(const std::string& path) {
  const std::string content = readFile(path);
  const ConeMap map = path.size() > 5 && path.substr(path.size() - 5) == ".yaml"
                          ? parseFssimYaml(content)
                          : parseConeCsv(content);
  const auto loopPerimeter = [](const std::vector<Cone>& cones) {
    std::vector<Eigen::Vector2d> positions;
    for (const Cone& cone : cones) positions.push_back(cone.position);
    Loop loop;
    for (std::size_t k : orderConeLoop(positions)) loop.push_back(positions[k]);
    return perimeter(loop);
  };
  const double left = loopPerimeter(map.left), right = loopPerimeter(map.right);
  return {std::min(left, right), std::max(left, right)};
}

void printRow(const std::string& name, const TrackSource& source, const Track& track) {
  std::printf("| %-60s | %-12s | %5zu | %8.1f | %6.2f | %6.2f | %7.4f | %4zu |\n", name.c_str(),
              toString(source.format).c_str(), source.points.size(), track.length(),
              track.minWidth(), track.maxWidth(), track.maxAbsCurvature(), track.clippedNodes());
}

TEST(TrackDataset, CenterlineFilesBuildWithDocumentedLength) {
  for (const CenterlineCase& c : centerlineCases()) {
    SCOPED_TRACE(c.path);
    const TrackSource source = loadTrackFile(kTracks + c.path);
    const Track track = Track::fromSource(source);
    printRow(c.path, source, track);
    // Smoothing cuts corners a little; the polyline cuts them too, so both lengths agree closely.
    EXPECT_NEAR(track.length(), c.polyline_length, 0.03 * c.polyline_length);
    if (c.formula_student) {
      EXPECT_GE(track.minWidth(), 2.5);
    }
  }
}

TEST(TrackDataset, ConeMapsBuildBetweenTheBoundaryPerimeters) {
  for (const std::string& path : coneCases()) {
    SCOPED_TRACE(path);
    const TrackSource source = loadTrackFile(kTracks + path);
    EXPECT_TRUE(source.from_cones);
    const Track track = Track::fromSource(source);
    printRow(path, source, track);
    const auto [inner, outer] = conePerimeters(kTracks + path);
    EXPECT_GT(track.length(), 0.98 * inner);
    EXPECT_LT(track.length(), 1.02 * outer);
    EXPECT_GE(track.minWidth(), 2.5);
    EXPECT_LT(track.maxWidth(), 8.0);
  }
}

TEST(TrackDataset, EpflConesAndCenterLineAgree) {
  const std::string epfl = kTracks + "epfl_track_database/";
  for (const char* name : {"fsds_competition_1", "fsds_competition_2", "fsds_default", "track_1",
                           "track_2", "track_5", "autoX_Vaudoise_Sponso", "21_05_2023"}) {
    SCOPED_TRACE(name);
    const std::string base = epfl + name + "/" + name;
    const Track from_line = Track::fromSource(loadTrackFile(base + "_center_line.csv"));
    const Track from_cones = Track::fromSource(loadTrackFile(base + "_cones.csv"));
    EXPECT_NEAR(from_cones.length(), from_line.length(), 0.05 * from_line.length());
    EXPECT_NEAR(from_cones.minWidth(), from_line.minWidth(), 0.5);
  }
}

TEST(TrackDataset, FsdsTrainingMatchesEpflDefault) {
  const Track eufs = Track::fromSource(loadTrackFile(kTracks + "eufs_sim_qut/FSDS_Training.csv"));
  const Track epfl = Track::fromSource(
      loadTrackFile(kTracks + "epfl_track_database/fsds_default/fsds_default_center_line.csv"));
  EXPECT_NEAR(eufs.length(), epfl.length(), 0.05 * epfl.length());
}

TEST(TrackDataset, ConeTracksRunWithBlueOnTheLeft) {
  // The lap must run so that the left cones are at +n: toCartesian(s, +w_left) is a left cone.
  for (const std::string& path :
       {std::string("amz_fssim/FSG.yaml"), std::string("fsds/track_droneport.csv")}) {
    SCOPED_TRACE(path);
    const std::string content = readFile(kTracks + path);
    const ConeMap map =
        path.substr(path.size() - 5) == ".yaml" ? parseFssimYaml(content) : parseConeCsv(content);
    const Track track = Track::fromSource(parseTrack(content, path));
    // A map without left cones would pass the count below: both maps have dozens.
    ASSERT_GE(map.left.size(), 20u);
    ASSERT_GE(map.right.size(), 20u);
    int left_side = 0;
    for (const Cone& cone : map.left) left_side += track.project(cone.position).n > 0.0 ? 1 : 0;
    EXPECT_EQ(left_side, static_cast<int>(map.left.size()));
  }
}

TEST(TrackDataset, OpenConeLayoutsAreRejected) {
  for (const char* name : {"acceleration.yaml", "skidpad.yaml"}) {
    SCOPED_TRACE(name);
    try {
      loadTrackFile(kTracks + "amz_fssim/" + name);
      ADD_FAILURE() << "accepted an open layout";
    } catch (const TrackError& e) {
      std::printf("%s -> %s\n", name, e.what());
      EXPECT_TRUE(e.code() == "not_closed" || e.code() == "cones_unpaired") << e.what();
    }
  }
}

}  // namespace
}  // namespace pitwall
