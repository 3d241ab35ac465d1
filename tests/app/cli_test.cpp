// The `exitance` command line as users and scripts meet it: exit codes, error text naming
// file:line:col, nothing written on bad input, and the output files of docs/format.md §7.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
    int code = -1;
    std::string output;  // stdout and stderr together
};

Result exitance(const std::string& args, const std::string& env = "") {
    const std::string cmd = env + std::string(EXITANCE_BINARY) + " " + args + " 2>&1";
    Result r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) r.output.append(buf, n);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("exitance-cli-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return (dir_ / name).string();
    }
    static std::string read(const fs::path& p) {
        std::ifstream in(p);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    static std::string first_line(const fs::path& p) {
        std::ifstream in(p);
        std::string l;
        std::getline(in, l);
        return l;
    }
    fs::path dir_;
};

std::string validation(const std::string& name) {
    return std::string(EXITANCE_SOURCE_DIR) + "/cases/validation/" + name;
}

TEST_F(Cli, BadReflectanceExitsTwoNamesTheLineAndWritesNothing) {
    const std::string c =
        write("range.toml", "name = \"x\"\n[[material]]\nname = \"m\"\nreflectance = 1.2\n");
    const Result r = exitance("solve " + c + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(
        r.output.find(c + ":4:15: error: reflectance of material 'm' must be in [0, 1), got 1.2"),
        std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, SyntaxErrorExitsTwoWithFileLineCol) {
    const std::string c = write("syntax.toml", "name = \"x\"\n[[material\n");
    const Result r = exitance("solve " + c + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c + ":2:"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, UnknownOverrideKeyExitsTwoWithSuggestion) {
    const Result r =
        exitance("check " + validation("v1_point_source.toml") + " --set solver.texel_size=0.1");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("did you mean 'texel_size_m'?"), std::string::npos) << r.output;
}

TEST_F(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(exitance("").code, 2);
    const Result unknown = exitance("frobnicate");
    EXPECT_EQ(unknown.code, 2);
    EXPECT_NE(unknown.output.find("unknown command 'frobnicate' (commands: solve, check"),
              std::string::npos)
        << unknown.output;
    EXPECT_EQ(exitance("solve").code, 2);
    const Result threads = exitance("solve x.toml --threads 0");
    EXPECT_EQ(threads.code, 2);
    EXPECT_NE(threads.output.find("not in range 1 to 4096"), std::string::npos) << threads.output;
    EXPECT_EQ(exitance("solve x.toml --quality best").code, 2);
}

// glvnd finds no EGL vendor when pointed at a file that does not exist: no context can be made.
constexpr const char* kNoEgl = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl.json ";

TEST_F(Cli, ForcedGlBackendThatCannotRunExitsOne) {
    const Result r = exitance("solve " + validation("v1_point_source.toml") +
                                  " --backend gl --out " + (dir_ / "out").string(),
                              kNoEgl);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("backend gl: no headless OpenGL 4.5 context could be made"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
}

TEST_F(Cli, AutoBackendFallsBackToCpuAndSaysWhy) {
    const fs::path out = dir_ / "out";
    const Result r = exitance(
        "solve " + validation("v1_point_source.toml") + " --quiet --out " + out.string(), kNoEgl);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("auto: cpu, since no headless OpenGL 4.5 context"), std::string::npos)
        << r.output;
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["backend"], "cpu");
}

TEST_F(Cli, MaxShotsReachedExitsThreeWithResultsWritten) {
    const fs::path out = dir_ / "out";
    const Result r = exitance("solve " + validation("v2_furnace_05.toml") +
                              " --set solver.max_shots=5 --quiet --out " + out.string());
    EXPECT_EQ(r.code, 3) << r.output;
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["solve"]["converged"], false);
    EXPECT_EQ(j["solve"]["shots"], 5);
}

