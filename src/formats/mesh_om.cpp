#include "nurbsub/formats/mesh_om.hpp"

#include <OpenMesh/Core/Utils/PropertyCreator.hh>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <memory>
#include <optional>
#include <sstream>
#include <streambuf>
#include <string_view>
#include <vector>

#include <sys/stat.h>

#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/mesh_build.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "out_buffer.hpp"

namespace nurbsub {

namespace {

using VH = Mesh::VertexHandle;
using FH = Mesh::FaceHandle;
using HH = Mesh::HalfedgeHandle;

// The format's constants (OpenMesh's OMFormat.hh).
constexpr std::uint8_t kVersion22 = (2 << 5) | 2;  // major in the top 3 bits, minor below
enum Entity : unsigned { kVertex = 0, kMesh = 1, kFace = 2, kEdge = 4, kHalfedge = 6, kSentinel = 7 };
enum Type : unsigned {
  kPos = 0, kNormal = 1, kTexcoord = 2, kStatus = 3, kColor = 4, kCustom = 6, kTopology = 7
};

// A chunk header: 1 reserved bit, then name (1), entity (3), type (4), signed (1), float (1),
// dimension - 1 (3), and the size code (2): 8 << code bits for integers, 32 << code for floats.
struct ChunkHeader {
  bool named = false;
  unsigned entity = 0, type = 0;
  bool is_signed = false, is_float = false;
  unsigned dim = 0, bits = 0;

  std::uint16_t encode() const {
    return std::uint16_t(unsigned(named) << 1 | entity << 2 | type << 5 |
                         unsigned(is_signed) << 9 | unsigned(is_float) << 10 | dim << 11 |
                         bits << 14);
  }
  static ChunkHeader decode(std::uint16_t v) {
    ChunkHeader h;
    h.named = (v >> 1) & 1;
    h.entity = (v >> 2) & 7;
    h.type = (v >> 5) & 15;
    h.is_signed = (v >> 9) & 1;
    h.is_float = (v >> 10) & 1;
    h.dim = (v >> 11) & 7;
    h.bits = (v >> 14) & 3;
    return h;
  }
};

// The mesh properties of grid knot data and their .om type names (OpenMesh's binary<T>).
struct TypedProperty {
  const char* name;
  const char* type;
};
constexpr TypedProperty kGridHeaderProperties[] = {
    {kUDegreeProperty, "int32_t"},           {kVDegreeProperty, "int32_t"},
    {kUPeriodicProperty, "bool"},            {kVPeriodicProperty, "bool"},
    {kUOriginProperty, "double"},            {kVOriginProperty, "double"},
    {kUBeforeProperty, "std::vector<double>"}, {kUAfterProperty, "std::vector<double>"},
    {kVBeforeProperty, "std::vector<double>"}, {kVAfterProperty, "std::vector<double>"},
    {kUPointsProperty, "int32_t"},           {kVPointsProperty, "int32_t"},
    {kCorner00Property, "int32_t"},          {kCorner10Property, "int32_t"},
};

// The integer size OpenMesh's writer uses for topology: enough for 4 * edges.
unsigned topology_bits(std::size_t n_edges) {
  const std::size_t s = n_edges * 4;
  return s <= 0x100 ? 0 : s <= 0x10000 ? 1 : 2;
}

// ------------------------------------------------------------------------------- writing

class OmWriter {
 public:
  OmWriter(std::FILE* f, const Mesh& m) : out_(f), m_(m) {}

