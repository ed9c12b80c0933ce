// The packet tracer of trace_packets.h for one vector width: packet_tracer.h includes
// it once per instruction set, with VFRAY_PACKET_ISA (the namespace), VFRAY_PACKET_LANES
// (4 or 8) and, for a set beyond the baseline, GCC's target pragma in force.

namespace vfray
{
namespace packets
{
namespace VFRAY_PACKET_ISA
{

constexpr int kPacketLanes = VFRAY_PACKET_LANES;
using VF = float __attribute__((vector_size(4 * kPacketLanes)));
using VI = int32_t __attribute__((vector_size(4 * kPacketLanes)));

} // namespace VFRAY_PACKET_ISA
} // namespace packets

template <>
struct ScalarOf<packets::VFRAY_PACKET_ISA::VF>
{
  using type = float;
};

namespace packets
{
namespace VFRAY_PACKET_ISA
{

VFRAY_HD_INLINE VF splat(float x)
{
  return VF{} + x;
}
VFRAY_HD_INLINE VI splat(int32_t x)
{
  return VI{} + x;
}
/// Lane masks (all bits set where true) as bits, lane j in bit j.
VFRAY_HD_INLINE unsigned bits(VI mask)
{
#if VFRAY_PACKET_LANES == 8 && defined(__AVX__)
  return unsigned(__builtin_ia32_movmskps256((VF)mask));
#elif VFRAY_PACKET_LANES == 4 && defined(__SSE2__)
  return unsigned(__builtin_ia32_movmskps((VF)mask));
#else
  unsigned b = 0;
  for (int j = 0; j < kPacketLanes; ++j)
    b |= mask[j] ? 1u << j : 0u;
  return b;
#endif
}
/// The lanes of `b` as a mask (the inverse of bits).
VFRAY_HD_INLINE VI maskOf(unsigned b)
{
#if VFRAY_PACKET_LANES == 8
  const VI lane{ 1, 2, 4, 8, 16, 32, 64, 128 };
#else
  static_assert(kPacketLanes == 4);
  const VI lane{ 1, 2, 4, 8 };
#endif
  return (lane & int32_t(b)) != 0;
}
/// m ? a : b for a mask m (each lane all ones or zero), as three bitwise operations.
VFRAY_HD_INLINE VF blend(VI m, VF a, VF b)
{
#if VFRAY_PACKET_LANES == 8 && defined(__AVX__)
  return __builtin_ia32_blendvps256(b, a, (VF)m); // one instruction: by m's sign bits
#else
  return (VF)(((VI)a & m) | ((VI)b & ~m));
#endif
}
VFRAY_HD_INLINE VI blend(VI m, VI a, VI b)
{
#if VFRAY_PACKET_LANES == 8 && defined(__AVX__)
  return (VI)__builtin_ia32_blendvps256((VF)b, (VF)a, (VF)m);
#else
  return (a & m) | (b & ~m);
#endif
}
/// math::signbit, lane by lane: the float's sign bit as a mask.
VFRAY_HD_INLINE VI signMask(VF x)
{
  return (VI)x < 0;
}
VFRAY_HD_INLINE VF absOf(VF x)
{
  return (VF)((VI)x & 0x7fffffff);
}
/// math::min and math::max, lane by lane (the same choice for NaN and signed zeros).
VFRAY_HD_INLINE VF blend(VI m, VF a, VF b);
VFRAY_HD_INLINE VF minOf(VF a, VF b)
{
  return blend(b < a, b, a);
}
VFRAY_HD_INLINE VF maxOf(VF a, VF b)
{
  return blend(a < b, b, a);
}

/// Three components, lane by lane.
struct V3
{
  VF x, y, z;
};
VFRAY_HD_INLINE V3 select(VI m, const V3& a, const V3& b)
{
  return { blend(m, a.x, b.x), blend(m, a.y, b.y), blend(m, a.z, b.z) };
}

/// p x (q - p) . dir, as plucker.h's edgeSide evaluates it.
VFRAY_HD_INLINE VF sideFrom(const V3& dir, const V3& p, const V3& q)
{
  const V3 e{ q.x - p.x, q.y - p.y, q.z - p.z };
  const V3 m{ p.y * e.z - e.y * p.z, p.z * e.x - e.z * p.x, p.x * e.y - e.x * p.y };
  return (dir.x * m.x + dir.y * m.y) + dir.z * m.z;
}

/// edgeSide (plucker.h) of the edges d -> v_k, lane by lane, but for an exact zero,
/// whose tie-break the caller makes lane by lane (zero is set where one was met). Both
/// directions are evaluated and one kept: cheaper than choosing the ends lane by lane.
VFRAY_HD_INLINE VF edgeSides(const V3& dir, VI idd, const V3& pd, VI idk, const V3& pk, VI& zero)
{
  const VI flip = idk < idd;
  const VF s = blend(flip, sideFrom(dir, pk, pd), sideFrom(dir, pd, pk));
  zero = s == 0.0f;
  return (VF)((VI)s ^ (flip & int32_t(0x80000000u))); // -s where flipped
}

/// One thread's packet over the pixels of rows it takes from `nextRow`.
template <class S>
class PacketTracer
{
public:
  PacketTracer(const FrameParams& F, const uint32_t* offsets, Entry* entries, glm::vec4* rgba, float* depth,
    std::atomic<int>& nextRow)
    : F(F)
    , P(F.trace)
    , M(F.trace.mesh)
    , Offsets(offsets)
    , Entries(entries)
    , Rgba(rgba)
    , Depth(depth)
    , NextRow(nextRow)
  {
  }