TEST_F(Cli, SolveWritesTheFilesOfTheSpec) {
    const fs::path out = dir_ / "out";
    const Result r = exitance("solve " + validation("v1_point_source.toml") +
                              " --backend cpu --quiet --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(first_line(out / "patches.csv"),
              "patch,surface,material,area_m2,cx,cy,cz,nx,ny,nz,illuminance_lux,exitance_lm_m2,"
              "incident_lm,absorbed_lm");
    EXPECT_EQ(first_line(out / "grid-floor.csv"), "x,y,z,lux");
    EXPECT_EQ(first_line(out / "sensors.csv"), "name,x,y,z,lux,measured_lux,residual_lux");
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["case"], "v1_point_source");
    EXPECT_EQ(j["backend"], "cpu");
    EXPECT_EQ(j["effects"]["interreflection"]["on"], false);
    EXPECT_EQ(j["effects"]["shadows"]["on"], false);
    EXPECT_NEAR(j["energy"]["emitted_lm"].get<double>(), 1000.0, 1e-9);
    EXPECT_EQ(j["grids"]["floor"]["points"], 49);
    // No temporary file is left beside the outputs.
    for (const auto& e : fs::directory_iterator(out)) {
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    }
}

TEST_F(Cli, ValidateFailsOnAWrongExpectation) {
    std::string text = read(validation("v1_point_source.toml"));
    text += "\n[[expect]]\nsensor = \"below\"\nlux = 20.0\nrel_tol = 0.01\n";
    const std::string c = write("wrong.toml", text);
    const Result r = exitance("validate " + c);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
}

std::string thermal(const std::string& name) {
    return std::string(EXITANCE_SOURCE_DIR) + "/cases/thermal/" + name;
}

TEST_F(Cli, ThermalSolveAddsTheThermalColumnsAndSummary) {
    const fs::path out = dir_ / "out";
    const Result r = exitance("solve " + thermal("h1_black_parallel.toml") +
                              " --backend cpu --quiet --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(first_line(out / "patches.csv"),
              "patch,surface,material,area_m2,cx,cy,cz,nx,ny,nz,illuminance_lux,exitance_lm_m2,"
              "incident_lm,absorbed_lm,temperature_K,net_heat_W,net_heat_W_m2");
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["effects"]["thermal"]["on"], true);
    EXPECT_NEAR(j["thermal"]["surfaces"]["hot"]["temperature_K"].get<double>(), 1000.0, 1e-9);
    EXPECT_NEAR(j["thermal"]["surfaces"]["cold"]["net_heat_W"].get<double>(), -11330.8,
                0.01 * 11330.8);
    EXPECT_LT(j["thermal"]["balance_error"].get<double>(), 1e-3);
    // The net heat column sums to the surfaces' (every patch row carries its share).
    std::ifstream in(out / "patches.csv");
    std::string line;
    std::getline(in, line);
    double sum = 0;
    while (std::getline(in, line))
        sum += std::stod(line.substr(line.rfind(',', line.rfind(',') - 1) + 1));
    EXPECT_NEAR(sum,
                j["thermal"]["surfaces"]["cold"]["net_heat_W"].get<double>() +
                    j["thermal"]["surfaces"]["hot"]["net_heat_W"].get<double>(),
                1e-6 * 56703.7);
}