  void write() {
    const std::size_t nv = m_.n_vertices(), ne = m_.n_edges(), nf = m_.n_faces();
    out_.text("OM");
    out_.ch('P');  // a polygonal mesh, as OpenMesh writes it for a PolyMesh
    out_.ch(char(kVersion22));
    out_.little_endian(std::uint32_t(nv));
    out_.little_endian(std::uint32_t(nf));
    out_.little_endian(std::uint32_t(ne));
    if (nv > 0) {
      header({false, kVertex, kPos, true, true, 2, 1});  // 3 signed 64-bit floats
      static_assert(sizeof(Mesh::Point) == 3 * sizeof(double));
      if constexpr (std::endian::native == std::endian::little)
        out_.bytes(&m_.point(VH(0)), nv * sizeof(Mesh::Point));
      else
        for (auto v : m_.vertices())
          for (int c = 0; c < 3; ++c) out_.little_endian(m_.point(v)[c]);
    }
    // OpenMesh marks its topology chunks signed and float; only the size code is used.
    const unsigned bits = topology_bits(ne);
    if (ne > 0) {
      header({false, kHalfedge, kTopology, true, true, 2, bits});
      for (std::size_t k = 0; k < 2 * ne; ++k) {
        const HH h{int(k)};
        integer(m_.next_halfedge_handle(h).idx(), bits);
        integer(m_.to_vertex_handle(h).idx(), bits);
        integer(m_.face_handle(h).idx(), bits);
      }
    }
    if (nv > 0) {
      header({false, kVertex, kTopology, true, true, 0, bits});
      for (std::size_t k = 0; k < nv; ++k) integer(m_.halfedge_handle(VH(int(k))).idx(), bits);
    }
    header({false, kFace, kTopology, true, true, 0, bits});
    for (std::size_t k = 0; k < nf; ++k) integer(m_.halfedge_handle(FH(int(k))).idx(), bits);

    properties(m_.vprops_begin(), m_.vprops_end(), kVertex);
    properties(m_.fprops_begin(), m_.fprops_end(), kFace);
    properties(m_.eprops_begin(), m_.eprops_end(), kEdge);
    properties(m_.hprops_begin(), m_.hprops_end(), kHalfedge);
    properties(m_.mprops_begin(), m_.mprops_end(), kMesh);
    ChunkHeader sentinel;
    sentinel.entity = kSentinel;
    header(sentinel);
    out_.flush();
  }

 private:
  void header(const ChunkHeader& h) { out_.little_endian(h.encode()); }

  void integer(int v, unsigned bits) {
    switch (bits) {
      case 0:
        return out_.little_endian(std::int8_t(v));
      case 1:
        return out_.little_endian(std::int16_t(v));
      default:
        return out_.little_endian(std::int32_t(v));
    }
  }

  // A name as OpenMesh stores it: a length byte and the characters.
  void name(const std::string& s) {
    if (s.size() > 255)
      throw IoError("cannot write the property name '" + s.substr(0, 40) +
                    "...' to a .om file: longer than 255 characters");
    out_.ch(char(static_cast<unsigned char>(s.size())));
    out_.text(s);
  }

  template <class It>
  void properties(It begin, It end, Entity entity) {
    for (It it = begin; it != end; ++it) {
      const OpenMesh::BaseProperty* p = *it;
      // Dead, unnamed, non-persistent and OpenMesh's own ("v:points") properties stay out.
      if (!p || p->name().empty() || !p->persistent() ||
          (p->name().size() > 1 && p->name()[1] == ':'))
        continue;
      ChunkHeader h;
      h.named = true;
      h.entity = entity;
      h.type = kCustom;
      h.bits = unsigned(p->element_size()) & 3;  // as OpenMesh truncates it
      header(h);
      name(p->name());
      name(p->get_storage_name());
      out_.little_endian(std::uint32_t(p->size_of()));
      if (auto* d = dynamic_cast<const OpenMesh::PropertyT<double>*>(p);
          d && std::endian::native == std::endian::little) {
        out_.bytes(d->data_vector().data(), d->data_vector().size() * sizeof(double));
      } else {  // any other type: its own serialization, as OpenMesh's writer calls it
        std::ostringstream os(std::ios::out | std::ios::binary);
        p->store(os, std::endian::native == std::endian::big);
        out_.text(std::move(os).str());
      }
    }
  }

