// The characteristic map's control net and its checks (characteristic_map.hpp).
#include "nurbsub/analysis/characteristic_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {
namespace {

using C = std::complex<double>;

double cross(C a, C b) { return a.real() * b.imag() - a.imag() * b.real(); }

// Orientation of segments: whether closed segments ab and cd meet.
int orient(C a, C b, C c, double tol) {
  const double v = cross(b - a, c - a);
  return v > tol ? 1 : v < -tol ? -1 : 0;
}
bool on_segment(C a, C b, C p) {
  return std::min(a.real(), b.real()) <= p.real() && p.real() <= std::max(a.real(), b.real()) &&
         std::min(a.imag(), b.imag()) <= p.imag() && p.imag() <= std::max(a.imag(), b.imag());
}
bool segments_meet(C a, C b, C c, C d, double tol) {
  const int o1 = orient(a, b, c, tol), o2 = orient(a, b, d, tol), o3 = orient(c, d, a, tol),
            o4 = orient(c, d, b, tol);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

}  // namespace

CharacteristicMap characteristic_map(const SubdivisionMatrix& m) {
  const EvSpectrum sp = ev_spectrum(m);
  const int n = m.valence, P = m.per_sector, c = m.centre, R = m.rings;
  Eigen::VectorXcd v = sp.blocks[1].vectors.col(0);
  CharacteristicMap cm;
  cm.points.assign(std::size_t(m.size()), C(0, 0));
  auto at = [&](int k, int i, int j) -> int {
    k = ((k % n) + n) % n;
    if (c) {  // positions i = 1..R, j = 0..R; (0, j) is (j, 0) of the next sector
      if (i == 0 && j == 0) return 0;
      if (i == 0) return c + ((k + 1) % n) * P + (j - 1) * (R + 1);
      return c + k * P + (i - 1) * (R + 1) + j;
    }
    return k * P + i * (R + 1) + j;
  };
  // Phase: sector 0's first ring point (1, 0) on the positive real axis; around a face, its
  // corner (0, 0) (the only point per sector at degree 2).
  const C ref = v[c ? at(0, 1, 0) - c : at(0, 0, 0)];
  if (std::abs(ref) > 0) v *= std::abs(ref) / ref;
  for (int k = 0; k < n; ++k) {
    const C w = std::polar(1.0, 2 * std::numbers::pi * k / n);
    for (int p = 0; p < P; ++p) cm.points[std::size_t(c + k * P + p)] = w * v[p];
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < R; ++j)
        cm.cells.push_back({at(k, i, j), at(k, i + 1, j), at(k, i + 1, j + 1), at(k, i, j + 1)});
    if (!c) {
      // The strip across the face's k-th edge, between sector k's j axis and sector k + 1's i
      // axis.
      for (int j = 0; j < R; ++j)
        cm.cells.push_back({at(k + 1, j, 0), at(k, 0, j), at(k, 0, j + 1), at(k + 1, j + 1, 0)});
    }
  }
  if (!c) {
    std::vector<int> face;
    for (int k = 0; k < n; ++k) face.push_back(at(k, 0, 0));
    cm.cells.push_back(face);
  }
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j <= R; ++j) cm.boundary.push_back(at(k, R, j));
    for (int i = R - 1; i >= (c ? 1 : 0); --i) cm.boundary.push_back(at(k, i, R));
  }
  check_characteristic_net(cm);
  return cm;
}

void check_characteristic_net(CharacteristicMap& cm) {
  // Checks, with a tolerance relative to the net's size.
  double scale = 0;
  for (C z : cm.points) scale = std::max(scale, std::abs(z));
  const double tol = 1e-12 * scale * scale;
  int sign = 0;
  bool mixed = false;
  for (const auto& cell : cm.cells) {
    const std::size_t q = cell.size();
    for (std::size_t a = 0; a < q; ++a) {
      const C p = cm.points[std::size_t(cell[a])];
      const C nx = cm.points[std::size_t(cell[(a + 1) % q])];
      const C pv = cm.points[std::size_t(cell[(a + q - 1) % q])];
      const double x = cross(nx - p, pv - p);
      const int s = x > tol ? 1 : x < -tol ? -1 : 0;
      if (s == 0 || (sign != 0 && s != sign)) mixed = true;
      if (sign == 0) sign = s;
    }
  }
  cm.regular = !mixed && sign != 0;
  cm.orientation = cm.regular ? sign : 0;
  bool simple = true;
  const std::size_t B = cm.boundary.size();
  for (std::size_t a = 0; a < B && simple; ++a)
    for (std::size_t b = a + 1; b < B && simple; ++b) {
      if (b == a + 1 || (a == 0 && b + 1 == B)) continue;  // neighbours share a corner
      const C p0 = cm.points[std::size_t(cm.boundary[a])], p1 = cm.points[std::size_t(cm.boundary[(a + 1) % B])];
      const C q0 = cm.points[std::size_t(cm.boundary[b])], q1 = cm.points[std::size_t(cm.boundary[(b + 1) % B])];
      if (segments_meet(p0, p1, q0, q1, tol)) simple = false;
    }
  cm.injective = cm.regular && simple && B >= 3;
}