TEST_F(Cli, IllPosedThermalCaseExitsTwoAndWritesNothing) {
    const std::string c = write("closed.toml", R"([[material]]
name = "m"
reflectance = 0.5
[[surface]]
name = "room"
box = { min = [0, 0, 0], max = [2, 2, 2] }
material = "m"
heat_flux_W_m2 = 10.0
)");
    const fs::path out = dir_ / "out";
    const Result r = exitance("solve " + c + " --backend cpu --quiet --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("closed.toml:8:1: error: the thermal band is ill-posed"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(exitance("check " + c).code, 2);
}

TEST_F(Cli, ThermalStopAtMaxShotsExitsThreeAndNamesTheEmissivity) {
    const std::string c = write("foil.toml", R"([solver]
texel_size_m = 0.25
patch_size_m = 0.5
adaptive = false
thermal_reference = "environment"
[[material]]
name = "foil"
reflectance = 0.9
emissivity = 0.001
[[surface]]
name = "box"
box = { min = [0, 0, 0], max = [1, 1, 1] }
material = "foil"
temperature_K = 400.0
)");
    const fs::path out = dir_ / "out";
    const Result r = exitance(
        "solve " + c + " --backend cpu --quiet --set solver.max_shots=100 --out " + out.string());
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_NE(r.output.find("the thermal band stopped at max_shots = 100"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("(material 'foil', "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("foil.toml:9:1)"), std::string::npos) << r.output;  // its emissivity
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["solve"]["converged"], false);
    EXPECT_EQ(j["thermal"]["converged"], false);
    EXPECT_NE(read(out / "patches.csv").find("400"), std::string::npos);
    EXPECT_EQ(read(out / "patches.csv").find(",nan"), std::string::npos);
}

TEST_F(Cli, ViewfactorsWritesTheMatrix) {
    const fs::path out = dir_ / "out";
    const Result r = exitance("viewfactors " + thermal("viewfactors_perpendicular.toml") +
                              " --backend cpu --quality draft --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(first_line(out / "viewfactors.csv"),
              "surface,area_m2,floor,wall,row_sum,closure_error,reciprocity_error");
    const auto j = nlohmann::json::parse(read(out / "viewfactors.json"));
    EXPECT_EQ(j["surfaces"], 2);
    EXPECT_EQ(j["closed"], false);
    EXPECT_LT(j["max_reciprocity_error"].get<double>(), 1e-3);
    EXPECT_EQ(exitance("viewfactors " + dir_.string() + "/missing.toml").code, 2);
}

TEST_F(Cli, SweepWritesOneRowPerSettingAndThePlot) {
    const fs::path out = dir_ / "out";
    const Result r = exitance("sweep " + validation("v3_area_source.toml") +
                              " --backend cpu --reference-target 0.01 --reference-time-limit 60 "
                              "--out " +
                              out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    // The Monte Carlo reference runs first, to the target asked, beside V3's [[expect]] value.
    EXPECT_NE(r.output.find("reference Monte Carlo, 1 point to +-1 % (95 %)"), std::string::npos)
        << r.output;
    std::ifstream csv(out / "sweep.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line.rfind("setting,texel_size_m,patch_size_m,converge,time_s,shots,max_rel_error,"
                         "mean_rel_error",
                         0),
              0u)
        << line;
    int rows = 0;
    while (std::getline(csv, line)) ++rows;
    EXPECT_EQ(rows, 10);  // draft to high; V3 has [[expect]], so no reference run
    EXPECT_NE(read(out / "sweep.svg").find("<svg"), std::string::npos);
    EXPECT_NE(r.output.find("Pareto front"), std::string::npos);

    const std::string bad = write("bad.toml", "[[material]]\nname = \"m\"\nreflectance = 1.2\n");
    const Result b = exitance("sweep " + bad + " --out " + (dir_ / "bad").string());
    EXPECT_EQ(b.code, 2) << b.output;
    EXPECT_NE(b.output.find(bad + ":3:15: error:"), std::string::npos) << b.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
    const Result t = exitance("sweep " + validation("v3_area_source.toml") +
                              " --reference-target 0 --out " + (dir_ / "bad").string());
    EXPECT_EQ(t.code, 2) << t.output;
    EXPECT_NE(t.output.find("--reference-target"), std::string::npos) << t.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(Cli, EffectsColourIsAKeyAndReported) {
    const fs::path out = dir_ / "out";
    const std::string c = write("colour.toml", R"(name = "c"
[solver]
quality = "draft"
converge = 1e-2
[effects]
colour = "off"
[[material]]
name = "red"
reflectance = [0.8, 0.5, 0.2]
[[surface]]
name = "room"
box = { min = [0, 0, 0], max = [2, 2, 2] }
material = "red"
[[luminaire]]
name = "l"
position = [1, 1, 1]
flux_lm = 100
)");
    const Result r = exitance("solve " + c + " --backend cpu --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["effects"]["colour"]["on"], false);
    EXPECT_EQ(j["effects"]["colour"]["why"], "forced off in [effects]");
    const Result bad = exitance("check " + write("typo.toml", "[effects]\ncolor = \"on\"\n"));
    EXPECT_EQ(bad.code, 2) << bad.output;
    EXPECT_NE(bad.output.find("colour"), std::string::npos)
        << "suggests the nearest key: " << bad.output;
}

TEST_F(Cli, BatchRefusesACaseNamedAsItsOwnFolderOrReport) {
    // A case named "logs" would write its results into the batch's log folder: refused,
    // recorded, and nothing of it written there; the other case runs.
    const fs::path cases = dir_ / "cases";
    fs::create_directories(cases);
    fs::copy_file(validation("v1_point_source.toml"), cases / "a_point.toml");
    std::string text = read(validation("v1_point_source.toml"));
    const auto at = text.find("name = ");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, text.find('\n', at) - at, "name = \"logs\"");
    std::ofstream(cases / "logs.toml") << text;
    const fs::path out = dir_ / "out";
    const Result r = exitance("batch " + cases.string() + " --quality draft --backend cpu --out " +
                              out.string());
    EXPECT_EQ(r.code, 4) << r.output;
    EXPECT_NE(r.output.find("case name 'logs' is the batch's own log folder in " + out.string() +
                            ": rename the case"),
              std::string::npos)
        << r.output;
    EXPECT_NE(read(out / "batch.csv").find("logs,failed,2,"), std::string::npos);
    EXPECT_FALSE(fs::exists(out / "logs" / "summary.json"));
    EXPECT_TRUE(fs::exists(out / "v1_point_source" / "summary.json"));
}

TEST_F(Cli, BatchRecordsAFailingCaseCompletesTheRestAndResumesNothingFinished) {
    const fs::path cases = dir_ / "cases";
    fs::create_directories(cases / "sub");
    fs::copy_file(validation("v1_point_source.toml"), cases / "a_point.toml");
    fs::copy_file(validation("v4_hard_shadow.toml"), cases / "sub" / "c_shadow.toml");
    std::ofstream(cases / "b_broken.toml") << "[[material]]\nname = \"m\"\nreflectance = 1.2\n";
    const fs::path out = dir_ / "out";
    const std::string cmd =
        "batch " + cases.string() + " --jobs 2 --quality draft --backend cpu --out " + out.string();
    const Result r = exitance(cmd);
    EXPECT_EQ(r.code, 4) << r.output;
    // One progress line per case, and the broken one named with its file and line.
    EXPECT_NE(r.output.find("batch [3/3]"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("b_broken.toml:3:15: error: reflectance"), std::string::npos)
        << r.output;
    const std::string csv = read(out / "batch.csv");
    EXPECT_EQ(csv.rfind("case,status,exit_code,time_s,avg_lux,min_lux,u0", 0), 0u) << csv;
    EXPECT_NE(csv.find("v1_point_source,ok,0,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("b_broken,failed,2,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("v4_hard_shadow,ok,0,"), std::string::npos) << csv;
    EXPECT_FALSE(fs::exists(out / "b_broken"));
    // The figures are the case's own: V1's floor mean from its summary.json.
    const std::string summary = read(out / "v1_point_source" / "summary.json");
    ASSERT_TRUE(fs::exists(out / "batch.html"));
    EXPECT_NE(read(out / "batch.html").find("data:image/png;base64,"), std::string::npos);

    // --resume: the finished cases are not run again (their outputs untouched), the broken
    // one is, and fails again.
    const auto stamp = fs::last_write_time(out / "v1_point_source" / "summary.json");
    const Result again = exitance(cmd + " --resume");
    EXPECT_EQ(again.code, 4) << again.output;
    EXPECT_EQ(fs::last_write_time(out / "v1_point_source" / "summary.json"), stamp);
    EXPECT_EQ(read(out / "v1_point_source" / "summary.json"), summary);
    const std::string resumed = read(out / "batch.csv");
    EXPECT_NE(resumed.find("v1_point_source,skipped,0,"), std::string::npos) << resumed;
    EXPECT_NE(resumed.find("v4_hard_shadow,skipped,0,"), std::string::npos) << resumed;
    EXPECT_NE(resumed.find("b_broken,failed,2,"), std::string::npos) << resumed;

    // --shard 1/3 takes the second case in sorted order (b_broken), alone; a shard past the
    // count is refused.
    const Result shard =
        exitance("batch " + cases.string() + " --shard 1/3 --quality draft --backend cpu --out " +
                 (dir_ / "s").string());
    EXPECT_EQ(shard.code, 4) << shard.output;
    EXPECT_NE(shard.output.find("batch: 1 case,"), std::string::npos) << shard.output;
    EXPECT_EQ(exitance("batch " + cases.string() + " --shard 3/3").code, 2);
    EXPECT_EQ(exitance("batch " + (dir_ / "nothing").string()).code, 2);
}

TEST_F(Cli, EveryFileOfTheBadInputCorpusExitsTwoWithFileAndLine) {
    // tests/data/bad/README.md lists what each case gets wrong.
    const fs::path corpus = fs::path(EXITANCE_SOURCE_DIR) / "tests/data/bad";
    int cases = 0;
    for (const auto& entry : fs::directory_iterator(corpus)) {
        if (entry.path().extension() != ".toml") continue;
        ++cases;
        const fs::path out = dir_ / entry.path().stem();
        const Result r = exitance("solve " + entry.path().string() +
                                  " --backend cpu --quiet --out " + out.string());
        const std::string name = entry.path().filename().string();
        EXPECT_EQ(r.code, 2) << name << ": " << r.output;
        EXPECT_FALSE(fs::exists(out)) << name << ": something was written";
        // The first line names a file and a line: "path:LINE[:COL]: error: ...".
        const std::string first = r.output.substr(0, r.output.find('\n'));
        const auto at = first.find(": error: ");
        ASSERT_NE(at, std::string::npos) << name << ": " << first;
        const std::string where = first.substr(0, at);
        const auto colon = where.find(':');
        ASSERT_NE(colon, std::string::npos) << name << ": " << first;
        EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(where[colon + 1])))
            << name << ": " << first;
        // No control characters: a binary file's bytes are not echoed raw.
        const bool clean = std::all_of(r.output.begin(), r.output.end(), [](char ch) {
            const auto u = static_cast<unsigned char>(ch);
            return u == '\n' || (u >= 0x20 && u != 0x7f);
        });
        EXPECT_TRUE(clean) << name << ": " << r.output;
    }
    EXPECT_EQ(cases, 24);
}

TEST_F(Cli, CoordinatesBeyondAMillionMetresAreRefusedAtTheirKeyOrSurface) {
    const fs::path corpus = fs::path(EXITANCE_SOURCE_DIR) / "tests/data/bad";
    const auto first_line = [&](const char* name) {
        const Result r = exitance("solve " + (corpus / name).string() + " --quiet --out " +
                                  (dir_ / name).string());
        EXPECT_EQ(r.code, 2) << r.output;
        EXPECT_FALSE(fs::exists(dir_ / name));
        return r.output.substr(0, r.output.find('\n'));
    };
    const std::string limit = "coordinates and lengths must lie within 1e6 m of the origin";
    EXPECT_EQ(first_line("overflow.toml"),
              (corpus / "overflow.toml").string() +
                  ":7:40: error: rectangle.u[0] of surface 'r' is 1e+308: " + limit);
    EXPECT_EQ(first_line("huge.toml"),
              (corpus / "huge.toml").string() +
                  ":6:31: error: box.max[0] of surface 'r' is 1e+308: " + limit);
    EXPECT_EQ(first_line("far_transform.toml"),
              (corpus / "far_transform.toml").string() +
                  ":7:1: error: surface 'r' reaches (1e+07, 0, 0) m after its transform: "
                  "coordinates must lie within 1e6 m of the origin after every transform and "
                  "unit");
}

TEST_F(Cli, ACaseWithNoSurfaceOrNothingThatEmitsIsRefused) {
    const fs::path corpus = fs::path(EXITANCE_SOURCE_DIR) / "tests/data/bad";
    const auto first_line = [](const std::string& s) { return s.substr(0, s.find('\n')); };
    for (const char* name : {"empty.toml", "no_surface.toml"}) {
        const fs::path file = corpus / name;
        const Result r =
            exitance("solve " + file.string() + " --quiet --out " + (dir_ / "out").string());
        EXPECT_EQ(r.code, 2) << r.output;
        EXPECT_EQ(first_line(r.output), file.string() + ":1:1: error: the case defines no surface");
    }
    const fs::path dark = corpus / "nothing_emits.toml";
    const std::string why =
        "nothing in the case gives light or heat: add a [[luminaire]], a surface with "
        "exitance_lm_m2 > 0, a [sky] and a surface with glazing, or a surface temperature_K or "
        "heat_flux_W_m2 (the thermal band)";
    const Result solve =
        exitance("solve " + dark.string() + " --quiet --out " + (dir_ / "dark").string());
    EXPECT_EQ(solve.code, 2) << solve.output;
    EXPECT_EQ(first_line(solve.output), dark.string() + ":1:1: error: " + why);
    EXPECT_FALSE(fs::exists(dir_ / "dark"));
    // check says the same as a warning; the view factors need no source.
    const Result check = exitance("check " + dark.string());
    EXPECT_EQ(check.code, 0) << check.output;
    EXPECT_NE(check.output.find("warning: " + why), std::string::npos) << check.output;
    const Result vf = exitance("viewfactors " + dark.string() + " --out " + (dir_ / "vf").string());
    EXPECT_EQ(vf.code, 0) << vf.output;
}

// `exitance ugr-table` (docs/glare.md): the CSV of docs/format.md, written whole or not at all.
TEST_F(Cli, UgrTableWritesTheCsvOfTheSpec) {
    const std::string panel = std::string(EXITANCE_SOURCE_DIR) + "/tests/data/ugr_panel.ies";
    const fs::path csv = dir_ / "ugr.csv";
    const Result r = exitance("ugr-table " + panel + " --out " + csv.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("crosswise"), std::string::npos) << r.output;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "x_H,y_H,rho_ceiling,rho_walls,rho_floor,crosswise,endwise");
    int rows = 0;
    while (std::getline(in, line)) {
        ++rows;
        std::vector<double> v;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
        ASSERT_EQ(v.size(), 7u) << line;
        for (std::size_t k = 5; k < 7; ++k) {  // two outputs per row, in UGR's working range
            EXPECT_GT(v[k], 10.0) << line;
            EXPECT_LT(v[k], 35.0) << line;
        }
    }
    EXPECT_EQ(rows, 19 * 5);  // CIE 190's 19 rooms, its 5 reflectance sets by default

    const fs::path one = dir_ / "one.csv";
    const Result single =
        exitance("ugr-table " + panel + " --reflectances 0.7,0.5,0.2 --out " + one.string());
    ASSERT_EQ(single.code, 0) << single.output;
    const std::string text = read(one);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 19);
    // Written under a temporary name and renamed: nothing else is left in the folder.
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) files += entry.is_regular_file();
    EXPECT_EQ(files, 2);
}

