// Text producers of the analysis (text.hpp).
#include "nurbsub/analysis/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace nurbsub {
namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string complex_json(std::complex<double> z) {
  if (std::abs(z.imag()) <= 1e-12 * std::max(1.0, std::abs(z))) return num(z.real());
  std::string s = "[";
  s += num(z.real());
  s += ", ";
  s += num(z.imag());
  s += "]";
  return s;
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += num(v[i]);
  }
  return s + "]";
}

// Weights of the edge and face neighbours (odd degree: positions (1, 0) and (1, 1) of each
// sector) or of the face's corners (even degree: (0, 0) of each sector).
void neighbour_weights(const SubdivisionMatrix& m, const LimitStencil& ls, std::vector<double>& edge,
                       std::vector<double>& face) {
  const int n = m.valence, P = m.per_sector, c = m.centre;
  for (int k = 0; k < n; ++k)
    for (int p = 0; p < P; ++p) {
      const auto pos = m.positions[std::size_t(p)];
      const double w = ls.full[c + k * P + p];
      if (c && pos[0] == 1 && pos[1] == 0) edge.push_back(w);
      if (c && pos[0] == 1 && pos[1] == 1) face.push_back(w);
      if (!c && pos[0] == 0 && pos[1] == 0) face.push_back(w);
    }
}

}  // namespace

std::string matrix_market(const SubdivisionMatrix& m) {
  std::ostringstream o;
  Index nnz = 0;
  for (Index r = 0; r < m.S.rows(); ++r)
    for (Index c = 0; c < m.S.cols(); ++c) nnz += m.S(r, c) != 0;
  o << "%%MatrixMarket matrix coordinate real general\n";
  if (m.boundary)
    o << "% nurbsub subdivision matrix: degree " << m.degree << ", boundary vertex of " << m.valence
      << " faces, " << to_string(*m.boundary) << ", rule " << m.rule << ", " << m.rings
      << " rings; row/column 1 is the vertex, then sector by sector, then the points on the last "
         "boundary edge (docs/analysis.md)\n";
  else
    o << "% nurbsub subdivision matrix: degree " << m.degree << ", valence " << m.valence << ", rule "
      << m.rule << ", " << m.rings << " rings" << (m.face_centred ? " around an extraordinary face" : "")
      << "; row/column 1 is the centre (odd degree), then sector by sector (docs/analysis.md)\n";
  o << m.S.rows() << " " << m.S.cols() << " " << nnz << "\n";
  for (Index r = 0; r < m.S.rows(); ++r)
    for (Index c = 0; c < m.S.cols(); ++c)
      if (m.S(r, c) != 0) o << r + 1 << " " << c + 1 << " " << num(m.S(r, c)) << "\n";
  return o.str();
}

std::string analysis_json(const SubdivisionMatrix& m, const EvSpectrum& sp, const LimitStencil& ls,
                          const CharacteristicMap& cm, const PatchCheck* patches) {
  std::ostringstream o;
  o << "{\"degree\": " << m.degree << ", \"valence\": " << m.valence << ", \"rule\": \"" << m.rule
    << "\", \"rings\": " << m.rings << ", \"face_centred\": " << (m.face_centred ? "true" : "false")
    << ", \"size\": " << m.size() << ", \"eigenvalues\": [";
  for (std::size_t i = 0; i < sp.values.size(); ++i) o << (i ? ", " : "") << complex_json(sp.values[i]);
  o << "], \"blocks\": [";
  for (std::size_t b = 0; b < sp.blocks.size(); ++b) {
    o << (b ? ", " : "") << "{\"frequency\": " << sp.blocks[b].frequency << ", \"eigenvalues\": [";
    for (Index i = 0; i < sp.blocks[b].values.size(); ++i)
      o << (i ? ", " : "") << complex_json(sp.blocks[b].values[i]);
    o << "]}";
  }
  o << "], \"lambda\": " << num(sp.lambda) << ", \"mu0\": " << num(sp.mu0) << ", \"mu2\": " << num(sp.mu2)
    << ", \"residuals\": {\"lambda2_minus_mu0\": " << num(sp.residual0())
    << ", \"lambda2_minus_mu2\": " << num(sp.residual2()) << "}";
  auto tf = [](bool b) { return b ? "true" : "false"; };
  if (patches)
    o << ", \"characteristic_map\": {\"regular\": " << tf(patches->regular) << ", \"injective\": "
      << tf(patches->injective) << ", \"check\": \"patches\", \"rings\": " << patches->rings
      << ", \"winding\": " << num(patches->winding) << ", \"net\": {\"regular\": " << tf(cm.regular)
      << ", \"injective\": " << tf(cm.injective) << "}}";
  else
    o << ", \"characteristic_map\": {\"regular\": " << tf(cm.regular) << ", \"injective\": " << tf(cm.injective)
      << ", \"check\": \"net\"}";
  std::vector<double> edge, face;
  neighbour_weights(m, ls, edge, face);
  o << ", \"limit_stencil\": {\"center\": " << (m.centre ? num(ls.centre) : "null") << ", \"edge\": " << list(edge)
    << ", \"face\": " << list(face) << ", \"sector\": [";
  for (std::size_t p = 0; p < ls.sector.size(); ++p)
    o << (p ? ", " : "") << "[" << m.positions[p][0] << ", " << m.positions[p][1] << ", " << num(ls.sector[p]) << "]";
  o << "]}, \"checks\": {\"row_sum_error\": " << num(m.row_sum_error)
    << ", \"outside_weight\": " << num(m.outside_weight) << "}}\n";
  return o.str();
}

