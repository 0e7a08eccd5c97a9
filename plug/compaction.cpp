// Bulk-density laws rho_b(P): checks and evaluation.
#include "plug/compaction.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plug/errors.hpp"

namespace fz::plug {

namespace {
void require_density(double rho, const char* name) {
  if (!(rho > 0.0 && rho <= 2.5e4)) {
    std::ostringstream m;
    m << name << " = " << rho << " kg/m^3 must be in (0, 25000] kg/m^3";
    throw InputError(m.str());
  }
}
}  // namespace

BulkDensityLaw BulkDensityLaw::constant(double rho) {
  require_density(rho, "bulk_density");
  BulkDensityLaw law;
  law.rho_0_ = rho;
  law.rho_inf_ = rho;
  return law;
}

BulkDensityLaw BulkDensityLaw::exponential(double rho_0, double rho_inf, double p_ref) {
  require_density(rho_0, "bulk_density.rho_0");
  require_density(rho_inf, "bulk_density.rho_inf");
  if (rho_inf < rho_0) throw InputError("bulk_density.rho_inf must be >= bulk_density.rho_0");
  if (!(p_ref > 0.0) || !std::isfinite(p_ref)) {
    throw InputError("bulk_density.p_ref must be finite and > 0 Pa");
  }
  BulkDensityLaw law;
  law.kind_ = Kind::exponential;
  law.rho_0_ = rho_0;
  law.rho_inf_ = rho_inf;
  law.p_ref_ = p_ref;
  return law;
}

BulkDensityLaw BulkDensityLaw::table(Table1D rho_of_P) {
  rho_of_P.require_range(1e-300, 2.5e4, "0 < rho_b <= 25000 kg/m^3");
  rho_of_P.require_non_decreasing();
  BulkDensityLaw law;
  law.kind_ = Kind::table;
  law.table_ = std::move(rho_of_P);
  return law;
}

double BulkDensityLaw::at(double P) const noexcept {
  switch (kind_) {
    case Kind::constant: return rho_0_;
    // saturating exponential compaction (a common empirical form; see docs/plug-model.md §5)
    case Kind::exponential: return rho_inf_ - (rho_inf_ - rho_0_) * std::exp(-std::max(P, 0.0) / p_ref_);
    case Kind::table: return table_(P);
  }
  return rho_0_;
}

double BulkDensityLaw::min_value() const noexcept {
  return kind_ == Kind::table ? table_.min_value() : rho_0_;
}

bool BulkDensityLaw::is_constant() const noexcept {
  return kind_ == Kind::constant || (kind_ == Kind::table && table_.is_constant()) ||
         (kind_ == Kind::exponential && rho_inf_ == rho_0_);
}

}  // namespace fz::plug
