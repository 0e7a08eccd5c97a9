// Triangulation of the analytic walls and the legacy-VTK writers.
#include "app/output/vtk_scene.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <fmt/core.h>

namespace fz::coupling {

namespace {
using dem::Real;
using dem::Vec3;
constexpr Real kPi = std::numbers::pi;

struct Mesher {
  Triangles& t;
  int wall;
  dem::WallFrame frame;
  int add(const Vec3& p_wall) {
    t.points.push_back(frame.to_lab(p_wall));
    return static_cast<int>(t.points.size()) - 1;
  }
  // A quad grid over (u, v) in [0,1]^2 mapped by f, nu x nv cells.
  template <class F>
  void grid(F&& f, int nu, int nv) {
    const int base = static_cast<int>(t.points.size());
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j) add(f(Real(i) / nu, Real(j) / nv));
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const int a = base + i * (nv + 1) + j, b = a + nv + 1;
        t.cells.push_back({a, b, b + 1});
        t.cells.push_back({a, b + 1, a + 1});
        t.wall.push_back(wall);
        t.wall.push_back(wall);
      }
  }
};

Vec3 cyl(Real x, Real r, Real th) { return {x, r * std::cos(th), r * std::sin(th)}; }

void mesh(Mesher& m, const dem::HelicalFlight& f, int per_turn) {
  const auto& p = f.params();
  const Real b = f.helix_b(), a = f.axial_thickness(), Rt = f.tip_radius();
  for (int j = 0; j < p.starts; ++j) {
    // Centre of start j: x_c(θ) = x0 + b (θ − θ0 − 2π j / n) (helical_flight.hpp): the full band
    // where it is inside [x0, x1], then the flat-cut end pieces (helical_flight.hpp: the band cut
    // by the planes x = x0 and x = x1).
    const Real thj = p.start_angle + 2 * kPi * j / p.starts;
    const Real th0 = thj + 0.5 * a / b;
    const Real th_end = thj + (p.x1 - p.x0 - 0.5 * a) / b;
    const int n = std::max(2, static_cast<int>(std::ceil((th_end - th0) / (2 * kPi) * per_turn)));
    auto xc = [&](Real th) { return p.x0 + b * (th - thj); };
    for (const Real side : {0.5 * a, -0.5 * a})  // pushing (+x) and trailing flank
      m.grid([&](Real u, Real v) {
        const Real th = th0 + u * (th_end - th0);
        return cyl(xc(th) + side, p.root_radius + v * (Rt - p.root_radius), th);
      }, n, 4);
    m.grid([&](Real u, Real v) {  // crest
      const Real th = th0 + u * (th_end - th0);
      return cyl(xc(th) - 0.5 * a + v * a, Rt, th);
    }, n, 1);
    const int ne = std::max(2, per_turn * static_cast<int>(std::ceil(a / (2 * kPi * b) * 8)) / 8);
    const Real Rr = p.root_radius, H = Rt - p.root_radius;
    // Start piece, θ in [θ_j − a/2b, θ_j + a/2b]: the pushing flank only (the trailing one is cut
    // away), the crest from x0, and the cap in the plane x = x0.
    const Real ts = thj - 0.5 * a / b;
    m.grid([&](Real u, Real v) {
      const Real th = ts + u * (th0 - ts);
      return cyl(xc(th) + 0.5 * a, Rr + v * H, th);
    }, ne, 4);
    m.grid([&](Real u, Real v) {
      const Real th = ts + u * (th0 - ts);
      return cyl(p.x0 + v * (xc(th) + 0.5 * a - p.x0), Rt, th);
    }, ne, 1);
    m.grid([&](Real u, Real v) { return cyl(p.x0, Rr + v * H, ts + u * (th0 - ts)); }, ne, 4);
    // End piece, θ in [θ_end, θ_end + a/b]: the trailing flank, the crest to x1, the cap at x1.
    const Real te = th_end + a / b;
    m.grid([&](Real u, Real v) {
      const Real th = th_end + u * (te - th_end);
      return cyl(xc(th) - 0.5 * a, Rr + v * H, th);
    }, ne, 4);
    m.grid([&](Real u, Real v) {
      const Real th = th_end + u * (te - th_end);
      const Real lo = xc(th) - 0.5 * a;
      return cyl(lo + v * (p.x1 - lo), Rt, th);
    }, ne, 1);
    m.grid([&](Real u, Real v) { return cyl(p.x1, Rr + v * H, th_end + u * (te - th_end)); }, ne, 4);
  }
}