  /// Traces every pixel of the rows it takes; gives the totals.
  TraceCounts run()
  {
    unsigned live = 0;
    for (int j = 0; j < kPacketLanes; ++j)
      if (startPixel(j))
        live |= 1u << j;
    while (live)
      live = step(live);
    return Counts;
  }

private:
  const FrameParams& F;
  const TraceParams& P;
  const MeshView& M;
  const uint32_t* Offsets;
  Entry* Entries;
  glm::vec4* Rgba;
  float* Depth;
  std::atomic<int>& NextRow;
  TraceCounts Counts;
  int Row = -1, Column = 0; ///< the next pixel to take

  // Per lane: its ray, the face it enters its tet through, the tet, and its pixel.
  RayFrame Ray[kPacketLanes];
  V3 Origin{}, Dir{};
  VI Id[3]{};
  V3 Pos[3]{};
  VF Dist[3]{}, Scalar[3]{}, Side[3]{};
  VF T0{}, S0{};
  uint32_t Tet[kPacketLanes] = {};
  // RayState, lane by lane.
  V3 Color{}, ColorComp{};
  VF Alpha{}, AlphaComp{}, Cursor{}, Far{};
  uint32_t Steps[kPacketLanes] = {};
  int Piece[kPacketLanes] = {};
  bool Done[kPacketLanes] = {};
  bool Truncated[kPacketLanes] = {};
  // The pixel: its index, entries (sorted), the entry being traced, its first depth.
  std::size_t Pixel[kPacketLanes] = {};
  int EntryAt[kPacketLanes] = {};
  bool Traced[kPacketLanes] = {}; ///< a ray has been traced from one of the entries
  int Count[kPacketLanes] = {};
  float FirstDepth[kPacketLanes] = {};
  // What a step reads of each lane's tet: its record's fields, its fourth vertex.
  VI RecordY{}, RecordZ{}, RecordW{};
  VI StepId{};
  V3 StepVertex{};
  VF StepScalar{};
  // Each lane's transfer-function piece (Piece): its nodes' values that a segment reads.
  VF PieceLo{}, PieceHi{}, PieceClearTo{}, PieceInv{}, PieceLoTau{}, PieceHiTau{};
  V3 PieceLoC{}, PieceHiC{};

