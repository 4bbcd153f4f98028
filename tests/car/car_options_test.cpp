#include "clients/car/car_options.hpp"

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

using Args = std::vector<std::string>;

TEST(CarOptions, Defaults) {
  const CarOptions o = parseCarOptions({"--track", "t.yaml", "--raceline", "r.csv"});
  EXPECT_EQ(o.track, "t.yaml");
  EXPECT_EQ(o.raceline, "r.csv");
  EXPECT_TRUE(o.vehicle.empty());
  EXPECT_EQ(o.reference, "raceline");
  EXPECT_EQ(o.horizon, 40);
  EXPECT_TRUE(o.terminal);
  EXPECT_EQ(o.settings, "car");
  EXPECT_EQ(o.model, "car");
  EXPECT_DOUBLE_EQ(o.grip_scale, 1.0);
  EXPECT_TRUE(o.grip_observer.empty());  // the model's default
  EXPECT_DOUBLE_EQ(o.stale_ms, 100.0);
  EXPECT_TRUE(o.replay.empty());
  EXPECT_EQ(o.stats_every, 0);
  EXPECT_EQ(o.realtime_priority, 0);
  EXPECT_EQ(o.cpu, -1);
}

TEST(CarOptions, Everything) {
  const CarOptions o = parseCarOptions({"--track",   "t",        "--raceline",    "r",
                                        "--vehicle", "v.json",   "--reference",   "centerline",
                                        "--horizon", "80",       "--no-terminal", "--settings",
                                        "paper",     "--model",  "car",           "--stale-ms",
                                        "62.5",      "--replay", "log.ndjson",    "--stats-every",
                                        "400"});
  EXPECT_EQ(o.vehicle, "v.json");
  EXPECT_EQ(o.reference, "centerline");
  EXPECT_EQ(o.horizon, 80);
  EXPECT_FALSE(o.terminal);
  EXPECT_EQ(o.settings, "paper");
  EXPECT_EQ(o.model, "car");
  EXPECT_DOUBLE_EQ(o.stale_ms, 62.5);
  EXPECT_EQ(o.replay, "log.ndjson");
  EXPECT_EQ(o.stats_every, 400);
  const CarOptions rt =
      parseCarOptions({"--track", "t", "--raceline", "r", "--realtime", "80", "--cpu", "3"});
  EXPECT_EQ(rt.realtime_priority, 80);
  EXPECT_EQ(rt.cpu, 3);
  const CarOptions grip = parseCarOptions(
      {"--track", "t", "--raceline", "r", "--grip-scale", "0.9", "--no-grip-observer"});
  EXPECT_DOUBLE_EQ(grip.grip_scale, 0.9);
  EXPECT_EQ(grip.grip_observer, "off");
  EXPECT_EQ(parseCarOptions({"--track", "t", "--raceline", "r", "--grip-observer"}).grip_observer,
            "on");
}

TEST(CarOptions, Refusals) {
  const Args base = {"--track", "t", "--raceline", "r"};
  const auto with = [&](Args extra) {
    Args a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  EXPECT_THROW(parseCarOptions({"--raceline", "r"}), UsageError);
  EXPECT_THROW(parseCarOptions({"--track", "t"}), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--horizon", "0"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--horizon", "4x"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--horizon"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--stale-ms", "-1"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--stale-ms", "nan"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--reference", "middle"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--stats-every", "-3"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--udp"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--settings", "full"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--settings"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--model", "full"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--model"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--realtime", "0"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--realtime", "100"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--realtime"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--cpu", "-1"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--cpu", "two"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--grip-scale", "0"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--grip-scale", "1.6"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--grip-scale", "nan"})), UsageError);
  EXPECT_THROW(parseCarOptions(with({"--grip-observer", "--no-grip-observer"})), UsageError);
  EXPECT_TRUE(parseCarOptions({"--help"}).help);
}

}  // namespace
}  // namespace pitwall::car
