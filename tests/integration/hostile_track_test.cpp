// Issue 14 #2 and #3: small or mid-size uploads that made the server allocate gigabytes or burn
// a core for hours now get a 422 naming what is too large, or are processed in near-linear
// time; the server answers the next request either way.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

class HostileTrackTest : public ServerTest {
 protected:
  void SetUp() override { start(); }

  httplib::Result upload(const std::string& content, const std::string& filename,
                         const std::string& type = "text/csv") {
    return client().Post("/v1/tracks?filename=" + filename, content, type);
  }

  json rejected(const httplib::Result& r, const std::string& code) {
    EXPECT_TRUE(isProblem(r, 422, "track_rejected"));
    const auto health = client().Get("/healthz");
    EXPECT_TRUE(health && health->status == 200) << describe(health);
    const json p = r ? json::parse(r->body, nullptr, false) : json();
    EXPECT_EQ(p.value("code", ""), code) << p;
    return p;
  }
};

TEST_F(HostileTrackTest, PointsMicrometresApartAndOneFarAwayDoNotExhaustMemory) {
  // The finding's 350-byte file: nine points 3 µm apart, then (50, 50), then (0, 3e-6).
  std::string csv = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  char line[96];
  for (int i = 0; i < 9; ++i) {
    std::snprintf(line, sizeof line, "%.7f,0,1.0,1.0\n", 3e-6 * i);
    csv += line;
  }
  csv += "50,50,1.0,1.0\n0,0.000003,1.0,1.0\n";
  const auto r = upload(csv, "tiny.csv");
  ASSERT_TRUE(r) << describe(r);
  // Whatever the verdict on this odd loop, it is an answer, not a 500 or a dead server.
  EXPECT_TRUE(r->status == 201 || isProblem(r, 422, "track_rejected")) << describe(r);
  const auto health = client().Get("/healthz");
  EXPECT_TRUE(health && health->status == 200) << describe(health);
}

TEST_F(HostileTrackTest, ConeTrianglesOf100KmAreTooLong) {
  const std::string cones =
      "tag,x,y\nblue,0,0\nblue,100000,0\nblue,50000,86600\n"
      "yellow,-10,-10\nyellow,100010,-10\nyellow,50000,86620\n";
  const json p = rejected(upload(cones, "triangle.csv"), "too_long");
  EXPECT_NE(p["detail"].get<std::string>().find("at most 5000 m"), std::string::npos) << p;
}

TEST_F(HostileTrackTest, TooManyConesAreRefusedBeforeTheTour) {
  std::string cones = "tag,x,y\n";
  char line[96];
  for (int i = 0; i < 1500; ++i) {
    const double a = 2 * kPi * i / 1500;
    std::snprintf(line, sizeof line, "blue,%.3f,%.3f\nyellow,%.3f,%.3f\n", 100 * std::cos(a),
                  100 * std::sin(a), 104 * std::cos(a), 104 * std::sin(a));
    cones += line;
  }
  const json p = rejected(upload(cones, "many.csv"), "too_many_cones");
  EXPECT_NE(p["detail"].get<std::string>().find("1500 blue"), std::string::npos) << p;
}

TEST_F(HostileTrackTest, TooManyCentreLinePointsNameTheLimit) {
  const std::string csv = centerlineCsv(100001, [](int i, double& x, double& y) {
    const double a = 2 * kPi * i / 100001;
    x = 3000 * std::cos(a);
    y = 3000 * std::sin(a);
  });
  const json p = rejected(upload(csv, "dense.csv"), "too_many_points");
  EXPECT_NE(p["detail"].get<std::string>().find("100001 points; at most 100000"), std::string::npos)
      << p;
}

TEST_F(HostileTrackTest, CoordinatesFarFromTheOriginAreImplausibleUnits) {
  const std::string csv = centerlineCsv(40, [](int i, double& x, double& y) {
    const double a = 2 * kPi * i / 40;
    x = 3e7 + 30 * std::cos(a);
    y = 30 * std::sin(a);
  });
  const json p = rejected(upload(csv, "far.csv"), "implausible_units");
  EXPECT_EQ(p["line"], 2) << p;
}

TEST_F(HostileTrackTest, LargeMpccJsonIsProcessedNotPinned) {
  // About 20 000 points per line in 640 KB: brute-force closest points took O(n·m) = 8·10^8
  // segment tests; the grid makes it linear. A circle between two circles: a valid track.
  const int n = 20000;
  std::string x, y, xi, yi, xo, yo;
  char v[32];
  const auto add = [&](std::string& to, double value) {
    std::snprintf(v, sizeof v, "%s%.3f", to.empty() ? "" : ",", value);
    to += v;
  };
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    add(x, 500 * std::cos(a));
    add(y, 500 * std::sin(a));
    add(xi, 496 * std::cos(a));
    add(yi, 496 * std::sin(a));
    add(xo, 504 * std::cos(a));
    add(yo, 504 * std::sin(a));
  }
  const std::string doc = "{\"X\":[" + x + "],\"Y\":[" + y + "],\"X_i\":[" + xi + "],\"Y_i\":[" +
                          yi + "],\"X_o\":[" + xo + "],\"Y_o\":[" + yo + "]}";
  const auto r = upload(doc, "big.json", "application/json");
  ASSERT_TRUE(r) << describe(r);
  EXPECT_EQ(r->status, 201) << describe(r);
}

}  // namespace
}  // namespace pitwall::testing
