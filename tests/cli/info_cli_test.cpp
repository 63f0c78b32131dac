// Runs the real cagex binary ($CAGEX_BIN, set by ctest) on files the test
// writes, and checks exit codes, stdout and stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cagex/mesh/mesh_io.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CommandResult run_cagex(const std::string& args, const cagex::test::TempDir& dir) {
  const char* bin = std::getenv("CAGEX_BIN");
  if (!bin || !*bin) return {-1, "", "CAGEX_BIN is not set (run through ctest)"};
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = shell_quote(bin) + " " + args + " > " + shell_quote(out.string()) + " 2> " +
                          shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// A closed octahedron: genus 0, 6 vertices, 8 triangles.
const char* kOctahedron =
    "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
    "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";

TEST(CagexInfo, JsonReportOfAGoodFile) {
  cagex::test::TempDir dir("cagex-info");
  write_text(dir / "octahedron.obj", kOctahedron);
  const CommandResult r = run_cagex("info --json " + shell_quote((dir / "octahedron.obj").string()), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("num_vertices").get<int>(), 6);
  EXPECT_EQ(j.at("num_faces").get<int>(), 8);
  EXPECT_EQ(j.at("num_edges").get<int>(), 12);
  EXPECT_EQ(j.at("genus").get<int>(), 0);
  EXPECT_TRUE(j.at("closed").get<bool>());
  EXPECT_EQ(j.at("file").get<std::string>(), (dir / "octahedron.obj").string());
}

TEST(CagexInfo, TextReportAndSeveralFiles) {
  cagex::test::TempDir dir("cagex-info");
  write_text(dir / "a.obj", kOctahedron);
  cagex::write_mesh(dir / "b.ply", cagex::read_mesh(dir / "a.obj"), {true});
  const CommandResult text = run_cagex("info " + shell_quote((dir / "a.obj").string()), dir);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("genus               0"), std::string::npos) << text.out;
  const CommandResult both = run_cagex("info --json " + shell_quote((dir / "a.obj").string()) + " " +
                                 shell_quote((dir / "b.ply").string()),
                             dir);
  ASSERT_EQ(both.exit_code, 0) << both.err;
  const nlohmann::json j = nlohmann::json::parse(both.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].at("num_faces"), j[1].at("num_faces"));
  EXPECT_EQ(j[0].at("bbox_diagonal"), j[1].at("bbox_diagonal"));
}

TEST(CagexInfo, BadFileGivesOneLineAndNonZeroExit) {
  cagex::test::TempDir dir("cagex-info");
  const fs::path bad = dir / "broken.obj";
  write_text(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  for (const fs::path& p : {bad, dir / "missing.off"}) {
    const CommandResult r = run_cagex("info --json " + shell_quote(p.string()), dir);
    EXPECT_NE(r.exit_code, 0) << p;
    EXPECT_TRUE(r.out.empty()) << r.out;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "exactly one line: " << r.err;
    EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
  }
  const CommandResult r = run_cagex("info " + shell_quote(bad.string()), dir);
  EXPECT_NE(r.err.find("line 4: face 0 refers to vertex 7"), std::string::npos) << r.err;
}

}  // namespace
