// Interrupted runs and unwritable outputs (docs/format.md, "Interrupted runs"), with real
// signals sent to real processes: SIGINT and SIGTERM stop a solve within a second with exit
// 130 or 143 and write nothing; `batch --resume` after a `kill -9` of the batch completes the
// unfinished cases and nothing else; a full disk (RLIMIT_FSIZE) or an --out that cannot be a
// folder exits 1 with the path and the system's reason, and leaves no partial file.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A child running the exitance binary with `args`, its stdout and stderr into `log`;
/// `file_limit` > 0 caps the size of any file it writes (RLIMIT_FSIZE, with SIGXFSZ ignored so
/// that a write past it fails with EFBIG, as on a full disk).
pid_t start(const std::vector<std::string>& args, const fs::path& log, long file_limit = 0) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::FILE* out = std::freopen(log.c_str(), "w", stdout);
        if (out == nullptr) ::_exit(127);
        ::dup2(STDOUT_FILENO, STDERR_FILENO);
        if (file_limit > 0) {
            ::signal(SIGXFSZ, SIG_IGN);
            const rlimit lim{static_cast<rlim_t>(file_limit), static_cast<rlim_t>(file_limit)};
            ::setrlimit(RLIMIT_FSIZE, &lim);
        }
        std::vector<char*> argv;
        static const std::string exe = EXITANCE_BINARY;
        argv.push_back(const_cast<char*>(exe.c_str()));
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(exe.c_str(), argv.data());
        ::_exit(127);
    }
    return pid;
}

/// Its exit status (128 + signal where a signal ended it).
int finish(pid_t pid) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Whether a process whose command line holds `needle` is alive.
bool running(const std::string& needle) {
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::string cmd = read(e.path() / "cmdline");
        for (char& c : cmd) c = c == '\0' ? ' ' : c;
        if (cmd.find(needle) != std::string::npos &&
            read(e.path() / "stat").find(") Z") == std::string::npos) {
            return true;
        }
    }
    return false;
}

class Interrupt : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("exitance-interrupt-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
    const std::string office = std::string(EXITANCE_SOURCE_DIR) + "/cases/office/office.toml";
};

TEST_F(Interrupt, SigtermDuringASolveWritesWhatItHasMarkedInterrupted) {
    // Issue 30: a long solve stopped by SIGTERM keeps its shots as a complete result set.
    const fs::path out = dir_ / "partial";
    const fs::path log = dir_ / "log-partial";
    const pid_t pid = start({"solve", office, "--backend", "cpu", "--set", "solver.converge=1e-6",
                             "--out", out.string()},
                            log);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ASSERT_EQ(::waitpid(pid, nullptr, WNOHANG), 0) << "the solve ended before the signal";
    const auto t0 = Clock::now();
    ::kill(pid, SIGTERM);
    EXPECT_EQ(finish(pid), 128 + SIGTERM) << read(log);
    // Stops shooting at once; writing the office's set takes well under a second more.
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0) << read(log);
    EXPECT_NE(read(log).find("exitance: interrupted by SIGTERM during the solve; the results so "
                             "far are in " +
                             out.string()),
              std::string::npos)
        << read(log);
    const nlohmann::json j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j.value("status", ""), "interrupted");
    EXPECT_FALSE(j["solve"].value("converged", true));
    const double unshot = j["solve"].value("unshot_fraction", 0.0);
    EXPECT_GT(unshot, 1e-6);  // it stopped short of converge = 1e-6
    EXPECT_LT(unshot, 1.0);   // but after the direct light
    for (const char* f : {"patches.csv", "sensors.csv", "grid-workplane.csv", "report.html"}) {
        EXPECT_TRUE(fs::exists(out / f)) << f;
    }
    // The grid read finite, positive light: the luminaires had shot.
    const std::string grid = read(out / "grid-workplane.csv");
    EXPECT_GT(std::count(grid.begin(), grid.end(), '\n'), 200);
    EXPECT_FALSE(fs::exists(dir_ / "partial.partial"));
}

