// Validates an input mesh and builds the compact layout: vertList, positively oriented
// tetList, conTet by matching each face among the tets of its smallest vertex (cut at
// folded faces), extFaces, zero-volume bits.
#include "vfray/error.h"
#include "vfray/host_memory.h"
#include "vfray/layout.h"
#include "layout_steps.h"
#include "parallel_errors.h"
#include "tet_orientation.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <sstream>

#if defined(_OPENMP)
#include <parallel/algorithm>
#endif

namespace vfray
{
namespace
{
/// A tet face keyed by its sorted vertex ids, and its tet: 16 B. Its local face, which a
/// 32-bit tet leaves no bits for, is the one that leaves out the tet's fourth id.
struct FaceKey
{
  uint32_t v[3];
  uint32_t tet;

  bool operator<(const FaceKey& o) const
  {
    if (v[0] != o.v[0])
      return v[0] < o.v[0];
    if (v[1] != o.v[1])
      return v[1] < o.v[1];
    if (v[2] != o.v[2])
      return v[2] < o.v[2];
    return tet < o.tet;
  }
};

template <typename It>
void parallelSort(It first, It last)
{
#if defined(_OPENMP)
  // In place: the default multiway mergesort allocates its buffer inside its parallel
  // region, where running out of memory would abort the program.
  __gnu_parallel::sort(first, last, __gnu_parallel::balanced_quicksort_tag());
#else
  std::sort(first, last);
#endif
}

/// Smallest index i in [0, n) with bad(i), or n.
template <typename Pred>
std::size_t firstBad(std::size_t n, Pred bad)
{
  std::size_t first = n;
#pragma omp parallel for reduction(min : first) schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i)
    if (bad(std::size_t(i)))
      first = std::min(first, std::size_t(i));
  return first;
}

std::string tetString(const MeshArrays& m, std::size_t t)
{
  std::ostringstream s;
  s << "tet " << t << " (points " << m.tets[4 * t] << ", " << m.tets[4 * t + 1] << ", " << m.tets[4 * t + 2] << ", "
    << m.tets[4 * t + 3] << ")";
  return s.str();
}

/// Face f's vertex ids, ascending.
void sortedFace(const glm::ivec4& tet, int f, uint32_t v[3])
{
  uint32_t a = uint32_t(tet[faceVertex(f, 0)]), b = uint32_t(tet[faceVertex(f, 1)]),
           c = uint32_t(tet[faceVertex(f, 2)]);
  if (a > b)
    std::swap(a, b);
  if (b > c)
    std::swap(b, c);
  if (a > b)
    std::swap(a, b);
  v[0] = a;
  v[1] = b;
  v[2] = c;
}

/// Does the tet hold vertex id v? Gives its local index.
int localIndex(const glm::ivec4& tet, int v)
{
  return tet.x == v ? 0 : tet.y == v ? 1 : tet.z == v ? 2 : tet.w == v ? 3 : -1;
}

/// A tet listed under one of its vertices: the tet, and its other three ids in local
/// order, so that a face is matched from the list alone, in 16 B. A 32-bit tet leaves no
/// bits for the local index of the list's vertex, and reading it from tetList at each
/// match slows the matching; vertex ids are below 2^31 (checkCounts; the records'
/// kZeroVolumeBit takes the same bit), so the top bits of the first two ids hold it.
struct Incidence
{
  uint32_t tet;
  uint32_t bits[3];

  Incidence() = default;
  Incidence(uint32_t t, const glm::ivec4& v, int local)
    : tet(t)
  {
    for (int k = 0, o = 0; k < 4; ++k)
      if (k != local)
        bits[o++] = uint32_t(v[k]);
    bits[0] |= uint32_t(local & 1) << 31;
    bits[1] |= uint32_t(local >> 1) << 31;
  }
  int other(int j) const { return int(bits[j] & 0x7fffffffu); }
  int local() const { return int(bits[0] >> 31 | (bits[1] >> 31) << 1); }
};
static_assert(sizeof(Incidence) == 16);

/// The face of a listed tet that leaves out its other(j): local vertex j, or j + 1 past
/// that of the list's vertex (`local`); the face opposite local vertex i is (i + 1) & 3.
int listedFaceWithout(int j, int local)
{
  return ((j < local ? j : j + 1) + 1) & 3;
}

/// The tets listed under each vertex that is the smallest of one of their faces (a tet's
/// two smallest ids): 32 B a tet and 8 a point, where a sort of every face's key took
/// 64 B a tet. A face's other tet is among those of its smallest vertex. The threads
/// fill the lists at once, in no set order: connectFaces gives the same conTet for any.
struct SmallestVertexTets
{
  std::unique_ptr<uint64_t[]> offsets; ///< per point, and one past the last
  std::unique_ptr<Incidence[]> tets;   ///< not zeroed first: the fill writes each once