  void loadPiece(int j, int p)
  {
    const TFNode& a = P.tf.nodes[p];
    const TFNode& b = P.tf.nodes[p + 1];
    Piece[j] = p;
    PieceLo[j] = a.s;
    PieceHi[j] = b.s;
    PieceClearTo[j] = a.clearTo;
    PieceInv[j] = a.invWidth;
    PieceLoTau[j] = a.tau;
    PieceHiTau[j] = b.tau;
    PieceLoC.x[j] = a.color.x;
    PieceLoC.y[j] = a.color.y;
    PieceLoC.z[j] = a.color.z;
    PieceHiC.x[j] = b.color.x;
    PieceHiC.y[j] = b.color.y;
    PieceHiC.z[j] = b.color.z;
  }

  /// Lane j's accumulator and ray state as the scalar code holds them.
  RayState state(int j) const
  {
    RayState st;
    st.acc.color = { Color.x[j], Color.y[j], Color.z[j] };
    st.acc.colorComp = { ColorComp.x[j], ColorComp.y[j], ColorComp.z[j] };
    st.acc.alpha = Alpha[j];
    st.acc.alphaComp = AlphaComp[j];
    st.tCursor = Cursor[j];
    st.tFar = Far[j];
    st.steps = Steps[j];
    st.piece = Piece[j];
    st.done = Done[j];
    st.truncated = Truncated[j];
    return st;
  }
  void setState(int j, const RayState& st)
  {
    Color.x[j] = st.acc.color.x;
    Color.y[j] = st.acc.color.y;
    Color.z[j] = st.acc.color.z;
    ColorComp.x[j] = st.acc.colorComp.x;
    ColorComp.y[j] = st.acc.colorComp.y;
    ColorComp.z[j] = st.acc.colorComp.z;
    Alpha[j] = st.acc.alpha;
    AlphaComp[j] = st.acc.alphaComp;
    Cursor[j] = st.tCursor;
    Far[j] = st.tFar;
    Steps[j] = st.steps;
    Piece[j] = st.piece;
    PieceLo[j] = NAN; // not loaded: the next segment looks the piece up
    Done[j] = st.done;
    Truncated[j] = st.truncated;
  }

  /// The next pixel with entries, as eachPixel visits them; pixels without are cleared
  /// on the way. False when no rows are left.
  bool takePixel(std::size_t& p, int& count)
  {
    const int W = F.camera.width, H = F.camera.height;
    for (;;)
    {
      if (Row >= H)
        return false; // every row is taken: a later call gives false at once
      if (Row < 0 || Column == W)
      {
        Row = NextRow.fetch_add(1, std::memory_order_relaxed);
        Column = 0;
        if (Row >= H)
          return false;
      }
      p = std::size_t(Row) * std::size_t(W) + std::size_t(Column++);
      count = int(Offsets[p + 1] - Offsets[p]);
      if (count > 0)
        return true;
      Rgba[p] = glm::vec4(0.0f);
      Depth[p] = INFINITY;
    }
  }

  /// Lane j starts its next pixel (tracePixel up to its loop over the entries) and its
  /// first traced entry; false when no pixel with one is left.
  bool startPixel(int j)
  {
    std::size_t p;
    int count;
    while (takePixel(p, count))
    {
      Entry* entries = Entries + Offsets[p];
      sortByDepth(entries, count);
      const int W = F.camera.width;
      const int i = int(p % std::size_t(W)), row = int(p / std::size_t(W));
      Ray[j] = rayFrame<S>(F.camera, i, row);
      Origin.x[j] = Ray[j].origin.x;
      Origin.y[j] = Ray[j].origin.y;
      Origin.z[j] = Ray[j].origin.z;
      Dir.x[j] = Ray[j].dir.x;
      Dir.y[j] = Ray[j].dir.y;
      Dir.z[j] = Ray[j].dir.z;
      RayState st;
      st.tFar = S::depth(P.depth) ? F.farDepth[p] / P.lengthScale : INFINITY;
      setState(j, st);
      Pixel[j] = p;
      Count[j] = count;
      EntryAt[j] = -1;
      Traced[j] = false;
      FirstDepth[j] = INFINITY;
      if (nextEntry(j))
        return true;
    }
    return false;
  }

