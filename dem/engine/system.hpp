// The DEM system: particles, walls, one contact law, the neighbour lists, and the time step that
// ties them together (velocity Verlet):
//   half kick, drift -> move walls -> rebuild lists if stale -> forces (pairs, walls; same law)
//   -> half kick.
// Rigid clumps (dem/bodies/rigid_clumps.hpp) take part through their member spheres: members
// touch other bodies' members and walls in the same force loop (never each other), their forces
// and torques are summed onto the body, and the body's kicks, drift and rotation place them.
// No I/O here: observers and writers read the state through const accessors.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "dem/bodies/rigid_clumps.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/contact/rolling_resistance.hpp"
#include "dem/core/particles.hpp"
#include "dem/engine/contact_record.hpp"
#include "dem/engine/system_state.hpp"
#include "dem/neighbours/cell_grid.hpp"
#include "dem/neighbours/verlet_list.hpp"
#include "dem/walls/wall.hpp"

namespace fz::dem {

struct SystemSettings {
  Real dt = 1e-5;                     // time step [s]
  Vec3 gravity{0, 0, -9.81};          // [m/s^2]
  Real mu = 0.29;                     // particle-particle friction coefficient
  // Rolling resistance (dem/contact/rolling_resistance.hpp): the model, and the particle-particle
  // rolling friction coefficient (a wall's is Wall::mu_r). NoRolling compiles the force loop
  // without any rolling code.
  RollingModel rolling = NoRolling{};
  Real mu_r = 0;
  Real skin = 0.9e-3;                 // Verlet skin [m]
  Real cell_factor = 1.0;             // cell edge / (2 max R + skin), >= 1
  bool sort_on_rebuild = true;        // reorder particles by cell at each rebuild (locality)
  // Stability guard: step() throws StabilityError when a contact overlaps by more than this
  // fraction of the smaller diameter (0 = no limit).
  Real max_overlap_fraction = 0;
  // Periodic along x over [period_x0, period_x0 + period) when period > 0.
  Real period_x0 = 0;
  Real period = 0;
};

// Every particle that ever entered is in exactly one entry: inserted = in_domain + discharged.
struct Ledger {
  std::uint64_t inserted = 0;
  std::uint64_t discharged = 0;
  // Periodic domains: net number of times particles crossed the period end going +x.
  std::int64_t period_crossings = 0;
  double discharged_mass = 0;       // [kg] mass of the discharged particles
  double period_crossing_mass = 0;  // [kg] net mass carried across the period end going +x
};

struct StepStats {
  std::uint64_t rebuilds = 0;
  std::uint64_t pair_candidates = 0;  // pairs in the Verlet list at the last build
  std::uint64_t contacts = 0;         // pairs with a positive normal force, last step
  std::uint64_t wall_contacts = 0;    // particle-wall contacts with a positive normal force
  // Largest overlap of the last step, as a fraction of the smaller diameter of the pair (of the
  // particle's diameter for a wall contact): the stability guard reads it.
  double max_overlap_fraction = 0;
  // Largest particle speed |v| at the end of the last step [m/s] (a pellet ejected from a pinch
  // shows here before it can reach a wall).
  double max_speed = 0;
  std::uint64_t particle_steps = 0;   // sum over steps of the particles integrated
  // Cumulative wall-clock time by phase [s] (as LIGGGHTS reports Pair / Neigh / Other).
  double pair_seconds = 0;       // particle-particle forces
  double wall_seconds = 0;       // particle-wall forces
  double neighbour_seconds = 0;  // list rebuilds (sinks, wrapping, sorting, history transfer)
  double integrate_seconds = 0;  // kicks and drift
};

// A step could not be completed physically: a non-finite value in a named field, or an overlap
// beyond SystemSettings::max_overlap_fraction. what() names the particle, the step and the cause.
// The state is that of the failed step (do not save it as a good checkpoint).
struct StabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ForceKernel;  // law-specific contact state and force loop (system.cpp)

class System {
 public:
  System(ContactLaw law, SystemSettings settings);
  ~System();
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  // Adds a solid sphere; returns its stable id. Counts as inserted.
  ParticleId add_particle(const Vec3& x, const Vec3& v, Real radius, Real density);
  // Adds a rigid clump of the given shape (principal frame), centre of mass x, velocity v,
  // orientation q (body -> lab), angular velocity omega and density; its members are particles
  // (each counts as inserted) of mass m / members. Returns the clump's index.
  std::size_t add_clump(const Vec3& x, const Vec3& v, const Quat& q, const Vec3& omega,
                        const ClumpShape& shape, Real density);
  // Removes the particle at index k (not a clump member). Counts as discharged.
  void discharge(std::size_t k);
  // Adds a wall. A rotating wall must be symmetric about its rotation axis or have a finite
  // sweep radius (sweep_radius), and cylinders must be coaxial with their rotation.
  std::size_t add_wall(Wall w);
  // Particles whose centre goes past this plane (signed distance < 0; the normal points into the
  // domain) are removed and counted as discharged, at the next neighbour-list rebuild.
  void add_sink(const Plane& plane);