// The throat's four vertical walls, from where they meet the barrel up to z_top.
void mesh(Mesher& m, const dem::HopperThroat& h) {
  const auto& p = h.params();
  const Real R = p.barrel_radius, hl = 0.5 * p.length, hw = 0.5 * p.width;
  auto z_barrel = [R](Real y) { return std::sqrt(std::max(Real(0), R * R - y * y)); };
  for (const Real x : {p.x - hl, p.x + hl})  // up- and downstream walls, across y
    m.grid([&](Real u, Real v) {
      const Real y = -hw + u * 2 * hw;
      return Vec3(x, y, z_barrel(y) + v * (p.z_top - z_barrel(y)));
    }, 16, 8);
  for (const Real y : {-hw, hw})  // side walls, along x
    m.grid([&](Real u, Real v) {
      const Real zb = z_barrel(y);
      return Vec3(p.x - hl + u * 2 * hl, y, zb + v * (p.z_top - zb));
    }, 16, 8);
}

void mesh_cylinder(Mesher& m, Real r, Real x0, Real x1, int per_turn) {
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / (2 * kPi * r / per_turn))));
  m.grid([&](Real u, Real v) { return cyl(x0 + v * (x1 - x0), r, 2 * kPi * u); }, per_turn, nx);
}

}  // namespace

Triangles triangulate_walls(const dem::System& sys, int per_turn) {
  Triangles t;
  const auto& p = sys.particles();
  Real xlo = 0, xhi = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    xlo = k ? std::min(xlo, p.x[k].x()) : p.x[k].x();
    xhi = k ? std::max(xhi, p.x[k].x()) : p.x[k].x();
  }
  for (std::size_t k = 0; k < sys.walls().size(); ++k) {
    const auto& w = sys.walls()[k];
    Mesher m{t, static_cast<int>(k), dem::WallFrame(w.motion)};
    if (const auto* f = std::get_if<dem::HelicalFlight>(&w.shape)) mesh(m, *f, per_turn);
    if (const auto* r = std::get_if<dem::ScrewRoot>(&w.shape))
      mesh_cylinder(m, r->params().radius0, r->params().x0, r->params().x1, per_turn);
    if (const auto* b = std::get_if<dem::Barrel>(&w.shape))
      mesh_cylinder(m, b->params().radius, xlo, xhi, per_turn);
    if (const auto* h = std::get_if<dem::HopperThroat>(&w.shape)) mesh(m, *h);
  }
  return t;
}

void write_vtk_scene(const std::filesystem::path& folder, const dem::System& sys) {
  const Triangles t = triangulate_walls(sys);
  {
    std::ofstream out(folder / "walls.vtk");
    out << "# vtk DataFile Version 3.0\nfeedzone walls\nASCII\nDATASET POLYDATA\n";
    out << fmt::format("POINTS {} double\n", t.points.size());
    for (const auto& q : t.points) out << fmt::format("{:.9g} {:.9g} {:.9g}\n", q.x(), q.y(), q.z());
    out << fmt::format("POLYGONS {} {}\n", t.cells.size(), 4 * t.cells.size());
    for (const auto& c : t.cells) out << fmt::format("3 {} {} {}\n", c[0], c[1], c[2]);
    out << fmt::format("CELL_DATA {}\nSCALARS wall int 1\nLOOKUP_TABLE default\n", t.cells.size());
    for (int w : t.wall) out << w << "\n";
    if (!out) throw std::runtime_error("cannot write " + (folder / "walls.vtk").string());
  }
  const auto& p = sys.particles();
  std::ofstream out(folder / "pellets.vtk");
  out << "# vtk DataFile Version 3.0\nfeedzone pellets\nASCII\nDATASET POLYDATA\n";
  out << fmt::format("POINTS {} double\n", p.size());
  for (const auto& q : p.x) out << fmt::format("{:.9g} {:.9g} {:.9g}\n", q.x(), q.y(), q.z());
  out << fmt::format("VERTICES {} {}\n", p.size(), 2 * p.size());
  for (std::size_t k = 0; k < p.size(); ++k) out << "1 " << k << "\n";
  out << fmt::format("POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default\n", p.size());
  for (const auto r : p.radius) out << fmt::format("{:.9g}\n", r);
  out << "SCALARS id long 1\nLOOKUP_TABLE default\n";
  for (const auto id : p.id) out << id << "\n";
  out << "VECTORS velocity double\n";
  for (const auto& v : p.v) out << fmt::format("{:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
  if (!out) throw std::runtime_error("cannot write " + (folder / "pellets.vtk").string());
}

}  // namespace fz::coupling