  explicit SmallestVertexTets(const Layout& L)
  {
    const std::size_t nt = L.tetList.size(), np = L.vertList.size();
    // One array is the counts, each list's end (its cursor, going down, while it is
    // filled) and the offsets: 64-bit, since the lists hold two entries a tet.
    offsets.reset(new uint64_t[np + 1]);
    auto twoSmallest = [&](std::size_t t, int& a, int& b) {
      const glm::ivec4& v = L.tetList[t];
      a = 0;
      for (int k = 1; k < 4; ++k)
        a = v[k] < v[a] ? k : a;
      b = a == 0 ? 1 : 0;
      for (int k = 0; k < 4; ++k)
        b = k != a && v[k] < v[b] ? k : b;
    };
    std::vector<uint64_t> partial(std::size_t(omp_get_max_threads()) + 1, 0);
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::ptrdiff_t i = 0; i <= std::ptrdiff_t(np); ++i)
        offsets[std::size_t(i)] = 0;
#pragma omp for schedule(static)
      for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(nt); ++t)
      {
        int a, b;
        twoSmallest(std::size_t(t), a, b);
        for (int local : { a, b })
        {
#pragma omp atomic
          ++offsets[std::size_t(L.tetList[std::size_t(t)][local])];
        }
      }
      // Each list's end: a running sum, by a sum per thread's range of points first.
      const std::size_t id = std::size_t(omp_get_thread_num()), n = std::size_t(omp_get_num_threads());
      const std::size_t lo = np * id / n, hi = np * (id + 1) / n;
      uint64_t sum = 0;
      for (std::size_t i = lo; i < hi; ++i)
        sum += offsets[i];
      partial[id + 1] = sum;
#pragma omp barrier
      sum = 0;
      for (std::size_t k = 0; k <= id; ++k)
        sum += partial[k];
      for (std::size_t i = lo; i < hi; ++i)
        offsets[i] = sum += offsets[i];
      if (id + 1 == n)
        offsets[np] = sum;
    }
    tets.reset(new Incidence[offsets[np]]);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t ti = 0; ti < std::ptrdiff_t(nt); ++ti)
    {
      const std::size_t t = std::size_t(ti);
      const glm::ivec4& v = L.tetList[t];
      int a, b;
      twoSmallest(t, a, b);
      for (int local : { a, b })
      {
        const Incidence e(uint32_t(t), v, local);
        uint64_t slot;
#pragma omp atomic capture
        slot = --offsets[std::size_t(v[local])];
        tets[slot] = e;
      }
    }
    // Each cursor stopped at its list's start.
  }
};

/// The parity of the permutation from a listed tet's ids, in local order, to
/// (a, lo, hi, off): a the list's vertex, off its other(j), lo < hi the face's other two.
/// A positively oriented tet winds the face outward as (a, lo, hi) where it is odd, so
/// two tets of the face wind it alike (windsAlike), and fold there, where it is the same.
int faceParity(const Incidence& e, int j)
{
  const int s0 = e.other(j == 0 ? 1 : 0), s1 = e.other(j == 2 ? 1 : 2);
  // a to the front, off to the back, then lo before hi.
  return (e.local() + 2 - j + (s0 > s1 ? 1 : 0)) & 1;
}

/// Whether tet tv's face f and its neighbour uv's side of it are wound outward the same
/// way round (one a rotation of the other), where across a proper face they run
/// opposite. Two outward normals of the triangle, in positively oriented tets, say the
/// same: alike across a fold, opposite across a proper face; this asks the ids alone,
/// exactly.
bool windsAlike(const glm::ivec4& tv, int f, const glm::ivec4& uv)
{
  const glm::ivec3 a = outwardFaceIds(tv, f), b = outwardFaceIds(uv, faceAcross(tv, f, uv));
  const int k = b.x == a.x ? 0 : b.x == a.y ? 1 : 2;
  return b.y == a[(k + 1) % 3];
}

/// A face met in one list: its two ids past the list's vertex, the list (a stamp: the
/// table is not cleared between lists), and where it was first met, as
/// (entry - list start) << 3 | matched << 2 | j (the face leaves out the entry's other(j)).
struct FaceSlot
{
  uint32_t p, q, list, first;
};
/// A thread's table of the faces of one list: 64 KB, for lists of up to kMaxHashed
/// tets at most 3/8 full (a list's tet holds up to three of its faces); longer lists,
/// which a mesh has few of, are matched pair by pair.
constexpr std::size_t kTableSlots = 4096;
constexpr uint64_t kMaxHashed = kTableSlots / 8;

