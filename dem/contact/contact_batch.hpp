// A batch of contacts as arrays, one per component (structure of arrays), for a law's
// evaluate_batch: the force loop gathers the touching pairs of a chunk of rows into it and the
// law evaluates them lane by lane in a loop the compiler vectorises across contacts. The
// arithmetic of each lane is that of the law's evaluate() for one ContactState, operation for
// operation, so both give the same forces bit for bit (tests/unit/dem/test_contact_batch.cpp).
#pragma once
#include <cstddef>
#include <cstdint>

#include "dem/core/vec3.hpp"

namespace fz::dem {

// Lanes a law evaluates together: a multiple of every vector width in use (2 SSE2, 4 AVX2 and
// 8 AVX-512 doubles).
inline constexpr std::size_t kContactLanes = 8;
inline constexpr std::size_t kContactScratch = 32;

struct ContactBatch {
  std::size_t size = 0;  // contacts; the arrays hold size rounded up to kContactLanes
  // Inputs (ContactState): unit normal, overlap, effective mass (laws with uses_mass), velocity
  // of the other body's contact point relative to i's.
  const Real *nx, *ny, *nz, *overlap, *m_eff, *vx, *vy, *vz;
  Real mu;  // Coulomb friction coefficient, the same for the whole batch
  // Where contact m's history is: hist[slot[m]].
  const std::uint32_t* slot;
  // Outputs (ContactResult): total force on i, its tangential part, the normal force.
  Real *fx, *fy, *fz, *tx, *ty, *tz, *fn;
  // Working arrays for the law: kContactScratch arrays of `stride` values each (stride >= size
  // rounded up to kContactLanes).
  std::size_t stride;
  Real* scratch;
  Real* work(std::size_t k) const { return scratch + k * stride; }
};

}  // namespace fz::dem
