// report.html as a user opens it: in headless Chromium (Debian's chromium, installed by
// scripts/setup.sh), the page of cases/office must load with no console message, every image
// must decode, and it must show the figures summary.json holds. A fit run adds its section.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

int run(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* chromium() {
    for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
        if (::access(c, X_OK) == 0) return c;
    }
    return nullptr;
}

struct Page {
    std::string dom;      ///< the DOM after load
    std::string console;  ///< every console line Chromium logged
};

/// Opens a copy of `html` with a probe appended that, once the page has loaded, writes the
/// number of images and of broken ones (not decoded, or zero width) into the body.
Page open_in_chromium(const fs::path& html, const fs::path& dir) {
    std::string text = read(html);
    const std::string probe =
        "<script>window.addEventListener('load', () => { const im = [...document.images];"
        " document.body.setAttribute('data-probe', 'images=' + im.length + ' broken=' +"
        " im.filter(i => !(i.complete && i.naturalWidth > 0)).length); });</script>";
    text.insert(text.rfind("</body>"), probe);
    const fs::path probed = dir / "probed.html";
    std::ofstream(probed) << text;
    const fs::path dom = dir / "dom.html", log = dir / "chromium.log";
    const std::string cmd = fmt::format(
        "HOME={} timeout 120 {} --headless=new --no-sandbox --disable-gpu --no-first-run "
        "--enable-logging=stderr --v=0 --virtual-time-budget=10000 --dump-dom file://{} > {} 2> {}",
        dir.string(), chromium(), probed.string(), dom.string(), log.string());
    EXPECT_EQ(run(cmd), 0) << read(log);
    Page p{read(dom), {}};
    std::istringstream lines(read(log));
    for (std::string l; std::getline(lines, l);) {
        if (l.find("CONSOLE") != std::string::npos) p.console += l + "\n";
    }
    return p;
}

class ReportHtml : public ::testing::Test {
protected:
    void SetUp() override {
        if (!chromium()) GTEST_SKIP() << "no chromium: scripts/setup.sh installs Debian's chromium";
        dir_ = fs::temp_directory_path() /
               ("exitance-report-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!dir_.empty()) fs::remove_all(dir_);
    }
    fs::path dir_;
};

TEST_F(ReportHtml, TheOfficeReportLoadsInChromiumWithItsImagesAndFigures) {
    const fs::path out = dir_ / "office";
    ASSERT_EQ(run(fmt::format("{} solve {}/cases/office/office.toml --quality draft --backend cpu "
                              "--quiet --out {} > /dev/null",
                              EXITANCE_BINARY, EXITANCE_SOURCE_DIR, out.string())),
              0);
    const Page page = open_in_chromium(out / "report.html", dir_);
    EXPECT_TRUE(page.console.empty()) << page.console;
    // One false-colour map per grid and two images per view (views/<name>.png and
    // views/<name>-luminance.png), every one decoded.
    const nlohmann::json summary = nlohmann::json::parse(read(out / "summary.json"));
    const std::size_t grids = summary["grids"].size();
    std::size_t views = 0;
    for (const auto& e : fs::directory_iterator(out / "views"))
        views += e.path().extension() == ".png" ? 1 : 0;
    ASSERT_GT(grids, 0u);
    ASSERT_EQ(views, 4u);  // cases/office has two [[view]]s
    EXPECT_NE(page.dom.find(fmt::format("data-probe=\"images={} broken=0\"", grids + views)),
              std::string::npos)
        << page.dom.substr(0, 400);
    for (const char* id :
         {"summary", "effects", "energy", "surfaces", "grids", "views", "sensors"}) {
        EXPECT_NE(page.dom.find(fmt::format("id=\"{}\"", id)), std::string::npos) << id;
    }
    // The figures are summary.json's: the workplane's Em and U0, and the balance error.
    const auto& g = summary["grids"]["workplane"];
    EXPECT_NE(page.dom.find(fmt::format("<td>{:.1f}</td>", g["avg_lux"].get<double>())),
              std::string::npos);
    EXPECT_NE(page.dom.find(fmt::format("<td>{:.2f}</td>", g["u0"].get<double>())),
              std::string::npos);
    EXPECT_NE(page.dom.find(
                  fmt::format("<td>{:.2g}</td>", summary["energy"]["balance_error"].get<double>())),
              std::string::npos);
    // The office is closed (the probe leaves out the floor under its cabinet, which sees only
    // the cabinet's backs): nothing escapes, and what the shots' elements miss is the
    // discretisation's (at draft +21 lm of 18 029), shown on the page.
    const double escaped = summary["energy"]["escaped_lm"].get<double>();
    const double d = summary["energy"]["discretisation_lm"].get<double>();
    EXPECT_EQ(escaped, 0.0);
    EXPECT_NE(d, 0.0);
    EXPECT_LT(std::abs(d), 2e-3 * summary["energy"]["emitted_lm"].get<double>());
    EXPECT_NE(page.dom.find(fmt::format("<td>{:.6g} lm</td>", d)), std::string::npos);
    // Self-contained: nothing is fetched from anywhere.
    const std::string html = read(out / "report.html");
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
    EXPECT_EQ(html.find("href=\"http"), std::string::npos);
}

TEST_F(ReportHtml, AFitRunAddsItsReflectancesAndResiduals) {
    const fs::path out = dir_ / "fit";
    ASSERT_EQ(run(fmt::format("{0} fit {1}/cases/office/office_fit.toml --measurements "
                              "{1}/cases/office/measurements.csv --quality draft --backend cpu "
                              "--quiet --out {2} > /dev/null",
                              EXITANCE_BINARY, EXITANCE_SOURCE_DIR, out.string())),
              0);
    const Page page = open_in_chromium(out / "report.html", dir_);
    EXPECT_TRUE(page.console.empty()) << page.console;
    EXPECT_NE(page.dom.find("id=\"fit\""), std::string::npos);
    // One residual row per reading of fit.json, with its fitted value from the final solve.
    const nlohmann::json fit = nlohmann::json::parse(read(out / "fit.json"));
    for (const auto& s : fit["sensors"]) {
        const double after = s["fitted_lux"].get<double>(),
                     measured = s["measured_lux"].get<double>();
        EXPECT_NE(page.dom.find(
                      fmt::format("<td>{:.1f}</td><td>{:.1f}</td></tr>", after, after - measured)),
                  std::string::npos)
            << s.dump();
    }
    for (const auto& [name, m] : fit["materials"].items()) {
        EXPECT_NE(page.dom.find(fmt::format("<td class=\"l\">{}</td>", name)), std::string::npos)
            << name;
    }
}

}  // namespace