/// conTet: each face's other tet, found among the tets listed under the face's smallest
/// vertex (a face is met in one list only, so each entry of conTet is written by one
/// thread). A face has at most two tets, so the pairs found do not depend on the lists'
/// order. Lists the folds met, as the lower tet's side of each: the faces whose two
/// tets, neither of zero volume, lie on the same side of it (a tangled mesh's cells
/// overlapping there; zero-volume tets have no side, and are oriented later). Throws for
/// a face of more than two tets.
void connectFaces(Layout& L, std::vector<uint64_t>& folds)
{
  const std::size_t nt = L.tetList.size(), np = L.vertList.size();
  const SmallestVertexTets incident(L);
  L.conTet.resize(nt); // unset: filled here, by the threads that will match the faces
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(nt); ++t)
    L.conTet[std::size_t(t)] = glm::uvec4(kNoTet);
  const MeshView view = L.view();
  // The stamp of no list: vertex ids are below 2^31.
  std::vector<FaceSlot> tables(std::size_t(omp_get_max_threads()) * kTableSlots, FaceSlot{ 0, 0, kNoTet, 0 });
  std::size_t crowded = nt; // the first tet with a face of three or more
  ParallelErrors errors;    // the lists of folds grow: out of memory is an error, not an abort
#pragma omp parallel reduction(min : crowded)
  {
    FaceSlot* table = tables.data() + std::size_t(omp_get_thread_num()) * kTableSlots;
    std::vector<uint64_t> mine;
    // Face jx of x and face jy of y, listed under one vertex, are one.
    auto link = [&](const Incidence& x, int jx, const Incidence& y, int jy) {
      const uint32_t t = x.tet, u = y.tet;
      const int f = listedFaceWithout(jx, x.local()), g = listedFaceWithout(jy, y.local());
      L.conTet[t][f] = u;
      L.conTet[u][g] = t;
      if (view.isZeroVolume(t) || view.isZeroVolume(u))
        return;
      if (faceParity(x, jx) == faceParity(y, jy))
        errors.run([&] { mine.push_back(t < u ? uint64_t(t) << 2 | uint64_t(f) : uint64_t(u) << 2 | uint64_t(g)); });
    };
#pragma omp for schedule(dynamic, 1024)
    for (std::ptrdiff_t ai = 0; ai < std::ptrdiff_t(np); ++ai)
    {
      const int a = int(ai);
      const uint64_t begin = incident.offsets[std::size_t(a)], end = incident.offsets[std::size_t(a) + 1];
      const uint64_t n = end - begin;
      if (n < 2)
        continue;
      int bits = 4; // the list's part of the table: at most 3/8 full
      while (n <= kMaxHashed && (uint64_t(1) << bits) < 8 * n)
        ++bits;
      const uint32_t mask = (uint32_t(1) << bits) - 1;
      for (uint64_t k = begin; k < end; ++k)
      {
        const Incidence& e = incident.tets[k];
        const int other[3] = { e.other(0), e.other(1), e.other(2) };
        // The faces of t through a whose smallest vertex is a: those that leave out the
        // one of t's other ids below a, if there is one, else all three.
        int below = -1;
        for (int j = 0; j < 3; ++j)
          below = other[j] < a ? j : below;
        for (int j = 0; j < 3; ++j)
        {
          if (below >= 0 && j != below)
            continue;
          const int p = other[(j + 1) % 3], q = other[(j + 2) % 3];
          if (n > kMaxHashed)
          {
            // Every later entry holding p and q.
            for (uint64_t m = k + 1; m < end; ++m)
            {
              const Incidence& o = incident.tets[m];
              int off = -1, held = 0; // o's other id off the face
              for (int r = 0; r < 3; ++r)
              {
                const bool on = o.other(r) == p || o.other(r) == q;
                held += on ? 1 : 0;
                off = on ? off : r;
              }
              if (held != 2)
                continue;
              const uint32_t mine = L.conTet[e.tet][listedFaceWithout(j, e.local())],
                             theirs = L.conTet[o.tet][listedFaceWithout(off, o.local())];
              if (mine != kNoTet || theirs != kNoTet)
              {
                // A third tet on the face: the first of them all is reported.
                crowded = std::min(crowded, std::size_t(std::min(e.tet, o.tet)));
                for (const uint32_t c : { mine, theirs })
                  if (c != kNoTet)
                    crowded = std::min(crowded, std::size_t(c));
                continue;
              }
              link(e, j, o, off);
            }
            continue;
          }
          // The face's slot: empty, or where it was met first.
          const uint32_t lo = uint32_t(std::min(p, q)), hi = uint32_t(std::max(p, q));
          uint32_t i = uint32_t(((uint64_t(lo) << 32 | hi) * 0x9e3779b97f4a7c15ull) >> (64 - bits));
          for (;; i = (i + 1) & mask)
          {
            FaceSlot& s = table[i];
            if (s.list != uint32_t(a))
            {
              s = { lo, hi, uint32_t(a), uint32_t(k - begin) << 3 | uint32_t(j) };
              break;
            }
            if (s.p != lo || s.q != hi)
              continue;
            const Incidence& first = incident.tets[begin + (s.first >> 3)];
            const int jf = int(s.first & 3);
            if (s.first & 4)
            {
              // A third tet on the face: the first of them all is reported.
              const uint32_t partner = L.conTet[first.tet][listedFaceWithout(jf, first.local())];
              crowded = std::min(crowded, std::size_t(std::min(e.tet, std::min(first.tet, partner))));
            }
            else
            {
              link(first, jf, e, j);
              s.first |= 4;
            }
            break;
          }
        }
      }
    }
#pragma omp critical
    errors.run([&] { folds.insert(folds.end(), mine.begin(), mine.end()); });
  }
  errors.rethrow();
  if (crowded < nt)
  {
    // The first such face of the first such tet, with its tets in order.
    for (int f = 0; f < 4; ++f)
    {
      uint32_t v[3];
      sortedFace(L.tetList[crowded], f, v);
      std::vector<uint32_t> sharing;
      for (uint64_t k = incident.offsets[v[0]]; k < incident.offsets[v[0] + 1]; ++k)
      {
        const glm::ivec4& other = L.tetList[incident.tets[k].tet];
        if (localIndex(other, int(v[1])) >= 0 && localIndex(other, int(v[2])) >= 0)
          sharing.push_back(incident.tets[k].tet);
      }
      if (sharing.size() < 3)
        continue;
      std::sort(sharing.begin(), sharing.end());
      std::ostringstream s;
      s << "mesh: the face with points " << v[0] << ", " << v[1] << ", " << v[2] << " is shared by " << sharing.size()
        << " tets (first: tets " << sharing[0] << " and " << sharing[1]
        << "); a valid mesh shares a face between at most two";
      throw Error(s.str());
    }
  }
}

