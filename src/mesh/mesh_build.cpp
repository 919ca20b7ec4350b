#include "nurbsub/mesh/mesh_build.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <memory>
#include <stdexcept>

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include "nurbsub/kernel/memory.hpp"

namespace nurbsub {

namespace {

using VH = Mesh::VertexHandle;
using FH = Mesh::FaceHandle;
using HH = Mesh::HalfedgeHandle;

// A corner in the list of its vertex's outgoing halfedges: the face runs prev -> vertex -> to,
// `halfedge` being vertex -> to. Flags in the spare top bits: kPaired once a face runs
// to -> vertex (the halfedge has a face on both sides), kLowest when the vertex is the face's
// lowest one (a duplicate face has the same lowest vertex, so it is only looked for there).
struct Outgoing {
  std::uint32_t to;
  std::uint32_t halfedge;
  std::uint32_t prev;
};
constexpr std::uint32_t kPaired = 1u << 31;
constexpr std::uint32_t kLowest = 1u << 31;

// Where a vertex's list is: from `begin` to the next vertex's begin, filled up to `fill`. Side
// by side, so that a vertex's bounds and fill level come in one cache line.
struct ListRange {
  std::uint32_t begin, fill;
};

// Corners are counted in uint32 and halfedges (at most two per corner) must leave kLowest free.
constexpr std::size_t kMaxCorners = std::size_t(1) << 29;

bool repeats_vertex(const int* face, Index k, std::vector<int>& scratch) {
  if (k <= 16) {  // the usual case: pairwise is cheaper than sorting
    for (Index a = 0; a < k; ++a)
      for (Index b = a + 1; b < k; ++b)
        if (face[a] == face[b]) return true;
    return false;
  }
  scratch.assign(face, face + k);
  std::sort(scratch.begin(), scratch.end());
  return std::adjacent_find(scratch.begin(), scratch.end()) != scratch.end();
}

// Walks the fan of a vertex through its outgoing list: from a corner to the one whose `to` is
// its `prev` (the next face round, across the edge entering the vertex). True when the walk
// meets every corner once, as one cycle or as one chain from the corner without a face on the
// other side to the one whose entering edge has none; `last` is then the chain's end (or -1).
// `lowest` counts the faces whose lowest vertex this is.
class FanWalk {
 public:
  bool single_fan(const Outgoing* list, std::uint32_t degree, int& first, int& last,
                  std::uint32_t& lowest) {
    int starts = 0;
    first = 0;
    lowest = 0;
    for (std::uint32_t i = 0; i < degree; ++i) {
      if (!(list[i].to & kPaired)) {
        ++starts;
        first = int(i);
      }
      lowest += (list[i].halfedge & kLowest) != 0;
    }
    if (starts > 1) return false;
    const bool sorted = degree > 16;  // long lists: binary search, not a scan
    if (sorted) {
      by_to_.clear();
      for (std::uint32_t i = 0; i < degree; ++i) by_to_.push_back({list[i].to & ~kPaired, int(i)});
      std::sort(by_to_.begin(), by_to_.end());
    }
    std::uint32_t count = 1;
    for (int i = first;;) {
      const int next = sorted ? find_sorted(list[i].prev) : find(list, degree, list[i].prev);
      if (next < 0) {  // the edge entering the vertex is on the boundary
        last = i;
        return starts == 1 && count == degree;
      }
      if (next == first) {
        last = -1;
        return starts == 0 && count == degree;
      }
      if (++count > degree) return false;
      i = next;
    }
  }

 private:
  static int find(const Outgoing* list, std::uint32_t degree, std::uint32_t to) {
    for (std::uint32_t i = 0; i < degree; ++i)
      if ((list[i].to & ~kPaired) == to) return int(i);
    return -1;
  }
  int find_sorted(std::uint32_t to) const {
    auto it = std::lower_bound(by_to_.begin(), by_to_.end(), std::pair<std::uint32_t, int>(to, -1));
    return it != by_to_.end() && it->first == to ? it->second : -1;
  }
  std::vector<std::pair<std::uint32_t, int>> by_to_;
};

// The faces through the outgoing lists: from the corner at one vertex to the corner at its `to`
// whose `prev` is that vertex (a single one, directed edges being unique by now).
class FaceLists {
 public:
  FaceLists(const Outgoing* outgoing, const ListRange* lists, Index largest_face)
      : outgoing_(outgoing), lists_(lists), largest_face_(std::size_t(largest_face)) {}

