// The CUDA backend's upload decision (residency.h), without a device: what a frame
// moves given what the device holds, and when a buffer is reused.
#include "vfray/residency.h"

#include <gtest/gtest.h>

namespace
{
vfray::FrameNeeds frame(uint64_t layout, uint64_t scalars, uint64_t tf)
{
  vfray::FrameNeeds f;
  f.layout = layout;
  f.scalars = scalars;
  f.tf = tf;
  f.layoutBytes = 1000;
  f.scalarBytes = 40;
  f.tfBytes = 96;
  f.psiBytes = 5000;
  f.farDepthBytes = 300;
  return f;
}
const vfray::Resident held{ 1, 2, 3, false };
} // namespace

TEST(Residency, FirstFrameUploadsEverything)
{
  const vfray::UploadPlan p = vfray::planUploads({}, frame(1, 2, 3));
  EXPECT_TRUE(p.layout);
  EXPECT_FALSE(p.scalars) << "the scalars go up with the layout";
  EXPECT_TRUE(p.tf);
  EXPECT_EQ(p.meshBytes, 1000u);
  EXPECT_EQ(p.scalarBytes, 0u);
  EXPECT_EQ(p.tfBytes, 96u);
  EXPECT_EQ(p.totalBytes(), 1096u);
  EXPECT_FALSE(p.releaseAll);
}

TEST(Residency, CameraOnlyUploadsNothing)
{
  const vfray::UploadPlan p = vfray::planUploads(held, frame(1, 2, 3));
  EXPECT_FALSE(p.layout || p.scalars || p.tf || p.psi || p.farDepth);
  EXPECT_EQ(p.totalBytes(), 0u);
}

TEST(Residency, TransferFunctionOnlyUploadsItsTable)
{
  const vfray::UploadPlan p = vfray::planUploads(held, frame(1, 2, 4));
  EXPECT_FALSE(p.layout || p.scalars);
  EXPECT_TRUE(p.tf);
  EXPECT_EQ(p.totalBytes(), 96u);
  EXPECT_EQ(p.meshBytes, 0u);
}

TEST(Residency, NewScalarsUploadOnlyTheScalars)
{
  const vfray::UploadPlan p = vfray::planUploads(held, frame(1, 5, 3));
  EXPECT_FALSE(p.layout);
  EXPECT_TRUE(p.scalars);
  EXPECT_FALSE(p.tf);
  EXPECT_EQ(p.scalarBytes, 40u);
  EXPECT_EQ(p.totalBytes(), 40u);
}

TEST(Residency, NewLayoutUploadsTheLayoutNotTheScalarsApart)
{
  const vfray::UploadPlan p = vfray::planUploads(held, frame(6, 7, 3));
  EXPECT_TRUE(p.layout);
  EXPECT_FALSE(p.scalars);
  EXPECT_EQ(p.totalBytes(), 1000u);
}

TEST(Residency, PsiTableWhileUsedAndFarDepthEachFrame)
{
  vfray::FrameNeeds f = frame(1, 2, 3);
  f.psi = true;
  f.farDepth = true;
  vfray::UploadPlan p = vfray::planUploads(held, f);
  EXPECT_TRUE(p.psi);
  EXPECT_TRUE(p.farDepth);
  EXPECT_FALSE(p.releasePsi || p.releaseFar);
  EXPECT_EQ(p.otherBytes, 5300u);
  vfray::Resident withPsi = held;
  withPsi.psi = true;
  p = vfray::planUploads(withPsi, f);
  EXPECT_FALSE(p.psi) << "held already";
  EXPECT_EQ(p.otherBytes, 300u) << "depth changes every frame";
  // A frame in another mode without opaque geometry releases both.
  p = vfray::planUploads(withPsi, frame(1, 2, 3));
  EXPECT_TRUE(p.releasePsi);
  EXPECT_TRUE(p.releaseFar);
  EXPECT_EQ(p.totalBytes(), 0u);
}

TEST(Residency, WithoutReuseEverythingGoesUpAgain)
{
  vfray::FrameNeeds f = frame(1, 2, 3);
  f.reuse = false;
  f.psi = true;
  vfray::Resident withPsi = held;
  withPsi.psi = true;
  const vfray::UploadPlan p = vfray::planUploads(withPsi, f);
  EXPECT_TRUE(p.releaseAll);
  EXPECT_TRUE(p.layout && p.tf && p.psi);
  EXPECT_EQ(p.totalBytes(), 1000u + 96u + 5000u);
}

TEST(Residency, IdentityZeroIsNeverCurrent)
{
  // A moved-from layout or table has id 0; nothing held may pass for it.
  const vfray::UploadPlan p = vfray::planUploads({}, frame(0, 0, 0));
  EXPECT_TRUE(p.layout);
  EXPECT_TRUE(p.tf);
}

TEST(Residency, BuffersAreReusedUnlessTooSmallOrTwiceTooLarge)
{
  using vfray::BufferFit;
  EXPECT_EQ(vfray::fitBuffer(0, 0), BufferFit::Keep);
  EXPECT_EQ(vfray::fitBuffer(0, 10), BufferFit::Allocate);
  EXPECT_EQ(vfray::fitBuffer(100, 100), BufferFit::Keep) << "same size";
  EXPECT_EQ(vfray::fitBuffer(100, 60), BufferFit::Keep) << "a little smaller";
  EXPECT_EQ(vfray::fitBuffer(100, 50), BufferFit::Keep) << "half: still kept";
  EXPECT_EQ(vfray::fitBuffer(100, 49), BufferFit::Allocate) << "under half: shrinks";
  EXPECT_EQ(vfray::fitBuffer(100, 101), BufferFit::Allocate) << "larger: grows";
  EXPECT_EQ(vfray::fitBuffer(100, 0), BufferFit::Release) << "an array the scene does not have";
  EXPECT_EQ(vfray::fitBuffer(100, 100, false), BufferFit::Allocate);
}
