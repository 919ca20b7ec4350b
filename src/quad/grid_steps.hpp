#pragma once
// Steps between neighbouring quads of a regular region read as grid cells (internal): a cell is
// a quad held as one of its halfedges, u runs along that halfedge and v along the quad's other
// side at its first vertex. Along u across the quad's next / previous side, along v across its
// opposite / own side; -1 across a boundary. next and prev are by formula when every face is a
// quad (the common case, inlined).
#include "nurbsub/quad/topology.hpp"

namespace nurbsub {

inline Index up_u(const PolyTopology& t, Index h) {
  const Index x = t.twin[t.next(h)];
  return x < 0 ? -1 : t.next(x);
}
inline Index down_u(const PolyTopology& t, Index h) {
  const Index x = t.twin[t.prev(h)];
  return x < 0 ? -1 : t.prev(x);
}
inline Index up_v(const PolyTopology& t, Index h) { return t.twin[t.next(t.next(h))]; }
inline Index down_v(const PolyTopology& t, Index h) {
  const Index x = t.twin[h];
  return x < 0 ? -1 : t.next(t.next(x));
}

}  // namespace nurbsub
