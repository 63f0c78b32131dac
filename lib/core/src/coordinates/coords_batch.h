// Private to cagex_coords: batched (SIMD) coordinate kernels that evaluate
// kBatch points at once in structure-of-arrays form. Every per-vertex,
// per-edge and per-face quantity is an array of kBatch doubles and the work is
// written as branch-free loops over the lanes, which the compiler vectorises.
// Each kernel is compiled three times (generic x86-64 / SSE2, x86-64-v3 /
// AVX2, x86-64-v4 / AVX-512) and the best one the CPU supports is chosen at
// run time (environment CAGEX_BATCH_ISA=generic|avx2|avx512 overrides it), so
// the build needs no -march flag. The file is compiled without floating-point
// contraction (no FMA): every variant then rounds exactly as the scalar
// kernels do, and the batched mean value coordinates are bitwise equal to
// mean_value_point's on every CPU.
//
// Points the batched code does not treat (within 2 surface_tol of a face
// plane, in the plane of a face, Green's exterior points) are flagged in the
// returned lane mask and must be evaluated by the scalar per-point kernels
// (mean_value_point, green_point), which give their exact boundary values.
// The kernels write straight into the column-major coordinate matrices (one
// contiguous run of kBatch rows per column).
#pragma once

#include <memory>
#include <vector>

#include "cage_geometry.h"

namespace cagex::coords_internal {

constexpr int kBatch = 8;  // points per batch (lanes)

enum class BatchIsa { Generic, Avx2, Avx512 };

// Best instruction set of this CPU for the batch kernels (cached).
BatchIsa best_batch_isa();
// Whether this CPU can run isa.
bool batch_isa_supported(BatchIsa isa);
const char* to_string(BatchIsa isa);

// Scratch for one cage, kBatch lanes (allocated once per chunk of points):
// one uninitialised, 64-byte aligned allocation (every entry is written before
// it is read; each array starts on a cache line, so a lane vector never
// straddles two).
struct BatchScratch {
  explicit BatchScratch(const CageGeometry& g);
  struct Array {
    double* p = nullptr;
    double* data() { return p; }
    const double* data() const { return p; }
  };
  Array ax, ay, az;  // Nc x kBatch: u_i (MVC) or v_i - x (GC)
  Array r;           // Nc x kBatch: 1/|v_i - x| (MVC) or |v_i - x| (GC)
  Array cx, cy, cz;  // E x kBatch: per edge a_a x a_b
  Array ev;          // E x kBatch: theta/(2|c|) (MVC) or L_e (GC)
  Array w;           // Nc x kBatch accumulated weights
  Array fv;          // Fc x kBatch: psi (GC)
  Array edge_t;      // E x 4: unit direction of edge a->b, 1/|v_b - v_a|^2 (per cage)

 private:
  std::unique_ptr<double[]> storage_;
};

// Mean value coordinates (as mean_value_point) of the kBatch points with
// coordinates X[l], X[kBatch + l], X[2 kBatch + l], l < kBatch (a short batch
// repeats a point). Writes the weights of lanes l < lanes column-major, as
// rows 0 .. lanes-1 of a matrix with leading dimension ld:
// phi[i * ld + l] = phi_i(x_l), i < Nc (so phi can be the first row of a
// batch in an N x Nc column-major matrix, ld = N), and winding[l], l < kBatch.
// Returns the mask of lanes (bit l) whose outputs are not valid and must be
// overwritten by mean_value_point (on or near a face, in a face's plane).
unsigned mean_value_batch(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                          long ld, int lanes, double* winding, BatchIsa isa);

// Green coordinates (as green_point) of kBatch points, laid out as in
// mean_value_batch: phi[i * ld + l] (i < Nc) and psi[f * ld + l] (f < Fc) for
// l < lanes, winding[l]. Lanes in the returned mask (on or near a face, on an
// edge's line, or outside the cage where the formula does not hold) must be
// overwritten by green_point (and its exterior treatment).
unsigned green_batch(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                     double* psi, long ld, int lanes, double* winding, BatchIsa isa);

}  // namespace cagex::coords_internal