/// The neighbour references of conTet, and how many of them a narrow and a wide record
/// cannot hold (RecordWidth's choice, as buildCompactTopology's Auto makes it).
struct NeighbourReach
{
  std::size_t refs = 0, narrowFar = 0, wideFar = 0;

  /// Takes back the two references across a face cut after they were counted.
  void takeBack(uint32_t t, uint32_t u)
  {
    const int64_t d = int64_t(u) - int64_t(t);
    refs -= 2;
    narrowFar -= withinDelta(d, kMaxNarrowDelta) ? 0 : 2;
    wideFar -= withinDelta(d, kMaxDelta) ? 0 : 2;
  }
};

/// extFaces: the faces of one tet, by their sorted vertex ids (as a sort of every
/// face's key lists them), and the reach of the others. Returns the number of distinct
/// faces.
std::size_t listBoundaryFaces(Layout& L, NeighbourReach& reach)
{
  const std::size_t nt = L.tetList.size();
  std::vector<FaceKey> keys;
  ParallelErrors errors; // the lists grow: out of memory is an error, not an abort
  std::size_t refs = 0, narrowFar = 0, wideFar = 0;
#pragma omp parallel
  {
    std::vector<FaceKey> mine;
#pragma omp for schedule(static) reduction(+ : refs, narrowFar, wideFar)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(nt); ++t)
      for (int f = 0; f < 4; ++f)
      {
        const uint32_t nb = L.conTet[std::size_t(t)][f];
        if (nb != kNoTet)
        {
          const int64_t d = int64_t(nb) - t;
          ++refs;
          narrowFar += withinDelta(d, kMaxNarrowDelta) ? 0 : 1;
          wideFar += withinDelta(d, kMaxDelta) ? 0 : 1;
          continue;
        }
        FaceKey k;
        sortedFace(L.tetList[std::size_t(t)], f, k.v);
        k.tet = uint32_t(t);
        errors.run([&] { mine.push_back(k); });
      }
#pragma omp critical
    errors.run([&] { keys.insert(keys.end(), mine.begin(), mine.end()); });
  }
  errors.rethrow();
  reach = { refs, narrowFar, wideFar };
  parallelSort(keys.begin(), keys.end()); // the keys are distinct: one order for any thread count
  L.extFaces.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
  {
    const FaceKey& k = keys[i];
    const glm::ivec4& tv = L.tetList[k.tet];
    const int f = faceWithout(tv, tv.x ^ tv.y ^ tv.z ^ tv.w ^ int(k.v[0] ^ k.v[1] ^ k.v[2]));
    L.extFaces[i] = uint64_t(k.tet) << 2 | uint64_t(f);
  }
  return (4 * nt + keys.size()) / 2;
}