  OutBuffer out_;
  const Mesh& m_;
};

// ------------------------------------------------------------------------------- reading

// A read-only stream over bytes in memory, for OpenMesh's own restore() of foreign properties.
class MemoryBuffer : public std::streambuf {
 public:
  MemoryBuffer(char* data, std::size_t n) { setg(data, data, data + n); }
};

class OmReader {
 public:
  OmReader(const std::string& path, Mesh& out) : path_(path), m_(out) {}

  OmRead read() {
    // The arrays are moved as they are in memory: little-endian hosts only (OpenMesh's reader
    // swaps bytes elsewhere).
    if constexpr (std::endian::native != std::endian::little) return OmRead::unsupported;
    open();
    unsigned char head[4] = {};
    if (size_ >= 4) bytes(head, 4, "the header");
    if (head[0] != 'O' || head[1] != 'M') fail("not a .om file (it does not start with \"OM\")");
    if (head[2] != 'T' && head[2] != 'Q' && head[2] != 'P')
      fail("not a .om file (unknown mesh kind '" + printable(head[2]) + "')");
    const unsigned version = head[3];
    if (version > kVersion22)
      fail("uses .om version " + std::to_string(version >> 5) + '.' + std::to_string(version & 31) +
           ", newer than the 2.2 that OpenMesh 9 reads and writes");
    std::uint32_t counts[3];
    for (auto& c : counts) c = u32("the header");
    nv_ = counts[0], nf_ = counts[1], ne_ = counts[2];
    if (nv_ >= 0x7fffffffu || nf_ >= 0x7fffffffu || ne_ >= 0x3fffffffu)
      fail("the header's counts (" + counts_text() + ") exceed what OpenMesh can hold");
    // The smallest file these counts allow (1-byte indices, single-precision points; before
    // 2.0, faces as lists of at least 3 vertices and no edges): a damaged header must not make
    // us, or OpenMesh's reader, allocate or loop for more than the file could ever fill.
    const std::uint64_t least =
        version >= (2 << 5) ? 16 + (nv_ ? 2 + 12ull * nv_ + 2 + nv_ : 0) +
                                  (ne_ ? 2 + 6ull * ne_ : 0) + (nf_ ? 2 + nf_ : 0)
                            : 16 + (nv_ ? 2 + 12ull * nv_ : 0) + (nf_ ? 2 + 3ull * nf_ : 0);
    if (least > size_)
      fail("the header's counts (" + counts_text() + ") need at least " + std::to_string(least) +
           " bytes, and the file has " + std::to_string(size_));
    if (version != kVersion22) return OmRead::unsupported;
    size_fresh_mesh(m_, nv_, ne_, nf_);

    // OpenMesh's reader also stops at the end of the file; a file cut at a chunk boundary
    // would then lose its knot data unnoticed, so the end marker is required.
    for (;;) {
      if (pos_ == size_) fail("the file ends before its end marker (a truncated file?)");
      const ChunkHeader h = ChunkHeader::decode(u16("a chunk header"));
      if (h.entity == kSentinel) break;
      std::string prop;
      if (h.named) prop = name("a property name");
      if (h.type == kCustom) {
        custom(h, prop);
        continue;
      }
      if (h.type == kPos && h.entity == kVertex && !h.named) {
        positions(h);
      } else if (h.type == kTopology && (h.entity == kHalfedge || h.entity == kVertex ||
                                         h.entity == kFace) && !h.named) {
        topology(h);
      } else if (const std::size_t size = attribute_size(h); size > 0 && !h.named) {
        // Normals, colours, texture coordinates and status: OpenMesh's reader, asked for
        // nothing more (as read_mesh asks it), passes over them too.
        skip(elements(h.entity) * std::uint64_t(size),
             "a chunk of normals, colours, texture coordinates or status");
      } else {
        fail("a chunk of unknown kind (entity " + std::to_string(h.entity) + ", type " +
             std::to_string(h.type) + ") at byte " + std::to_string(pos_ - 2));
      }
    }
    if (nv_ > 0 && !seen_points_) fail("it has vertices but no chunk of vertex positions");
    if (ne_ > 0 && !seen_[kHalfedge]) fail("it has edges but no chunk of halfedge topology");
    if (nv_ > 0 && !seen_[kVertex]) fail("it has vertices but no chunk of vertex topology");
    if (nf_ > 0 && !seen_[kFace]) fail("it has faces but no chunk of face topology");
    return OmRead::done;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + what); }

