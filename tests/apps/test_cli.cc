// The alight binary end to end: the default flight, determinism of logs, one-line errors.
#include <catch2/catch.hpp>

#include "scenarios/scenario_file.h"
#include "tests/apps/cli_runner.h"

using namespace alight_test;

TEST_CASE("simulate flies the default demo and writes the log", "[apps]") {
  const fs::path log = Dir() / "demo.csv";
  const Result r = Run("simulate --vehicle paper-quad --commands " + kSource + "/examples/paper-quad-demo.csv --log " +
                       log.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("paper-quad") && Catch::Contains("log"));
  const std::string text = Slurp(log);
  CHECK(text.rfind("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,roll,pitch,yaw,p,q,r,rpm_1,", 0) == 0);
  CHECK(Lines(text) == 24001 + 1);  // header and one row a millisecond from t = 0 to 24 s
  CHECK_FALSE(fs::exists(log.string() + ".tmp"));
}

TEST_CASE("the same script gives a bit-identical log", "[apps]") {
  const std::string base =
      "simulate --vehicle t810-hexa --commands " + kSource + "/examples/paper-quad-demo.csv --quiet --log ";
  REQUIRE(Run(base + (Dir() / "a.csv").string()).code == 0);
  REQUIRE(Run(base + (Dir() / "b.csv").string()).code == 0);
  const std::string a = Slurp(Dir() / "a.csv");
  CHECK(a.size() > 100000);
  CHECK(a == Slurp(Dir() / "b.csv"));
}

TEST_CASE("a motor-speed script flies too, with --duration and --log-rate", "[apps]") {
  const fs::path cmds = Write("rpm.csv", "t,rpm_1,rpm_2,rpm_3,rpm_4\n0,4480,4480,4480,4480\n");
  const Result r = Run("simulate --vehicle paper-quad --commands " + cmds.string() +
                       " --duration 2 --log-rate 100 --log " + (Dir() / "rpm_log.csv").string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(Lines(Slurp(Dir() / "rpm_log.csv")) == 1 + 201);
}

TEST_CASE("bad inputs give one line naming the file and the rule, and a non-zero exit", "[apps]") {
  const fs::path vehicle = Write("bad.yaml",
                                 "name: bad\nframe: plus\nmass: 0.5\narm_length: 0.1\n"
                                 "inertia: [3.0e-4, 3.0e-4, -0.001]\nk_thrust: 6.11e-8\n"
                                 "k_moment: 1.5e-9\nmotor_gain: 20\nrpm_min: 1200\nrpm_max: 7800\n");
  const std::string demo = kSource + "/examples/paper-quad-demo.csv";
  Result r =
      Run("simulate --vehicle " + vehicle.string() + " --commands " + demo + " --log " + (Dir() / "x.csv").string());
  CHECK(r.code == 2);
  CHECK(r.err == "alight simulate: " + vehicle.string() + ":5: inertia[2] (-0.001) must be a finite value > 0\n");
  CHECK_FALSE(fs::exists(Dir() / "x.csv"));

  const fs::path cmds = Write("bad.csv", "t,rpm_1,rpm_2,rpm_3,rpm_4\n0,4480,4480,4480,4480\n1,4480,fast,4480,4480\n");
  r = Run("simulate --vehicle paper-quad --commands " + cmds.string() + " --log " + (Dir() / "x.csv").string());
  CHECK(r.code == 2);
  CHECK(r.err == "alight simulate: " + cmds.string() + ":3: rpm_2 (fast) must be a finite number\n");

  r = Run("simulate --vehicle paper-quad --log " + (Dir() / "x.csv").string());
  CHECK(r.code == 2);
  CHECK(Lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("--commands"));

  r = Run("frobnicate");
  CHECK(r.code == 2);
  CHECK(r.err == "alight: unknown command 'frobnicate' (see alight --help)\n");
}

TEST_CASE("every subcommand has --help", "[apps]") {
  for (const char* sub : {"simulate", "bench"}) {
    const Result r = Run(std::string(sub) + " --help");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("--"));
  }
}

TEST_CASE("scenario check and sample", "[apps][scenario]") {
  Result r = Run("scenario check " + kSource + "/scenarios/library/train_randomized.yaml --draws 4");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains(": ok (scenario 'train_randomized'"));
  r = Run("scenario sample " + kSource + "/scenarios/library/gusty_fixed_target.yaml --seed 9 --episode 2");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("episode: 2") && Catch::Contains("seed: 9") && !Catch::Contains("uniform"));
  const fs::path bad =
      Write("bad_scenario.yaml", "name: x\nuavs: [{vehicle: paper-quad}]\ncarrier: {type: pad}\ncamera: {rate: -5}\n");
  r = Run("scenario check " + bad.string());
  CHECK(r.code == 2);
  CHECK(r.err == "alight scenario: " + bad.string() + ":4: camera.rate (-5) must be in [1, 1000]\n");
}