/// A zero-volume tet has no orientation of its own. Orient it as the limit of a tet
/// lifted off its plane away from a proper neighbour, or, where it has none, away from a
/// flat neighbour oriented before it (breadth first from those with one), so that
/// traversal and boundary entries treat it like any other tet. Where layers pass through
/// each other, no lift keeps every neighbour on the far side of its face: two proper
/// neighbours on opposite sides across faces that face the same way (a fold through the
/// flat tet), or two flat tets oriented from such layers that meet wound alike. Each
/// face that the lifts leave wound alike is a fold, listed in `folds` to be cut:
/// connected, it hides the faces by which rays enter the layer beyond it. Returns how
/// many were flipped.
std::size_t orientZeroVolumeTets(Layout& L, std::vector<uint64_t>& folds)
{
  const MeshView m = L.view();
  const std::size_t nt = L.tetList.size();
  std::size_t flipped = 0;
  // Lifted away from neighbour nb across face f, the shared face is wound one way in each.
  auto orientFrom = [&](std::size_t t, int f, uint32_t nb) {
    if (windsAlike(L.tetList[t], f, L.tetList[nb]))
    {
      // (v0, v1, v3, v2): faces 1 and 2 keep their numbers, 0 and 3 trade them, in the
      // tet's conTet; its neighbours' entries name the tet alone, and stay.
      std::swap(L.tetList[t].z, L.tetList[t].w);
      std::swap(L.conTet[t].x, L.conTet[t].w);
      ++flipped;
    }
  };
  std::vector<bool> oriented(L.zeroVolume.empty() ? 0 : nt, false);
  std::vector<uint32_t> queue; // the flat tets oriented, in the order they were
  auto spread = [&](std::size_t from) {
    for (std::size_t i = from; i < queue.size(); ++i)
    {
      const uint32_t t = queue[i];
      for (int f = 0; f < 4; ++f)
      {
        const uint32_t nb = L.conTet[t][f];
        if (nb == kNoTet || !m.isZeroVolume(nb) || oriented[nb])
          continue;
        orientFrom(nb, faceAcross(L.tetList[t], f, L.tetList[nb]), t);
        oriented[nb] = true;
        queue.push_back(nb);
      }
    }
  };
  // The flat tets, by the bitset's set bits in order.
  auto eachFlat = [&](auto&& visit) {
    for (std::size_t w = 0; w < L.zeroVolume.size(); ++w)
      for (int b = 0; b < 32 && L.zeroVolume[w] >> b; ++b)
        if (L.zeroVolume[w] >> b & 1u)
          visit(32 * w + std::size_t(b));
  };
  // Those with a proper neighbour, then the flat tets beside them, breadth first.
  eachFlat([&](std::size_t t) {
    for (int f = 0; f < 4; ++f)
    {
      const uint32_t nb = L.conTet[t][f];
      if (nb == kNoTet || m.isZeroVolume(nb))
        continue;
      orientFrom(t, f, nb);
      oriented[t] = true;
      queue.push_back(uint32_t(t));
      break;
    }
  });
  spread(0);
  // Groups of flat tets with no proper neighbour: each from its first tet, as it is.
  eachFlat([&](std::size_t t) {
    if (oriented[t])
      return;
    oriented[t] = true;
    queue.push_back(uint32_t(t));
    spread(queue.size() - 1);
  });
  for (const uint32_t t : queue)
    for (int f = 0; f < 4; ++f)
    {
      const uint32_t nb = L.conTet[t][f];
      if (nb != kNoTet && (!m.isZeroVolume(nb) || t < nb) && windsAlike(L.tetList[t], f, L.tetList[nb]))
        folds.push_back(uint64_t(t) << 2 | uint64_t(f));
    }
  return flipped;
}

/// A fold needs both its tets' sides. A tet flat within the rounding of its float
/// coordinates has none: a flat piece of a cell cut through its vertices or along its
/// edges, whose new points, rounded to float, leave it a hair's breadth inverted and
/// folded over its neighbours (ParaView's ordered compositing clips the cells at its
/// regions' planes so). Each such tet on a folded face (connectFaces lists them) is taken
/// as of zero volume: it keeps its connectivity, is oriented away from a proper neighbour
/// and contributes nothing. The folds left are those between two tets with sides.
/// Returns how many tets were taken so; those flipped as inverted are no longer counted.
std::size_t flattenRoundedFolds(Layout& L, const MeshArrays& m, std::vector<uint64_t>& folds)
{
  auto flat = [&](uint32_t t) {
    const glm::ivec4& v = L.tetList[t];
    double longest2 = 0.0, largest = 0.0;
    const double det = orientation(L.vertList.data(), v, longest2);
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c)
        largest = std::max(largest, std::fabs(double(L.vertList[std::size_t(v[k])][c])));
    return flatWithinRounding(det, longest2, largest);
  };
  std::vector<uint32_t> flattened;
  for (const uint64_t p : folds)
  {
    const uint32_t t = uint32_t(p >> 2), u = L.conTet[t][int(p & 3)];
    for (const uint32_t x : { t, u })
      if (flat(x))
        flattened.push_back(x);
  }
  if (flattened.empty())
    return 0;
  std::sort(flattened.begin(), flattened.end());
  flattened.erase(std::unique(flattened.begin(), flattened.end()), flattened.end());
  if (L.zeroVolume.empty())
    L.zeroVolume.assign((L.tetList.size() + 31) / 32, 0u);
  for (const uint32_t t : flattened)
  {
    L.zeroVolume[t >> 5] |= 1u << (t & 31);
    // Flipped as inverted where its third id is the input's fourth.
    if (int64_t(L.tetList[t].z) != m.tets[4 * std::size_t(t) + 2])
      --L.stats.numReoriented;
  }
  const MeshView view = L.view();
  folds.erase(std::remove_if(folds.begin(), folds.end(),
                [&](uint64_t p) {
                  const uint32_t t = uint32_t(p >> 2);
                  return view.isZeroVolume(t) || view.isZeroVolume(L.conTet[t][int(p & 3)]);
                }),
    folds.end());
  return flattened.size();
}