  static std::string printable(unsigned char c) {
    if (c >= 32 && c < 127) return std::string(1, char(c));
    const char* hex = "0123456789abcdef";
    return std::string("\\x") + hex[c >> 4] + hex[c & 15];
  }
  std::string counts_text() const {
    return std::to_string(nv_) + " vertices, " + std::to_string(nf_) + " faces, " +
           std::to_string(ne_) + " edges";
  }

  void open() {
    file_.reset(std::fopen(path_.c_str(), "rb"));
    if (!file_) throw IoError("cannot open '" + path_ + "': " + std::strerror(errno));
    struct stat st;
    if (fstat(fileno(file_.get()), &st) != 0 || !S_ISREG(st.st_mode))
      throw IoError("cannot read '" + path_ + "': not a regular file");
    size_ = std::uint64_t(st.st_size);
  }

  // Exactly n bytes, or an error naming what they were to be.
  void bytes(void* to, std::size_t n, const char* what) {
    if (n > size_ - pos_)
      fail(std::string("the file ends inside ") + what + " (at byte " + std::to_string(pos_) +
           " of " + std::to_string(size_) + ")");
    if (n != 0 && std::fread(to, 1, n, file_.get()) != n)
      throw IoError("cannot read '" + path_ + "': " +
                    (std::ferror(file_.get()) ? std::strerror(errno) : "it became shorter"));
    pos_ += n;
  }
  void skip(std::uint64_t n, const char* what) {
    if (n > size_ - pos_) fail(std::string("the file ends inside ") + what);
    if (std::fseek(file_.get(), long(n), SEEK_CUR) != 0)
      throw IoError("cannot read '" + path_ + "': " + std::strerror(errno));
    pos_ += n;
  }
  template <class T>
  T little(const char* what) {
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }
  std::uint16_t u16(const char* what) { return little<std::uint16_t>(what); }
  std::uint32_t u32(const char* what) { return little<std::uint32_t>(what); }
  std::string name(const char* what) {
    const unsigned char n = little<std::uint8_t>(what);
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }

  void once(bool& seen, const char* what) {
    if (seen) fail(std::string("it has a second chunk of ") + what);
    seen = true;
  }

  // Bytes per element of the attribute chunks OpenMesh 9 writes (0 for anything else):
  // normals as 3 floats or doubles, colours as 3 bytes, texture coordinates as 2 floats,
  // status as a 32-bit word.
  static std::size_t attribute_size(const ChunkHeader& h) {
    const bool vertex_or_face = h.entity == kVertex || h.entity == kFace;
    switch (h.type) {
      case kNormal:
        return vertex_or_face && h.is_float && h.dim == 2 && h.bits <= 1 ? 12u << h.bits : 0;
      case kTexcoord:
        return h.entity == kVertex && h.is_float && h.dim == 1 && h.bits == 0 ? 8 : 0;
      case kColor:
        return vertex_or_face && !h.is_float && h.dim == 2 && h.bits == 0 ? 3 : 0;
      case kStatus:
        return h.entity == kVertex || h.entity == kFace || h.entity == kEdge ||
                       h.entity == kHalfedge
                   ? 4
                   : 0;
      default:
        return 0;
    }
  }