  // Whether two of the faces whose lowest vertex is `v` are on the same vertices.
  bool duplicate_at(std::uint32_t v) {
    vertices_.clear();
    starts_.clear();
    for (std::uint32_t p = lists_[v].begin; p < lists_[v + 1].begin; ++p)
      if (outgoing_[p].halfedge & kLowest) {
        starts_.push_back(vertices_.size());
        if (!append_vertices(v, outgoing_[p])) return true;  // cannot happen: refuse
        std::sort(vertices_.begin() + long(starts_.back()), vertices_.end());
      }
    starts_.push_back(vertices_.size());
    const std::size_t n = starts_.size() - 1;
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = i;
    auto less = [&](std::size_t a, std::size_t b) {
      return std::lexicographical_compare(face(a), face(a) + size(a), face(b), face(b) + size(b));
    };
    std::sort(order_.begin(), order_.end(), less);  // a handful, unless v is a fan's centre
    for (std::size_t i = 1; i < n; ++i)
      if (!less(order_[i - 1], order_[i])) return true;
    return false;
  }

 private:
  const int* face(std::size_t i) const { return vertices_.data() + starts_[i]; }
  std::size_t size(std::size_t i) const { return starts_[i + 1] - starts_[i]; }

  // Appends the vertices of the face through `corner`, a corner at `v`.
  bool append_vertices(std::uint32_t v, const Outgoing& corner) {
    const std::size_t begin = vertices_.size();
    vertices_.push_back(int(v));
    std::uint32_t from = v, at = corner.to & ~kPaired;
    while (at != v) {
      vertices_.push_back(int(at));
      const Outgoing* next = nullptr;
      for (std::uint32_t p = lists_[at].begin; p < lists_[at + 1].begin && !next; ++p)
        if (outgoing_[p].prev == from) next = &outgoing_[p];
      if (!next || vertices_.size() - begin > largest_face_) return false;
      from = at;
      at = next->to & ~kPaired;
    }
    return true;
  }