  /// Lane j goes on to its pixel's next entry that a ray is traced from (tracePixel's
  /// loop); false when the pixel is done, whose results are then written.
  bool nextEntry(int j)
  {
    while (++EntryAt[j] < Count[j])
    {
      Entry* entries = Entries + Offsets[Pixel[j]];
      const BoundaryFace& b = M.topo.boundary[entries[EntryAt[j]].face];
      CrossFace face;
      float t, s;
      if (!compactBoundaryEntry(M, Ray[j], b, face, t, s) || (t < 0.0f && !S::parallel(F.camera)))
        continue;
      if (FirstDepth[j] == INFINITY)
        FirstDepth[j] = math::max(t, 0.0f);
      if (Traced[j] && t < Cursor[j] && !Truncated[j])
      {
        // Layers that overlap: the ray again, as tracePixel traces it then.
        const std::size_t p = Pixel[j];
        const int W = F.camera.width;
        uint32_t steps = 0;
        bool truncated = false;
        glm::vec4 rgba;
        traceOverlappingPixel<S>(
          F, int(p % std::size_t(W)), int(p / std::size_t(W)), entries, Count[j], rgba, steps, truncated);
        writePixel(j, rgba, Steps[j] + steps, truncated);
        return false;
      }
      if (Done[j] || (S::depth(P.depth) && t >= Far[j]))
        break;
      Traced[j] = true;
      for (int k = 0; k < 3; ++k)
      {
        Id[k][j] = face.id[k];
        Pos[k].x[j] = face.p[k].x;
        Pos[k].y[j] = face.p[k].y;
        Pos[k].z[j] = face.p[k].z;
        Dist[k][j] = face.t[k];
        Scalar[k][j] = face.s[k];
        Side[k][j] = face.w[k];
      }
      T0[j] = t;
      S0[j] = s;
      Tet[j] = b.tet;
      return true;
    }
    const RayState st = state(j);
    writePixel(j, st.acc.rgba(), st.steps, st.truncated);
    return false;
  }

  /// Lane j's pixel is done: its colour and first depth, and what it adds to the counts.
  void writePixel(int j, const glm::vec4& rgba, uint32_t steps, bool truncated)
  {
    const std::size_t p = Pixel[j];
    Rgba[p] = rgba;
    Depth[p] = FirstDepth[j] * P.lengthScale;
    Counts.raysHit += Depth[p] < INFINITY ? 1 : 0;
    Counts.tetSteps += steps;
    Counts.truncatedRays += truncated ? 1 : 0;
  }

  /// Lane j's ray left its tet: the next entry, or the next pixel. False when neither
  /// is left.
  bool advance(int j) { return nextEntry(j) || startPixel(j); }

