// The knot-data codec of the mesh formats: grid knot data (the comment's full interval vectors,
// the legacy .om string's before/after form) and quad knot data (per strip, keyed by vertex
// indices), all read through JsonReader.
#include "nurbsub/formats/knot_codec.hpp"

#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/numbers.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"
#include "json_read.hpp"
#include "knot_json.hpp"

namespace nurbsub {

namespace {

using VH = Mesh::VertexHandle;
using HH = Mesh::HalfedgeHandle;
using json = nlohmann::json;

std::string edge_words(Index a, Index b) {
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void number(std::string& out, double x) {
  out += shortest(x);
}

// The strip interval of every strip (its first edge's), after checking that every quad's
// opposite edges carry the same bits.
std::vector<double> strip_intervals(const PolyTopology& t, const Strips& s,
                                    const std::vector<double>& iv) {
  for (Index e = 0; e < t.edge_count; ++e)
    if (!std::isfinite(iv[std::size_t(e)])) {
      const Index h = t.edge_halfedge[e];
      throw InputError(edge_words(t.from[h], t.to(h)) + ": interval " + shortest(iv[std::size_t(e)]) +
                       " is not finite");
    }
  for (Index f = 0; f < t.face_count(); ++f) {
    if (t.face_size(f) != 4) continue;
    const Index h0 = t.first_halfedge(f);
    for (Index k = 0; k < 2; ++k) {
      const Index ha = h0 + k, hb = h0 + k + 2;
      const double a = iv[std::size_t(t.edge[ha])], b = iv[std::size_t(t.edge[hb])];
      if (!same_bits(a, b))
        throw InputError("face " + std::to_string(f) + ": opposite edges " +
                         edge_words(t.from[ha], t.to(ha)) + " and " + edge_words(t.from[hb], t.to(hb)) +
                         " have different intervals " + shortest(a) + " and " + shortest(b) +
                         " (intervals must be constant along each strip)");
    }
  }
  std::vector<double> out(std::size_t(s.count));
  for (Index k = 0; k < s.count; ++k) out[std::size_t(k)] = iv[std::size_t(s.first_edge[std::size_t(k)])];
  return out;
}

// ---- Grid knot data ---------------------------------------------------------------------------

using ordered_json = nlohmann::ordered_json;

std::string grid_words(Index nu, Index nv, bool pu, bool pv) {
  return std::to_string(nu) + " x " + std::to_string(nv) + " (" + (pu ? "periodic" : "open") +
         " x " + (pv ? "periodic" : "open") + ")";
}

// `text` as a JSON object of version 1.
json parse_versioned(const JsonReader& r, const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    r.fail("", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) r.fail("", "expected a JSON object, got " + json_what_is(j));
  const json& version = r.require(j, "", "version");
  if (!version.is_number_integer() || version.get<long long>() != 1)
    r.fail("version", version.dump() + " is not a version this reader knows (1)");
  return j;
}

// A pair of non-negative integers, j[key].
std::pair<int, int> int_pair(const JsonReader& r, const json& j, const char* key, const char* of) {
  const json& p = r.array(r.require(j, "", key), key, of);
  if (p.size() != 2) r.fail(key, std::string("expected two ") + of + ", got " + std::to_string(p.size()));
  constexpr int most = std::numeric_limits<int>::max();
  return {r.integer(p[0], json_element(key, 0), 0, most), r.integer(p[1], json_element(key, 1), 0, most)};
}

// The grid size and corner of a grid knot object.
void read_grid_frame(const JsonReader& r, const json& j, Index& nu, Index& nv, GridOrientation& corner) {
  const auto [a, b] = int_pair(r, j, "points", "point counts [nu, nv]");
  nu = a;
  nv = b;
  const auto [o, n] = int_pair(r, j, "corner", "vertex indices [node (0,0), node (1,0)]");
  corner = {o, n};
}

void write_grid_frame(ordered_json& j, const GridTopology& g) {
  j["version"] = 1;
  j["points"] = {g.nu, g.nv};
  j["corner"] = {g.orientation().origin, g.orientation().u_next};
}

const json& direction_object(const JsonReader& r, const json& j, const char* key) {
  return r.object(r.require(j, "", key), key, "the direction's degree and knots");
}

// A grid knot comment as read: full interval vectors, weights by vertex.
struct GridComment {
  Index nu = 0, nv = 0;
  GridOrientation corner;
  Direction u, v;
  std::optional<std::vector<double>> weights;
};

GridComment parse_grid_comment(const std::string& text) {
  const JsonReader r("knot comment");
  const json j = parse_versioned(r, text);
  r.only_keys(j, "", {"version", "points", "corner", "u", "v", "weights"});
  GridComment c;
  read_grid_frame(r, j, c.nu, c.nv, c.corner);
  c.u = r.direction(direction_object(r, j, "u"), "u").dir;
  c.v = r.direction(direction_object(r, j, "v"), "v").dir;
  if (const json* w = JsonReader::optional(j, "weights")) c.weights = r.numbers(*w, "weights");
  return c;
}

// A grid knot comment laid out on the mesh's grid (recovered with the stored corner).
GridKnots comment_on_mesh(const Mesh& mesh, const std::string& text, LinkCheck links) {
  const std::string where = "knot comment";
  GridComment c = parse_grid_comment(text);
  GridKnots k;
  k.grid = recover_grid(mesh, c.corner, links);
  const GridTopology& g = k.grid;
  if (g.nu != c.nu || g.nv != c.nv || g.periodic_u != c.u.periodic || g.periodic_v != c.v.periodic)
    throw InputError("the mesh is a " + grid_words(g.nu, g.nv, g.periodic_u, g.periodic_v) +
                     " grid but its " + where + " describes " +
                     grid_words(c.nu, c.nv, c.u.periodic, c.v.periodic));
  for (Direction* d : {&c.u, &c.v}) {
    const Index points = d == &c.u ? g.nu : g.nv;
    const Index expected = d->periodic ? points : points + d->degree;
    if (Index(d->intervals.size()) != expected)
      throw InputError(where + ": " + std::to_string(d->intervals.size()) + " " + (d == &c.u ? "u" : "v") +
                       " intervals, degree " + std::to_string(d->degree) + " " +
                       (d->periodic ? "periodic" : "open") + " with " + std::to_string(points) +
                       " points needs " + std::to_string(expected));
  }
  k.u = std::move(c.u);
  k.v = std::move(c.v);
  if (c.weights) {
    const std::vector<double>& w = *c.weights;
    if (w.size() != mesh.n_vertices())
      throw InputError(where + ": " + std::to_string(w.size()) + " weights for " +
                       std::to_string(mesh.n_vertices()) + " vertices");
    k.weights.resize(std::size_t(g.nu * g.nv));
    for (Index p = 0; p < g.nu * g.nv; ++p)
      k.weights[std::size_t(p)] = w[std::size_t(g.node(p / g.nv, p % g.nv).idx())];
  }
  return k;
}

std::string encode_grid_comment(const Mesh& mesh, const GridTopology* grid) {
  const std::optional<GridKnots> k = grid_knots(mesh, grid);
  const GridTopology& g = k->grid;
  ordered_json j;
  write_grid_frame(j, g);
  for (const Direction* d : {&k->u, &k->v}) {
    ordered_json dj;
    dj["degree"] = d->degree;
    dj["periodic"] = d->periodic;
    dj["origin"] = d->origin;
    dj["intervals"] = d->intervals;
    j[d == &k->u ? "u" : "v"] = dj;
  }
  if (!k->weights.empty()) {
    std::vector<double> by_vertex(mesh.n_vertices());
    for (Index p = 0; p < g.nu * g.nv; ++p)
      by_vertex[std::size_t(g.node(p / g.nv, p % g.nv).idx())] = k->weights[std::size_t(p)];
    j["weights"] = by_vertex;
  }
  return j.dump();
}

void decode_grid_comment(Mesh& mesh, const std::string& text, LinkCheck links, GridTopology* grid) {
  GridKnots k = comment_on_mesh(mesh, text, links);
  set_knot_data(mesh, k.grid, k.u, k.v, k.weights);
  if (grid) *grid = std::move(k.grid);
}

// The legacy string: the fields of GridKnotHeader, each direction's header keys beside
// "before" and "after".
GridKnotHeader parse_legacy_knots(const std::string& text) {
  const JsonReader r(std::string("knot data (mesh property ") + kLegacyKnotsProperty + ")");
  const json j = parse_versioned(r, text);
  r.only_keys(j, "", {"version", "points", "corner", "u", "v"});
  GridKnotHeader k;
  read_grid_frame(r, j, k.nu, k.nv, k.corner);
  for (const char* key : {"u", "v"}) {
    const json& d = direction_object(r, j, key);
    r.only_keys(d, key, {"degree", "periodic", "origin", "before", "after"});
    DirectionHeader& h = key[0] == 'u' ? k.u : k.v;
    h.degree = r.integer(r.require(d, key, "degree"), json_member(key, "degree"), 1, kMaxDegree);
    h.periodic = r.boolean(r.require(d, key, "periodic"), json_member(key, "periodic"));
    h.origin = r.number(r.require(d, key, "origin"), json_member(key, "origin"));
    h.before = r.intervals(r.require(d, key, "before"), json_member(key, "before"));
    h.after = r.intervals(r.require(d, key, "after"), json_member(key, "after"));
  }
  return k;
}

}  // namespace

void convert_legacy_knot_data(Mesh& mesh) {
  OpenMesh::MPropHandleT<std::string> h;
  if (!mesh.get_property_handle(h, kLegacyKnotsProperty)) return;
  const GridKnotHeader k = parse_legacy_knots(mesh.property(h));
  mesh.remove_property(h);
  set_grid_knot_header(mesh, k);
}

Surface grid_comment_surface(const Mesh& mesh, const std::string& text, LinkCheck links) {
  if (is_quad_knot_comment(text))
    throw InputError("the knot comment holds quad-mesh knot data (per strip), not that of a grid surface");
  GridKnots k = comment_on_mesh(mesh, text, links);
  return grid_surface(mesh, k.grid, std::move(k.u), std::move(k.v), std::move(k.weights));
}

KnotKind knot_kind(const Mesh& mesh) {
  if (has_knot_data(mesh)) return KnotKind::grid;
  auto& m = const_cast<Mesh&>(mesh);
  if (stored_degree(mesh) || OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(m, kQuadIntervalProperty))
    return KnotKind::quad;
  return KnotKind::none;
}

void append_quad_knots(std::string& out, const Mesh& mesh, bool every_strip, const char* sep,
                       bool with_degree) {
  const std::optional<int> degree = stored_degree(mesh);
  if (degree && with_degree) {
    out += sep;
    out += "\"degree\": " + std::to_string(*degree);
  }
  const std::vector<double> iv = edge_intervals(mesh);
  const std::vector<double> hr = halfedge_ratios(mesh);
  const std::vector<double> w = vertex_weights(mesh);
  if (mesh.n_faces() > 0) {
    const PolyTopology t = topology_from_mesh(mesh);
    const Strips s = find_strips(t);
    const std::vector<double> per_strip = strip_intervals(t, s, iv);
    // Each strip is named by its edge of smallest (lower, higher) vertex pair, smaller vertex
    // first, and the strips are listed in that order: the text depends on the vertices and
    // faces only, not on how edges are numbered.
    std::vector<std::pair<Index, Index>> name(std::size_t(s.count), {-1, -1});
    for (Index e = 0; e < t.edge_count; ++e) {
      const Index he = t.edge_halfedge[e];
      const Index a = t.from[he], b = t.to(he);
      const std::pair<Index, Index> p{std::min(a, b), std::max(a, b)};
      auto& n = name[std::size_t(s.of_edge[std::size_t(e)])];
      if (n.first < 0 || p < n) n = p;
    }
    std::vector<Index> order(std::size_t(s.count));
    for (Index k = 0; k < s.count; ++k) order[std::size_t(k)] = k;
    std::sort(order.begin(), order.end(), [&](Index a, Index b) { return name[std::size_t(a)] < name[std::size_t(b)]; });
    out += sep;
    out += "\"intervals\": [";
    bool first = true;
    for (const Index k : order) {
      const double h = per_strip[std::size_t(k)];
      if (!every_strip && same_bits(h, 1.0)) continue;
      out += first ? "[" : ", [";
      first = false;
      out += std::to_string(name[std::size_t(k)].first) + ", " + std::to_string(name[std::size_t(k)].second) + ", ";
      number(out, h);
      out += ']';
    }
    out += ']';
    if (!hr.empty()) {
      // One ratio per strip: from the first edge of the strip that has one, written from the
      // halfedge whose value the other is 1 minus (so set_strip_ratio gives both back bit for
      // bit).
      std::vector<char> done(std::size_t(s.count), 0);
      std::string entries;
      for (auto e : mesh.edges()) {
        const Index k = s.of_edge[std::size_t(e.idx())];
        if (done[std::size_t(k)]) continue;
        const HH h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
        const double r0 = hr[std::size_t(h0.idx())], r1 = hr[std::size_t(h1.idx())];
        if (std::isnan(r0) && std::isnan(r1)) continue;
        done[std::size_t(k)] = 1;
        const bool use0 = !std::isnan(r0) && (std::isnan(r1) || same_bits(r1, 1.0 - r0));
        const HH h = use0 ? h0 : h1;
        const double r = use0 ? r0 : (std::isnan(r1) ? 1.0 - r0 : r1);
        entries += entries.empty() ? "[" : ", [";
        entries += std::to_string(mesh.from_vertex_handle(h).idx()) + ", " +
                   std::to_string(mesh.to_vertex_handle(h).idx()) + ", ";
        number(entries, r);
        entries += ']';
      }
      out += sep;
      out += "\"ratios\": [" + entries + "]";
    }
  }
  if (!w.empty()) {
    out += sep;
    out += "\"weights\": [";
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (i) out += ", ";
      number(out, w[i]);
    }
    out += ']';
  }
}

void apply_quad_knots(Mesh& mesh, const json& obj, const std::string& prefix) {
  auto fail = [&](const std::string& where, const std::string& what) {
    throw InputError(prefix + where + ": " + what);
  };
  const Index nv = Index(mesh.n_vertices());
  auto vertex = [&](const json& j, const std::string& where) -> Index {
    if (!j.is_number_integer() && !(j.is_number() && j.get<double>() == std::floor(j.get<double>())))
      fail(where, "expected a vertex index, got " + j.dump());
    const double x = j.get<double>();
    if (!(x >= 0 && x < double(nv)))
      fail(where, "vertex " + j.dump() + " is out of range (the mesh has " + std::to_string(nv) +
                      " vertices, numbered from 0)");
    return Index(x);
  };
  auto finite = [&](const json& j, const std::string& where) {
    if (!j.is_number()) fail(where, "expected a number, got " + j.dump());
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(where, "the number is not finite");
    return x;
  };
  // [i, j, x] entries: the halfedge i -> j and x.
  struct Entry {
    HH h;
    Index a, b;
    double x;
  };
  auto entries = [&](const char* key) {
    std::vector<Entry> out;
    auto it = obj.find(key);
    if (it == obj.end()) return out;
    if (!it->is_array()) fail(key, "expected an array of [i, j, value] entries, got " + it->dump());
    for (std::size_t k = 0; k < it->size(); ++k) {
      const std::string where = std::string(key) + "[" + std::to_string(k) + "]";
      const json& e = (*it)[k];
      if (!e.is_array() || e.size() != 3) fail(where, "expected [i, j, value], got " + e.dump());
      const Index a = vertex(e[0], where + "[0]"), b = vertex(e[1], where + "[1]");
      const HH h = mesh.find_halfedge(VH(int(a)), VH(int(b)));
      if (!h.is_valid()) fail(where, edge_words(a, b) + " is not an edge of the mesh");
      out.push_back({h, a, b, finite(e[2], where + "[2]")});
    }
    return out;
  };
  if (auto it = obj.find("degree"); it != obj.end()) {
    if (!it->is_number_integer() || it->get<long long>() < 1 || it->get<long long>() > kMaxDegree)
      fail("degree", "expected an integer in 1.." + std::to_string(kMaxDegree) + ", got " + it->dump());
    set_degree(mesh, int(it->get<long long>()));
  }
  const std::vector<Entry> intervals = entries("intervals");
  const std::vector<Entry> ratios = entries("ratios");
  if (!intervals.empty()) {
    const PolyTopology t = topology_from_mesh(mesh);
    const Strips s = find_strips(t);
    std::vector<double> per_edge(mesh.n_edges(), 1.0);
    std::vector<Index> set_by(std::size_t(s.count), -1);
    for (std::size_t k = 0; k < intervals.size(); ++k) {
      const Entry& e = intervals[k];
      const std::string where = "intervals[" + std::to_string(k) + "]";
      if (e.x < 0) fail(where, edge_words(e.a, e.b) + ": interval " + shortest(e.x) + " is negative");
      const Index st = s.of_edge[std::size_t(mesh.edge_handle(e.h).idx())];
      if (set_by[std::size_t(st)] >= 0) {
        const Entry& o = intervals[std::size_t(set_by[std::size_t(st)])];
        if (!same_bits(o.x, e.x)) {
          const auto face = mesh.face_handle(e.h).is_valid() ? mesh.face_handle(e.h)
                                                             : mesh.opposite_face_handle(e.h);
          fail(where, "face " + std::to_string(face.idx()) + ": " + edge_words(e.a, e.b) + " is in the strip of " +
                          edge_words(o.a, o.b) + " (intervals[" + std::to_string(set_by[std::size_t(st)]) +
                          "]), opposite edges of quads carry one interval, but the two entries give " +
                          shortest(o.x) + " and " + shortest(e.x));
        }
        continue;
      }
      set_by[std::size_t(st)] = Index(k);
    }
    for (Index e = 0; e < t.edge_count; ++e) {
      const Index by = set_by[std::size_t(s.of_edge[std::size_t(e)])];
      if (by >= 0) per_edge[std::size_t(e)] = intervals[std::size_t(by)].x;
    }
    set_edge_intervals(mesh, per_edge);
  }
  for (std::size_t k = 0; k < ratios.size(); ++k) {
    const Entry& e = ratios[k];
    if (!(e.x > 0 && e.x < 1))
      fail("ratios[" + std::to_string(k) + "]", edge_words(e.a, e.b) + ": ratio " + shortest(e.x) +
                                                   " is not inside (0, 1)");
    set_strip_ratio(mesh, e.h, e.x);
  }
  if (auto it = obj.find("weights"); it != obj.end()) {
    if (!it->is_array()) fail("weights", "expected an array of numbers, got " + it->dump());
    if (it->size() != mesh.n_vertices())
      fail("weights", std::to_string(it->size()) + " weights for " + std::to_string(mesh.n_vertices()) +
                          " vertices");
    std::vector<double> w;
    w.reserve(it->size());
    for (std::size_t k = 0; k < it->size(); ++k) {
      const std::string where = "weights[" + std::to_string(k) + "]";
      const double x = finite((*it)[k], where);
      if (!(x > 0)) fail(where, "weight " + shortest(x) + " is not positive");
      w.push_back(x);
    }
    set_weights(mesh, w);
  }
}

std::vector<double> quad_face_areas(const Mesh& mesh) {
  std::vector<double> out;
  if (knot_kind(mesh) != KnotKind::quad) return out;
  const std::vector<double> iv = edge_intervals(mesh);
  out.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    double sum = 0;
    int n = 0;
    std::array<double, 2> first{};
    for (auto h : mesh.fh_range(f)) {
      const double x = iv[std::size_t(mesh.edge_handle(h).idx())];
      if (n < 2) first[std::size_t(n)] = x;
      sum += x;
      ++n;
    }
    const double mean = n ? sum / n : 0.0;
    out.push_back(n == 4 ? first[0] * first[1] : mean * mean);
  }
  return out;
}

