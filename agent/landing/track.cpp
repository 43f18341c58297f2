#include "agent/landing/track.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace aerie::landing {
namespace {

constexpr int kSubsteps = 64;  // chords per piece for the arc-length integration

Eigen::Vector2d bezier(const CubicPiece& c, double t) {
  const double m = 1 - t;
  return m * m * m * c.control[0] + 3 * m * m * t * c.control[1] + 3 * m * t * t * c.control[2] +
         t * t * t * c.control[3];
}

Eigen::Vector2d bezier_derivative(const CubicPiece& c, double t) {
  const double m = 1 - t;
  return 3 * m * m * (c.control[1] - c.control[0]) + 6 * m * t * (c.control[2] - c.control[1]) +
         3 * t * t * (c.control[3] - c.control[2]);
}

CubicPiece straight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {{a, a + (b - a) / 3, a + 2 * (b - a) / 3, b}};
}

// Arc of the circle (centre, r) from angle a0 to a0 + delta (delta < 0: clockwise).
CubicPiece arc(const Eigen::Vector2d& centre, double r, double a0, double delta) {
  const double a1 = a0 + delta;
  const double k = 4.0 / 3.0 * std::tan(std::abs(delta) / 4) * r;
  const double sign = delta < 0 ? -1 : 1;
  const Eigen::Vector2d p0 = centre + r * Eigen::Vector2d(std::cos(a0), std::sin(a0));
  const Eigen::Vector2d p3 = centre + r * Eigen::Vector2d(std::cos(a1), std::sin(a1));
  const Eigen::Vector2d t0 = sign * Eigen::Vector2d(-std::sin(a0), std::cos(a0));
  const Eigen::Vector2d t1 = sign * Eigen::Vector2d(-std::sin(a1), std::cos(a1));
  return {{p0, p0 + k * t0, p3 - k * t1, p3}};
}

// Linear interpolation of table `v` (uniform spacing) at fractional index x, clamped.
template <class T>
T lerp_table(const std::vector<T>& v, double x) {
  const double last = static_cast<double>(v.size() - 1);
  x = std::clamp(x, 0.0, last);
  const auto i = std::min(static_cast<std::size_t>(x), v.size() - 2);
  const double f = x - static_cast<double>(i);
  return v[i] * (1 - f) + v[i + 1] * f;
}

}  // namespace

Track::Track(std::vector<CubicPiece> pieces, double half_width_m, double step, double cell,
             double band)
    : pieces_(std::move(pieces)), half_width_(half_width_m), step_(step), cell_(cell) {
  if (pieces_.empty()) throw std::invalid_argument("track: no pieces");
  if (!(step > 0 && cell > 0 && band > 0))
    throw std::invalid_argument("track: sample step, grid cell and band must be positive");
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const auto& next = pieces_[(i + 1) % pieces_.size()];
    if ((pieces_[i].control[3] - next.control[0]).norm() > 1e-3)
      throw std::invalid_argument("track: piece " + std::to_string(i) +
                                  " does not end where the next begins");
  }
  // Arc length at p = i / (n kSubsteps), by chords.
  const std::size_t n = pieces_.size() * kSubsteps;
  s_of_p_.resize(n + 1);
  s_of_p_[0] = 0;
  Eigen::Vector2d prev = pieces_[0].control[0];
  for (std::size_t i = 1; i <= n; ++i) {
    const Eigen::Vector2d q =
        spline_point(static_cast<double>(i) / static_cast<double>(n) - (i == n ? 1e-12 : 0));
    s_of_p_[i] = s_of_p_[i - 1] + (q - prev).norm();
    prev = q;
  }
  length_ = s_of_p_.back();
  // Parameter, position and tangent at s = i * step: invert the table, evaluate the spline.
  const auto m = static_cast<std::size_t>(std::ceil(length_ / step_)) + 1;
  p_of_s_.resize(m);
  pos_.resize(m);
  tan_.resize(m);
  std::size_t k = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double s = std::min(static_cast<double>(i) * step_, length_);
    while (k + 1 < n && s_of_p_[k + 1] < s) ++k;
    const double ds = s_of_p_[k + 1] - s_of_p_[k];
    const double f = ds > 0 ? (s - s_of_p_[k]) / ds : 0;
    double p = (static_cast<double>(k) + f) / static_cast<double>(n);
    p = std::min(p, 1 - 1e-12);
    p_of_s_[i] = p;
    pos_[i] = spline_point(p);
    const double x = p * static_cast<double>(pieces_.size());
    const auto piece = std::min(static_cast<std::size_t>(x), pieces_.size() - 1);
    tan_[i] = bezier_derivative(pieces_[piece], x - static_cast<double>(piece)).normalized();
  }
  // Grid of nearest samples over the band round the centre line.
  Eigen::Vector2d lo = pos_[0], hi = pos_[0];
  for (const auto& q : pos_) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  grid_origin_ = lo - Eigen::Vector2d::Constant(band);
  nx_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * band) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * band) / cell_)) + 1;
  grid_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), -1);
  std::vector<float> best(grid_.size(), std::numeric_limits<float>::infinity());
  const int reach = static_cast<int>(std::ceil(band / cell_));
  for (std::size_t i = 0; i + 1 < pos_.size(); ++i) {  // the last sample repeats the first
    const Eigen::Vector2d g = (pos_[i] - grid_origin_) / cell_;
    const int cx = static_cast<int>(g.x()), cy = static_cast<int>(g.y());
    for (int y = std::max(0, cy - reach); y <= std::min(ny_ - 1, cy + reach); ++y)
      for (int x = std::max(0, cx - reach); x <= std::min(nx_ - 1, cx + reach); ++x) {
        const Eigen::Vector2d c = grid_origin_ + cell_ * Eigen::Vector2d(x + 0.5, y + 0.5);
        const auto d2 = static_cast<float>((c - pos_[i]).squaredNorm());
        if (d2 > band * band) continue;
        const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                                static_cast<std::size_t>(x);
        if (d2 < best[idx]) {
          best[idx] = d2;
          grid_[idx] = static_cast<std::int32_t>(i);
        }
      }
  }
}

