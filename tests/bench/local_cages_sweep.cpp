// Issue 15: local cages (local_cages.h) against the global cage on the
// Sumner pairs horse -> camel (poses 01..05, raw error) and cat -> lion
// (01..04, raw and with the mean offset removed, as the lion poses pin one
// vertex), with the default refinement and Eq. 5 after the transfer.
//
//   local_cages_sweep [--quick] [--kinds mvc,gc] [--parts 3,4,6,8] [--blends 0.015,0.03,0.06,0.1]
//                     [--margins 1] [--anchors 0] [--poses N]
//
// (--margins: fit.local_margin, --anchors: fit.local_anchor; one value each
// by default, the default's, and then the settings are named parts / blend;
// with more, parts / blend / margin / anchor.)
// For MVC and GC, every pose runs the default pipeline (run_pipeline with a
// StudyCache: the alignment, cage and coordinates are shared) with the
// global cage and with local cages for every fit.local_parts of the grid.
// The number of parts is then chosen by leave one pose out (lowest mean
// error on the pair's other poses, scored on the held-out pose).
// Not a test: its figures go into BENCHMARKS.md ("Local cages (issue 15)").
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bench_data.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/study.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Cell {
  double T1_raw = 0, T1_offset = 0, raw = 0, offset = 0, wall = 0, cpu = 0, local_s = 0;
  int inverted_T1 = 0, inverted_op = 0, caged = 0, parts = 0;
  std::string sizes;
};

}  // namespace

std::vector<double> list_of(const char* s) {
  std::vector<double> out;
  for (const char* p = s; *p;) {
    char* end = nullptr;
    out.push_back(std::strtod(p, &end));
    if (end == p) break;
    p = *end == ',' ? end + 1 : end;
  }
  return out;
}