  void positions(const ChunkHeader& h) {
    if (!h.is_float || h.dim != 2 || h.bits > 1)
      fail("its vertex positions are not 3 single- or double-precision numbers");
    once(seen_points_, "vertex positions");
    const char* what = "the vertex positions";
    static_assert(sizeof(Mesh::Point) == 3 * sizeof(double));
    double* xyz = nv_ ? &m_.point(VH(0))[0] : nullptr;
    if (h.bits == 1) {
      bytes(xyz, std::size_t(nv_) * 24, what);
    } else {
      for_blocks(nv_, 12, what, [&](const unsigned char* p, std::size_t first, std::size_t n) {
        for (std::size_t k = 0; k < 3 * n; ++k) {
          std::uint32_t bits;
          std::memcpy(&bits, p + 4 * k, 4);
          xyz[3 * first + k] = double(std::bit_cast<float>(bits));
        }
      });
    }
    for (std::size_t k = 0; k < 3 * std::size_t(nv_); ++k)
      if (!std::isfinite(xyz[k]))
        fail("vertex " + std::to_string(k / 3) + " has a coordinate that is not finite (" +
             (std::isnan(xyz[k]) ? "nan" : xyz[k] > 0 ? "inf" : "-inf") + ")");
  }

  // Reads n entries of `size` bytes through a buffer, handing over whole entries.
  template <class F>
  void for_blocks(std::uint64_t n, std::size_t size, const char* what, F&& use) {
    if (n > (size_ - pos_) / size) {
      const std::uint64_t have = (size_ - pos_) / size;
      fail(std::string("the file ends inside ") + what + " (it holds " + std::to_string(have) +
           " of " + std::to_string(n) + " entries)");
    }
    const std::size_t per_block = std::max<std::size_t>(1, (std::size_t(1) << 20) / size);
    buffer_.resize(per_block * size);
    for (std::uint64_t first = 0; first < n; first += per_block) {
      const std::size_t count = std::size_t(std::min<std::uint64_t>(per_block, n - first));
      bytes(buffer_.data(), count * size, what);
      use(buffer_.data(), std::size_t(first), count);
    }
  }