TEST_CASE("a scenario episode is logged beside its concrete scenario, which re-runs it bit for bit",
          "[apps][scenario]") {
  const std::string scenario = kSource + "/scenarios/library/truck_severe_turbulence.yaml";
  const fs::path log = Dir() / "episode.csv";
  Result r = Run("simulate " + scenario + " --seed 4 --episode 1 --pilot hold --duration 3 --log " + log.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("truck_severe_turbulence") && Catch::Contains("uav 0"));
  const fs::path concrete = Dir() / "episode.scenario.yaml";
  REQUIRE(fs::exists(concrete));
  const std::string text = Slurp(log);
  CHECK_THAT(
      text.substr(0, text.find('\n')),
      Catch::EndsWith("rpm_cmd_4,wind_x,wind_y,wind_z,carrier_x,carrier_y,carrier_z,h_range,dx_px,dy_px,act_roll,"
                      "act_pitch,reward,uav"));
  // The concrete file alone reproduces the episode exactly.
  const fs::path again = Dir() / "again.csv";
  r = Run("simulate " + concrete.string() + " --pilot hold --duration 3 --log " + again.string());
  REQUIRE(r.code == 0);
  CHECK(Slurp(again) == text);
  // A pilot script flies it too; a motor-speed script is refused as a pilot.
  const fs::path script = Write("pilot.csv", "t,roll_deg,pitch_deg,yaw_deg,climb_rate\n0,0,5,0,-0.5\n1,0,-5,0,-0.5\n");
  r = Run("simulate " + scenario + " --pilot script:" + script.string() + " --duration 2 --quiet --log " +
          (Dir() / "s.csv").string());
  CHECK(r.code == 0);
  const fs::path rpm = Write("rpm_pilot.csv", "t,rpm_1,rpm_2,rpm_3,rpm_4\n0,1,1,1,1\n");
  r = Run("simulate " + scenario + " --pilot script:" + rpm.string() + " --log " + (Dir() / "s.csv").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("must be attitude-level"));
  r = Run("simulate " + scenario + " --pilot genius --log " + (Dir() / "s.csv").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::StartsWith("alight simulate: pilot (genius) must be one of: hold, follow ("));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

TEST_CASE("bench tracker --json is JSON (no NaN where a height has no fix), with the read limit", "[apps][render]") {
  const Result r = Run("bench tracker --views 1 --read-limit 4 --json");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("nan") == std::string::npos);
  CHECK_THAT(r.out, Catch::Contains("\"baseline_rms_px\": null"));  // the single marker is lost at 0.3 m
  CHECK_THAT(r.out, Catch::Contains("\"read_limit\"") && Catch::Contains("\"oracle_read_share\""));
  size_t rows = 0;
  for (size_t at = r.out.find("\"dictionary\""); at != std::string::npos; at = r.out.find("\"dictionary\"", at + 1))
    ++rows;
  CHECK(rows == 8);  // four dictionaries, two margins
}

TEST_CASE("tracker error reports a render log by depth and by side, and its bad options get one line", "[apps]") {
  const fs::path log = Write("tracker_log.csv",
                             "t,oracle_dx_px,oracle_dy_px,track_dx_px,track_dy_px,track_fix,oracle_fix,marker_side_px,"
                             "view_angle_deg,true_x_m,true_y_m,true_z_m,track_x_m,track_y_m,track_z_m\n"
                             "0.001,1,2,1.5,2,1,1,40,10,0.1,0.2,3.5,0.11,0.2,3.55\n"
                             "0.034,1,2,nan,nan,0,1,20,10,0.1,0.2,0.5,nan,nan,nan\n");
  Result r = Run("tracker error " + log.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("0.0-1.0") && Catch::Contains("3.0-4.0") && Catch::Contains("all"));
  r = Run("tracker error " + log.string() + " --band 2 --json");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"from_m\": 2, \"to_m\": 4, \"frames\": 1"));
  r = Run("tracker error " + log.string() + " --band 0");
  CHECK(r.code == 2);
  CHECK(r.err == "alight tracker: --band (0) must be a positive width\n");
  r = Run("tracker error " + log.string() + " --by side --band 5");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("side [px]") && Catch::Contains("20.0-25.0") && Catch::Contains("40.0-45.0"));
  r = Run("tracker fit " + log.string());
  CHECK(r.code == 2);
  CHECK(r.err == "alight tracker: --out FILE is required for fit\n");
  r = Run("tracker error " + log.string() + " --miss-only " + log.string());
  CHECK(r.code == 2);
  CHECK(r.err == "alight tracker: --miss-only is for tracker fit, not tracker error\n");
}