  /// One step of every live lane (traceFrom's loop body, with crossTet and
  /// integrateClipped); gives the lanes still live.
  unsigned step(unsigned live)
  {
    // The step bound, then what the step reads of each lane's tet.
    VI& idd = StepId;
    V3& vd = StepVertex;
    VF& sd = StepScalar;
    unsigned stepping = 0, ended = 0;
    for (unsigned m = live; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      if (Steps[j] >= P.maxSteps)
      {
        Truncated[j] = Done[j] = true;
        ended |= 1u << j;
        continue;
      }
      ++Steps[j];
      stepping |= 1u << j;
      const glm::uvec4 rec = M.topo.record(Tet[j]);
      RecordY[j] = int32_t(rec.y);
      RecordZ[j] = int32_t(rec.z);
      RecordW[j] = int32_t(rec.w);
      const int d = xorOfIds(rec) ^ Id[0][j] ^ Id[1][j] ^ Id[2][j];
      const glm::vec4 v = M.verts[d];
      idd[j] = d;
      vd.x[j] = v.x;
      vd.y[j] = v.y;
      vd.z[j] = v.z;
      sd[j] = v.w;
    }

    // The three new sides and the exit.
    const V3 pd{ vd.x - Origin.x, vd.y - Origin.y, vd.z - Origin.z };
    const VF td = (pd.x * Dir.x + pd.y * Dir.y) + pd.z * Dir.z;
    VF x[3];
    VI zero[3];
    for (int k = 0; k < 3; ++k)
      x[k] = edgeSides(Dir, idd, pd, Id[k], Pos[k], zero[k]);
    for (unsigned m = bits(zero[0] | zero[1] | zero[2]) & stepping; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      for (int k = 0; k < 3; ++k)
        x[k][j] =
          edgeSide(Ray[j], idd[j], { pd.x[j], pd.y[j], pd.z[j] }, Id[k][j], { Pos[k].x[j], Pos[k].y[j], Pos[k].z[j] });
    }
    const VI neg0 = signMask(x[0]), neg1 = signMask(x[1]), neg2 = signMask(x[2]);
    VI k = blend(neg0 & ~neg1, splat(0), blend(neg1 & ~neg2, splat(1), blend(neg2 & ~neg0, splat(2), splat(-1))));
    const unsigned unclean = bits(k < 0) & stepping;
    for (unsigned m = unclean; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      const float xj[3] = { x[0][j], x[1][j], x[2][j] }, wj[3] = { Side[0][j], Side[1][j], Side[2][j] };
      k[j] = closestExit(xj, wj);
    }
    const VI k1 = blend(k == 2, splat(0), k + 1), k2 = blend(k1 == 2, splat(0), k1 + 1);
    const VF xk = blend(k == 0, x[0], blend(k == 1, x[1], x[2]));
    const VF xk1 = blend(k1 == 0, x[0], blend(k1 == 1, x[1], x[2]));
    const VI entryIds[3] = { Id[0], Id[1], Id[2] };
    VI omitted{};
    for (int q = 0; q < 3; ++q)
    {
      const VI isK2 = k2 == q, isK1 = k1 == q;
      omitted = blend(isK2, Id[q], omitted);
      Id[q] = blend(isK2, idd, Id[q]);
      Pos[q] = select(isK2, pd, Pos[q]);
      Dist[q] = blend(isK2, td, Dist[q]);
      Scalar[q] = blend(isK2, sd, Scalar[q]);
      Side[q] = blend(isK2, xk, blend(isK1, -xk1, Side[q]));
    }
    if (unclean)
    {
      const VI mask = maskOf(unclean);
      for (VF& w : Side)
        w = blend(mask, minOf(w, splat(-0.0f)), w); // the fallback may carry a wrong sign
    }

    // crossTet: where the ray leaves, then the segment's integration.
    const VF u0 = absOf(Side[1]), u1 = absOf(Side[2]), u2 = absOf(Side[0]);
    const VF sum = u0 + u1 + u2;
    const VI hit = sum > 0.0f;
    const VF inv = 1.0f / sum;
    VF t1 = blend(hit, (u0 * Dist[0] + u1 * Dist[1] + u2 * Dist[2]) * inv, T0);
    VF s1 = blend(hit, (u0 * Scalar[0] + u1 * Scalar[1] + u2 * Scalar[2]) * inv, S0);
    t1 = maxOf(t1, T0);
    VF s0 = S0;
    if (S::cell(M))
    {
      for (unsigned m = stepping; m; m &= m - 1)
      {
        const int j = __builtin_ctz(m);
        s0[j] = M.cellScalars[Tet[j]];
      }
      s1 = s0;
    }
    unsigned integrating = stepping;
    if (M.anyZeroVolume)
      for (unsigned m = stepping; m; m &= m - 1)
      {
        const int j = __builtin_ctz(m);
        if (M.isZeroVolume(Tet[j]))
          integrating &= ~(1u << j);
      }
    integrate(integrating, s0, t1, s1);
    if (S::depth(P.depth))
      for (unsigned m = bits(t1 >= Far) & stepping; m; m &= m - 1)
        Done[__builtin_ctz(m)] = true;

    // The exit face is the one opposite the omitted vertex: its slot is that vertex's
    // rank among the tet's four ids.
    const VI slot = -((entryIds[0] < omitted) + (entryIds[1] < omitted) + (entryIds[2] < omitted) + (idd < omitted));
    T0 = t1;
    S0 = s1;
    unsigned done = 0;
    for (unsigned m = stepping; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      done |= Done[j] ? 1u << j : 0u;
    }
    VI tet;
    std::memcpy(&tet, Tet, sizeof tet);
    VI boundary, far;
    const VI across = neighbours(tet, slot, boundary, far);
    const unsigned going = stepping & ~done;
    const unsigned left = bits(boundary) & going; // left the mesh
    ended |= (stepping & done) | left;
    unsigned next = going & ~left;
    std::memcpy(Tet, &across, sizeof tet); // the lanes not in next take new tets or none
    for (unsigned m = bits(far) & next; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      Tet[j] = uint32_t(M.topo.escapes.find(uint64_t(uint32_t(tet[j])) * 4 + uint64_t(slot[j])));
    }
    for (unsigned m = ended; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      if (advance(j))
        next |= 1u << j;
    }
    return next;
  }

