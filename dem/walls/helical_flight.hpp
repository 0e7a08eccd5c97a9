// The screw flight: a solid helical band (one or several starts) between the root radius and the
// barrel radius, with an exact closest point (Newton on the helix parameter) and, as an option, the
// seed paper's tangent-plane approximation so that its cost and error can be measured.
//
// Frame and conventions (the screw's rotating frame)
// --------------------------------------------------
// Screw axis = +x through the origin. Cylindrical coordinates (x, r, θ) with y = r cos θ,
// z = r sin θ, so θ turns positively about +x (right-hand rule: e_x, e_r, e_θ is right-handed).
// The flight is RIGHT-HANDED: its surfaces are x = b θ + const, b = L / (2π) > 0, i.e. the flight
// advances towards +x when θ increases (a right-hand thread about +x).
// Conveying: a lab-frame angle θ_lab sees the flank at x = b (θ_lab − Ωt) + const when the screw has
// turned by Ωt about +x, so the flank moves along x at −bΩ. A right-handed flight therefore conveys
// towards +x when the screw turns NEGATIVELY about +x: angular velocity ω = −|ω| e_x (clockwise seen
// from the discharge end looking back at the hopper, counter-clockwise seen from the drive end
// looking downstream, the usual sense for a right-handed extruder screw).
// Pushing flank = the +x-facing flank of each band (it pushes the pellets ahead of it towards +x);
// trailing flank = the −x-facing flank (the rear of the channel ahead). A channel is bounded by
// the pushing flank of the band behind it and the trailing flank of the band ahead.
//
// Solid: at angle θ the band of start j occupies |x − x_c(θ) − m L| ≤ a / 2 (m ∈ Z),
//   x_c(θ) = x0 + b (θ − θ0) − j L / n,   R_r ≤ r ≤ R_t,   x0 ≤ x ≤ x1,
// R_t = R_b − δ the tip radius (δ the radial tip clearance, 0 by default: the tip on the barrel).
// Below, "crest" is the cylinder r = R_t between the flanks; R_b enters only through R_t and the
// default R_ref.
// i.e. at the start plane x = x0 the centre of start j sits at θ0 + 2πj/n. a is the AXIAL thickness
// (constant: both flanks are true helicoids, the trailing flank being the pushing one turned by
// θ_e = 2π a / L, as the seed's eq. 15 has it). The band ends are CUT FLAT by the planes x = x0 and
// x = x1 (end caps, annular sectors of angular width 2π a / L; they and their edges are contact
// surfaces). The root-side face r = R_r between the flanks is fused to the screw root and is not a
// surface of the flight; its edges with the flanks (root edges) are.
//
// Thickness: FlightThickness::Axial takes e as a. FlightThickness::Normal takes e measured normal to
// the flank at the reference radius R_ref (default the mean radius (R_r + R_b)/2, the Tadmor–Klein
// W̄ convention): on the cylinder r = R_ref developed into a plane the flank traces are parallel lines
// at the helix angle φ, tan φ(r) = L / (2π r) = b / r (seed eq. 13), their axial spacing is a and
// their perpendicular spacing is a cos φ, so a = e / cos φ(R_ref) = e √(R_ref² + b²) / R_ref exactly.
// (The seed's eq. 16, θ_e = 2 asin(e / (2 sin φ R)), is the chord form of θ_e = 2π a / L = e /
// (R sin φ) evaluated at the pellet's radius, i.e. a normal thickness at every radius, which would
// make the flanks non-helicoidal; we keep a constant a, exact helicoids, and state R_ref.)
//
// Patches (contact-history keys): see HelicalFlight::Patch.
#pragma once
#include "dem/core/vec3.hpp"
#include "dem/walls/surface_point.hpp"

namespace fz::dem {

enum class FlightThickness { Axial, Normal };
enum class FlightDistance { Exact, SeedApproximate };

struct HelicalFlightParams {
  Real root_radius = 0;    // R_r [m]
  Real barrel_radius = 0;  // R_b [m]
  Real tip_clearance = 0;  // δ [m]: flight tip (crest) radius R_t = R_b − δ; 0 as the seed
  Real lead = 0;           // L [m], axial advance of one start per turn
  Real thickness = 0;      // e [m]
  FlightThickness thickness_kind = FlightThickness::Normal;
  Real thickness_ref_radius = 0;  // R_ref [m] for Normal; 0 = mean radius (R_r + R_b)/2
  int starts = 1;                 // n, number of parallel flights
  Real start_angle = 0;           // θ0 [rad]: centre of start 0 at x = x0
  Real x0 = 0, x1 = 0;            // axial extent [m], x0 < x1
  FlightDistance distance = FlightDistance::Exact;
};

class HelicalFlight {
 public:
  enum Patch : int {
    kPushingFlank = 0,
    kTrailingFlank = 1,
    kCrest = 2,
    kPushingCrestEdge = 3,   // pushing flank ∩ crest (helix r = R_b)
    kTrailingCrestEdge = 4,  // trailing flank ∩ crest
    kPushingRootEdge = 5,    // pushing flank ∩ root (helix r = R_r)
    kTrailingRootEdge = 6,   // trailing flank ∩ root
    kStartCap = 7,           // plane x = x0
    kEndCap = 8,             // plane x = x1
    kCapEdge = 9,            // any edge or corner of an end cap
    kPatchCount = 10
  };

  // Throws std::invalid_argument naming the offending parameter.
  explicit HelicalFlight(const HelicalFlightParams& params);

  // false guarantees that no surface point of the flight is within `cutoff` of p.
  bool maybe_within(const Vec3& p, Real cutoff) const;
  // Closest surface point by the method chosen in params().distance.
  SurfacePoint closest(const Vec3& p) const {
    return params_.distance == FlightDistance::Exact ? closest_exact(p)
                                                     : closest_seed_approximate(p);
  }
  int patch_count() const { return kPatchCount; }

  // Exact closest point of the surface (flanks, crest, edges, end caps); gap < 0 inside the band.
  SurfacePoint closest_exact(const Vec3& p) const;
  // The seed's tangent-plane estimate (error bound in helical_flight.cpp): gap ≈ (x − x_flank(θ)) cos φ(r) for the
  // nearest flank at the pellet's own angle, radial distance for the crest, the two combined in
  // quadrature at crest and root edges; ends are not modelled (the seed's flight is endless).
  SurfacePoint closest_seed_approximate(const Vec3& p) const;

  // p inside the solid band (closed set).
  bool inside(const Vec3& p) const;

  const HelicalFlightParams& params() const { return params_; }
  Real axial_thickness() const { return a_; }             // a [m]
  Real helix_b() const { return b_; }                     // L / 2π [m/rad]
  Real helix_angle(Real r) const;                         // φ(r), tan φ = b / r
  Real normal_thickness_at(Real r) const;                 // a cos φ(r) (developed cylinder)
  Real tip_radius() const { return Rb_; }                 // R_t = R_b − δ [m]

 private:
  struct Best;
  void flank_candidate(const Vec3& p, Real rho, Real ca, Real sa, int side, Real u,
                       Best& best) const;
  Real band_offset(Real px, Real alpha) const;  // x offset from the nearest band centre, [−P/2, P/2)

  HelicalFlightParams params_;
  Real Rr_, Rb_, L_, b_, a_, P_, x0_, x1_, theta0_;  // Rb_: the tip radius R_t
};

}  // namespace fz::dem