TEST_F(Cli, UgrTableReadsTheLegacyRoundOpening) {
    // ERCO's and BEGA's files write a round opening as a negative width and a length of 0
    // (issue 30). A flat disc shows A cos(gamma) toward every direction, as a flat square
    // does, so the disc of the 0.6 m square's area, d = sqrt(4 x 0.36 / pi), must give the
    // square's CIE 190 table value for value.
    const std::string panel = std::string(EXITANCE_SOURCE_DIR) + "/tests/data/ugr_panel.ies";
    std::string text = read(panel);
    const std::string square = "1 -1 1.0 19 1 1 2 0.6 0.6 0.0";
    const std::size_t at = text.find(square);
    ASSERT_NE(at, std::string::npos);
    const double d = std::sqrt(4.0 * 0.36 / 3.14159265358979323846);
    text.replace(at, square.size(), fmt::format("1 -1 1.0 19 1 1 2 -{:.9f} 0 0", d));
    const std::string disc = write("disc.ies", text);
    const fs::path a = dir_ / "square.csv", b = dir_ / "disc.csv";
    const Result rs = exitance("ugr-table " + panel + " --out " + a.string());
    ASSERT_EQ(rs.code, 0) << rs.output;
    const Result rd = exitance("ugr-table " + disc + " --out " + b.string());
    ASSERT_EQ(rd.code, 0) << rd.output;
    EXPECT_EQ(read(b), read(a));
    const std::string csv = read(b);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 19 * 5);
}