TEST_CASE("bench vision pairs the two cameras, lists the trials whose outcome differs and redraws the oracle",
          "[apps][render]") {
  const fs::path report = Dir() / "vision.json";
  const Result r =
      Run("bench vision " + kSource + "/scenarios/library/paper_fixed_target.yaml --pilot pid --episodes 2 " +
          "--threads 1 --null-draws 2 --report " + report.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("paper_fixed_target") && Catch::Contains("target: rendered success within 3"));
  // The oracle against itself under two other draws of its tracker error, each paired with the oracle.
  CHECK_THAT(r.out, Catch::Contains("the oracle against itself, 2 other draws") &&
                        Catch::Contains("trials that differ, all rows:"));
  const std::string json = Slurp(report);
  CHECK_THAT(json, Catch::Contains("\"trials\": 2") && Catch::Contains("\"differ\": ["));
  const size_t null = json.find("\"null\": [{\"gap\": ");
  REQUIRE(null != std::string::npos);
  CHECK(json.find("{\"gap\": ", json.find("}, ", null)) != std::string::npos);  // a second draw
  CHECK_THAT(json, Catch::Contains("\"null_mean_success\": 1.0000"));           // both land every trial
  // Each differing trial names its episode and how each camera's flight ended.
  const size_t key = json.find("\"differ\": [");
  REQUIRE(key != std::string::npos);
  const size_t differ = key + 11;
  if (json[differ] != ']') CHECK_THAT(json.substr(differ), Catch::StartsWith("{\"episode\": "));
  CHECK(json.find("nan") == std::string::npos);
}

TEST_CASE("tracker fit writes a model file that loads, whatever its made_by holds", "[apps]") {
  // Twelve frames of a 40 px marker at 3.5 m, 0.1-0.2 px off, the depth 2-5 cm off.
  std::string csv =
      "t,oracle_dx_px,oracle_dy_px,track_dx_px,track_dy_px,track_fix,oracle_fix,marker_side_px,"
      "view_angle_deg,true_x_m,true_y_m,true_z_m,track_x_m,track_y_m,track_z_m\n";
  for (int k = 0; k < 12; ++k) {
    const double e = (k % 2 ? 0.1 : -0.2), ez = (k % 3 ? 0.02 : -0.05);
    csv += std::to_string(0.033 * k) + "," + std::to_string(k) + ",2," + std::to_string(k + e) +
           ",2,1,1,40,10,0.1,0.2,3.5,0.1,0.2," + std::to_string(3.5 + ez) + "\n";
  }
  const fs::path log = Write("fit_log.csv", csv);
  const fs::path model = Dir() / "model.yaml";
  const std::string made_by(600, 'x');  // longer than any fixed buffer, with quotes and a backslash
  const Result r =
      Run("tracker fit " + log.string() + " --out " + model.string() + " --made-by '" + made_by + " \"q\" \\ end\tx'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("depth law"));
  const alight::engine::TrackerErrorModel m = alight::scenarios::LoadTrackerError(model.string());
  // The depth's error as a side's, e_z 40 / 3.5 over 8 of 0.02 and 4 of -0.05 (no pad_white: no clip
  // term): their mean, and their RMS about it.
  const double mean = (8 * 0.02 - 4 * 0.05) / 12.0, rms = std::sqrt((8 * 0.02 * 0.02 + 4 * 0.05 * 0.05) / 12.0);
  CHECK(m.depth_bias_px == Approx(mean * 40 / 3.5).epsilon(0.01));
  CHECK(m.depth_clip_px == 0.0);
  CHECK(m.depth_px == Approx(std::sqrt(rms * rms - mean * mean) * 40 / 3.5).epsilon(0.01));
  CHECK(m.miss_rate[3] == 0.0);
  CHECK_THAT(Slurp(model), Catch::Contains(made_by + " \\\"q\\\" \\\\ end\\x09x\""));  // a tab as \x09
}
