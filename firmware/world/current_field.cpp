#include "firmware/world/current_field.hpp"

#include <cmath>

#include "firmware/core/fmath.hpp"

namespace rdv::world {
namespace {

bool finite(float x) { return std::isfinite(x); }
bool finite(double x) { return std::isfinite(x); }

// Spreading weights in grid units (header, "HADCP blending"): sigma_h = 1 horizontal spacing,
// sigma_z = 0.5 vertical spacing, both cut at 3 sigma.
constexpr float kCutH = 3.0f;         // 3 sigma_h, in nodes
constexpr float kCutZ = 1.5f;         // 3 sigma_z, in nodes
constexpr float kInvTwoSigH2 = 0.5f;  // 1 / (2 * 1^2)
constexpr float kInvTwoSigZ2 = 2.0f;  // 1 / (2 * 0.5^2)

}  // namespace

// One accepted HADCP cell: fractional grid coordinates and innovation (measured - sampled).
struct CurrentField::CellInnovation {
  float fi, fj, fk;
  float du, dv;
};

Status CurrentField::init(const hal::CurrentForecastView& f) {
  ready_ = false;
  if (f.u_mps == nullptr || f.v_mps == nullptr || f.w_mps == nullptr) return Status::InvalidArgument;
  if (f.nx < 2 || f.ny < 2 || f.nz < 1) return Status::InvalidArgument;
  if (f.nx > cap::kCurrentMaxNodesXY || f.ny > cap::kCurrentMaxNodesXY || f.nz > cap::kCurrentMaxLayers) {
    return Status::Full;
  }
  if (!finite(f.spacing_xy_m) || !finite(f.spacing_z_m) || !finite(f.origin_north_m) || !finite(f.origin_east_m) ||
      !finite(f.origin_depth_m)) {
    return Status::NotFinite;
  }
  if (!(f.spacing_xy_m > 0.0f)) return Status::InvalidArgument;
  if (f.nz > 1 && !(f.spacing_z_m > 0.0f)) return Status::InvalidArgument;
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny * f.nz;
  // Check everything before copying anything, so a rejected forecast leaves no trace.
  for (std::size_t q = 0; q < n; ++q) {
    const float a = f.u_mps[q], b = f.v_mps[q], c = f.w_mps[q];
    if (!finite(a) || !finite(b) || !finite(c)) return Status::NotFinite;
    if (std::fabs(a) > kForecastMaxSpeedMps || std::fabs(b) > kForecastMaxSpeedMps ||
        std::fabs(c) > kForecastMaxSpeedMps) {
      return Status::OutOfRange;
    }
  }
  for (std::size_t q = 0; q < n; ++q) {
    uvw_[3 * q] = f.u_mps[q];
    uvw_[3 * q + 1] = f.v_mps[q];
    uvw_[3 * q + 2] = f.w_mps[q];
  }
  nx_ = f.nx;
  ny_ = f.ny;
  nz_ = f.nz;
  spacing_xy_m_ = f.spacing_xy_m;
  spacing_z_m_ = f.nz > 1 ? f.spacing_z_m : 1.0f;
  origin_north_m_ = f.origin_north_m;
  origin_east_m_ = f.origin_east_m;
  origin_depth_m_ = f.origin_depth_m;
  pending_change_mps_ = 0.0f;
  have_profile_ = false;
  last_profile_us_ = 0;
  ++version_;
  ready_ = true;
  return Status::Ok;
}

void CurrentField::set_significance_mps(float threshold) {
  if (finite(threshold) && threshold > 0.0f) significance_mps_ = threshold;
}

Vec3f CurrentField::node(std::uint16_t i, std::uint16_t j, std::uint16_t k) const {
  if (!ready_) return Vec3f::Zero();
  const std::size_t ii = i < nx_ ? i : nx_ - 1u, jj = j < ny_ ? j : ny_ - 1u, kk = k < nz_ ? k : nz_ - 1u;
  const std::size_t q = index(ii, jj, kk);
  return Vec3f(uvw_[3 * q], uvw_[3 * q + 1], uvw_[3 * q + 2]);
}

// Step 1 of the blending (docs/ocean-currents.md "HADCP blending"): the whole profile (count,
// nav, heading, depth, time). Ok, or why it is refused.
Status CurrentField::check_profile(const hal::HadcpProfile& p, const hal::NavEstimate& nav) const {
  if (!ready_) return Status::NotReady;
  if (p.count > hal::kHadcpMaxCells) return Status::OutOfRange;
  if (!nav.valid) return Status::InvalidArgument;
  if (!finite(nav.north_m) || !finite(nav.east_m) || !finite(p.beam_heading_rad) || !finite(p.depth_m))
    return Status::NotFinite;
  const float top = origin_depth_m_, bottom = origin_depth_m_ + spacing_z_m_ * static_cast<float>(nz_ - 1);
  if (p.depth_m < 0.0f || (nz_ > 1 && (p.depth_m < top || p.depth_m > bottom))) return Status::OutOfRange;
  const hal::TimeUs skew = p.time_us > nav.time_us ? p.time_us - nav.time_us : nav.time_us - p.time_us;
  if (skew > kMaxNavSkewUs || (have_profile_ && p.time_us <= last_profile_us_)) return Status::Stale;
  return Status::Ok;
}

// Steps 2 and 3: accept cells (each refusal counted with its reason) and compute their
// innovations against the grid before this profile, at fractional grid coordinates (vertical
// fk). Returns the number of cells written to `cells`.
std::size_t CurrentField::innovations(const hal::HadcpProfile& p, const hal::NavEstimate& nav, float fk,
                                      CellInnovation* cells) {
  const float cb = fm::cosf(p.beam_heading_rad), sb = fm::sinf(p.beam_heading_rad);
  const float n0 = static_cast<float>(nav.north_m), e0 = static_cast<float>(nav.east_m);
  const float north_max = origin_north_m_ + spacing_xy_m_ * static_cast<float>(nx_ - 1);
  const float east_max = origin_east_m_ + spacing_xy_m_ * static_cast<float>(ny_ - 1);
  std::size_t used = 0;
  for (std::size_t c = 0; c < p.count; ++c) {
    const hal::HadcpCell& cell = p.cells[c];
    CurrentRejects& why = stats_.cell_reasons;
    if (!finite(cell.range_m) || !finite(cell.vel_north_mps) || !finite(cell.vel_east_mps) ||
        !finite(cell.correlation)) {
      ++why.not_finite;
    } else if (!(cell.range_m > 0.0f) || cell.range_m > kHadcpMaxRangeM) {
      ++why.bad_range;
    } else if (std::sqrt(cell.vel_north_mps * cell.vel_north_mps + cell.vel_east_mps * cell.vel_east_mps) >
               kHadcpMaxSpeedMps) {
      ++why.too_fast;
    } else if (cell.correlation < kHadcpMinCorrelation) {
      ++why.low_correlation;
    } else {
      const float cn = n0 + cell.range_m * cb, ce = e0 + cell.range_m * sb;
      if (!finite(cn) || !finite(ce) || cn < origin_north_m_ || cn > north_max || ce < origin_east_m_ ||
          ce > east_max) {
        ++why.off_grid;
      } else {
        const Vec3f here = sample(cn, ce, p.depth_m);
        cells[used++] = CellInnovation{(cn - origin_north_m_) / spacing_xy_m_, (ce - origin_east_m_) / spacing_xy_m_,
                                       fk, cell.vel_north_mps - here.x(), cell.vel_east_mps - here.y()};
        continue;
      }
    }
    ++stats_.cells_rejected;
  }
  return used;
}

// Step 4: spread the innovations of `used` (>= 1) cells to the nodes within 3 sigma of any of
// them, with the weights of the header's scheme. Returns the largest node change.
float CurrentField::spread(const CellInnovation* cells, std::size_t used, float fk) {
  float lo_i = cells[0].fi, hi_i = cells[0].fi, lo_j = cells[0].fj, hi_j = cells[0].fj;
  for (std::size_t c = 1; c < used; ++c) {
    lo_i = cells[c].fi < lo_i ? cells[c].fi : lo_i;
    hi_i = cells[c].fi > hi_i ? cells[c].fi : hi_i;
    lo_j = cells[c].fj < lo_j ? cells[c].fj : lo_j;
    hi_j = cells[c].fj > hi_j ? cells[c].fj : hi_j;
  }
  auto first = [](float x) { return x <= 0.0f ? std::size_t{0} : static_cast<std::size_t>(std::ceil(x)); };
  auto last = [](float x, std::uint16_t n) {
    const float top_node = static_cast<float>(n - 1);
    return static_cast<std::size_t>(std::floor(x < top_node ? x : top_node));
  };
  const std::size_t i_lo = first(lo_i - kCutH), i_hi = last(hi_i + kCutH, nx_);
  const std::size_t j_lo = first(lo_j - kCutH), j_hi = last(hi_j + kCutH, ny_);
  const std::size_t k_lo = nz_ > 1 ? first(fk - kCutZ) : 0, k_hi = nz_ > 1 ? last(fk + kCutZ, nz_) : 0;

  float max_change = 0.0f;
  for (std::size_t k = k_lo; k <= k_hi; ++k) {
    const float dk = static_cast<float>(k) - fk;
    if (nz_ > 1 && (dk > kCutZ || dk < -kCutZ)) continue;
    const float ez = nz_ > 1 ? dk * dk * kInvTwoSigZ2 : 0.0f;
    for (std::size_t j = j_lo; j <= j_hi; ++j) {
      for (std::size_t i = i_lo; i <= i_hi; ++i) {
        float wsum = 0.0f, nu = 0.0f, nv = 0.0f;
        for (std::size_t c = 0; c < used; ++c) {
          const float di = static_cast<float>(i) - cells[c].fi, dj = static_cast<float>(j) - cells[c].fj;
          const float d2 = di * di + dj * dj;
          if (d2 > kCutH * kCutH) continue;
          const float wgt = fm::expf(-(d2 * kInvTwoSigH2 + ez));
          wsum += wgt;
          nu += wgt * cells[c].du;
          nv += wgt * cells[c].dv;
        }
        if (wsum <= 0.0f) continue;
        // Optimal-interpolation-like nudge: the node trusts the cells as much as their summed
        // weight compares with the forecast's weight R, and never takes more than the gain.
        const float scale = kBlendGain / (wsum + kBlendForecastWeight);
        const float du = scale * nu, dv = scale * nv;
        const std::size_t q = index(i, j, k);
        uvw_[3 * q] += du;
        uvw_[3 * q + 1] += dv;
        const float change = std::sqrt(du * du + dv * dv);
        max_change = change > max_change ? change : max_change;
      }
    }
  }
  return max_change;
}

Status CurrentField::assimilate(const hal::HadcpProfile& p, const hal::NavEstimate& nav) {
  stats_.last_max_correction_mps = 0.0f;
  const Status refused = check_profile(p, nav);
  if (refused != Status::Ok) {
    ++stats_.profiles_rejected;
    return refused;
  }
  last_profile_us_ = p.time_us;
  have_profile_ = true;

  const float fk = nz_ > 1 ? (p.depth_m - origin_depth_m_) / spacing_z_m_ : 0.0f;
  CellInnovation cells[hal::kHadcpMaxCells];
  const std::size_t used = innovations(p, nav, fk, cells);
  if (used == 0) return Status::Empty;
  const float max_change = spread(cells, used, fk);

  stats_.cells_used += static_cast<std::uint32_t>(used);
  ++stats_.profiles_used;
  stats_.last_max_correction_mps = max_change;
  // The sum of per-profile maxima bounds the change of any node since the last bump (triangle
  // inequality), so the signal is never late; it may come early when corrections cancel.
  pending_change_mps_ += max_change;
  if (pending_change_mps_ > significance_mps()) {
    ++version_;
    pending_change_mps_ = 0.0f;
  }
  return Status::Ok;
}

}  // namespace rdv::world