TEST_F(Interrupt, SigintAndSigtermWithNoPartialStopASolveWithinASecondAndWriteNothing) {
    for (const int sig : {SIGINT, SIGTERM}) {
        const fs::path out = dir_ / ("out-" + std::to_string(sig));
        const fs::path log = dir_ / ("log-" + std::to_string(sig));
        // The office to 1e-6 of its light: thousands of shots, far longer than the wait.
        const pid_t pid = start({"solve", office, "--backend", "cpu", "--set",
                                 "solver.converge=1e-6", "--no-partial", "--out", out.string()},
                                log);
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));
        ASSERT_EQ(::waitpid(pid, nullptr, WNOHANG), 0) << "the solve ended before the signal";
        const auto t0 = Clock::now();
        ::kill(pid, sig);
        const int code = finish(pid);
        const double took = std::chrono::duration<double>(Clock::now() - t0).count();
        EXPECT_EQ(code, 128 + sig) << read(log);
        EXPECT_LT(took, 1.0) << read(log);
        EXPECT_FALSE(fs::exists(out)) << "something was written";
        const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
        EXPECT_NE(read(log).find("exitance: interrupted by " + name +
                                 " during the solve; nothing was written"),
                  std::string::npos)
            << read(log);
    }
}

TEST_F(Interrupt, BatchResumeAfterKillNineCompletesTheUnfinishedCasesAndNothingElse) {
    // a: quick; b: the office to 1e-4, seconds; c: quick. One job, so they run a, b, c.
    const fs::path cases = dir_ / "cases";
    fs::create_directories(cases);
    const std::string v1 =
        read(std::string(EXITANCE_SOURCE_DIR) + "/cases/validation/v1_point_source.toml");
    std::ofstream(cases / "a.toml") << "name = \"a\"\n" << v1.substr(v1.find("\n[") + 1);
    std::ofstream(cases / "c.toml") << "name = \"c\"\n" << v1.substr(v1.find("\n[") + 1);
    std::string b = read(office);
    b = "name = \"b\"\n" + b.substr(b.find("\n[") + 1);
    // The office's files it names, beside it.
    for (const auto& e : fs::directory_iterator(fs::path(office).parent_path())) {
        if (e.path().extension() != ".toml") fs::copy(e.path(), cases / e.path().filename());
    }
    std::ofstream(cases / "b.toml") << b;
    const fs::path out = dir_ / "out";
    const std::vector<std::string> args = {
        "batch", cases.string(),         "--backend", "cpu",       "--jobs", "1",
        "--set", "solver.converge=1e-4", "--out",     out.string()};
    const pid_t batch = start(args, dir_ / "batch.log");
    // Wait until a is complete and b is under way.
    const auto t0 = Clock::now();
    while (!fs::exists(out / "a" / "summary.json") &&
           Clock::now() - t0 < std::chrono::seconds(60)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(fs::exists(out / "a" / "summary.json")) << read(dir_ / "batch.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_TRUE(running(cases.string() + "/b.toml")) << read(dir_ / "batch.log");
    ::kill(batch, SIGKILL);
    EXPECT_EQ(finish(batch), 128 + SIGKILL);
    // Its case stops too (it asked for SIGTERM at its parent's death) and writes what it has,
    // marked interrupted, which --resume does not take for a finished case.
    const auto t1 = Clock::now();
    while (running(cases.string() + "/b.toml") && Clock::now() - t1 < std::chrono::seconds(5)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t1).count(), 1.5);
    if (fs::exists(out / "b" / "summary.json")) {
        EXPECT_NE(read(out / "b" / "summary.json").find("\"status\": \"interrupted\""),
                  std::string::npos);
    }
    EXPECT_FALSE(fs::exists(out / "c"));
    const auto a_time = fs::last_write_time(out / "a" / "summary.json");

    std::vector<std::string> resume = args;
    resume.push_back("--resume");
    EXPECT_EQ(finish(start(resume, dir_ / "resume.log")), 0) << read(dir_ / "resume.log");
    // a was kept as it was; b and c ran.
    EXPECT_EQ(fs::last_write_time(out / "a" / "summary.json"), a_time);
    EXPECT_TRUE(fs::exists(out / "b" / "summary.json")) << read(dir_ / "resume.log");
    EXPECT_TRUE(fs::exists(out / "c" / "summary.json")) << read(dir_ / "resume.log");
    const std::string csv = read(out / "batch.csv");
    EXPECT_NE(csv.find("a,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("skipped"), std::string::npos) << csv;
}

/// The first line of a log.
std::string first_line(const fs::path& log) {
    const std::string s = read(log);
    return s.substr(0, s.find('\n'));
}

/// Every path under a folder, with no temporary left among them.
std::vector<fs::path> listing(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

TEST_F(Interrupt, AFullDiskExitsOneWithThePathAndTheReasonAndLeavesNothing) {
    const std::string v1 = std::string(EXITANCE_SOURCE_DIR) + "/cases/office/office.toml";
    const std::vector<std::string> draft = {"--backend", "cpu", "--quality", "draft", "--quiet"};
    const auto solve = [&](const fs::path& out, long limit) {
        std::vector<std::string> args = {"solve", v1, "--out", out.string()};
        args.insert(args.end(), draft.begin(), draft.end());
        return finish(start(args, dir_ / "log", limit));
    };
    // A 64 kB file limit: patches.csv cannot be written (EFBIG, as a full disk gives ENOSPC).
    const fs::path out = dir_ / "out";
    EXPECT_EQ(solve(out, 64 * 1024), 1) << read(dir_ / "log");
    EXPECT_EQ(first_line(dir_ / "log"), "exitance: error: cannot write " +
                                            (out / "patches.csv").string() + ": File too large");
    EXPECT_FALSE(fs::exists(out)) << "the folder it made stays";

    // Into a folder holding an earlier complete report: the new set is written beside it and
    // fails, so the earlier report stays whole, file for file and byte for byte, and nothing
    // of this run stays beside it (issue 30: never a mix of two runs).
    const fs::path again = dir_ / "again";
    ASSERT_EQ(solve(again, 0), 0) << read(dir_ / "log");
    const std::vector<fs::path> earlier = listing(again);
    const std::string summary = read(again / "summary.json");
    EXPECT_EQ(solve(again, 64 * 1024), 1) << read(dir_ / "log");
    EXPECT_EQ(first_line(dir_ / "log"), "exitance: error: cannot write " +
                                            (again / "patches.csv").string() + ": File too large");
    EXPECT_EQ(listing(again), earlier);
    EXPECT_EQ(read(again / "summary.json"), summary);
    EXPECT_FALSE(fs::exists(dir_ / "again.partial"));
    EXPECT_FALSE(fs::exists(dir_ / "again.old"));

    // A file of the user's, or of another command (`exitance reference`), beside a result
    // set stays through a rewrite; the earlier set's own files are replaced whole.
    std::ofstream(again / "notes.txt") << "keep";
    ASSERT_EQ(solve(again, 0), 0) << read(dir_ / "log");
    EXPECT_EQ(read(again / "notes.txt"), "keep");
    EXPECT_TRUE(fs::exists(again / "summary.json"));

    // An --out below a file: the folder cannot be made.
    std::ofstream(dir_ / "file") << "x";
    EXPECT_EQ(solve(dir_ / "file" / "out", 0), 1);
    EXPECT_EQ(first_line(dir_ / "log"), "exitance: error: cannot make the output folder " +
                                            (dir_ / "file" / "out").string() + ": Not a directory");

    // A real full disk where this machine lets us mount one: a 64 kB tmpfs.
    const fs::path mnt = dir_ / "tmpfs";
    fs::create_directories(mnt);
    const std::string mount = "mount -t tmpfs -o size=64k tmpfs " + mnt.string() + " 2>/dev/null";
    if (std::system(mount.c_str()) != 0) {
        // Not root, or a container that forbids it: the file-size limit above stands for it.
        std::printf("no tmpfs could be mounted here: the full disk was the 64 kB file limit\n");
        return;
    }
    EXPECT_EQ(solve(mnt / "out", 0), 1);
    EXPECT_EQ(first_line(dir_ / "log"), "exitance: error: cannot write " +
                                            (mnt / "out" / "patches.csv").string() +
                                            ": No space left on device");
    EXPECT_TRUE(fs::is_empty(mnt));
    EXPECT_EQ(std::system(("umount " + mnt.string()).c_str()), 0);
}

}  // namespace