std::string analysis_text(const SubdivisionMatrix& m, const EvSpectrum& sp, const LimitStencil& ls,
                          const CharacteristicMap& cm, const PatchCheck* patches) {
  std::ostringstream o;
  o.precision(10);
  o << "degree " << m.degree << ", valence " << m.valence << ", rule " << m.rule << ", " << m.rings
    << " rings" << (m.face_centred ? " around an extraordinary face" : "") << ": " << m.size() << " x "
    << m.size() << " (invariant: largest weight outside " << m.outside_weight << ", row sums within "
    << m.row_sum_error << ")\n";
  o << "lambda " << sp.lambda << "\nmu0    " << sp.mu0 << "  (lambda^2 - mu0 = " << sp.residual0()
    << ")\nmu2    " << sp.mu2 << "  (lambda^2 - mu2 = " << sp.residual2() << ")\n";
  o << "eigenvalues:";
  const std::size_t shown = std::min<std::size_t>(sp.values.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto z = sp.values[i];
    if (std::abs(z.imag()) <= 1e-12)
      o << " " << z.real();
    else
      o << " (" << z.real() << (z.imag() < 0 ? "" : "+") << z.imag() << "i)";
  }
  if (shown < sp.values.size()) o << " ... (" << sp.values.size() << " in all)";
  if (patches)
    o << "\ncharacteristic map (B-spline patches, " << patches->rings << " rings): "
      << (patches->regular ? "regular" : "NOT regular") << ", " << (patches->injective ? "injective" : "NOT injective");
  o << "\ncharacteristic map (control net): " << (cm.regular ? "regular" : "NOT regular") << ", "
    << (cm.injective ? "injective" : "NOT injective") << "\n";
  std::vector<double> edge, face;
  neighbour_weights(m, ls, edge, face);
  o << "limit stencil: centre " << ls.centre << ", edge " << (edge.empty() ? 0.0 : edge[0]) << " x "
    << edge.size() << ", face " << (face.empty() ? 0.0 : face[0]) << " x " << face.size() << "\n";
  return o.str();
}

namespace {

std::string complex_list_json(const std::vector<std::complex<double>>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + complex_json(v[i]);
  return s + "]";
}

void complex_list_text(std::ostream& o, const std::vector<std::complex<double>>& v, std::size_t most) {
  const std::size_t shown = std::min(v.size(), most);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto z = v[i];
    if (std::abs(z.imag()) <= 1e-12)
      o << " " << z.real();
    else
      o << " (" << z.real() << (z.imag() < 0 ? "" : "+") << z.imag() << "i)";
  }
  if (shown < v.size()) o << " ... (" << v.size() << " in all)";
}

}  // namespace

std::string boundary_analysis_json(const SubdivisionMatrix& m, const BoundarySpectrum& bs) {
  std::ostringstream o;
  o << "{\"degree\": " << m.degree << ", \"faces\": " << m.valence << ", \"edges\": " << m.valence + 1
    << ", \"boundary\": \"" << (m.boundary ? to_string(*m.boundary) : std::string()) << "\", \"rule\": \""
    << m.rule << "\", \"rings\": " << m.rings << ", \"size\": " << m.size()
    << ", \"eigenvalues\": " << complex_list_json(bs.values)
    << ", \"curve_eigenvalues\": " << complex_list_json(bs.curve)
    << ", \"interior_eigenvalues\": " << complex_list_json(bs.interior)
    << ", \"lambda_interior\": " << num(bs.lambda_interior) << ", \"max_imag\": " << num(bs.max_imag)
    << ", \"checks\": {\"row_sum_error\": " << num(m.row_sum_error) << ", \"outside_weight\": "
    << num(m.outside_weight) << ", \"curve_coupling\": " << num(bs.curve_coupling) << "}}\n";
  return o.str();
}