  const Outgoing* outgoing_;
  const ListRange* lists_;
  std::size_t largest_face_;
  std::vector<int> vertices_;  // the faces' sorted vertices, one after the other
  std::vector<std::size_t> starts_, order_;
};

// Huge-page advice for the reserved storage of the mesh's double and point properties.
template <class It>
void advise_property_arrays(It begin, It end) {
  for (It it = begin; it != end; ++it) {
    if (auto* d = dynamic_cast<OpenMesh::PropertyT<double>*>(*it))
      advise_huge_pages(d->data_vector().data(), d->data_vector().capacity() * sizeof(double));
    else if (auto* p = dynamic_cast<OpenMesh::PropertyT<Mesh::Point>*>(*it))
      advise_huge_pages(p->data_vector().data(),
                        p->data_vector().capacity() * sizeof(Mesh::Point));
  }
}

}  // namespace

namespace {

// Reserves and advises the mesh's arrays and those of its properties; leaves one element in each.
void reserve_fresh_mesh(Mesh& m, std::size_t n_vertices, std::size_t n_edges, std::size_t n_faces) {
  m.reserve(n_vertices, n_edges, n_faces);
  m.resize(1, 1, 1);  // an element in each array, to reach its storage
  advise_huge_pages(&m.vertex(Mesh::VertexHandle(0)), n_vertices * sizeof(Mesh::Vertex));
  advise_huge_pages(&m.edge(Mesh::EdgeHandle(0)), n_edges * sizeof(Mesh::Edge));
  advise_huge_pages(&m.face(Mesh::FaceHandle(0)), n_faces * sizeof(Mesh::Face));
  advise_property_arrays(m.vprops_begin(), m.vprops_end());
  advise_property_arrays(m.eprops_begin(), m.eprops_end());
  advise_property_arrays(m.fprops_begin(), m.fprops_end());
}

}  // namespace

void size_fresh_mesh(Mesh& m, std::size_t n_vertices, std::size_t n_edges, std::size_t n_faces) {
  reserve_fresh_mesh(m, n_vertices, n_edges, n_faces);
  m.resize(n_vertices, n_edges, n_faces);
}

void size_fresh_mesh(Mesh& m, std::size_t n_vertices, std::size_t n_edges, std::size_t n_faces,
                     const char* name, std::vector<double>&& values) {
  if (values.size() != n_edges) throw std::logic_error("size_fresh_mesh: one value per edge is needed");
  reserve_fresh_mesh(m, n_vertices, n_edges, n_faces);
  // The property at its full size already, so that the resize below leaves it as it is.
  auto p = OpenMesh::getOrMakeProperty<Mesh::EdgeHandle, double>(m, name);
  m.property(p.getRawProperty()).data_vector().swap(values);
  m.resize(n_vertices, n_edges, n_faces);
}

bool halfedge_links_match_openmesh() {
  static const bool match = [] {
    Mesh m;
    m.new_vertex(Mesh::Point(0, 0, 0));
    m.new_vertex(Mesh::Point(1, 0, 0));
    const Mesh::HalfedgeHandle h = m.new_edge(Mesh::VertexHandle(0), Mesh::VertexHandle(1));
    set_halfedge_links(m, h, {11, 12, 13, 14});
    return m.face_handle(h).idx() == 11 && m.to_vertex_handle(h).idx() == 12 &&
           m.next_halfedge_handle(h).idx() == 13 && m.prev_halfedge_handle(h).idx() == 14;
  }();
  return match;
}

bool build_manifold_mesh(std::vector<Mesh::Point>& points, const std::vector<Index>& face_starts,
                         const std::vector<int>& corners, Mesh& out) {
  if (face_starts.empty() || points.size() >= std::size_t(INT_MAX) ||
      corners.size() > kMaxCorners || face_starts.size() > kMaxCorners)
    return false;
  const std::size_t nv = points.size(), nf = face_starts.size() - 1;
  if (face_starts.front() != 0 || face_starts.back() != Index(corners.size())) return false;
  const int* corner = corners.data();

  // Faces: sizes, indices, repeated vertices; out-degrees, shifted by one to become the starts
  // of the outgoing lists.
  //
  // No huge pages here, for these arrays or the mesh's (unlike size_fresh_mesh): a file is
  // read in a process of its own as a rule, whose memory is fresh to the machine, and on a
  // virtual machine whose host takes back freed memory (as the benchmark machine's does), fresh
  // huge pages are much dearer to touch than small ones (docs/performance.md, "Huge pages").
  auto lists = std::make_unique_for_overwrite<ListRange[]>(nv + 1);
  std::fill(lists.get(), lists.get() + nv + 1, ListRange{0, 0});
  std::vector<int> scratch;
  Index largest_face = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const Index b = face_starts[f], e = face_starts[f + 1];
    if (e - b < 3) return false;  // also catches decreasing starts
    largest_face = std::max(largest_face, e - b);
    for (Index c = b; c < e; ++c) {
      const int v = corner[c];
      if (v < 0 || std::size_t(v) >= nv) return false;
      ++lists[std::size_t(v) + 1].begin;
    }
    if (repeats_vertex(corner + b, e - b, scratch)) return false;
  }
  for (std::size_t v = 0; v < nv; ++v) {
    lists[v + 1].begin += lists[v].begin;
    lists[v].fill = lists[v].begin;
  }

