// The image a frame gives back (RenderOptions::image): the 8-bit image is the float
// image rounded to nearest, byte for byte, on the test backend (OpenMP, or CUDA with each
// schedule), the float image of an 8-bit frame is the Float frame's, and the CUDA
// backend's bytes are the OpenMP backend's wherever their floats agree.
#include "render_test_util.h"

#include "vfray/generate.h"
#include "vfray/renderer.h"
#include "vfray/rgba8.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace
{

/// The byte an 8-bit framebuffer holds for x, computed apart from the library: the
/// nearest to 255 x in long double, clamped.
int nearestByte(float x)
{
  if (!(x > 0.0f))
    return 0;
  if (x >= 1.0f)
    return 255;
  return int(std::lround(255.0L * static_cast<long double>(x)));
}

struct Scene
{
  vfray::Scene s;
  vfray::Layout layout;
  vfray::TFTable tf;
  vfray::Camera camera;
  Scene()
    : s(make())
    , layout(vfray::buildLayout(vfray::arraysOf(s.mesh)))
    , tf(s.tf)
    , camera(vfray::Camera::fromDesc(s.camera))
  {
  }
  static vfray::Scene make()
  {
    vfray::Scene s;
    s.mesh = vfray::defaultSceneMesh(8);
    const auto range = std::minmax_element(s.mesh.scalars.begin(), s.mesh.scalars.end());
    s.tf = vfray::rainbowTF(*range.first, *range.second, 0.6f, 0.2f);
    s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 96, 72);
    return s;
  }
  std::size_t pixels() const { return std::size_t(camera.width) * std::size_t(camera.height); }
};

vfray::RenderOptions options(vfray::ImageFormat format)
{
  vfray::RenderOptions o;
  o.schedule = vfray_test::testSchedule();
  o.image = format;
  return o;
}

/// The bytes of an Rgba8 frame, copied out of the backend's memory.
std::vector<std::uint8_t> bytesOf(const vfray::Image& img)
{
  const std::size_t n = 4 * std::size_t(img.width) * std::size_t(img.height);
  return img.rgba8 ? std::vector<std::uint8_t>(img.rgba8, img.rgba8 + n) : std::vector<std::uint8_t>{};
}

/// Channels of `bytes` that are not nearestByte of `rgba`'s.
std::size_t notRounded(const std::vector<std::uint8_t>& bytes, const std::vector<glm::vec4>& rgba)
{
  std::size_t bad = 0;
  for (std::size_t p = 0; p < rgba.size(); ++p)
    for (int k = 0; k < 4; ++k)
      bad += int(bytes[4 * p + std::size_t(k)]) == nearestByte(rgba[p][k]) ? 0 : 1;
  return bad;
}