  /// neighbourOf (compact_topology.h) lane by lane from the records' fields (deltaField's
  /// decoding): the tet across the face of `slot`; `boundary` where there is none, `far`
  /// where the escape table holds it instead.
  VI neighbours(VI tet, VI slot, VI& boundary, VI& far) const
  {
    using VU = uint32_t __attribute__((vector_size(4 * kPacketLanes)));
    VI delta;
    if (M.topo.narrow)
    {
      const VI word = blend(slot < 2, RecordY, RecordZ);
      const VU half = (VU)blend((slot & 1) != 0, (VI)((VU)word >> 16), word & 0xffff);
      delta = (VI)(half << 16) >> 16;
      boundary = delta == -(1 << 15);
      far = delta == -(1 << 15) + 1;
    }
    else
    {
      const VU y = (VU)RecordY, z = (VU)RecordZ, w = (VU)RecordW;
      const VU field = (VU)blend(slot == 0, (VI)(y & 0xffffffu),
        blend(slot == 1, (VI)((y >> 24) | ((z & 0xffffu) << 8)),
          blend(slot == 2, (VI)((z >> 16) | ((w & 0xffu) << 16)), (VI)(w >> 8))));
      delta = (VI)(field << 8) >> 8;
      boundary = delta == kDeltaBoundary;
      far = delta == kDeltaFar;
    }
    return (VI)((VU)tet + (VU)delta);
  }

  /// integrateClipped over [T0, t1] (scalars s0, s1) for the lanes of `lanes`.
  void integrate(unsigned lanes, VF s0, VF t1, VF s1)
  {
    const VF ta = maxOf(T0, Cursor);
    const VF tb = S::depth(P.depth) ? minOf(t1, Far) : t1;
    const unsigned active = bits(tb > ta) & lanes;
    if (!active)
      return;
    const VI clipped = (ta > T0) | (tb < t1);
    const VF invLength = 1.0f / (t1 - T0);
    const VF sa = blend(clipped, s0 + (s1 - s0) * ((ta - T0) * invLength), s0);
    const VF sb = blend(clipped, s0 + (s1 - s0) * ((tb - T0) * invLength), s1);
    const VF length = (tb - ta) * P.lengthScale;

    // integrateSegment. A lane's last piece (its hint) mostly holds the new segment's
    // lower end, and then it is firstPiece's answer: only the others look it up.
    const TFView& tf = P.tf;
    const VI ascending = sb > sa;
    const VF lo = blend(ascending, sa, sb), hi = blend(ascending, sb, sa);
    const unsigned positive = bits(length > 0.0f) & active;
    for (unsigned m = positive & ~bits((PieceLo <= lo) & (lo < PieceHi)); m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      loadPiece(j, tf.firstPiece(lo[j], Piece[j]));
    }
    const unsigned clear = P.skipTransparent ? bits(hi <= PieceClearTo) & positive : 0u;
    const unsigned single = positive & ~clear & ~bits(PieceHi < hi);
    // A segment over several pieces: the scalar code.
    for (unsigned m = positive & ~clear & ~single; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      RayState st = state(j);
      integrateSegment<S::mode>(tf, P.psi, sa[j], sb[j], length[j], st.acc, st.piece, P.skipTransparent);
      setState(j, st);
    }
    if (single)
      integrateSingle(single, sa, sb, length);

    Cursor = blend(maskOf(active), tb, Cursor);
    if (S::stop(P.stopAlpha))
      for (unsigned m = bits(Alpha >= P.stopAlpha) & active; m; m &= m - 1)
        Done[__builtin_ctz(m)] = true;
  }