namespace {

// The d + 1 uniform B-spline basis values at t in [0, 1] on integer knots, leftmost first, and
// their derivatives (Cox-de Boor, as The NURBS Book's BasisFuns with knots U_k = k).
void basis(int d, double t, std::vector<double>& N, std::vector<double>& dN) {
  auto values = [&](int p, std::vector<double>& out) {
    out.assign(std::size_t(p + 1), 0.0);
    std::vector<double> left(std::size_t(p + 1)), right(std::size_t(p + 1));
    out[0] = 1;
    for (int j = 1; j <= p; ++j) {
      left[std::size_t(j)] = t + j - 1;
      right[std::size_t(j)] = j - t;
      double saved = 0;
      for (int r = 0; r < j; ++r) {
        const double tmp = out[std::size_t(r)] / (right[std::size_t(r + 1)] + left[std::size_t(j - r)]);
        out[std::size_t(r)] = saved + right[std::size_t(r + 1)] * tmp;
        saved = left[std::size_t(j - r)] * tmp;
      }
      out[std::size_t(j)] = saved;
    }
  };
  values(d, N);
  std::vector<double> low;
  values(d - 1, low);
  dN.assign(std::size_t(d + 1), 0.0);
  for (int r = 0; r <= d; ++r)
    dN[std::size_t(r)] = (r < d ? -low[std::size_t(r)] : 0.0) + (r > 0 ? low[std::size_t(r - 1)] : 0.0);
}

}  // namespace

PatchCheck characteristic_map_patches(const SchemeOptions& opt) {
  const int d = opt.degree;
  if (opt.boundary)
    throw InputError("the patch check of the characteristic map is for interior EVs (a boundary vertex's "
                     "matrix has no rotation symmetry)");
  if (d % 2 == 0)
    throw InputError("the patch check of the characteristic map is for odd degrees (the per-face rules)");
  const int m = (d - 1) / 2, a = m + 1, Rb = 3 * m + 2, n = opt.valence;
  SchemeOptions big = opt;
  big.rings = std::max(opt.rings, Rb);
  const SubdivisionMatrix M = subdivision_matrix(big, true);
  const EvSpectrum sp = ev_spectrum(M);
  const Eigen::VectorXcd v = sp.blocks[1].vectors.col(0);
  const int R = M.rings;
  const C w1 = std::polar(1.0, -2 * std::numbers::pi / n);
  // Control point at grid (i, j) of the half-plane around ray 0 (i >= 1; j < 0 is sector n - 1).
  auto ctrl = [&](int i, int j) -> C {
    if (j >= 0) return v[(i - 1) * (R + 1) + j];
    return w1 * v[(-j - 1) * (R + 1) + i];
  };
  std::vector<double> Nu, dNu, Nv, dNv;
  auto eval = [&](double x, double y, C& p, C& du, C& dv) {
    const int i = std::min(int(std::floor(x)), 2 * a - 1), j = std::min(int(std::floor(y)), 2 * a - 1);
    basis(d, x - i, Nu, dNu);
    basis(d, y - j, Nv, dNv);
    p = du = dv = 0;
    for (int r = 0; r <= d; ++r)
      for (int q = 0; q <= d; ++q) {
        const C c = ctrl(i - m + r, j - m + q);
        p += Nu[std::size_t(r)] * Nv[std::size_t(q)] * c;
        du += dNu[std::size_t(r)] * Nv[std::size_t(q)] * c;
        dv += Nu[std::size_t(r)] * dNv[std::size_t(q)] * c;
      }
  };
  PatchCheck pc;
  pc.rings = R;
  double scale = 0;
  for (Index k = 0; k < v.size(); ++k) scale = std::max(scale, std::abs(v[k]));
  int sign = 0;
  bool mixed = false;
  C p, du, dv;
  for (int i = a; i < 2 * a; ++i)
    for (int j = -2 * a; j < 2 * a; ++j) {
      ++pc.patches;
      for (int s = 0; s <= 4; ++s)
        for (int t = 0; t <= 4; ++t) {
          eval(i + 0.25 * s, j + 0.25 * t, p, du, dv);
          const double jac = cross(du, dv);
          const int sg = jac > 1e-12 * scale * scale ? 1 : jac < -1e-12 * scale * scale ? -1 : 0;
          if (sg == 0 || (sign != 0 && sg != sign)) mixed = true;
          if (sign == 0) sign = sg;
          ++pc.samples;
        }
    }
  pc.regular = !mixed && sign != 0;
  // The boundary square of radius 2a: in the frame of ray k the segment x = 2a, y in [-2a, 2a)
  // (the top of sector k - 1's square and the right side of sector k's).
  std::vector<C> curve;
  const int per_unit = 4;
  for (int k = 0; k < n; ++k) {
    const C wk = std::polar(1.0, 2 * std::numbers::pi * k / n);
    for (int q = 0; q < 4 * a * per_unit; ++q) {
      eval(2.0 * a, -2.0 * a + double(q) / per_unit, p, du, dv);
      curve.push_back(wk * p);
    }
  }
  double turn = 0;
  for (std::size_t q = 0; q < curve.size(); ++q) turn += std::arg(curve[(q + 1) % curve.size()] / curve[q]);
  pc.winding = turn / (2 * std::numbers::pi);
  bool simple = true;
  const std::size_t B = curve.size();
  double cs = 0;
  for (C z : curve) cs = std::max(cs, std::abs(z));
  for (std::size_t x = 0; x < B && simple; ++x)
    for (std::size_t y = x + 2; y < B && simple; ++y) {
      if (x == 0 && y + 1 == B) continue;
      if (segments_meet(curve[x], curve[x + 1], curve[y], curve[(y + 1) % B], 1e-13 * cs * cs)) simple = false;
    }
  pc.injective = pc.regular && simple && std::abs(std::abs(pc.winding) - 1) < 1e-6;
  return pc;
}

}  // namespace nurbsub