/// Cuts the connectivity at every folded face (connectFaces lists them): both its sides
/// become boundary faces, so that the parts overlapping there are separate intervals of
/// a ray (cuda/README.md, "Tangled meshes"). Returns the number of faces cut.
std::size_t cutFoldedFaces(Layout& L, std::vector<uint64_t>& cut, NeighbourReach& reach)
{
  std::sort(cut.begin(), cut.end()); // the same extFaces for any thread count
  for (const uint64_t p : cut)
  {
    const uint32_t t = uint32_t(p >> 2), u = L.conTet[t][int(p & 3)];
    const int f = int(p & 3), g = faceAcross(L.tetList[t], f, L.tetList[u]);
    L.conTet[t][f] = kNoTet;
    L.conTet[u][g] = kNoTet;
    reach.takeBack(t, u);
    L.extFaces.push_back(p);
    L.extFaces.push_back(uint64_t(u) << 2 | uint64_t(g));
  }
  return cut.size();
}

/// Throws for the first NaN or infinite scalar.
void checkScalars(const float* values, std::size_t n, bool perTet)
{
  const std::size_t bad = firstBad(n, [&](std::size_t i) { return !std::isfinite(values[i]); });
  if (bad < n)
    throw Error(
      std::string("mesh: the scalar of ") + (perTet ? "tet " : "point ") + std::to_string(bad) + " is NaN or infinite");
}

void setScalarRange(Layout& L)
{
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  // Per tet, or each point's w.
  const bool cells = L.stats.cellScalars;
  const float* s = cells ? L.cellScalars.data() : &L.vertList[0].w;
  const std::size_t stride = cells ? 1 : 4;
  const std::ptrdiff_t n = std::ptrdiff_t(cells ? L.cellScalars.size() : L.vertList.size());
#pragma omp parallel for reduction(min : lo) reduction(max : hi) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
  {
    lo = std::min(lo, s[std::size_t(i) * stride]);
    hi = std::max(hi, s[std::size_t(i) * stride]);
  }
  L.stats.scalarMin = lo;
  L.stats.scalarMax = hi;
}
} // namespace

void updateScalars(Layout& L, const float* values, std::size_t count)
{
  const bool perTet = L.stats.cellScalars;
  const std::size_t want = perTet ? L.stats.numTets : L.vertList.size();
  if (!values || count != want)
    throw Error("mesh: updateScalars got " + std::to_string(values ? count : 0) + " values for a layout of " +
      std::to_string(want) + (perTet ? " tets (cell scalars)" : " points (point scalars)"));
  checkScalars(values, count, perTet);
  if (perTet)
    std::copy(values, values + count, L.cellScalars.begin());
  else
  {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(count); ++i)
      L.vertList[i].w = values[i];
  }
  setScalarRange(L);
  L.scalarsId = Identity{};
}

MeshArrays arraysOf(const HostMesh& m)
{
  if (m.points.size() % 3 != 0)
    throw Error("mesh: " + std::to_string(m.points.size()) + " point coordinates, not 3 per point");
  if (m.tets.size() % 4 != 0)
    throw Error("mesh: " + std::to_string(m.tets.size()) + " tet point ids, not 4 per tet");
  if (!m.scalars.empty() && m.scalars.size() != m.numPoints())
    throw Error(
      "mesh: " + std::to_string(m.scalars.size()) + " point scalars for " + std::to_string(m.numPoints()) + " points");
  if (!m.cellScalars.empty() && m.cellScalars.size() != m.numTets())
    throw Error(
      "mesh: " + std::to_string(m.cellScalars.size()) + " cell scalars for " + std::to_string(m.numTets()) + " tets");
  return { m.points.data(), m.scalars.empty() ? nullptr : m.scalars.data(), m.tets.data(), m.numPoints(), m.numTets(),
    m.cellScalars.empty() ? nullptr : m.cellScalars.data() };
}

Identity::Identity()
{
  static std::atomic<uint64_t> next{ 1 };
  Value = next.fetch_add(1, std::memory_order_relaxed);
}

std::size_t Layout::bytes() const
{
  return vertList.size() * sizeof(glm::vec4) + compact.bytes() + cellScalars.size() * sizeof(float);
}

std::size_t Layout::hostBytes() const
{
  return bytes() + tetList.size() * sizeof(glm::ivec4) + conTet.size() * sizeof(glm::uvec4) +
    extFaces.size() * sizeof(uint64_t) + zeroVolume.size() * sizeof(uint32_t);
}

