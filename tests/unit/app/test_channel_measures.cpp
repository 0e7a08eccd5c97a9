// The feed-section figures of app/observe/channel_measures.hpp against closed forms: the
// conveying angle of a hand-placed rigid plug moving with Darnell–Mol's kinematics, the
// screw-frame velocities against the helical frame's own split, the fill of a turn holding a
// known pellet volume and the turns' positions, the hold-up and residence time of a constructed
// ledger, and Darnell–Mol's open-discharge angle of a frictionless screw (90 deg - helix angle).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <nlohmann/json.hpp>

#include "app/config/case_config.hpp"
#include "app/observe/channel_measures.hpp"
#include "dem/observers/channel_profile.hpp"
#include "dem/observers/helical_coordinates.hpp"
#include "plug/conveying_angle.hpp"

namespace fz::coupling {
namespace {

constexpr double kPi = std::numbers::pi;
using fz::dem::Vec3;

// The seed's screw: D_b = 50.8 mm, H = 10.16 mm, L = 50.8 mm, e = 5.08 mm, four leads.
fz::dem::HelicalFlightParams seed_flights() {
  fz::dem::HelicalFlightParams p;
  p.barrel_radius = 0.0254;
  p.root_radius = 0.0254 - 0.01016;
  p.lead = 0.0508;
  p.thickness = 0.00508;
  p.thickness_kind = fz::dem::FlightThickness::Normal;
  p.start_angle = 0.3;
  p.x0 = 0.0;
  p.x1 = 4 * 0.0508;
  return p;
}

// A rigid plug: axial velocity Va, angular velocity Omega about +x, pellets at several radii,
// angles and positions along the channel.
void rigid_plug(double Va, double Omega, std::vector<Vec3>& x, std::vector<Vec3>& v,
                std::vector<double>& m) {
  for (int i = 0; i < 40; ++i) {
    const double r = 0.0160 + 0.0002 * (i % 9), th = 0.37 * i, xi = 0.01 + 0.0045 * i;
    x.emplace_back(xi, r * std::cos(th), r * std::sin(th));
    v.emplace_back(Va, -Omega * r * std::sin(th), Omega * r * std::cos(th));
    m.push_back(1e-5 * (1 + 0.1 * (i % 3)));  // unequal masses: the means are mass-weighted
  }
}

TEST(ConveyingAngle, ARigidPlugMovingDownTheChannelGivesDarnellMolsAngle) {
  // 100 rpm conveying +x (omega < 0); the plug slides exactly down the channel at theta = 25 deg:
  // V_a = V_b F(theta) (Darnell–Mol's kinematics), V_theta = V_b - V_a / tan(phi_b).
  const double Rb = 0.0254, L = 0.0508, omega = -2 * kPi * 100 / 60;
  const double Vb = std::abs(omega) * Rb, phi = std::atan(L / (2 * kPi * Rb));
  const double theta = 25 * kPi / 180;
  const double Va = Vb * fz::plug::displacement_fraction(theta, phi);
  const double Vt = Vb - Va / std::tan(phi);
  std::vector<Vec3> x, v;
  std::vector<double> m;
  rigid_plug(Va, -Vt / Rb, x, v, m);  // turning with the screw (negative about +x)
  ConveyingAngleMeter meter(Rb, L, 0.0, 4 * L);
  meter.observe(x, v, m, omega);
  meter.observe(x, v, m, omega);
  const auto r = meter.result();
  EXPECT_NEAR(r.angle * 180 / kPi, 25.0, 1e-9);
  EXPECT_NEAR(r.axial, Va, 1e-12);
  EXPECT_NEAR(r.circumferential, Vt, 1e-12);
  EXPECT_NEAR(r.barrel, Vb, 1e-12);
  EXPECT_NEAR(r.cross_channel, 0.0, 1e-12);  // exactly down the channel
  EXPECT_NEAR(r.down_channel, fz::plug::downchannel_velocity_at_barrel(theta, phi, Vb), 1e-12);
  EXPECT_NEAR(conveying_angle_from_channel(r.down_channel, r.cross_channel, Vb, phi), theta, 1e-12);
}

TEST(ConveyingAngle, TheLimitsAndTheRegion) {
  const double Rb = 0.0254, L = 0.0508, omega = -2 * kPi * 100 / 60;
  ConveyingAngleMeter meter(Rb, L, 0.0, 4 * L);
  std::vector<Vec3> x, v;
  std::vector<double> m;
  rigid_plug(0.03, 0.0, x, v, m);  // a plug that does not turn: purely axial, theta = 90 deg
  // Pellets outside the barrel or past the flights, moving otherwise, are not counted.
  x.emplace_back(0.1, 0.0, 0.030), v.emplace_back(0.0, 5.0, 0.0), m.push_back(1.0);
  x.emplace_back(0.3, 0.0, 0.020), v.emplace_back(0.0, 5.0, 0.0), m.push_back(1.0);
  meter.observe(x, v, m, omega);
  EXPECT_NEAR(meter.result().angle * 180 / kPi, 90.0, 1e-9);
  // A plug turning with the screw: no conveying, theta = 0, no screw-frame velocity.
  meter.reset();
  x.clear(), v.clear(), m.clear();
  rigid_plug(0.0, omega, x, v, m);
  meter.observe(x, v, m, omega);
  const auto r = meter.result();
  EXPECT_NEAR(r.angle, 0.0, 1e-12);
  EXPECT_NEAR(r.down_channel, 0.0, 1e-12);
  EXPECT_NEAR(r.cross_channel, 0.0, 1e-12);
  // Checkpoint sums round-trip.
  ConveyingAngleMeter back(Rb, L, 0.0, 4 * L);
  ASSERT_TRUE(back.load_sums(meter.save_sums()));
  EXPECT_EQ(back.result().down_channel, r.down_channel);
}

TEST(ConveyingAngle, ScrewFrameVelocitiesAgreeWithTheHelicalFrameAtTheBarrel) {
  // One pellet just inside the barrel with an arbitrary velocity: its down- and cross-channel
  // screw-frame velocities must be the helical frame's (dem/observers/helical_coordinates.hpp).
  const auto fp = seed_flights();
  const fz::dem::HelicalFrame frame(fp);
  const double omega = -2 * kPi * 60 / 60, r = fp.barrel_radius * (1 - 1e-12), th = 1.1;
  const Vec3 x(0.07, r * std::cos(th), r * std::sin(th));
  const Vec3 v(0.012, -0.031, 0.047);
  ConveyingAngleMeter meter(fp.barrel_radius, fp.lead, fp.x0, fp.x1);
  meter.observe(std::vector<Vec3>{x}, std::vector<Vec3>{v}, std::vector<double>{1e-5}, omega);
  const auto mine = meter.result();
  const auto ref = frame.velocity(x, v, omega).screw;
  EXPECT_NEAR(mine.down_channel, ref.down, 1e-9);
  EXPECT_NEAR(mine.cross_channel, ref.cross, 1e-9);
}

TEST(HoldUp, AConstructedLedgerGivesMassAndResidenceTime) {
  // Three observations: 4, 6 and 8 pellets of 2 g in the channel (mean 12 g), one pellet in the
  // hopper above the barrel each time; at 36 kg/h = 0.01 kg/s the mean residence time is 1.2 s.
  HoldUpMeter h(0.0254, 0.0, 0.2, 2);
  for (int n : {4, 6, 8}) {
    std::vector<Vec3> x;
    std::vector<double> m;
    for (int i = 0; i < n; ++i) x.emplace_back(0.01 + 0.02 * i, 0.0, -0.02), m.push_back(0.002);
    x.emplace_back(0.05, 0.0, 0.06), m.push_back(0.002);  // in the hopper
    const double pk[2] = {0.1 * n, 0.3};
    h.observe(x, m, pk);
  }
  EXPECT_NEAR(h.mean_mass(), 0.012, 1e-15);
  EXPECT_NEAR(h.mean_domain_mass(), 0.014, 1e-15);
  EXPECT_NEAR(mean_residence_time(h.mean_mass(), 36.0), 1.2, 1e-12);
  EXPECT_NEAR(h.mean_fill_by_turn()[0], 0.6, 1e-12);
  EXPECT_TRUE(std::isnan(mean_residence_time(0.012, 0.0)));  // no output, no residence time
  EXPECT_TRUE(std::isnan(mean_residence_time(0.012, std::nan(""))));
}

TEST(HoldUp, AKnownFillingGivesTheFillOfItsTurnAndTheTurnsPositions) {
  // N pellets of radius 1 mm on the centre line of one turn: that turn's fill is N V_p / V_turn
  // (V_turn analytic: W Δs (R_b² − R_r²)/2 for a whole turn), the others' none.
  const auto fp = seed_flights();
  const fz::dem::HelicalFrame frame(fp);
  fz::dem::AlongChannelBins turn;
  turn.ds = 2 * kPi;
  fz::dem::ChannelProfile per_turn(frame, turn);
  CaseConfig k;
  k.barrel = BarrelConfig{0.0508, 0.5};
  k.screw = ScrewConfig{};
  k.screw->channel_depth = 0.01016, k.screw->lead = 0.0508, k.screw->flight_thickness = 0.00508;
  k.screw->friction = 0.25;
  ChannelMeasures cm(k, frame, per_turn);

  const auto d0 = per_turn.result();
  const auto& lo = d0.column("s_lo").values;
  // The first bin whose channel lies wholly inside the flights (the bin from s = 0 loses the
  // half channel before x0).
  const double b = frame.helix_b(), half_w = 0.5 * frame.channel_width();
  std::size_t j = 0;
  while (b * lo[j] - half_w < fp.x0) ++j;
  ASSERT_LT(b * d0.column("s_hi").values[j] + half_w, fp.x1);
  const double rp = 0.001, rmid = 0.5 * (fp.root_radius + fp.barrel_radius);
  fz::dem::Particles p;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double s = lo[j] + 0.3 + (2 * kPi - 0.6) * i / (n - 1);
    p.add(static_cast<fz::dem::ParticleId>(i), frame.to_lab(s, 0, 0.5, rmid, 0.0),
          Vec3::Zero(), rp, 945.0);
  }
  fz::dem::ObservedParticles obs;
  obs.x = p.x;
  obs.v = p.v;
  obs.radius = p.radius;
  per_turn.observe(obs);
  const auto pk = per_turn.result().column("packing_fraction").values;
  cm.observe(p, -2 * kPi * 100 / 60, pk);

