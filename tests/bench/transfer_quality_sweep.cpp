// Issue 4's quality table over a grid of settings: coordinate kind, hull-cage
// vertex budget, regulariser and its weight, on the Sumner pairs horse -> camel
// (poses 01..05) and cat -> lion (01..04), plus the two baselines (do nothing;
// one best-fit affine map S0 -> S1 applied to T0). One cage and one pair of
// coordinate matrices per (kind, budget); one fit per pose and weight.
//
//   transfer_quality_sweep [--quick]
//
// prints one line per setting: mean error (RMS vertex distance / the answer's
// bounding-box diagonal) over the poses, and with the mean offset removed.
// --quick runs the 40-vertex cage only. Not a test: its figures go into
// BENCHMARKS.md ("Transfer pipeline").
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_data.h"
#include "cagex/fit/alignment.h"
#include "cagex/cage/cage_builder.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/fit/transfer.h"

namespace {

namespace fs = std::filesystem;

struct Pair {
  const char* source;
  const char* target;
  int poses;
  cagex::SurfaceMesh S0, T0;
  std::vector<Eigen::MatrixX3d> S1, answers;
};

Pair load(const fs::path& dir, const char* src, const char* tgt, int poses) {
  Pair p{src, tgt, poses, {}, {}, {}, {}};
  p.S0 = cagex::read_mesh(dir / src / (std::string(src) + "-reference.obj"));
  p.T0 = cagex::read_mesh(dir / tgt / (std::string(tgt) + "-reference.obj"));
  for (int k = 1; k <= poses; ++k) {
    char nn[8];
    std::snprintf(nn, sizeof nn, "-%02d.obj", k);
    p.S1.push_back(cagex::read_mesh(dir / src / (src + std::string(nn))).V);
    p.answers.push_back(cagex::read_mesh(dir / tgt / (tgt + std::string(nn))).V);
  }
  return p;
}

struct Mean {
  double error = 0, offset_removed = 0;
  void add(const cagex::ReferenceError& e, int n) {
    error += e.rms / n;
    offset_removed += e.rms_offset_removed / n;
  }
};

void print(const char* setting, const Mean& a, const Mean& b) {
  std::printf("%-52s %.4f (%.4f)   %.4f (%.4f)\n", setting, a.error, a.offset_removed, b.error, b.offset_removed);
  std::fflush(stdout);
}

Mean baseline(const Pair& p, bool affine) {
  Mean m;
  for (int k = 0; k < p.poses; ++k) {
    const Eigen::MatrixX3d T1 =
        affine ? cagex::apply_transform(cagex::best_fit_affine(p.S0.V, p.S1[k]), p.T0.V) : p.T0.V;
    m.add(cagex::reference_error(T1, p.answers[k]), p.poses);
  }
  return m;
}

struct Prepared {
  cagex::Cage cage;
  cagex::CageCoordinates cs, ct;
};

Prepared prepare(const Pair& p, cagex::CoordinateKind kind, int budget) {
  cagex::CageOptions co;
  co.kind = cagex::CageKind::Joint;
  co.vertex_budget = budget;
  Prepared r;
  r.cage = cagex::build_cage({p.S0.V, p.T0.V}, co);
  r.cs = cagex::compute_coordinates(kind, p.S0.V, r.cage);
  r.ct = cagex::compute_coordinates(kind, p.T0.V, r.cage);
  return r;
}

Mean score(const Pair& p, const Prepared& pr, const cagex::FitOptions& fo) {
  Mean m;
  for (int k = 0; k < p.poses; ++k) {
    const cagex::FitResult fit = cagex::fit_cage(pr.cs, pr.cage, p.S0.V, p.S1[k], fo);
    const Eigen::MatrixX3d T1 = cagex::transfer(pr.ct, pr.cage, fit.deformed_cage_V);
    m.add(cagex::reference_error(T1, p.answers[k]), p.poses);
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const fs::path dir = sumner_dir("transfer_quality_sweep");
  if (dir.empty()) return 2;
  const Pair hc = load(dir, "horse", "camel", 5), cl = load(dir, "cat", "lion", 4);
  std::printf("%-52s %-17s  %s\n", "setting", "horse -> camel", "cat -> lion");
  print("do nothing", baseline(hc, false), baseline(cl, false));
  print("one best-fit affine map S0 -> S1", baseline(hc, true), baseline(cl, true));

  using cagex::CoordinateKind;
  using cagex::Regularizer;
  const std::vector<int> budgets = quick ? std::vector<int>{40} : std::vector<int>{40, 80, 120, 160};
  for (CoordinateKind kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
    for (int budget : budgets) {
      const Prepared a = prepare(hc, kind, budget), b = prepare(cl, kind, budget);
      struct Row {
        Regularizer reg;
        double mu;
      };
      const std::vector<Row> rows = {{Regularizer::Tikhonov, 0.05}, {Regularizer::Tikhonov, 0.1},
                                     {Regularizer::Tikhonov, 0.2},  {Regularizer::Linear, 0.05},
                                     {Regularizer::Linear, 0.1},    {Regularizer::Linear, 0.2},
                                     {Regularizer::Affine, 0.1},
                                     {Regularizer::Smoothness, 0.03},
                                     {Regularizer::Smoothness, 0.1},  {Regularizer::Smoothness, 0.3},
                                     {Regularizer::Smoothness, 1.0},  {Regularizer::Smoothness, 3.0}};
      for (const Row& row : rows) {
        cagex::FitOptions fo;
        fo.mode = kind == CoordinateKind::Green ? cagex::FitMode::Full : cagex::FitMode::Displacement;
        fo.regularizer = row.reg;
        fo.weight = row.mu;
        char name[96];
        std::snprintf(name, sizeof name, "%s joint %d (%d/%d v), %s mu %.2f", cagex::to_string(kind), budget,
                      a.cage.num_vertices(), b.cage.num_vertices(), cagex::to_string(row.reg), row.mu);
        print(name, score(hc, a, fo), score(cl, b, fo));
      }
    }
  }
  return 0;
}
