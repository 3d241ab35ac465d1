// The `exitance` command line as users and scripts meet it: exit codes, error text naming
// file:line:col, nothing written on bad input, and the output files of SPEC.md.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
    const std::string c = write("range.toml", "name = \"x\"\n[[material]]\nname = \"m\"\nreflectance = 1.2\n");
    const Result r = exitance("solve " + c + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c + ":4:15: error: reflectance of material 'm' must be in [0, 1), got 1.2"),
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
    const Result r = exitance("check " + validation("v1_point_source.toml") +
                              " --set solver.texel_size=0.1");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("did you mean 'texel_size_m'?"), std::string::npos) << r.output;
}

TEST_F(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(exitance("").code, 2);
    EXPECT_EQ(exitance("frobnicate").code, 2);
    EXPECT_EQ(exitance("solve").code, 2);
    EXPECT_EQ(exitance("solve x.toml --quality best").code, 2);
}

// glvnd finds no EGL vendor when pointed at a file that does not exist: no context can be made.
constexpr const char* kNoEgl = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl.json ";

TEST_F(Cli, ForcedGlBackendThatCannotRunExitsOne) {
    const Result r = exitance("solve " + validation("v1_point_source.toml") + " --backend gl --out " +
                              (dir_ / "out").string(), kNoEgl);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("--backend gl: no headless OpenGL 4.5 context could be made"),
              std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
}

TEST_F(Cli, AutoBackendFallsBackToCpuAndSaysWhy) {
    const fs::path out = dir_ / "out";
    const Result r = exitance("solve " + validation("v1_point_source.toml") + " --quiet --out " +
                              out.string(), kNoEgl);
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

}  // namespace