  const double W = frame.channel_width();
  const double v_turn = W * 2 * kPi * 0.5 *
                        (fp.barrel_radius * fp.barrel_radius - fp.root_radius * fp.root_radius);
  const double v_p = 4.0 / 3.0 * kPi * rp * rp * rp;
  Summary s;
  cm.summarize(s, nullptr, std::nan(""), p);
  const auto written = nlohmann::json::parse(s.dump());  // as summary.json holds it (NaN: null)
  const auto& h = written["hold_up"];
  const auto fill = h["fill_by_turn"];
  ASSERT_EQ(fill.size(), per_turn.bins());
  EXPECT_NEAR(per_turn.bin_volume()[j], v_turn, 1e-12 * v_turn);
  EXPECT_NEAR(fill[j].get<double>(), n * v_p / v_turn, 1e-12);
  for (std::size_t t = 0; t < fill.size(); ++t)
    if (t != j) {
      EXPECT_EQ(fill[t].get<double>(), 0.0) << "turn " << t + 1;
    }
  // Turn j's channel centre line runs from x0 + b s_lo to x0 + b s_hi: one lead.
  EXPECT_NEAR(h["turn_start_LD"][j].get<double>(), lo[j] * frame.helix_b() / 0.0508, 1e-12);
  EXPECT_NEAR(h["turn_end_LD"][j].get<double>() - h["turn_start_LD"][j].get<double>(), 1.0, 1e-12);
  // All pellets are in the barrel between the flights' ends: the hold-up is their mass.
  EXPECT_NEAR(h["mass_kg"].get<double>(), n * v_p * 945.0, 1e-15);
  // No output in this summary: no residence time (null, not 0).
  EXPECT_TRUE(h["mean_residence_time_s"].is_null());
}

TEST(DarnellMolAngle, AFrictionlessScrewConveysAtNinetyDegreesLessTheHelixAngle) {
  // With f_s = 0 the balance cos(theta) = K sin(theta) + M0 has M0 = 0 and K = (Dbar/D_b)
  // tan(thetabar) = L / (pi D_b) = tan(phi_b): theta0 = 90 deg - phi_b, whatever f_b.
  CaseConfig k;
  k.barrel = BarrelConfig{0.0508, 0.4};
  k.screw = ScrewConfig{};
  k.screw->channel_depth = 0.01016, k.screw->lead = 0.0508, k.screw->flight_thickness = 0.00508;
  k.screw->friction = 0.0;
  std::string why;
  const double phi_b = std::atan(0.0508 / (kPi * 0.0508));
  EXPECT_NEAR(darnell_mol_angle(k, why), kPi / 2 - phi_b, 1e-9);
  EXPECT_TRUE(why.empty());
  // More screw friction holds the plug back: a smaller angle; far more, none at all (M0 >= 1).
  k.screw->friction = 0.25;
  const double with = darnell_mol_angle(k, why);
  EXPECT_LT(with, kPi / 2 - phi_b);
  EXPECT_GT(with, 0.0);
  k.barrel->friction = 0.05;
  k.screw->friction = 0.6;
  EXPECT_TRUE(std::isnan(darnell_mol_angle(k, why)));
  EXPECT_NE(why.find("M0"), std::string::npos) << why;
}

}  // namespace
}  // namespace fz::coupling