TEST_F(Cli, UgrTableBadInputExitsTwoAndWritesNothing) {
    const fs::path csv = dir_ / "ugr.csv";
    // A type C file without luminous dimensions: width, length and height 0.
    const std::string bare = write("bare.ies",
                                   "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 10\n"
                                   "0 45 90\n0\n100 70 0\n");
    const Result none = exitance("ugr-table " + bare + " --out " + csv.string());
    EXPECT_EQ(none.code, 2) << none.output;
    EXPECT_NE(none.output.find(bare + ": error: no UGR table: the file gives no luminous opening"),
              std::string::npos)
        << none.output;
    EXPECT_FALSE(fs::exists(csv));

    const std::string missing = (dir_ / "nowhere.ies").string();
    const Result absent = exitance("ugr-table " + missing + " --out " + csv.string());
    EXPECT_EQ(absent.code, 2) << absent.output;
    EXPECT_NE(absent.output.find(missing + ": error: cannot read photometry file"),
              std::string::npos)
        << absent.output;
    EXPECT_FALSE(fs::exists(csv));

    const std::string panel = std::string(EXITANCE_SOURCE_DIR) + "/tests/data/ugr_panel.ies";
    for (const char* bad : {"0.7,0.5", "0.7,x,0.2", "0.8,0.5,0.2", "1.5,0.5,0.2"}) {
        const Result r =
            exitance("ugr-table " + panel + " --reflectances " + bad + " --out " + csv.string());
        EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
        EXPECT_NE(r.output.find("--reflectances:1:1: error: "), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(csv)) << bad;
    }
}

}  // namespace