bool sameBits(const glm::vec4& a, const glm::vec4& b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

// Every float maps to the byte nearest to 255 x: each step's two sides, the halves
// between steps, the one exact tie (0.5, up), and clamping of what lies outside [0, 1].
TEST(Rgba8, RoundsEachChannelToNearest)
{
  for (int k = 0; k < 256; ++k)
  {
    const float exact = float(double(k) / 255.0);
    EXPECT_EQ(int(vfray::toUnorm8(exact)), k) << exact;
    if (k == 255)
      break;
    const double half = (double(k) + 0.5) / 255.0;
    const float below = std::nextafter(float(half), 0.0f), above = std::nextafter(float(half), 1.0f);
    const float at = float(half); // half is never a float but 0.5; the float nearest to it
    EXPECT_EQ(int(vfray::toUnorm8(below)), double(below) < half ? k : k + 1) << below;
    EXPECT_EQ(int(vfray::toUnorm8(above)), double(above) < half ? k : k + 1) << above;
    EXPECT_EQ(int(vfray::toUnorm8(at)), nearestByte(at)) << at;
  }
  EXPECT_EQ(vfray::toUnorm8(0.5f), 128);
  EXPECT_EQ(vfray::toUnorm8(-0.25f), 0);
  EXPECT_EQ(vfray::toUnorm8(-0.0f), 0);
  EXPECT_EQ(vfray::toUnorm8(1.5f), 255);
  EXPECT_EQ(vfray::toUnorm8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(vfray::toUnorm8(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(vfray::toUnorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::size_t bad = 0;
  for (int i = 0; i < 200000; ++i)
  {
    const float x = u(rng);
    bad += int(vfray::toUnorm8(x)) == nearestByte(x) ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u);
}

// An Rgba8 frame gives the float frame's image rounded, and nothing else; its float
// image (kept by the backend, on CUDA on the device) is the Float frame's, bit for bit.
TEST(ImageFormat, Rgba8IsTheFloatImageRounded)
{
  const Scene sc;
  vfray::Renderer r(vfray_test::testBackend());
  vfray::Image floats, eight, kept;
  EXPECT_THROW(r.floatImage(kept), vfray::Error) << "nothing rendered yet";
  r.render(sc.layout, sc.tf, sc.camera, options(vfray::ImageFormat::Float), floats);
  ASSERT_EQ(floats.rgba.size(), sc.pixels());
  ASSERT_EQ(floats.depth.size(), sc.pixels());
  EXPECT_EQ(floats.rgba8, nullptr);
  EXPECT_THROW(r.floatImage(kept), vfray::Error) << "a Float frame's image is its caller's";

  vfray::RenderStats stats;
  r.render(sc.layout, sc.tf, sc.camera, options(vfray::ImageFormat::Rgba8), eight, &stats);
  EXPECT_EQ(stats.backend, vfray_test::testBackend());
  ASSERT_NE(eight.rgba8, nullptr);
  EXPECT_EQ(eight.width, sc.camera.width);
  EXPECT_EQ(eight.height, sc.camera.height);
  EXPECT_TRUE(eight.rgba.empty());
  EXPECT_TRUE(eight.depth.empty());
  const std::vector<std::uint8_t> bytes = bytesOf(eight);
  EXPECT_EQ(notRounded(bytes, floats.rgba), 0u) << "bytes that are not the float image rounded";

  r.floatImage(kept);
  ASSERT_EQ(kept.rgba.size(), sc.pixels());
  ASSERT_EQ(kept.depth.size(), sc.pixels());
  EXPECT_EQ(kept.width, sc.camera.width);
  EXPECT_EQ(vfray_test::flat(kept), vfray_test::flat(floats));
  EXPECT_EQ(kept.depth, floats.depth);

  // The scene has content to round: covered pixels, and bytes strictly between 0 and 255.
  std::size_t covered = 0, between = 0;
  for (std::size_t p = 0; p < sc.pixels(); ++p)
  {
    covered += floats.rgba[p].w > 0.0f ? 1 : 0;
    for (int k = 0; k < 4; ++k)
      between += bytes[4 * p + std::size_t(k)] > 0 && bytes[4 * p + std::size_t(k)] < 255 ? 1 : 0;
  }
  std::printf("%s: %zu of %zu pixels covered, %zu channels strictly between 0 and 255\n",
    vfray::backendName(stats.backend), covered, sc.pixels(), between);
  EXPECT_GT(covered, sc.pixels() / 8);
  EXPECT_GT(between, sc.pixels() / 4);
}

// Float frames without depth: the same colour, no depth; a camera change then an Rgba8
// frame of another size keeps only its own frame's float image.
TEST(ImageFormat, DepthOnlyWhenAskedAndTheKeptImageIsTheLastFrames)
{
  const Scene sc;
  vfray::Renderer r(vfray_test::testBackend());
  vfray::Image with, without;
  r.render(sc.layout, sc.tf, sc.camera, options(vfray::ImageFormat::Float), with);
  vfray::RenderOptions noDepth = options(vfray::ImageFormat::Float);
  noDepth.depthImage = false;
  r.render(sc.layout, sc.tf, sc.camera, noDepth, without);
  EXPECT_TRUE(without.depth.empty());
  EXPECT_EQ(vfray_test::flat(without), vfray_test::flat(with));

  vfray::CameraDesc other = vfray::azimuth(sc.s.camera, 25.0);
  other.width = 50;
  other.height = 40;
  const vfray::Camera cam = vfray::Camera::fromDesc(other);
  vfray::Image floats, eight, kept;
  r.render(sc.layout, sc.tf, cam, options(vfray::ImageFormat::Float), floats);
  r.render(sc.layout, sc.tf, cam, options(vfray::ImageFormat::Rgba8), eight);
  r.floatImage(kept);
  EXPECT_EQ(kept.width, 50);
  EXPECT_EQ(kept.height, 40);
  EXPECT_EQ(vfray_test::flat(kept), vfray_test::flat(floats));
  EXPECT_EQ(notRounded(bytesOf(eight), floats.rgba), 0u);
}

// The two backends round alike: where their float images agree bit for bit their bytes
// are equal, and elsewhere apart by no more than the floats' difference in 8-bit steps,
// rounded up. Run by the gpu variants (CUDA against OpenMP); skipped on OpenMP alone.
TEST(ImageFormat, CudaBytesAreOpenMPsWhereTheFloatsAgree)
{
  if (vfray_test::testBackend() != vfray::Backend::CUDA)
    GTEST_SKIP() << "compares the CUDA backend with OpenMP: the gpu variants run it";
  const Scene sc;
  vfray::CudaRenderer cuda;
  vfray::OpenMPRenderer cpu;
  vfray::Image a, b, fa, fb;
  cuda.render(sc.layout, sc.tf, sc.camera, options(vfray::ImageFormat::Rgba8), a);
  const std::vector<std::uint8_t> ba = bytesOf(a);
  cuda.floatImage(fa);
  cpu.render(sc.layout, sc.tf, sc.camera, options(vfray::ImageFormat::Rgba8), b);
  const std::vector<std::uint8_t> bb = bytesOf(b);
  cpu.floatImage(fb);
  ASSERT_EQ(ba.size(), 4 * sc.pixels());
  ASSERT_EQ(bb.size(), 4 * sc.pixels());
  std::size_t agree = 0, agreeCovered = 0, covered = 0, badAgreeing = 0, badOthers = 0;
  for (std::size_t p = 0; p < sc.pixels(); ++p)
  {
    const bool same = sameBits(fa.rgba[p], fb.rgba[p]);
    const bool hit = fa.rgba[p].w > 0.0f;
    agree += same ? 1 : 0;
    covered += hit ? 1 : 0;
    agreeCovered += same && hit ? 1 : 0;
    for (int k = 0; k < 4; ++k)
    {
      const std::size_t c = 4 * p + std::size_t(k);
      const int steps = std::abs(int(ba[c]) - int(bb[c]));
      const double d = std::fabs(double(fa.rgba[p][k]) - double(fb.rgba[p][k]));
      if (same)
        badAgreeing += steps == 0 ? 0 : 1;
      else
        badOthers += steps <= int(std::ceil(255.0 * d)) ? 0 : 1;
    }
  }
  std::printf("CUDA (%s) and OpenMP: %zu of %zu pixels with the same floats (%zu of the %zu covered)\n",
    vfray::scheduleName(vfray_test::testSchedule()), agree, sc.pixels(), agreeCovered, covered);
  EXPECT_EQ(notRounded(ba, fa.rgba), 0u) << "CUDA's bytes are not its floats rounded";
  EXPECT_EQ(notRounded(bb, fb.rgba), 0u) << "OpenMP's bytes are not its floats rounded";
  EXPECT_EQ(badAgreeing, 0u) << "channels whose bytes differ where the floats agree";
  EXPECT_EQ(badOthers, 0u) << "channels whose bytes differ by more than their floats";
  EXPECT_GT(covered, sc.pixels() / 8);
  EXPECT_GT(agree, sc.pixels() / 2) << "the background at least agrees";
}