Track Track::figure_eight(const TrackShape& sh) {
  const double r = sh.radius_m, d = sh.centre_distance_m / 2;
  if (!(r > 0 && d > r))
    throw std::invalid_argument(
        "figure eight: needs radius_m > 0 and centre_distance_m > 2 radius_m");
  const double alpha = std::asin(r / d), l = std::sqrt(d * d - r * r);
  const Eigen::Vector2d u(std::cos(alpha), std::sin(alpha)), w(std::cos(alpha), -std::sin(alpha));
  const double pi = std::numbers::pi, sweep = pi + 2 * alpha;
  constexpr int kArcs = 8;
  std::vector<CubicPiece> p;
  p.push_back(straight(-l * u, l * u));
  for (int i = 0; i < kArcs; ++i)
    p.push_back(arc({d, 0}, r, pi / 2 + alpha - i * sweep / kArcs, -sweep / kArcs));
  p.push_back(straight(l * w, -l * w));
  for (int i = 0; i < kArcs; ++i)
    p.push_back(arc({-d, 0}, r, pi / 2 - alpha + i * sweep / kArcs, sweep / kArcs));
  const Eigen::Rotation2Dd rot(sh.heading_deg * std::numbers::pi / 180);
  for (CubicPiece& c : p)
    for (Eigen::Vector2d& q : c.control) q = rot * q + sh.centre_m;
  return Track(std::move(p), sh.half_width_m);
}

Eigen::Vector2d Track::spline_point(double p) const {
  p -= std::floor(p);
  const double x = p * static_cast<double>(pieces_.size());
  const auto i = std::min(static_cast<std::size_t>(x), pieces_.size() - 1);
  return bezier(pieces_[i], x - static_cast<double>(i));
}

double Track::wrap(double s) const {
  if (s >= 0 && s < length_) return s;
  s = std::fmod(s, length_);
  return s < 0 ? s + length_ : s;
}

double Track::arc_length_at(double p) const {
  p -= std::floor(p);
  return lerp_table(s_of_p_, p * static_cast<double>(s_of_p_.size() - 1));
}

double Track::parameter_at(double s) const { return lerp_table(p_of_s_, wrap(s) / step_); }

Eigen::Vector2d Track::point(double s) const { return lerp_table(pos_, wrap(s) / step_); }

Eigen::Vector2d Track::tangent(double s) const {
  return lerp_table(tan_, wrap(s) / step_).normalized();
}

Eigen::Vector2d Track::tangent_unnormalised(double s) const {
  return lerp_table(tan_, wrap(s) / step_);
}

Eigen::Vector2d Track::position(double s, double offset) const {
  Eigen::Vector2d t;
  return position(s, offset, t);
}

Eigen::Vector2d Track::position(double s, double offset, Eigen::Vector2d& tangent) const {
  const double x = wrap(s) / step_;
  tangent = lerp_table(tan_, x);
  return lerp_table(pos_, x) + offset * Eigen::Vector2d(-tangent.y(), tangent.x());
}

std::optional<Track::Nearest> Track::nearest(const Eigen::Vector2d& q) const {
  const Eigen::Vector2d g = (q - grid_origin_) / cell_;
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() < nx_ && g.y() < ny_)) return std::nullopt;
  const std::int32_t i =
      grid_[static_cast<std::size_t>(static_cast<int>(g.y())) * static_cast<std::size_t>(nx_) +
            static_cast<std::size_t>(static_cast<int>(g.x()))];
  if (i < 0) return std::nullopt;
  const auto k = static_cast<std::size_t>(i);
  const Eigen::Vector2d t = tan_[k];
  const Eigen::Vector2d dq = q - pos_[k];
  const double s = wrap(static_cast<double>(k) * step_ + t.dot(dq));
  // One refinement at the projected arc length.
  const Eigen::Vector2d t2 = tangent(s);
  const Eigen::Vector2d dq2 = q - point(s);
  const double s2 = wrap(s + t2.dot(dq2));
  const Eigen::Vector2d t3 = tangent(s2);
  return Nearest{s2, t3.x() * (q - point(s2)).y() - t3.y() * (q - point(s2)).x()};
}

}  // namespace aerie::landing