MeshView Layout::frameView() const
{
  MeshView v = view();
  v.tets = nullptr;
  v.conTet = nullptr;
  v.extFaces = nullptr;
  v.zeroVolume = nullptr;
  return v;
}

MeshView Layout::view() const
{
  MeshView v;
  v.verts = vertList.data();
  v.topo = compact.view();
  v.tets = tetList.data();
  v.conTet = conTet.data();
  v.extFaces = extFaces.data();
  v.zeroVolume = zeroVolume.empty() ? nullptr : zeroVolume.data();
  v.anyZeroVolume = !zeroVolume.empty();
  v.cellScalars = cellScalars.empty() ? nullptr : cellScalars.data();
  v.numTets = uint32_t(stats.numTets);
  v.numExtFaces = uint32_t(extFaces.size());
  return v;
}

void boundsOf(const float* p, std::size_t n, std::size_t stride, glm::dvec3& lo, glm::dvec3& hi)
{
  float lx = INFINITY, ly = INFINITY, lz = INFINITY, hx = -INFINITY, hy = -INFINITY, hz = -INFINITY;
#pragma omp parallel for reduction(min : lx, ly, lz) reduction(max : hx, hy, hz) schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i)
  {
    const float* q = p + stride * std::size_t(i);
    lx = std::min(lx, q[0]);
    ly = std::min(ly, q[1]);
    lz = std::min(lz, q[2]);
    hx = std::max(hx, q[0]);
    hy = std::max(hy, q[1]);
    hz = std::max(hz, q[2]);
  }
  lo = { lx, ly, lz };
  hi = { hx, hy, hz };
}

void setBoundsAndScalarRange(Layout& L)
{
  glm::dvec3 lo, hi;
  boundsOf(&L.vertList[0].x, L.vertList.size(), 4, lo, hi);
  L.frame.boundsMin = glm::vec3(lo);
  L.frame.boundsMax = glm::vec3(hi);
  L.stats.boundsMin = glm::vec3(L.frame.toWorld(glm::vec3(lo)));
  L.stats.boundsMax = glm::vec3(L.frame.toWorld(glm::vec3(hi)));
  setScalarRange(L);
}

namespace
{
/// The layout's frame for the input's points (LayoutFrame).
LayoutFrame frameOf(const MeshArrays& m)
{
  glm::dvec3 lo, hi;
  boundsOf(m.points, m.numPoints, 3, lo, hi);
  return layoutFrame(lo, hi, m.origin);
}
} // namespace

LayoutFrame layoutFrame(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& origin)
{
  const glm::dvec3 size = hi - lo;
  const double extent = std::max(std::max(size.x, size.y), size.z);
  if (!(extent <= kMaxExtent))
  {
    std::ostringstream msg;
    msg << "mesh: its extent of " << extent << " exceeds " << kMaxExtent
        << ", beyond which lengths along rays overflow float: draw it in larger units";
    throw Error(msg.str());
  }
  LayoutFrame f;
  // 2^e with extent / 2^e in [1, 2), within float's normal range; a mesh of one point
  // keeps scale 1.
  int e = 0;
  if (extent > 0.0)
  {
    std::frexp(extent, &e);
    e = std::min(127, std::max(-126, e - 1));
  }
  f.scale = std::ldexp(1.0f, e);
  f.origin = origin;
  return f;
}

