// Per-pellet quantities that need the contacts themselves, read from one step's ContactRecord:
// the coordination number (pellet–pellet and pellet–wall contacts counted separately), its
// normalised distribution (seed Fig 9), and each pellet's Love–Weber moment Σ_c l_c ⊗ f_c
// (l_c from the pellet centre to the contact point, f_c the force on the pellet), whose sum over a
// volume divided by the volume is the contact stress tensor (Love 1927, Weber 1966; e.g.
// Christoffersen, Mehrabadi & Nemat-Nasser 1981, eq. 2.9). Sign: tension positive, so a
// compressed bed has a negative trace and the mean pressure p = −tr(σ)/3 is positive.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dem/engine/contact_record.hpp"

namespace fz::dem {

using Mat3 = Eigen::Matrix<Real, 3, 3>;

struct Coordination {
  std::vector<std::uint16_t> pairs;  // per particle index: load-bearing pellet–pellet contacts
  std::vector<std::uint16_t> walls;  // per particle index: load-bearing pellet–wall contacts
};

// Contacts with a positive normal force count (a touching pair at zero force does not). n = the
// number of particles of the step the record belongs to.
Coordination coordination(std::size_t n, const ContactRecord& record);

// Normalised frequency of the total coordination number (pairs + walls when with_walls, else
// pairs only): entry k = fraction of pellets with k contacts, k = 0 .. max_k (the last entry
// collects k >= max_k). Sums to 1 (empty when n = 0).
std::vector<double> coordination_distribution(const Coordination& c, int max_k = 16,
                                              bool with_walls = true);

// Σ_c l_c ⊗ f_c per particle [N m] (rows: l, columns: f), pair and wall contacts.
std::vector<Mat3> love_weber_moments(std::size_t n, const ContactRecord& record,
                                     const std::vector<Vec3>& positions);

}  // namespace fz::dem