  // Corners into their vertex's list, in face order, each paired on the way with the opposite
  // one met before it. An edge is made where add_face would make it, at the first of its two
  // halfedges, and numbered as add_face numbers them (halfedge 2e runs along that face).
  // A vertex's fan is checked as soon as its last face is in (its list is still in cache): the
  // faces running into it are its faces, so its list is final then. The ends of a boundary
  // vertex's chain give its gap, linked once the mesh is written. Every element of the two
  // big arrays is written before it is read: no initialisation.
  auto outgoing = std::make_unique_for_overwrite<Outgoing[]>(corners.size());
  const auto corner_halfedge = std::make_unique_for_overwrite<std::uint32_t[]>(corners.size());
  struct Gap {
    std::uint32_t vertex, first_halfedge, last_halfedge;
  };
  std::vector<Gap> gaps;
  std::vector<std::uint32_t> shared_lowest;  // vertices that are the lowest of several faces
  FanWalk walk;
  auto fan_is_single = [&](std::uint32_t v) {
    const Outgoing* list = outgoing.get() + lists[v].begin;
    const std::uint32_t degree = lists[v + 1].begin - lists[v].begin;
    int chain_first, chain_last;
    std::uint32_t lowest_faces;
    if (!walk.single_fan(list, degree, chain_first, chain_last, lowest_faces)) return false;
    if (chain_last >= 0)
      gaps.push_back(
          {v, list[chain_first].halfedge & ~kLowest, list[chain_last].halfedge & ~kLowest});
    if (lowest_faces > 1) shared_lowest.push_back(v);
    return true;
  };
  std::uint32_t n_edges = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const Index b = face_starts[f], e = face_starts[f + 1];
    const int lowest = *std::min_element(corner + b, corner + e);
    for (Index c = b; c < e; ++c) {
      const std::uint32_t from = std::uint32_t(corner[c]);
      const std::uint32_t to = std::uint32_t(corner[c + 1 < e ? c + 1 : b]);
      Outgoing* opposite = nullptr;
      for (std::uint32_t p = lists[to].begin; p < lists[to].fill; ++p)
        if ((outgoing[p].to & ~kPaired) == from) {
          if (opposite) return false;  // to -> from twice
          opposite = &outgoing[p];
        }
      std::uint32_t h;
      if (opposite) {
        if (opposite->to & kPaired) return false;  // from -> to twice
        opposite->to |= kPaired;
        h = (opposite->halfedge & ~kLowest) ^ 1u;
      } else {
        h = 2 * n_edges++;
      }
      // from -> to twice without a face the other way shows as two fans (two boundary gaps).
      outgoing[lists[from].fill++] = {opposite ? to | kPaired : to,
                                      corner[c] == lowest ? h | kLowest : h,
                                      std::uint32_t(corner[c > b ? c - 1 : e - 1])};
      corner_halfedge[std::size_t(c)] = h;
    }
    for (Index c = b; c < e; ++c) {
      const std::uint32_t v = std::uint32_t(corner[c]);
      if (lists[v].fill == lists[v + 1].begin && !fan_is_single(v)) return false;
    }
  }
  // Isolated vertices have no list, and no halfedge, as add_face leaves them.

  // Once every fan is right, so that faces can be followed through the lists.
  FaceLists faces(outgoing.get(), lists.get(), largest_face);
  for (std::uint32_t v : shared_lowest)
    if (faces.duplicate_at(v)) return false;
  // The lists are done with: their memory goes before the mesh's comes.
  outgoing.reset();
  lists.reset();

  // The soup's points array becomes the mesh's before the mesh is sized, which then leaves it
  // as it is: no copy, and no zero-filled array of its size to be thrown away. (`points` gets
  // the fresh mesh's empty one.)
  out.property(out.points_pph()).data_vector().swap(points);
  out.resize(nv, n_edges, nf);  // (small pages: see above)

  // Face halfedges: to-vertex, face, next and prev. The face's halfedge is its last corner's
  // and a vertex's the one leaving it in the last face around it, as add_face leaves them
  // (boundary vertices are put right below).
  for (std::size_t f = 0; f < nf; ++f) {
    const Index b = face_starts[f], e = face_starts[f + 1];
    const FH fh{int(f)};
    for (Index c = b; c < e; ++c) {
      const Index next = c + 1 < e ? c + 1 : b;
      const HH h{int(corner_halfedge[std::size_t(c)])};
      out.set_vertex_handle(h, VH(corner[next]));
      out.set_face_handle(h, fh);
      out.set_next_halfedge_handle(h, HH(int(corner_halfedge[std::size_t(next)])));  // and prev
      out.set_halfedge_handle(VH(corner[c]), h);
    }
    out.set_halfedge_handle(fh, HH(int(corner_halfedge[std::size_t(e - 1)])));
  }

  // Boundary halfedges (to-vertex, next and prev) and boundary vertices, whose halfedge is
  // the boundary one leaving them: the gap runs from the chain's first face's far side to its
  // last face's near side.
  for (const Gap& gap : gaps) {
    const VH vh{int(gap.vertex)};
    const HH gap_in = out.opposite_halfedge_handle(HH(int(gap.first_halfedge)));
    const HH gap_out =
        out.opposite_halfedge_handle(out.prev_halfedge_handle(HH(int(gap.last_halfedge))));
    out.set_vertex_handle(gap_in, vh);
    out.set_next_halfedge_handle(gap_in, gap_out);  // and its prev
    out.set_halfedge_handle(vh, gap_out);
  }

  return true;
}

}  // namespace nurbsub
