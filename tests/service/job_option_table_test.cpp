// The one option table: what the API validates, what GET /v1/job-options lists, what
// `pitwall submit` offers as flags and what docs/api.md shows are all made from it.
#include "api/job_option_table.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "api/problem.hpp"

namespace pitwall::api {
namespace {

using nlohmann::json;

TEST(JobOptionTable, DocsShowTheTableAsItIs) {
  std::ifstream in(std::string(PITWALL_SOURCE_DIR) + "/docs/api.md");
  std::stringstream docs;
  docs << in.rdbuf();
  const std::string table = jobOptionsMarkdown(WorkerBounds{});
  EXPECT_NE(docs.str().find(table), std::string::npos)
      << "docs/api.md \"Job options\" must hold the table as the code makes it:\n"
      << table;
}

TEST(JobOptionTable, EveryOptionIsAFieldWithItsDefaultAndAFlag) {
  const WorkerBounds bounds;
  for (const char* type : {"lto", "sim", "identify"}) {
    const json defaults = normalizeJobOptions(type, json::object(), bounds);
    const json fields = jobOptionFieldsJson(type, bounds);
    ASSERT_EQ(fields.size(), defaults.size()) << type;
    std::set<std::string> flags;
    for (const json& f : fields) {
      const std::string name = f.at("name");
      EXPECT_EQ(f.at("default"), defaults.at(name)) << name;
      // `pitwall submit` queues LTO and sim jobs only: an identify option has no flag.
      if (std::string(type) == "identify") {
        EXPECT_TRUE(f.at("cli_flag").is_null()) << name;
      } else {
        EXPECT_EQ(f.at("cli_flag").get<std::string>().substr(0, 2), "--") << name;
        EXPECT_TRUE(flags.insert(f.at("cli_flag")).second)
            << "two options share " << f.at("cli_flag");
      }
      EXPECT_FALSE(f.at("doc").get<std::string>().empty()) << name;
    }
  }
  // The sim's delay compensation follows its plant: the table's dependent default.
  EXPECT_EQ(normalizeJobOptions("sim", {{"plant", "model"}}, WorkerBounds{}).at("delay_steps"), 0);
  EXPECT_GT(normalizeJobOptions("sim", json::object(), WorkerBounds{}).at("delay_steps"), 0);
}

TEST(JobOptionTable, AValueOfTheWrongKindNamesTheOption) {
  for (const JobOption& o : jobOptionTable()) {
    // A string is wrong for every kind but a choice, and no choice is called this.
    json bad = {{o.name, o.kind == OptionKind::Choice ? json("no-such-choice") : json("x")}};
    try {
      normalizeJobOptions(o.job_type, bad, WorkerBounds{});
      ADD_FAILURE() << o.name << " took " << bad.dump();
    } catch (const ApiError& e) {
      EXPECT_EQ(e.status(), 400) << o.name;
      EXPECT_EQ(e.extra().value("field", ""), "options." + o.name) << o.name << ": " << e.what();
    }
  }
  // A limit that depends on the server: the CPU time past its job time limit.
  WorkerBounds short_jobs;
  short_jobs.job_time_limit_s = 60;
  EXPECT_THROW(normalizeJobOptions("lto", {{"max_cpu_time_s", 120.0}}, short_jobs), ApiError);
  EXPECT_EQ(normalizeJobOptions("lto", json::object(), short_jobs).at("max_cpu_time_s"), 60.0);
}

}  // namespace
}  // namespace pitwall::api
