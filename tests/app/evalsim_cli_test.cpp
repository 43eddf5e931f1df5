// lineloc eval / simulate end to end: outputs and exit codes.
#include "lineloc/core/dataset.h"
#include "lineloc/core/io.h"

#include "run_lineloc.h"
#include "test_support.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <utility>

namespace lineloc::app {
namespace {

using lineloc::testing::DataDir;

// Exit code and stdout + stderr of `lineloc ARGS`.
std::pair<int, std::string> Lineloc(const std::string& args) {
  const lineloc::testing::CommandRun run = lineloc::testing::RunLineloc(args);
  return {run.exit_code, run.output};
}

TEST(EvalSimCli, SimulateThenEvalThePriorOnRealData) {
  LINELOC_REQUIRE_DATA();
  const auto euroc = DataDir() / "euroc";
  const auto out = lineloc::testing::TempDir("evalsim_cli") / "v102";
  auto [code, text] = Lineloc("simulate --gt " + (euroc / "V1_02_medium/groundtruth.csv").string() +
                              " --map " + (euroc / "V1_room/line_3d.txt").string() + " --camera " +
                              (euroc / "cam0_sensor.yaml").string() + " --bias " +
                              (euroc / "V1_02_medium/sensor_original.yaml").string() +
                              " --duration-s 20 --seed 3 --out " + out.string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("occlusion is not modelled"), std::string::npos) << text;
  core::Dataset dataset;
  ASSERT_TRUE(core::LoadDataset(out, &dataset).ok());
  EXPECT_EQ(dataset.frames.size(), 401u);
  const std::string json = (out / "eval.json").string();
  std::tie(code, text) = Lineloc("eval --est " + (out / "prior.tum").string() + " --gt " +
                                 (out / "groundtruth.tum").string() + " --rpe 5 --json " + json);
  EXPECT_EQ(code, 0) << text;
  EXPECT_NE(text.find("translation (m)"), std::string::npos) << text;
  // The protocol through the commands: track from the synthetic PnP pairs, score without alignment.
  const std::string tracked = (out / "tracked.tum").string();
  std::tie(code, text) = Lineloc(
      "track --dataset " + out.string() + " --map " + (euroc / "V1_room/line_3d.txt").string() +
      " --init pnp:" + (out / "pnp_pairs.json").string() + " --out " + tracked);
  ASSERT_EQ(code, 0) << text;
  std::tie(code, text) = Lineloc("eval --est " + tracked + " --gt " +
                                 (out / "groundtruth.tum").string() + " --rpe 5 --json " + json);
  EXPECT_EQ(code, 0) << text;
  std::string json_text;
  ASSERT_TRUE(core::ReadFileToString(json, &json_text).ok());
  const nlohmann::json result = nlohmann::json::parse(json_text);
  EXPECT_EQ(result["matched_poses"].get<int>(), 401);
  EXPECT_LT(result["ate_rmse_m"].get<double>(), 0.05) << text;
  EXPECT_FALSE(result["frame_mismatch"].get<bool>());
  // The map-frame ground truth scored against the raw Vicon-frame one: a frame mismatch.
  std::tie(code, text) = Lineloc("eval --est " + (out / "groundtruth.tum").string() + " --gt " +
                                 (euroc / "V1_02_medium/groundtruth.csv").string());
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("another frame"), std::string::npos) << text;
  std::tie(code, text) = Lineloc("eval --est " + (out / "groundtruth.tum").string() + " --gt " +
                                 (euroc / "V1_02_medium/groundtruth.csv").string() + " --bias " +
                                 (euroc / "V1_02_medium/sensor_original.yaml").string());
  EXPECT_EQ(code, 0) << text;
}

TEST(EvalSimCli, BadInputExitsWithTwo) {
  LINELOC_REQUIRE_DATA();
  const auto euroc = DataDir() / "euroc";
  const std::string v102 = (euroc / "V1_02_medium/groundtruth.csv").string();
  const std::string v201 = (euroc / "V2_01_easy/groundtruth.csv").string();
  auto [code, text] = Lineloc("eval --est " + v102 + " --gt " + v201);
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("do not overlap in time"), std::string::npos) << text;
  const auto dir = lineloc::testing::TempDir("evalsim_cli_bad");
  const auto unsorted =
      lineloc::testing::WriteFile(dir, "unsorted.tum", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  std::tie(code, text) = Lineloc("eval --est " + unsorted.string() + " --gt " + v102);
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("unsorted.tum:2"), std::string::npos) << text;
  std::tie(code, text) = Lineloc("eval --est " + v102 + " --gt " + v102 + " --align sim4");
  EXPECT_EQ(code, 2);
  std::tie(code, text) =
      Lineloc("simulate --gt " + v102 + " --map " + unsorted.string() + " --camera " +
              (euroc / "cam0_sensor.yaml").string() + " --out " + (dir / "x").string());
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("unsorted.tum:1"), std::string::npos) << text;
  std::tie(code, text) =
      Lineloc("simulate --gt " + v102 + " --map " + (euroc / "V1_room/line_3d.txt").string() +
              " --camera " + (euroc / "cam0_sensor.yaml").string() +
              " --observation-probability 1.5 --out " + (dir / "x").string());
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("observation_probability"), std::string::npos) << text;
}

}  // namespace
}  // namespace lineloc::app