  void step();
  void run(std::uint64_t steps);

  // Body forces beyond gravity (a back-pressure zone, say): called after every force evaluation,
  // before the second half kick; each may add to p.f (and p.tq) and must not touch anything else.
  using ForceField = std::function<void(Particles& p, Real time)>;
  void add_force_field(ForceField field);

  // The next force evaluation records every overlapping contact into contact_record() (one step;
  // the normal step records nothing). Ask before a step; read after it.
  void record_contacts_next_step() { record_next_ = true; }
  const ContactRecord& contact_record() const { return record_; }

  const Particles& particles() const { return p_; }
  const RigidClumps& clumps() const { return clumps_; }
  // Translational + rotational kinetic energy [J]: of free spheres and of rigid bodies (the
  // particle store's own sum counts clump members as loose spheres).
  Real kinetic_energy() const;
  // For set-up and tests: after changing particles directly, the lists are rebuilt next step.
  Particles& particles_mut() {
    lists_valid_ = false;
    return p_;
  }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& walls_mut() { return walls_; }
  const SystemSettings& settings() const { return s_; }
  const ContactLaw& law() const;
  const Ledger& ledger() const { return ledger_; }
  const StepStats& stats() const { return stats_; }
  const VerletList& verlet() const { return list_; }
  Real time() const { return time_; }
  std::uint64_t steps() const { return steps_; }

  // Smallest effective mass of any contact the current particles can make [kg].
  Real min_effective_mass() const;

  // Forces from the current state without advancing (rebuilds the lists first if stale).
  void compute_forces();

  // The complete state after the last step, and its exact restoration (same law required).
  SystemState save_state() const;
  void restore_state(const SystemState& state);

 private:
  void rebuild(bool sort);
  Real wall_motion_since_build() const;  // largest surface displacement of a turning wall [m]
  Real effective_sweep(const Wall& w) const;  // surface displacement per radian of turn [m]
  void kick(Real half_dt);
  // Clumps: member rows, flags and contact masses from the ids (after any reorder or removal);
  // members placed from their bodies; members' forces summed onto the bodies.
  void index_clumps();
  void place_member(std::size_t body, std::size_t slot, const Eigen::Matrix3d& R, const Vec3& omega,
                    Real& moved2);
  void gather_clump_forces();
  void discharge_clumps_past_sinks();

  Particles p_;
  std::vector<Wall> walls_;
  SystemSettings s_;
  std::unique_ptr<ForceKernel> kernel_;
  CellGrid grid_;
  VerletList list_;
  std::vector<std::vector<std::uint32_t>> wall_candidates_;  // per wall: particle indices
  std::vector<Plane> sinks_;
  std::vector<ForceField> fields_;
  bool record_next_ = false;
  ContactRecord record_;
  bool lists_valid_ = false;
  bool forces_valid_ = false;
  // Whether the lists are stale, when step() has just tested it during the drift.
  enum class Staleness { Unknown, Fresh, Stale } stale_ = Staleness::Unknown;
  std::vector<ParticleId> built_ids_;   // id of each index when the lists were built
  std::vector<double> wall_angle_build_;  // wall angles when the lists were built
  std::vector<std::int64_t> id_slot_;   // scratch: id -> old row / slot
  RigidClumps clumps_;
  std::vector<std::int32_t> body_of_id_;     // per id: its clump, or -1
  std::vector<std::uint32_t> member_index_;  // per member slot: particle index
  std::vector<std::uint8_t> is_member_;      // per particle index
  std::vector<Real> contact_mass_;           // per particle index: the body's mass for members
  bool restoring_ = false;                   // rebuild() inside restore_state()
  Ledger ledger_;
  StepStats stats_;
  ParticleId next_id_ = 0;
  Real time_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace fz::dem