  static int integer(const unsigned char* p, unsigned bits) {
    switch (bits) {
      case 0:
        return std::int8_t(p[0]);
      case 1: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return std::int16_t(v);
      }
      case 2: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return std::int32_t(v);
      }
      default: {
        std::uint64_t v;
        std::memcpy(&v, p, 8);
        const auto s = std::int64_t(v);
        return s < -1 || s > 0x7fffffff ? -2 : int(s);  // -2: out of any range
      }
    }
  }

  void topology(const ChunkHeader& h) {
    const unsigned bits = h.bits;
    const std::size_t w = std::size_t(1) << bits;
    const int nh = int(2 * ne_), nv = int(nv_), nf = int(nf_);
    auto range = [&](const char* element, std::size_t k, const char* link, int v, int n) {
      fail(std::string(element) + ' ' + std::to_string(k) + ": its " + link + ' ' +
           std::to_string(v) + " is out of range (the file has " + std::to_string(n) + ")");
    };
    if (h.entity == kHalfedge) {
      once(seen_[kHalfedge], "halfedge topology");
      for_blocks(2 * std::uint64_t(ne_), 3 * w, "the halfedge topology",
                 [&](const unsigned char* p, std::size_t first, std::size_t n) {
                   for (std::size_t k = first; k < first + n; ++k, p += 3 * w) {
                     const int next = integer(p, bits), to = integer(p + w, bits),
                               face = integer(p + 2 * w, bits);
                     if (next < 0 || next >= nh) range("halfedge", k, "next halfedge", next, nh);
                     if (to < 0 || to >= nv) range("halfedge", k, "to-vertex", to, nv);
                     if (face < -1 || face >= nf) range("halfedge", k, "face", face, nf);
                     const HH hh{int(k)};
                     m_.set_vertex_handle(hh, VH(to));
                     m_.set_face_handle(hh, FH(face));
                     m_.set_next_halfedge_handle(hh, HH(next));  // and the next one's prev
                   }
                 });
    } else if (h.entity == kVertex) {
      once(seen_[kVertex], "vertex topology");
      for_blocks(nv_, w, "the vertex topology",
                 [&](const unsigned char* p, std::size_t first, std::size_t n) {
                   for (std::size_t k = first; k < first + n; ++k, p += w) {
                     const int he = integer(p, bits);
                     if (he < -1 || he >= nh) range("vertex", k, "halfedge", he, nh);
                     m_.set_halfedge_handle(VH(int(k)), HH(he));
                   }
                 });
    } else {
      once(seen_[kFace], "face topology");
      for_blocks(nf_, w, "the face topology",
                 [&](const unsigned char* p, std::size_t first, std::size_t n) {
                   for (std::size_t k = first; k < first + n; ++k, p += w) {
                     const int he = integer(p, bits);
                     if (he < 0 || he >= nh) range("face", k, "halfedge", he, nh);
                     m_.set_halfedge_handle(FH(int(k)), HH(he));
                   }
                 });
    }
  }

  static const char* entity_name(unsigned entity) {
    return entity == kVertex ? "vertex" : entity == kEdge ? "edge" : "halfedge";
  }

  std::size_t elements(unsigned entity) const {
    switch (entity) {
      case kVertex:
        return nv_;
      case kFace:
        return nf_;
      case kEdge:
        return ne_;
      case kHalfedge:
        return 2 * std::size_t(ne_);
      default:
        return 1;
    }
  }

  // A named property: ours (doubles on vertices, edges and halfedges, the grid knot data's
  // typed mesh properties, the legacy knot string and the quad degree on the mesh) go straight
  // into persistent properties; others are created the way OpenMesh's reader does, for the
  // types it knows, and restored by their own code; the rest is skipped.
  void custom(const ChunkHeader& h, const std::string& prop) {
    if (h.entity != kVertex && h.entity != kFace && h.entity != kEdge && h.entity != kHalfedge &&
        h.entity != kMesh)
      fail("a property chunk '" + prop + "' for an unknown kind of element (" +
           std::to_string(h.entity) + ")");
    const std::string type = name("a property's type name");
    const std::uint32_t block = u32("a property's byte count");
    if (block > size_ - pos_)
      fail("the file ends inside property '" + prop + "' (" + std::to_string(block) +
           " bytes announced, " + std::to_string(size_ - pos_) + " left)");
    if (!h.named) return skip(block, "an unnamed property");
    const std::size_t n = elements(h.entity);
    const bool ours_double = type == "double" &&
                             ((h.entity == kEdge && prop == kEdgeIntervalProperty) ||
                              (h.entity == kHalfedge && prop == kQuadRatioProperty) ||
                              (h.entity == kVertex && (prop == kUIntervalProperty ||
                                                       prop == kVIntervalProperty ||
                                                       prop == kWeightProperty)));
    if (ours_double) {
      if (block != n * sizeof(double))
        fail("property '" + prop + "' holds " + std::to_string(block) + " bytes, not the " +
             std::to_string(n * sizeof(double)) + " of one double per element");
      std::vector<double>* data = nullptr;
      if (h.entity == kEdge) data = &new_property<OpenMesh::EPropHandleT<double>>(prop);
      else if (h.entity == kHalfedge) data = &new_property<OpenMesh::HPropHandleT<double>>(prop);
      else data = &new_property<OpenMesh::VPropHandleT<double>>(prop);
      bytes(data->data(), block, "a property");
      // NaN marks an absent value (an edge of an even-degree grid direction, a strip without
      // its own ratio); an infinite one, or a weight that is not a number, is no value at all.
      for (std::size_t k = 0; k < data->size(); ++k)
        if (std::isinf((*data)[k]) || (prop == kWeightProperty && std::isnan((*data)[k])))
          fail("property '" + prop + "' of " + entity_name(h.entity) + ' ' + std::to_string(k) +
               " is not finite");
      return;
    }
    if (h.entity == kMesh)
      for (const TypedProperty& t : kGridHeaderProperties)
        if (prop == t.name) return grid_header(prop, type, t.type, block);
    if (h.entity == kMesh && prop == kLegacyKnotsProperty && type == "std::string") {
      const std::uint16_t len = block >= 2 ? u16("the knot data") : 0;
      if (block < 2 || block != 2u + len)
        fail("property '" + prop + "' holds " + std::to_string(block) +
             " bytes, which is not a string's length and characters");
      std::string& s = new_mesh_property<std::string>(prop);
      s.resize(len);
      bytes(s.data(), len, "the knot data");
      return;
    }
    // Sharp features: floats on edges and vertices, rules as ints on the mesh (their values are
    // checked by read_sharp_features, which read_mesh runs on the result).
    const bool sharp_float = (h.entity == kEdge && prop == kSharpnessProperty) ||
                             (h.entity == kVertex && prop == kCornerProperty);
    const bool sharp_rule = h.entity == kMesh && (prop == kBoundaryRuleProperty || prop == kCreaseMethodProperty ||
                                                  prop == kTriangleRuleProperty);
    if ((sharp_float && type != "float") || (sharp_rule && type != "int32_t" && type != "int"))
      fail("property '" + prop + "' has type " + type + ", not the " + (sharp_float ? "float" : "int32_t") +
           " it needs");
    if (sharp_float) {
      if (block != n * sizeof(float))
        fail("property '" + prop + "' holds " + std::to_string(block) + " bytes, not the " +
             std::to_string(n * sizeof(float)) + " of one float per element");
      std::vector<float>* data = nullptr;
      if (h.entity == kEdge) data = &new_property<OpenMesh::EPropHandleT<float>>(prop);
      else data = &new_property<OpenMesh::VPropHandleT<float>>(prop);
      bytes(data->data(), block, "a property");  // (little-endian, as the doubles above)
      return;
    }
    if (sharp_rule) {
      if (block != sizeof(int))
        fail("property '" + prop + "' holds " + std::to_string(block) + " bytes, not the " +
             std::to_string(sizeof(int)) + " of one int");
      new_mesh_property<int>(prop) = little<std::int32_t>("a property");
      return;
    }
    if (h.entity == kMesh && prop == kQuadDegreeProperty && (type == "int32_t" || type == "int")) {
      if (block != sizeof(int))
        fail("property '" + prop + "' holds " + std::to_string(block) + " bytes, not the " +
             std::to_string(sizeof(int)) + " of one int");
      bytes(&new_mesh_property<int>(prop), sizeof(int), "the degree");
      return;
    }
    foreign(h.entity, prop, type, block, n);
  }

  // A mesh property of grid knot data, of the type `want`: a 32-bit int, a bool (one byte, the
  // value in bit 0), a double, or a vector of doubles (a 32-bit count, then the values).
  void grid_header(const std::string& prop, const std::string& type, const char* want,
                   std::uint32_t block) {
    if (type != want)
      fail("property '" + prop + "' has type " + type + ", not the " + want + " it needs");
    const std::string_view t = want;
    const std::uint32_t fixed = t == "int32_t" ? 4 : t == "bool" ? 1 : t == "double" ? 8 : 0;
    auto wrong_size = [&](std::uint64_t expected) {
      fail("property '" + prop + "' holds " + std::to_string(block) + " bytes, not the " +
           std::to_string(expected) + " of its " + want);
    };
    if (fixed != 0 && block != fixed) wrong_size(fixed);
    if (t == "int32_t") {
      new_mesh_property<int>(prop) = little<std::int32_t>("a property");
    } else if (t == "bool") {
      const bool value = little<std::uint8_t>("a property") & 1;
      OpenMesh::MPropHandleT<bool> ph;
      add_mesh_property(ph, prop);
      m_.property(ph) = value;
    } else if (t == "double") {
      new_mesh_property<double>(prop) = little<double>("a property");
    } else {
      if (block < 4) wrong_size(4);
      const std::uint32_t n = u32("a property");
      if (block != 4 + 8ull * n) wrong_size(4 + 8ull * n);
      std::vector<double>& v = new_mesh_property<std::vector<double>>(prop);
      v.resize(n);
      bytes(v.data(), 8 * std::size_t(n), "a property");
    }
  }

  template <class Handle>
  void add_mesh_property(Handle& ph, const std::string& prop) {
    if (m_.get_property_handle(ph, prop)) fail("it has property '" + prop + "' twice");
    m_.add_property(ph, prop);
    m_.mproperty(ph).set_persistent(true);
  }
  template <class T>
  T& new_mesh_property(const std::string& prop) {
    OpenMesh::MPropHandleT<T> ph;
    add_mesh_property(ph, prop);
    return m_.property(ph);
  }

  // The property's values, as many as its elements.
  template <class Handle>
  std::vector<typename Handle::Value>& new_property(const std::string& prop) {
    Handle ph;
    if (m_.get_property_handle(ph, prop)) fail("it has property '" + prop + "' twice");
    m_.add_property(ph, prop);
    m_.property(ph).set_persistent(true);
    return m_.property(ph).data_vector();
  }

  // The property OpenMesh's reader would create for this chunk (null for a type it does not
  // know), as its PropertyCreationManager makes it.
  OpenMesh::BaseProperty* create_as_openmesh(unsigned entity, const std::string& type,
                                             const std::string& prop) {
    auto& creator = OpenMesh::PropertyCreationManager::instance();
    switch (entity) {
      case kVertex:
        creator.create_property<OpenMesh::VertexHandle>(m_, type, prop);
        return m_._get_vprop(prop);
      case kFace:
        creator.create_property<OpenMesh::FaceHandle>(m_, type, prop);
        return m_._get_fprop(prop);
      case kEdge:
        creator.create_property<OpenMesh::EdgeHandle>(m_, type, prop);
        return m_._get_eprop(prop);
      case kHalfedge:
        creator.create_property<OpenMesh::HalfedgeHandle>(m_, type, prop);
        return m_._get_hprop(prop);
      default:
        creator.create_property<OpenMesh::MeshHandle>(m_, type, prop);
        return m_._get_mprop(prop);
    }
  }

  void foreign(unsigned entity, const std::string& prop, const std::string& type,
               std::uint32_t block, std::size_t n) {
    OpenMesh::BaseProperty* p = nullptr;
    {
      const QuietOpenMeshErrors quiet;  // a type it cannot create is no error here
      p = create_as_openmesh(entity, type, prop);
    }
    // OpenMesh's own test of whether a block fits the property.
    const std::size_t unknown = OpenMesh::BaseProperty::UnknownSize;
    const bool fits = p && p->get_storage_name() == type &&
                      (p->size_of(n) == unknown || p->size_of(n) == block) &&
                      (p->element_size() == unknown || n * p->element_size() == block);
    if (!fits) return skip(block, "a property");
    std::vector<char> data(block);
    bytes(data.data(), block, "a property");
    MemoryBuffer buf(data.data(), data.size());
    std::istream is(&buf);
    is.unsetf(std::ios::skipws);  // as OpenMesh's reader does, for bool properties
    const std::size_t got = p->restore(is, false);
    if (got != block)
      fail("property '" + prop + "' (" + type + "): " + std::to_string(block) +
           " bytes announced, " + std::to_string(got) + " make up its values");
  }

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  const std::string& path_;
  Mesh& m_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::uint64_t size_ = 0, pos_ = 0;
  std::uint32_t nv_ = 0, nf_ = 0, ne_ = 0;
  bool seen_points_ = false;
  bool seen_[8] = {};
  std::vector<unsigned char> buffer_;
};

}  // namespace

void write_om_chunks(std::FILE* out, const Mesh& m) { OmWriter(out, m).write(); }

OmRead read_om_chunks(const std::string& path, Mesh& out) { return OmReader(path, out).read(); }

}  // namespace nurbsub