int main(int argc, char** argv) {
  std::vector<double> parts_list{3, 4, 6, 8}, blends{0.015, 0.03, 0.06, 0.1}, anchors{cagex::LocalCageOptions{}.anchor},
      margins{cagex::LocalCageOptions{}.margin};
  std::vector<cagex::CoordinateKind> kinds{cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green};
  int max_poses = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--quick") parts_list = {6}, blends = {0.05}, max_poses = 1;
    else if (a == "--parts") parts_list = list_of(v), ++i;
    else if (a == "--blends") blends = list_of(v), ++i;
    else if (a == "--anchors") anchors = list_of(v), ++i;
    else if (a == "--margins") margins = list_of(v), ++i;
    else if (a == "--poses") max_poses = std::atoi(v), ++i;
    else if (a == "--kinds") {
      kinds.clear();
      if (std::strstr(v, "mvc")) kinds.push_back(cagex::CoordinateKind::MeanValue);
      if (std::strstr(v, "gc")) kinds.push_back(cagex::CoordinateKind::Green);
      ++i;
    } else {
      std::fprintf(stderr, "local_cages_sweep: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const fs::path dir = sumner_dir("local_cages_sweep");
  if (dir.empty()) return 2;
  struct PairDef {
    const char *src, *tgt;
    int poses;
    bool offset;
  };
  const std::vector<PairDef> pairs = {{"horse", "camel", std::min(5, max_poses), false},
                                      {"cat", "lion", std::min(4, max_poses), true}};
  // Grid: parts 0 = the global cage; else (fit.local_parts, fit.local_blend,
  // fit.local_margin, fit.local_anchor).
  struct Setting {
    int parts;
    double blend, margin, anchor;
  };
  std::vector<Setting> grid{{0, 0, 0, 0}};
  for (double parts : parts_list)
    for (double blend : blends)
      for (double margin : margins)
        for (double anchor : anchors) grid.push_back({static_cast<int>(parts), blend, margin, anchor});
  auto name = [&](std::size_t g) {
    char b[64];
    if (grid[g].parts == 0) return std::string("global");
    if (anchors.size() == 1 && margins.size() == 1) std::snprintf(b, sizeof b, "%d/%g", grid[g].parts, grid[g].blend);
    else
      std::snprintf(b, sizeof b, "%d/%g/%g/%g", grid[g].parts, grid[g].blend, grid[g].margin, grid[g].anchor);
    return std::string(b);
  };
  const int nk = static_cast<int>(kinds.size());
  struct PoseRow {
    std::string pair;
    int index;
    bool offset;
    std::vector<Cell> cells[2];  // per kind, per grid entry
  };
  std::vector<PoseRow> rows;
  std::printf("| coords | pair | pose | parts / blend | T1 raw (offset removed) | T_op raw | T_op offset removed | inverted T1 / T_op | parts / caged | part sizes (source) | local s | run wall s | run CPU s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const PairDef& pd : pairs) {
    const cagex::SurfaceMesh S0 = cagex::read_mesh(dir / pd.src / (std::string(pd.src) + "-reference.obj"));
    const cagex::SurfaceMesh T0 = cagex::read_mesh(dir / pd.tgt / (std::string(pd.tgt) + "-reference.obj"));
    for (int k = 1; k <= pd.poses; ++k) {
      char nn[16];
      std::snprintf(nn, sizeof nn, "-%02d.obj", k);
      PoseRow row{std::string(pd.src) + "->" + pd.tgt, k, pd.offset, {}};
      cagex::PipelineInputs in;
      in.s0 = S0;
      in.s1 = cagex::read_mesh(dir / pd.src / (std::string(pd.src) + nn));
      in.t0 = {T0};
      in.references = {cagex::read_mesh(dir / pd.tgt / (std::string(pd.tgt) + nn))};
      for (int m = 0; m < nk; ++m) {
        cagex::StudyCache cache;
        for (std::size_t g = 0; g < grid.size(); ++g) {
          cagex::PipelineParams params;
          params.coords = kinds[m];
          params.interpolation.frames = 0;
          params.local_cages.enabled = grid[g].parts > 0;
          if (grid[g].parts > 0) {
            params.local_cages.parts = grid[g].parts;
            params.local_cages.blend = grid[g].blend;
            params.local_cages.margin = grid[g].margin;
            params.local_cages.anchor = grid[g].anchor;
          }
          const auto t = Clock::now();
          const std::clock_t c0 = std::clock();
          const cagex::PipelineResult r = cagex::run_pipeline(in, params, cache);
          Cell c;
          c.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
          c.wall = since(t);
          const cagex::TargetResult& tr = r.targets[0];
          c.T1_raw = tr.error->rms;
          c.T1_offset = tr.error->rms_offset_removed;
          c.raw = tr.error_optimized->rms;
          c.offset = tr.error_optimized->rms_offset_removed;
          c.inverted_T1 = tr.check.inverted_faces;
          c.inverted_op = tr.T_op_inverted_faces;
          for (const auto& [stage, s] : r.stage_seconds)
            if (stage == "local_cages") c.local_s = s;
          if (tr.local) {
            c.parts = static_cast<int>(tr.local_cages.parts.size());
            c.caged = tr.local_cages.caged_parts;
            for (const auto& p : tr.local_cages.parts) {
              char b[96];
              if (p.caged)
                std::snprintf(b, sizeof b, "%s%d* (%.4f->%.4f)", c.sizes.empty() ? "" : " ", p.source_vertices,
                              p.global_residual_relative, p.local_residual_relative);
              else
                std::snprintf(b, sizeof b, "%s%d", c.sizes.empty() ? "" : " ", p.source_vertices);
              c.sizes += b;
            }
          }
          std::printf("| %s | %s | %02d | %s | %.4f (%.4f) | %.4f | %.4f | %d / %d | %d / %d | %s | %.2f | %.2f | %.2f |\n",
                      cagex::to_string(kinds[m]), row.pair.c_str(), k, name(g).c_str(), c.T1_raw, c.T1_offset, c.raw, c.offset, c.inverted_T1,
                      c.inverted_op, c.parts, c.caged, c.sizes.c_str(), c.local_s, c.wall, c.cpu);
          std::fflush(stdout);
          row.cells[m].push_back(c);
        }
      }
      rows.push_back(std::move(row));
    }
  }
  // Leave one pose out within the pair: the score is raw for horse -> camel,
  // with the offset removed for cat -> lion (the goals).
  auto score = [&](const PoseRow& r, int m, std::size_t g) {
    return r.offset ? r.cells[m][g].offset : r.cells[m][g].raw;
  };
  std::printf("\n| coords | pair | global mean | best fixed parts (mean, all poses) | held-out mean (parts chosen per held-out pose) |\n|---|---|---|---|---|\n");
  for (int m = 0; m < nk; ++m)
    for (const PairDef& pd : pairs) {
      const std::string pair_name = std::string(pd.src) + "->" + pd.tgt;
      std::vector<int> idx;
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (rows[i].pair == pair_name) idx.push_back(static_cast<int>(i));
      double global = 0;
      for (int i : idx) global += score(rows[i], m, 0) / idx.size();
      std::string best_fixed;
      double bf = std::numeric_limits<double>::infinity();
      for (std::size_t g = 1; g < grid.size(); ++g) {
        double s = 0;
        for (int i : idx) s += score(rows[i], m, g) / idx.size();
        if (s < bf) bf = s, best_fixed = name(g);
      }
      double held_sum = 0;
      std::string chosen;
      for (int h : idx) {
        std::size_t best = 1;
        double b = std::numeric_limits<double>::infinity();
        for (std::size_t g = 1; g < grid.size(); ++g) {
          double s = 0;
          for (int i : idx)
            if (i != h) s += score(rows[i], m, g);
          if (s < b) b = s, best = g;
        }
        held_sum += score(rows[h], m, best);
        chosen += (chosen.empty() ? "" : ", ") + name(best);
      }
      std::printf("| %s | %s | %.4f | %s: %.4f | %.4f (%s) |\n", cagex::to_string(kinds[m]), pair_name.c_str(), global,
                  best_fixed.c_str(), bf, held_sum / idx.size(), chosen.c_str());
    }
  return 0;
}