  /// The lanes whose segment lies inside one piece (the lane's Piece): its two ends'
  /// colour and attenuation (evalPiece), the piece's weights (in the lanes for Exact in
  /// its small-depth regime, else lane by lane) and the compositing.
  void integrateSingle(unsigned lanes, VF sa, VF sb, VF length)
  {
    auto eval = [&](VF x, V3& c, VF& tau) {
      const VF w = minOf(maxOf((x - PieceLo) * PieceInv, splat(0.0f)), splat(1.0f));
      c = { PieceLoC.x + w * (PieceHiC.x - PieceLoC.x), PieceLoC.y + w * (PieceHiC.y - PieceLoC.y),
        PieceLoC.z + w * (PieceHiC.z - PieceLoC.z) };
      tau = PieceLoTau + w * (PieceHiTau - PieceLoTau);
    };
    V3 c0, c1;
    VF tau0, tau1;
    eval(sa, c0, tau0);
    eval(sb, c1, tau1);
    const unsigned adding = bits((tau0 > 0.0f) | (tau1 > 0.0f)) & lanes;
    if (!adding)
      return;
    const VF a = tau0 * length, b = tau1 * length;
    VF front{}, back{}, opacity{};
    unsigned scalar = adding;
    if constexpr (S::mode == IntegrationMode::Exact)
    {
      const VF h = 0.5f * (a + b), k = 0.5f * (b - a);
      // Most packets lie on one side of lowDegreeDepth: one polynomial for them.
      const VI low = h < math::Limits<float>::lowDegreeDepth;
      const unsigned lowLanes = bits(low) & adding;
      VF f;
      if (lowLanes == adding)
      {
        f = lowDegreeFront(h, k);
        opacity = lowDegreeOpacity(h);
      }
      else if (lowLanes == 0)
      {
        f = highDegreeFront(h, k);
        opacity = highDegreeOpacity(h);
      }
      else
      {
        f = blend(low, lowDegreeFront(h, k), highDegreeFront(h, k));
        opacity = blend(low, lowDegreeOpacity(h), highDegreeOpacity(h));
      }
      front = minOf(maxOf(f, splat(0.0f)), opacity);
      back = opacity - front;
      scalar &= ~bits((h < math::Limits<float>::smallDepth) & (a >= 0.0f) & (b >= 0.0f));
    }
    for (unsigned m = scalar; m; m &= m - 1)
    {
      const int j = __builtin_ctz(m);
      const PieceWeights<float> w = modeWeights<S::mode>(P.psi, a[j], b[j]);
      front[j] = w.front;
      back[j] = w.back;
      opacity[j] = w.opacity;
    }
    // RayAccum::add.
    const VI mask = maskOf(adding);
    const VF t = maxOf(1.0f - Alpha, splat(0.0f));
    V3 color = Color, comp = ColorComp;
    VF alpha = Alpha, alphaComp = AlphaComp;
    kahanAdd(color.x, comp.x, t * (front * c0.x + back * c1.x));
    kahanAdd(color.y, comp.y, t * (front * c0.y + back * c1.y));
    kahanAdd(color.z, comp.z, t * (front * c0.z + back * c1.z));
    kahanAdd(alpha, alphaComp, t * opacity);
    Color = select(mask, color, Color);
    ColorComp = select(mask, comp, ColorComp);
    Alpha = blend(mask, alpha, Alpha);
    AlphaComp = blend(mask, alphaComp, AlphaComp);
  }
};

} // namespace VFRAY_PACKET_ISA
} // namespace packets
} // namespace vfray