std::string boundary_analysis_text(const SubdivisionMatrix& m, const BoundarySpectrum& bs) {
  std::ostringstream o;
  o.precision(10);
  o << "degree " << m.degree << ", boundary vertex of " << m.valence << (m.valence == 1 ? " face (" : " faces (")
    << m.valence + 1 << " edges), " << (m.boundary ? to_string(*m.boundary) : std::string()) << ", rule "
    << m.rule << ", " << m.rings << " rings: " << m.size() << " x " << m.size()
    << " (invariant: largest weight outside " << m.outside_weight << ", row sums within " << m.row_sum_error
    << "; curve rows on interior points " << bs.curve_coupling << ")\n";
  o << "boundary curve:";
  complex_list_text(o, bs.curve, 12);
  o << "\ninterior:";
  complex_list_text(o, bs.interior, 12);
  int above = 0;  // eigenvalues strictly between the curve's 1/2 and 1
  for (const auto& z : bs.values) above += std::abs(z) > 0.5 + 1e-9 && std::abs(z - 1.0) > 1e-9;
  o << "\nlambda interior " << bs.lambda_interior << " ("
    << (std::abs(bs.lambda_interior - 0.5) <= 1e-12 ? "equal to" : bs.lambda_interior > 0.5 ? "above" : "below")
    << " the boundary curve's 1/2; " << above << (above == 1 ? " eigenvalue" : " eigenvalues")
    << " between 1/2 and 1)\neigenvalues:";
  complex_list_text(o, bs.values, 12);
  o << "\n";
  return o.str();
}

std::string tune_json(const TuneOptions& opt, const TuneResult& r) {
  std::ostringstream o;
  o << "{\"degree\": " << opt.degree << ", \"valence\": " << opt.valence << ", \"alpha\": " << num(r.alpha)
    << ", \"beta\": " << num(r.beta) << ", \"gamma\": " << num(r.gamma)
    << ", \"zeta\": " << (r.zeta ? num(*r.zeta) : "null") << ", \"lambda\": " << num(r.lambda)
    << ", \"mu0\": " << num(r.mu0) << ", \"mu2\": " << num(r.mu2)
    << ", \"criterion\": \"" << (opt.gamma ? "gamma given" : "beta = gamma") << "\"}\n";
  return o.str();
}

std::string tune_text(const TuneOptions& opt, const TuneResult& r) {
  std::ostringstream o;
  o.precision(10);
  o << "degree " << opt.degree << ", valence " << opt.valence << " ("
    << (opt.gamma ? "gamma given" : "beta = gamma") << "):\nalpha " << r.alpha << "\nbeta  " << r.beta
    << "\ngamma " << r.gamma << "\n";
  if (r.zeta) o << "zeta  " << *r.zeta << "\n";
  o << "lambda " << r.lambda << ", lambda^2 " << r.lambda * r.lambda << ", mu0 " << r.mu0 << ", mu2 " << r.mu2
    << "\n";
  return o.str();
}

std::string characteristic_map_svg(const CharacteristicMap& cm) {
  double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
  for (auto z : cm.points) {
    lo_x = std::min(lo_x, z.real());
    hi_x = std::max(hi_x, z.real());
    lo_y = std::min(lo_y, z.imag());
    hi_y = std::max(hi_y, z.imag());
  }
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 1e-300});
  const double size = 800, pad = 20, s = (size - 2 * pad) / span;
  auto X = [&](std::complex<double> z) { return pad + (z.real() - lo_x) * s; };
  auto Y = [&](std::complex<double> z) { return pad + (hi_y - z.imag()) * s; };
  std::ostringstream o;
  o.precision(8);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\"" << size
    << "\" viewBox=\"0 0 " << size << " " << size << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const auto& cell : cm.cells) {
    o << "<polygon fill=\"#cfe0f5\" stroke=\"#1f4e8c\" stroke-width=\"1\" points=\"";
    for (int q : cell) o << X(cm.points[std::size_t(q)]) << "," << Y(cm.points[std::size_t(q)]) << " ";
    o << "\"/>\n";
  }
  o << "<polygon fill=\"none\" stroke=\"black\" stroke-width=\"2\" points=\"";
  for (int q : cm.boundary) o << X(cm.points[std::size_t(q)]) << "," << Y(cm.points[std::size_t(q)]) << " ";
  o << "\"/>\n<text x=\"" << pad << "\" y=\"" << size - 6 << "\" font-family=\"sans-serif\" font-size=\"14\">"
    << "characteristic map (control net): " << (cm.regular ? "regular" : "not regular") << ", "
    << (cm.injective ? "injective" : "not injective") << "</text>\n</svg>\n";
  return o.str();
}

std::string characteristic_map_obj(const CharacteristicMap& cm) {
  std::ostringstream o;
  o.precision(17);
  o << "# nurbsub characteristic map (control net of block 1's eigenvector of lambda)\n";
  for (auto z : cm.points) o << "v " << z.real() << " " << z.imag() << " 0\n";
  for (const auto& cell : cm.cells) {
    o << "f";
    for (int q : cell) o << " " << q + 1;
    o << "\n";
  }
  return o.str();
}

}  // namespace nurbsub