namespace
{
/// What is refused from the counts and pointers alone, before anything is read or
/// allocated.
void checkCounts(const MeshArrays& m)
{
  if (m.numPoints == 0 || m.numTets == 0)
    throw Error("mesh: empty (" + std::to_string(m.numPoints) + " points, " + std::to_string(m.numTets) + " tets)");
  if (!m.points || !m.tets)
    throw Error("mesh: missing points or cells");
  if (!m.scalars == !m.cellScalars)
    throw Error(m.scalars ? "mesh: both point and cell scalars given; a layout takes one"
                          : "mesh: missing scalars (neither point nor cell scalars given)");
  if (m.numTets > kMaxTets)
    throw Error("mesh: " + std::to_string(m.numTets) + " tets exceed the layout's limit of " +
      std::to_string(kMaxTets) + " (2^32 - 1: tet indices are 32-bit)");
  if (m.numPoints > kMaxPoints)
    throw Error("mesh: " + std::to_string(m.numPoints) + " points exceed the layout's limit of " +
      std::to_string(kMaxPoints) + " (2^31 - 1: vertex ids are 31-bit)");
}

Layout build(const MeshArrays& m)
{
  const std::size_t np = m.numPoints, nt = m.numTets;
  std::size_t bad = firstBad(np, [&](std::size_t i) {
    return !std::isfinite(m.points[3 * i]) || !std::isfinite(m.points[3 * i + 1]) ||
      !std::isfinite(m.points[3 * i + 2]);
  });
  if (bad < np)
    throw Error("mesh: point " + std::to_string(bad) + " has a NaN or infinite coordinate");
  checkScalars(m.scalars ? m.scalars : m.cellScalars, m.scalars ? np : nt, !m.scalars);
  auto outside = [&](std::size_t t) {
    for (int k = 0; k < 4; ++k)
      if (m.tets[4 * t + k] < 0 || m.tets[4 * t + k] >= int64_t(np))
        return true;
    return false;
  };
  // Both tests of the ids in one pass: one of a point outside, anywhere, is reported
  // before a repeated point.
  bad = firstBad(nt, [&](std::size_t t) {
    const int64_t* v = m.tets + 4 * t;
    return outside(t) || v[0] == v[1] || v[0] == v[2] || v[0] == v[3] || v[1] == v[2] || v[1] == v[3] || v[2] == v[3];
  });
  if (bad < nt)
  {
    const std::size_t out = firstBad(nt, outside);
    if (out < nt)
      throw Error("mesh: " + tetString(m, out) + " has a point id outside [0, " + std::to_string(np) + ")");
    throw Error("mesh: " + tetString(m, bad) + " repeats a point");
  }

  Layout L;
  L.stats.numPoints = np;
  L.stats.numTets = nt;
  L.stats.cellScalars = m.cellScalars != nullptr;
  L.frame = frameOf(m);
  L.vertList.resize(np);
  const float toLocal = 1.0f / L.frame.scale; // a power of two: exact
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(np); ++i)
    L.vertList[i] = { m.points[3 * i] * toLocal, m.points[3 * i + 1] * toLocal, m.points[3 * i + 2] * toLocal,
      m.scalars ? m.scalars[i] : 0.0f };
  if (m.cellScalars)
    L.cellScalars.assign(m.cellScalars, m.cellScalars + nt);
  setBoundsAndScalarRange(L);

  // Orientation: flip inverted tets; mark zero-volume ones (relative to the longest edge,
  // so the test does not depend on the mesh's units).
  L.tetList.resize(nt);
  L.zeroVolume.assign((nt + 31) / 32, 0u);
  std::size_t flipped = 0, zero = 0;
#pragma omp parallel for reduction(+ : flipped, zero) schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(nt); ++t)
  {
    const int64_t* v = m.tets + 4 * t;
    glm::ivec4 tet{ int(v[0]), int(v[1]), int(v[2]), int(v[3]) };
    double longest2 = 0.0;
    const double det = orientation(L.vertList.data(), tet, longest2);
    if (hasZeroVolume(det, longest2))
    {
      ++zero;
#pragma omp atomic
      L.zeroVolume[t >> 5] |= 1u << (t & 31);
    }
    else if (det < 0.0)
    {
      std::swap(tet.z, tet.w);
      ++flipped;
    }
    L.tetList[t] = tet;
  }
  L.stats.numReoriented = flipped;
  L.stats.numZeroVolume = zero;
  if (zero == 0)
    L.zeroVolume = {}; // the bitset is held (and read) only where a tet needs it

  std::vector<uint64_t> folds;
  connectFaces(L, folds);
  L.stats.numZeroVolume += flattenRoundedFolds(L, m, folds);
  orientZeroVolumeTets(L, folds);
  NeighbourReach reach;
  L.stats.numFaces = listBoundaryFaces(L, reach);
  L.stats.numFoldedFaces = cutFoldedFaces(L, folds, reach);
  L.stats.numBoundaryFaces = L.extFaces.size();
  if (L.extFaces.size() > kMaxBoundaryFaces)
    throw Error("mesh: " + std::to_string(L.extFaces.size()) + " boundary faces exceed the layout's limit of " +
      std::to_string(kMaxBoundaryFaces) + " (32-bit counts)");
  // Auto's width, from the counts above: no pass of its own over conTet.
  const bool narrow = narrowRecordsPay(nt, reach.refs, reach.narrowFar, reach.wideFar);
  L.compact = buildCompactTopology(L, kMaxDelta, narrow ? RecordWidth::Narrow : RecordWidth::Wide);
  return L;
}
} // namespace

Layout buildLayout(const MeshArrays& m)
{
  checkCounts(m);
  // The layout's arrays (16 bytes a point, 32 a tet) and, while they are built, the
  // lists of tets by smallest vertex (32 bytes a tet, 8 a point), freed before the
  // compact topology's 12 or 16 bytes a tet are made.
  const double bytes = 24.0 * double(m.numPoints) + 64.0 * double(m.numTets);
  const std::string what = "mesh: out of host memory building the layout of " + std::to_string(m.numTets) +
    " tets and " + std::to_string(m.numPoints) + " points";
  const char* advice = "free memory, or draw a smaller mesh";
  checkHostMemory(bytes, what, advice);
  try
  {
    return build(m);
  }
  catch (const std::bad_alloc&)
  {
    std::ostringstream msg;
    msg << what << " (about " << std::llround(bytes / 1e6) << " MB while it is built): " << advice;
    throw HostMemoryError(msg.str());
  }
}

} // namespace vfray