bool is_quad_knot_comment(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  auto it = j.find("type");
  return it != j.end() && it->is_string() && it->get<std::string>() == "quad";
}

std::optional<std::string> encode_knot_comment(const Mesh& mesh, const GridTopology* grid) {
  switch (knot_kind(mesh)) {
    case KnotKind::none:
      return std::nullopt;
    case KnotKind::grid:
      return encode_grid_comment(mesh, grid);
    case KnotKind::quad:
      break;
  }
  std::string out = "{\"type\": \"quad\", \"version\": 1";
  append_quad_knots(out, mesh, false, ", ");
  out += '}';
  // Compact, as the grid comment: no white space (PLY splits long comments over several lines
  // and trims each piece), and no string in it holds any.
  std::erase(out, ' ');
  return out;
}

void decode_knot_comment(Mesh& mesh, const std::string& text, LinkCheck links, GridTopology* grid) {
  if (!is_quad_knot_comment(text)) {
    decode_grid_comment(mesh, text, links, grid);
    return;
  }
  const json j = json::parse(text);
  auto v = j.find("version");
  if (v == j.end() || !v->is_number_integer() || v->get<long long>() != 1)
    throw InputError("quad knot comment: \"version\" is not 1 (this reader knows version 1)");
  JsonReader("quad knot comment").only_keys(j, "", {"type", "version", "degree", "intervals", "ratios", "weights"});
  remove_quad_knot_data(mesh);
  apply_quad_knots(mesh, j, "quad knot comment: ");
}

}  // namespace nurbsub
