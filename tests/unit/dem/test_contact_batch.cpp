// The laws' batch evaluation (evaluate_batch, the force loop's path for particle pairs) gives the
// same forces and histories as evaluate() (the path for walls and the laws' own definition), bit
// for bit, over histories that load, slide, unload, reverse and separate: random contacts with
// random motions, stepped through many steps, compared value by value. Every compiled variant of
// the lanes the CPU supports is checked (generic x86-64, AVX2, AVX-512: contact_lanes.hpp).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "dem/contact/contact_lanes.hpp"

namespace fz::dem {
namespace {

// The variants this CPU runs (generic always); each is tested.
std::vector<LaneIsa> supported_isas() {
  std::vector<LaneIsa> v;
  for (LaneIsa isa : kLaneIsas)
    if (lane_isa_supported(isa)) v.push_back(isa);
  return v;
}

bool same_bits(Real a, Real b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Law>
struct Slot {
  typename Law::History law;
};

template <class Law>
void expect_batch_matches_scalar(const Law& law, std::uint32_t seed, const LaneKernels& lanes) {
  SCOPED_TRACE(lane_isa_name(lanes.isa));
  constexpr std::size_t n = 37;  // not a multiple of the lanes: the padded tail is exercised
  constexpr int steps = 400;
  const Real dt = 1e-5, mu = 0.29;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<Slot<Law>> hs(n), hb(n);
  std::vector<std::uint32_t> slot(n);
  for (std::size_t m = 0; m < n; ++m) slot[m] = static_cast<std::uint32_t>(n - 1 - m);  // scattered
  const std::size_t cap = 40;
  std::vector<Real> nx(cap), ny(cap), nz(cap), ov(cap), me(cap), vx(cap), vy(cap), vz(cap);
  std::vector<Real> fx(cap), fy(cap), fz(cap), tx(cap), ty(cap), tz(cap), fn(cap);
  std::vector<Real> scratch(cap * kContactScratch);
  // Per contact: an overlap that oscillates through zero (loading, unloading, separation) and
  // a tangential velocity that turns (reversals, sliding), with some contacts at rest.
  std::vector<Real> amp(n), phase(n), freq(n), vt(n);
  for (std::size_t m = 0; m < n; ++m) {
    amp[m] = 3e-5 * (1 + u(rng)), phase[m] = 3 * u(rng), freq[m] = 200 * (1.5 + u(rng));
    vt[m] = m % 7 == 0 ? 0.0 : 0.05 * u(rng);
  }
  std::size_t loaded = 0, slid = 0;
  for (int s = 0; s < steps; ++s) {
    const Real t = s * dt;
    for (std::size_t m = 0; m < n; ++m) {
      Vec3 nv(u(rng) * 0.05, u(rng) * 0.05, 1);
      nv.normalize();
      nx[m] = nv.x(), ny[m] = nv.y(), nz[m] = nv.z();
      ov[m] = amp[m] * std::sin(freq[m] * t + phase[m]) + 0.5 * amp[m];
      me[m] = 1e-5 * (1 + 0.5 * u(rng));
      const Real a = freq[m] * t;
      vx[m] = vt[m] * std::cos(a), vy[m] = vt[m] * std::sin(a), vz[m] = 0.01 * u(rng);
    }
    ContactBatch b{n,   nx.data(), ny.data(), nz.data(), ov.data(), me.data(), vx.data(),
                   vy.data(), vz.data(), mu, slot.data(), fx.data(), fy.data(), fz.data(),
                   tx.data(), ty.data(), tz.data(), fn.data(), cap, scratch.data()};
    evaluate_batch(law, b, hb.data(), dt, lanes);
    for (std::size_t m = 0; m < n; ++m) {
      if (!(ov[m] > 0)) {  // the force loop calls neither path for a pair that is apart
        hs[slot[m]] = {};
        hb[slot[m]] = {};
        continue;
      }
      ContactState c;
      c.n = Vec3(nx[m], ny[m], nz[m]);
      c.overlap = ov[m];
      c.m_eff = me[m];
      c.v_rel = Vec3(vx[m], vy[m], vz[m]);
      c.mu = mu;
      const ContactResult r = law.evaluate(c, hs[slot[m]].law, dt);
      ASSERT_TRUE(same_bits(r.force.x(), fx[m]) && same_bits(r.force.y(), fy[m]) &&
                  same_bits(r.force.z(), fz[m]))
          << "step " << s << " contact " << m << ": " << r.force.transpose() << " vs " << fx[m]
          << " " << fy[m] << " " << fz[m];
      ASSERT_TRUE(same_bits(r.tangential.x(), tx[m]) && same_bits(r.tangential.y(), ty[m]) &&
                  same_bits(r.tangential.z(), tz[m]));
      ASSERT_TRUE(same_bits(r.normal, fn[m]));
      const auto a = hs[slot[m]].law.save(), bb = hb[slot[m]].law.save();
      for (std::size_t f = 0; f < a.size(); ++f)
        ASSERT_TRUE(same_bits(a[f], bb[f])) << "history field " << f << " at step " << s;
      loaded += r.normal > 0;
      slid += r.tangential.norm() >= mu * r.normal * (1 - 1e-12) && r.normal > 0;
    }
  }
  // The sequence went through the branches: loaded contacts, and sliding ones among them.
  EXPECT_GT(loaded, n * steps / 4);
  EXPECT_GT(slid, 100u);
}

TEST(ContactBatch, LinearSpringDashpotLanesEqualEvaluateBitForBit) {
  LinearSpringDashpot law;
  law.p.k = 375, law.p.k_t = 375, law.p.beta = LinearSpringDashpot::beta_from_restitution(0.5);
  for (LaneIsa isa : supported_isas()) expect_batch_matches_scalar(law, 11, lane_kernels(isa));
}

TEST(ContactBatch, WaltonBraunLanesEqualEvaluateBitForBit) {
  WaltonBraun law;
  law.p = {375, 1500, 375, 1. / 3};
  for (LaneIsa isa : supported_isas()) {
    law.p.gamma = 1. / 3;
    expect_batch_matches_scalar(law, 12, lane_kernels(isa));
    law.p.gamma = 0.5;  // the std::pow path
    expect_batch_matches_scalar(law, 13, lane_kernels(isa));
  }
}

// The force loop runs the widest variant this CPU supports: on a CPU with AVX-512 a generic build
// still evaluates 8 contacts per instruction.
TEST(ContactBatch, ForceLoopUsesTheWidestVariantTheCpuSupports) {
  EXPECT_EQ(lane_kernels().isa, supported_isas().back());
  EXPECT_EQ(lane_kernels(LaneIsa::generic).isa, LaneIsa::generic);
}

}  // namespace
}  // namespace fz::dem
