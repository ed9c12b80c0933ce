#include "vtkVFRayMapper.h"

#include "mapper_display.h"
#include "mapper_input.h"
#include "mapper_interop.h"
#include "mapper_view.h"

#include "vfray/backend.h"
#include "vfray/backend_cuda.h"
#include "vfray/device_choice.h"
#include "vfray/error.h"
#include "vfray/integration_mode.h"
#include "vfray/layout.h"
#include "vfray/render_options.h"
#include "vfray/renderer.h"
#include "vfray/transfer_function.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkAlgorithmOutput.h>
#include <vtkFloatArray.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPlaneCollection.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTransform.h>
#include <vtkUnstructuredGridBase.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <new>
#include <string>
#include <utility>
#include <vector>

namespace
{

// The VTK int properties are the rows' indices in the kernel library's tables.
template <class E, std::size_t N>
constexpr bool rowIs(const vfray::EnumTable<E, N>& table, int index, E value)
{
  return index >= 0 && std::size_t(index) < N && table[std::size_t(index)].value == value;
}
static_assert(rowIs(vfray::kBackends, vtkVFRayMapper::Auto, vfray::Backend::Auto) &&
    rowIs(vfray::kBackends, vtkVFRayMapper::CUDA, vfray::Backend::CUDA) &&
    rowIs(vfray::kBackends, vtkVFRayMapper::OpenMP, vfray::Backend::OpenMP),
  "vtkVFRayMapper's backends are the rows of vfray::kBackends");
static_assert(rowIs(vfray::kIntegrationModes, vtkVFRayMapper::IntegrationExact, vfray::IntegrationMode::Exact) &&
    rowIs(vfray::kIntegrationModes, vtkVFRayMapper::IntegrationAveraged, vfray::IntegrationMode::Averaged) &&
    rowIs(vfray::kIntegrationModes, vtkVFRayMapper::IntegrationPsiTable, vfray::IntegrationMode::PsiTable),
  "vtkVFRayMapper's integration modes are the rows of vfray::kIntegrationModes");

/// The row of a VTK int property, or null outside the table.
template <class E, std::size_t N>
const vfray::EnumEntry<E>* rowOf(const vfray::EnumTable<E, N>& table, int index)
{
  return index >= 0 && std::size_t(index) < N ? &table[std::size_t(index)] : nullptr;
}

/// The row's value; the first row's outside the table (the property is clamped to it).
template <class E, std::size_t N>
E valueOf(const vfray::EnumTable<E, N>& table, int index)
{
  const vfray::EnumEntry<E>* row = rowOf(table, index);
  return row ? row->value : table[0].value;
}

/// The one place that holds the kernel library's renderer.
class BackendRenderer
{
public:
  void render(int backend, const vfray::Layout& layout, const vfray::TFTable& tf, const vfray::CameraDesc& camera,
    const vfray::RenderOptions& options, vfray::Image& image, vfray::RenderStats* stats)
  {
    this->Impl.setBackend(valueOf(vfray::kBackends, backend));
    this->Impl.render(layout, tf, camera, options, image, stats);
  }
  /// A row of vfray::kBackends (the table is indexed by value).
  int activeBackend() const { return static_cast<int>(this->Impl.activeBackend()); }
  /// The CUDA device of the last frame, -1 where CUDA did not draw it.
  int activeDevice() const { return this->Impl.activeDevice(); }
  /// Why Auto rendered on OpenMP ("" when it did not need to).
  const std::string& fallbackReason() const { return this->Impl.fallbackReason(); }
  /// The float image of the last frame, an 8-bit one (vfray::Renderer::floatImage).
  void floatImage(vfray::Image& image) { this->Impl.floatImage(image); }

private:
  vfray::Renderer Impl;
};

double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

/// What identifies the layout's geometry: a change of any of these rebuilds it.
struct LayoutKey
{
  vtkUnstructuredGridBase* input = nullptr;
  vtkMTimeType inputTime = 0;
  int cellScalars = 0; ///< point and cell scalars make different layouts
  /// For a volume matrix that is not a similarity, the points are moved by it.
  bool worldPoints = false;
  std::array<double, 16> matrix{};

  bool operator==(const LayoutKey& o) const
  {
    return input == o.input && inputTime == o.inputTime && cellScalars == o.cellScalars &&
      worldPoints == o.worldPoints && (!worldPoints || matrix == o.matrix);
  }
};

/// What identifies the layout's scalars: a change of these alone replaces the scalars
/// in place (vfray::updateScalars), keeping the geometry.
struct ScalarsKey
{
  vtkDataArray* scalars = nullptr;
  vtkMTimeType scalarsTime = 0;
  int component = 0; ///< the component rendered, or vtkvfray::kMagnitude

  bool operator==(const ScalarsKey& o) const
  {
    return scalars == o.scalars && scalarsTime == o.scalarsTime && component == o.component;
  }
};

class vtkVFRayMapper::vtkInternals
{
public:
  BackendRenderer Renderer;

  std::unique_ptr<vfray::Layout> Layout;
  LayoutKey Key;
  ScalarsKey Scalars;
  bool HaveKey = false;
  std::string LayoutError;         ///< why the layout for Key could not be built ("" if it was)
  bool LayoutOutOfMemory = false;  ///< that was host memory, not the input
  std::string ScalarsError;        ///< why the scalars for Scalars could not be converted
  std::string ReportedError;       ///< the last error reported ("" after a frame drawn)
  vtkMTimeType ReportedTime = 0;   ///< the mapper's, input's and property's latest MTime then
  std::size_t CollapsedTets = 0;   ///< tets of the input left out for repeating a point
  std::vector<vtkIdType> TetCells; ///< per layout tet, its input cell (for cell scalars)

  std::unique_ptr<vfray::TFTable> TF;
  vtkVolumeProperty* TFProperty = nullptr;
  vtkMTimeType TFTime = 0;
  double TFScale = 0.0;

  vfray::Image Image; ///< float, or 8-bit (LastDisplayEightBit)
  /// After an 8-bit frame: its float image, fetched by GetLastImage (FloatImageFetched).
  vfray::Image FloatImage;
  bool FloatImageFetched = false;
  std::vector<float> Depth;
  vtkvfray::View View; ///< of the last image
  vtkvfray::ImageDisplay ImageDisplay;
  /// Where an 8-bit image stays on the device for the display (CudaOpenGLInterop), and
  /// why the last render's did not.
  vtkvfray::DeviceImageBuffer DeviceImage;
  std::string InteropReason = "nothing rendered yet";
  vtkNew<vtkFloatArray> ZBuffer;

  /// Render time (s) per renderer and volume, for AutoAdjustSampleDistances.
  std::map<std::pair<vtkRenderer*, vtkVolume*>, double> RenderTimes;
  /// Warnings already given (each once per mapper).
  std::set<std::string> Warned;
  /// What the last render drew of a multi-component array ("" for one component), so
  /// that what is rendered is told once per change.
  std::string RenderedComponent;
};

vtkStandardNewMacro(vtkVFRayMapper);

vtkVFRayMapper::vtkVFRayMapper()
{
  this->Internals = new vtkInternals;
}

vtkVFRayMapper::~vtkVFRayMapper()
{
  delete this->Internals;
}

const char* vtkVFRayMapper::GetBackendAsString(int backend)
{
  const auto* row = rowOf(vfray::kBackends, backend);
  return row ? row->vtkName : "none";
}

int vtkVFRayMapper::GetNumberOfBackends()
{
  return static_cast<int>(vfray::kBackends.size());
}

const char* vtkVFRayMapper::GetIntegrationModeAsString(int mode)
{
  const auto* row = rowOf(vfray::kIntegrationModes, mode);
  return row ? row->vtkName : "none";
}

int vtkVFRayMapper::GetNumberOfIntegrationModes()
{
  return static_cast<int>(vfray::kIntegrationModes.size());
}

double vtkVFRayMapper::GetBytesPerTet()
{
  return this->Internals->Layout ? this->Internals->Layout->bytesPerTet() : 0.0;
}

vtkTypeUInt64 vtkVFRayMapper::GetLayoutBytes()
{
  return this->Internals->Layout ? vtkTypeUInt64(this->Internals->Layout->bytes()) : 0;
}

void vtkVFRayMapper::SetClampedFloat(const char* name, float& member, float value, float lo, float hi)
{
  if (std::isnan(value))
  {
    vtkErrorMacro(<< name << " set to NaN, which is no value: kept at " << member << " (give one in [" << lo << ", "
                  << hi << "])");
    return;
  }
  value = std::min(std::max(value, lo), hi);
  if (member != value)
  {
    member = value;
    this->Modified();
  }
}

void vtkVFRayMapper::SetImageSampleDistance(float distance)
{
  this->SetClampedFloat("ImageSampleDistance", this->ImageSampleDistance, distance, 0.1f, 100.0f);
}

void vtkVFRayMapper::SetMinimumImageSampleDistance(float distance)
{
  this->SetClampedFloat("MinimumImageSampleDistance", this->MinimumImageSampleDistance, distance, 0.1f, 100.0f);
}

void vtkVFRayMapper::SetMaximumImageSampleDistance(float distance)
{
  this->SetClampedFloat("MaximumImageSampleDistance", this->MaximumImageSampleDistance, distance, 0.1f, 100.0f);
}

void vtkVFRayMapper::SetEarlyTerminationThreshold(float threshold)
{
  this->SetClampedFloat("EarlyTerminationThreshold", this->EarlyTerminationThreshold, threshold, 0.0f, 1.0f);
}

vtkIdType vtkVFRayMapper::GetNumberOfTets()
{
  return this->Internals->Layout ? vtkIdType(this->Internals->Layout->stats.numTets) : 0;
}

vtkIdType vtkVFRayMapper::GetNumberOfBoundaryFaces()
{
  return this->Internals->Layout ? vtkIdType(this->Internals->Layout->stats.numBoundaryFaces) : 0;
}

vtkIdType vtkVFRayMapper::GetNumberOfZeroVolumeTets()
{
  return this->Internals->Layout ? vtkIdType(this->Internals->Layout->stats.numZeroVolume) : 0;
}

vtkIdType vtkVFRayMapper::GetNumberOfReorientedTets()
{
  return this->Internals->Layout ? vtkIdType(this->Internals->Layout->stats.numReoriented) : 0;
}

vtkIdType vtkVFRayMapper::GetNumberOfFoldedFaces()
{
  return this->Internals->Layout ? vtkIdType(this->Internals->Layout->stats.numFoldedFaces) : 0;
}

vtkIdType vtkVFRayMapper::GetNumberOfCollapsedTets()
{
  return this->Internals->Layout ? vtkIdType(this->Internals->CollapsedTets) : 0;
}

void vtkVFRayMapper::GetLastImage(vtkFloatArray* rgba)
{
  if (!rgba)
    return;
  vtkInternals& in = *this->Internals;
  if (this->LastDisplayEightBit && !in.FloatImageFetched)
  {
    in.FloatImageFetched = true;
    try
    {
      in.Renderer.floatImage(in.FloatImage);
    }
    catch (const std::exception& e)
    {
      in.FloatImage.rgba.clear();
      vtkErrorMacro(<< "the float image of the last render: " << e.what());
    }
  }
  const vfray::Image& im = this->LastDisplayEightBit ? in.FloatImage : in.Image;
  const std::size_t n = this->LastImageSize[0] > 0
    ? std::min(im.rgba.size(), std::size_t(this->LastImageSize[0]) * std::size_t(this->LastImageSize[1]))
    : 0;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(vtkIdType(n));
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 4; ++k)
      rgba->SetTypedComponent(vtkIdType(p), k, im.rgba[p][k]);
}

void vtkVFRayMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Internals->ImageDisplay.releaseGraphicsResources(win);
  this->Internals->DeviceImage.releaseGraphicsResources(win);
}

const char* vtkVFRayMapper::GetCudaOpenGLInteropReason()
{
  return this->Internals->InteropReason.c_str();
}

void vtkVFRayMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  const auto start = std::chrono::steady_clock::now();
  this->ActiveBackend = -1;
  this->ActiveDevice = -1;
  this->LastImageSize[0] = this->LastImageSize[1] = 0;
  this->LastDisplayEightBit = 0;
  this->LastCudaOpenGLInterop = 0;
  // The image's buffers are kept for the frame to fill (LastImageSize says whether it
  // did): clearing them would have each frame zero its image first.
  in.Image.rgba8 = nullptr;
  in.Image.rgba8OnDevice = false;
  in.FloatImageFetched = false;

  try
  {
    // The input, brought up to date (as vtkUnstructuredGridVolumeRayCastMapper does).
    if (vtkAlgorithm* producer = this->GetInputAlgorithm())
      producer->Update(this->GetInputConnection(0, 0)->GetIndex());
    vtkUnstructuredGridBase* input = this->GetInput();
    if (!input)
      throw vfray::Error("no input");
    if (input->GetNumberOfCells() == 0)
      throw vfray::Error("the input has no cells");

    int cellFlag = 0;
    vtkDataArray* scalars = this->ChooseScalars(input, cellFlag);

    vtkVolumeProperty* property = vol->GetProperty();
    if (!property)
      throw vfray::Error("the volume has no property");

    // What the volume property asks for that the library does not do, and which
    // component of a multi-component array is rendered.
    const int component = this->ChooseComponent(scalars, cellFlag, property);
    if (property->GetShade(0))
      this->WarnOnce("shading (the volume is rendered unshaded)");
    if (property->HasGradientOpacity(0))
      this->WarnOnce("gradient opacity (ignored)");
    if (this->BlendMode != vtkUnstructuredGridVolumeMapper::COMPOSITE_BLEND)
      this->WarnOnce("blend modes other than composite (composite is used)");
    if (this->ClippingPlanes && this->ClippingPlanes->GetNumberOfItems() > 0)
      this->WarnOnce("clipping planes (ignored)");

    double volumeScale = 1.0;
    const double buildMs = this->UpdateLayout(input, scalars, cellFlag, component, vol, volumeScale);
    this->UpdateTransferFunction(property, volumeScale);

    const float oldSampleDistance = this->ImageSampleDistance;
    this->AdjustSampleDistance(ren, vol);

    int viewport[2], origin[2];
    ren->GetTiledSizeAndOrigin(&viewport[0], &viewport[1], &origin[0], &origin[1]);
    if (viewport[0] <= 0 || viewport[1] <= 0)
      return;
    int w = 0, h = 0;
    vtkvfray::imageSize(viewport, this->ImageSampleDistance, w, h);
    in.View = vtkvfray::makeView(ren, vol, w, h);
    const vtkvfray::View& view = in.View;
    for (const std::string& warning : view.warnings)
      this->WarnOnce(warning);

    // The image comes back in what the framebuffer holds: 8 bits a channel where it has
    // no more (found now, while it is bound: the display draws into it in this call) and
    // each pixel shows one texel. A magnified image keeps float texels: filtering rounded
    // ones would round twice.
    const bool eightBit =
      this->EightBitDisplay && w == viewport[0] && h == viewport[1] && vtkvfray::drawsToEightBits(ren);
    vfray::RenderOptions options;
    options.image = eightBit ? vfray::ImageFormat::Rgba8 : vfray::ImageFormat::Float;
    options.depthImage = false; // the display needs none
    options.earlyTermination = this->EarlyTerminationThreshold;
    options.numThreads = this->NumberOfThreads;
    options.integration = valueOf(vfray::kIntegrationModes, this->IntegrationMode);
    if (this->Backend != OpenMP)
      options.cudaDevice = vfray::chooseDevice(this->DeviceIndex, vfray::cudaDeviceCount(), vfray::launcherLocalRank());
    // Not only when ren->GetNumberOfPropsRendered(): under a render pass (ParaView's
    // compositing passes, vtkRenderStepsPass) that count is made after the frame.
    // Where nothing was drawn the depth is 1 and the rays go through; where nothing was
    // drawn at all the frame has no depth to copy or test.
    this->LastZBufferRead = this->IntermixIntersectingGeometry && vtkvfray::mayDrawOpaqueGeometry(ren) ? 1 : 0;
    if (this->LastZBufferRead)
    {
      if (vtkvfray::readDepth(ren, viewport, origin, in.ZBuffer) &&
        vtkvfray::zbufferToDepth(view, in.ZBuffer->GetPointer(0), in.Depth))
        options.farDepth = in.Depth.data();
    }

    // An 8-bit image that CUDA may draw goes into OpenGL's buffer on the device where the
    // window's OpenGL runs there; the buffer is given back to OpenGL however the frame
    // ends.
    double interopMs = 0.0;
    struct Unmap
    {
      vtkvfray::DeviceImageBuffer& buffer;
      ~Unmap() { buffer.unmap(); }
    } unmapOnExit{ in.DeviceImage };
    vtkOpenGLRenderWindow* glWindow = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
    if (!this->CudaOpenGLInterop)
      in.InteropReason = "CudaOpenGLInterop is off";
    else if (!eightBit)
      in.InteropReason = "the image is not 8-bit (EightBitDisplay, the framebuffer or the sample distance)";
    else if (this->Backend == OpenMP)
      in.InteropReason = "the backend is OpenMP";
    else if (!glWindow)
      in.InteropReason = "the render window is not an OpenGL render window";
    else
    {
      const auto mapStart = std::chrono::steady_clock::now();
      options.deviceRgba8 = in.DeviceImage.map(glWindow, options.cudaDevice, w, h);
      interopMs += msSince(mapStart);
      in.InteropReason = in.DeviceImage.reason();
    }

    const auto castStart = std::chrono::steady_clock::now();
    vfray::RenderStats stats;
    this->LastFrameUploadedBytes = 0;
    in.Renderer.render(this->Backend, *in.Layout, *in.TF, view.camera, options, in.Image, &stats);
    const auto unmapStart = std::chrono::steady_clock::now();
    if (options.deviceRgba8)
    {
      in.DeviceImage.unmap();
      if (!in.Image.rgba8OnDevice)
        in.InteropReason = "the frame was drawn by " + std::string(vfray::backendName(stats.backend));
    }
    const double unmapMs = msSince(unmapStart);
    this->LastFrameUploadedBytes = vtkTypeUInt64(stats.uploadedBytes);
    this->DeviceBytesUploaded += vtkTypeUInt64(stats.uploadedBytes);
    // Auto on a machine without a usable device is the normal OpenMP case, not a warning.
    if (!in.Renderer.fallbackReason().empty())
    {
      vtkDebugMacro(<< "Auto backend on OpenMP: " << in.Renderer.fallbackReason());
      // A device named by the user that could not be used is worth a word (once).
      if (this->DeviceIndex >= 0)
      {
        const std::string warning = "DeviceIndex " + std::to_string(this->DeviceIndex) +
          " cannot be used, the volume is drawn on OpenMP: " + in.Renderer.fallbackReason();
        if (in.Warned.insert(warning).second)
          vtkWarningMacro(<< warning);
      }
    }
    const double castMs = msSince(castStart) - unmapMs;
    interopMs += unmapMs;
    this->LastCopyBackTimeMs = std::min(stats.copyBackMilliseconds, castMs);
    this->LastRayCastTimeMs = castMs - this->LastCopyBackTimeMs;
    this->LastDeviceTimeMs = stats.deviceMilliseconds;
    this->LastDisplayEightBit = eightBit;
    this->LastCudaOpenGLInterop = in.Image.rgba8OnDevice ? 1 : 0;
    this->ActiveBackend = in.Renderer.activeBackend();
    this->ActiveDevice = in.Renderer.activeDevice();
    this->LastImageSize[0] = w;
    this->LastImageSize[1] = h;

    vtkRenderWindow* win = ren->GetRenderWindow();
    if (win && win->GetAbortRender())
    {
      this->ImageSampleDistance = oldSampleDistance;
      return;
    }

    const auto displayStart = std::chrono::steady_clock::now();
    this->Display(ren, vol);
    // The buffer's map and unmap count as display: they are what the texture costs.
    this->LastDisplayTimeMs = msSince(displayStart) + interopMs;

    const double ms = msSince(start) - buildMs;
    this->LastRenderTimeMs = ms;
    in.RenderTimes[{ ren, vol }] = ms / 1000.0;
  }
  catch (const std::exception& e)
  {
    this->ActiveBackend = -1;
    this->ActiveDevice = -1;
    this->LastDisplayEightBit = 0;
    this->LastCudaOpenGLInterop = 0;
    in.Image.rgba.clear();
    in.Image.rgba8 = nullptr;
    in.Image.rgba8OnDevice = false;
    this->LastImageSize[0] = this->LastImageSize[1] = 0;
    // Once per change: the same error of the same input (and property) is not repeated
    // every frame (a camera move redraws the scene many times a second).
    vtkUnstructuredGridBase* input = this->GetInput();
    const vtkMTimeType changed = std::max({ this->GetMTime(), input ? input->GetMTime() : vtkMTimeType(0),
      vol && vol->GetProperty() ? vol->GetProperty()->GetMTime() : vtkMTimeType(0) });
    // Memory the frame itself could not have (its image, the rays' entries) says so.
    const std::string what = dynamic_cast<const std::bad_alloc*>(&e)
      ? "out of host memory for the frame: free memory, or raise ImageSampleDistance"
      : e.what();
    // The same error again, though the memory it found available differs.
    const std::string stem = what.substr(0, what.find(" (needs about "));
    if (stem != in.ReportedError || changed != in.ReportedTime)
    {
      in.ReportedError = stem;
      in.ReportedTime = changed;
      vtkErrorMacro(<< "volume not drawn: " << what);
    }
    return;
  }
  in.ReportedError.clear();
}

double vtkVFRayMapper::UpdateLayout(vtkUnstructuredGridBase* input, vtkDataArray* scalars, int cellFlag, int component,
  vtkVolume* vol, double& volumeScale)
{
  // The layout, rebuilt only when the input, the scalars or (for a volume matrix that is
  // not a similarity) the matrix change.
  vtkInternals& in = *this->Internals;
  LayoutKey key;
  key.input = input;
  key.inputTime = input->GetMTime();
  key.cellScalars = cellFlag;
  ScalarsKey scalarsKey;
  scalarsKey.scalars = scalars;
  scalarsKey.scalarsTime = scalars->GetMTime();
  scalarsKey.component = component;
  // A rotation, translation and uniform scale goes into the camera; any other matrix
  // (non-uniform scale, shear, reflection) into the points, rebuilding the layout
  // whenever it changes.
  vtkMatrix4x4* matrix = vol->GetMatrix();
  key.worldPoints = !vtkvfray::isSimilarity(matrix, volumeScale);
  if (key.worldPoints)
  {
    double a[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        a[r][c] = matrix->GetElement(r, c);
    const double det = vtkMath::Determinant3x3(a);
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
      throw vfray::Error("the volume's matrix is singular or not finite");
    std::copy(&matrix->Element[0][0], &matrix->Element[0][0] + 16, key.matrix.begin());
    volumeScale = 1.0;
  }
  double buildMs = 0.0;
  // Another array of the same kind on the same grid (or another component): the
  // geometry stays, only the scalars are converted and replaced, and a device backend
  // moves only them.
  if (in.HaveKey && key == in.Key && in.Layout && !(scalarsKey == in.Scalars))
  {
    in.Scalars = scalarsKey;
    in.ScalarsError.clear();
    try
    {
      const std::vector<float> values =
        vtkvfray::convertScalars(input, scalars, cellFlag != 0, scalarsKey.component, in.TetCells);
      vfray::updateScalars(*in.Layout, values.data(), values.size());
      ++this->NumberOfScalarUpdates;
      this->BytesUploaded += vtkTypeUInt64(values.size() * sizeof(float));
    }
    catch (const std::exception& e)
    {
      // The layout keeps the scalars it had, which must not be drawn for these.
      in.ScalarsError = e.what();
    }
  }
  // Memory that was short may be free now: a layout it stopped is tried again each frame
  // (refused again at once where it is still short).
  if (!in.HaveKey || !(key == in.Key) || (!in.Layout && (!(scalarsKey == in.Scalars) || in.LayoutOutOfMemory)))
  {
    in.Layout.reset();
    in.LayoutOutOfMemory = false;
    in.Key = key;
    in.Scalars = scalarsKey;
    in.HaveKey = true;
    in.LayoutError.clear();
    in.ScalarsError.clear();
    const auto t0 = std::chrono::steady_clock::now();
    try
    {
      // Progress: conversion to 0.8 of the range, the layout build the rest.
      this->UpdateProgress(0.0);
      bool split = false;
      std::size_t collapsed = 0, leftOut = 0;
      std::string leftOutTypes;
      glm::dvec3 origin(0.0);
      vfray::HostMesh mesh = vtkvfray::convertInput(
        input, scalars, cellFlag != 0, scalarsKey.component, [this](double p) { this->UpdateProgress(0.8 * p); },
        key.worldPoints ? matrix : nullptr, &split, &collapsed, &in.TetCells, &leftOut, &leftOutTypes, &origin);
      if (leftOut)
        vtkWarningMacro(<< "left out " << leftOut << " cells that are not 3D (" << leftOutTypes
                        << "): a volume is drawn of its 3D cells");
      in.CollapsedTets = collapsed;
      if (collapsed)
        vtkWarningMacro(<< "the input has " << collapsed
                        << " tetrahedra that repeat a point (collapsed cells, for example from "
                           "merged coincident points): they have no volume and are left out");
      std::unique_ptr<vfray::Layout> layout;
      try
      {
        vfray::MeshArrays arrays = vfray::arraysOf(mesh);
        arrays.origin = origin;
        layout = std::make_unique<vfray::Layout>(vfray::buildLayout(arrays));
      }
      catch (const vfray::HostMemoryError&)
      {
        throw; // not about the tets
      }
      catch (const vfray::Error& e)
      {
        // The library numbers the tets it was given.
        if (collapsed)
          throw vfray::Error("in the input without its " + std::to_string(collapsed) + " collapsed tets: " + e.what());
        if (split)
          throw vfray::Error(std::string("in the tetrahedralization of the input: ") + e.what());
        throw;
      }
      ++this->NumberOfLayoutBuilds;
      this->BytesUploaded += vtkTypeUInt64(layout->bytes());
      // Degenerate cells are rendered correctly, but the user should know they are there.
      if (layout->stats.numZeroVolume)
        vtkWarningMacro(<< "the input has " << layout->stats.numZeroVolume
                        << " zero-volume (flat) tetrahedra: they are kept for connectivity and "
                           "contribute nothing to the image");
      const vfray::LayoutStats& st = layout->stats;
      if (st.numFoldedFaces)
        vtkWarningMacro(<< "the mesh is tangled: " << st.numFoldedFaces
                        << " faces are folded (both their cells lie on one side, so cells overlap) and "
                        << st.numReoriented
                        << " tetrahedra are inverted; where cells overlap, each point shows the largest value "
                           "of the cells holding it. Untangle the mesh where this is not intended");
      else if (st.numReoriented)
        vtkWarningMacro(<< "the input has " << st.numReoriented
                        << " inverted tetrahedra (negative volume in VTK's point order): they are reoriented and "
                           "drawn");
      in.Layout = std::move(layout);
      this->UpdateProgress(1.0);
    }
    catch (const std::bad_alloc&)
    {
      in.LayoutError = vtkvfray::outOfMemoryConverting(input) + ": " + vtkvfray::kOutOfMemoryAdvice;
      in.LayoutOutOfMemory = true;
      this->UpdateProgress(1.0);
    }
    catch (const vfray::HostMemoryError& e)
    {
      in.LayoutError = e.what();
      in.LayoutOutOfMemory = true;
      this->UpdateProgress(1.0);
    }
    catch (const std::exception& e)
    {
      in.LayoutError = "bad input: " + std::string(e.what());
      this->UpdateProgress(1.0);
    }
    buildMs = msSince(t0);
    this->LastLayoutBuildTimeMs = buildMs;
  }
  if (!in.Layout)
    throw vfray::Error(in.LayoutError);
  if (!in.ScalarsError.empty())
    throw vfray::Error("bad input: " + in.ScalarsError);
  return buildMs;
}

void vtkVFRayMapper::WarnOnce(const std::string& what)
{
  if (this->Internals->Warned.insert(what).second)
    vtkWarningMacro(<< "not supported: " << what);
}

void vtkVFRayMapper::UpdateTransferFunction(vtkVolumeProperty* property, double volumeScale)
{
  // The table is rebuilt when the property, its functions or the volume's scale change.
  vtkInternals& in = *this->Internals;
  vtkMTimeType time = property->GetMTime();
  time = std::max(time, property->GetScalarOpacity(0)->GetMTime());
  time = std::max(time,
    property->GetColorChannels(0) == 1 ? property->GetGrayTransferFunction(0)->GetMTime()
                                       : property->GetRGBTransferFunction(0)->GetMTime());
  if (in.TF && in.TFProperty == property && in.TFTime == time && in.TFScale == volumeScale)
    return;
  in.TF.reset();
  std::vector<std::string> warnings;
  const vfray::TransferFunction tf = vtkvfray::transferFunction(property, volumeScale, warnings);
  for (const std::string& w : warnings)
    this->WarnOnce(w);
  in.TF = std::make_unique<vfray::TFTable>(tf);
  in.TFProperty = property;
  in.TFTime = time;
  in.TFScale = volumeScale;
}

int vtkVFRayMapper::ChooseComponent(vtkDataArray* scalars, int cellFlag, vtkVolumeProperty* property)
{
  vtkInternals& in = *this->Internals;
  const int numComponents = scalars->GetNumberOfComponents();
  if (numComponents <= 1)
  {
    in.RenderedComponent.clear();
    return 0;
  }
  if (!property->GetIndependentComponents())
  {
    this->WarnOnce("dependent components (IndependentComponents off): component 0 is rendered with "
                   "the transfer functions of component 0");
    return 0;
  }
  if (property->GetColorChannels(0) == 1)
  {
    // A gray function has no vector mode (and asking for the RGB function would make one).
    this->WarnOnce("vector modes with a gray transfer function (component 0 is rendered)");
    return 0;
  }
  // As VTK's volume mappers that map vectors (vtkSmartVolumeMapper's VectorMode, the
  // OSPRay and ANARI volume nodes): the magnitude in MAGNITUDE mode, else (COMPONENT,
  // RGBCOLORS) the colour function's VectorComponent, through the functions of
  // component 0.
  vtkColorTransferFunction* color = property->GetRGBTransferFunction(0);
  const bool magnitude = color->GetVectorMode() == vtkScalarsToColors::MAGNITUDE;
  const int component = magnitude ? vtkvfray::kMagnitude : color->GetVectorComponent();
  const std::string array = "the " + std::to_string(numComponents) + "-component " + (cellFlag ? "cell" : "point") +
    " array '" + (scalars->GetName() ? scalars->GetName() : "") + "'";
  const std::string rendered =
    magnitude ? "the magnitude of " + array : "component " + std::to_string(component) + " of " + array;
  if (rendered != in.RenderedComponent)
  {
    in.RenderedComponent = rendered;
    vtkWarningMacro(<< "rendering " << rendered << " (the colour transfer function's vector mode)");
  }
  return component;
}

vtkDataArray* vtkVFRayMapper::ChooseScalars(vtkDataSet* input, int& cellFlag)
{
  // As every VTK volume mapper chooses them.
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (scalars)
    return scalars;
  if (this->ScalarMode == VTK_SCALAR_MODE_USE_POINT_FIELD_DATA ||
    this->ScalarMode == VTK_SCALAR_MODE_USE_CELL_FIELD_DATA)
  {
    const std::string which = this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME
      ? std::string("named '") + (this->ArrayName ? this->ArrayName : "") + "'"
      : "number " + std::to_string(this->ArrayId);
    throw vfray::Error(std::string("the input has no ") +
      (this->ScalarMode == VTK_SCALAR_MODE_USE_POINT_FIELD_DATA ? "point" : "cell") + " array " + which);
  }
  throw vfray::Error("the input has no scalars (set point or cell scalars, or select an array)");
}

void vtkVFRayMapper::AdjustSampleDistance(vtkRenderer* ren, vtkVolume* vol)
{
  // As vtkUnstructuredGridVolumeRayCastMapper: scaled by sqrt(last time / allocated
  // time) of this renderer and volume, kept within the minimum and the maximum.
  if (!this->AutoAdjustSampleDistances)
    return;
  const auto found = this->Internals->RenderTimes.find({ ren, vol });
  const double oldTime = found == this->Internals->RenderTimes.end() ? 0.0 : found->second;
  const double newTime = vol->GetAllocatedRenderTime();
  float d = this->ImageSampleDistance;
  if (newTime > 0.0)
    d = float(d * std::sqrt(oldTime / newTime));
  d = std::min(d, this->MaximumImageSampleDistance);
  this->ImageSampleDistance = std::max(d, this->MinimumImageSampleDistance);
}

void vtkVFRayMapper::Display(vtkRenderer* ren, vtkVolume* vol)
{
  // The depth of the image, as VTK's ray casters draw theirs (vtkRayCastImageDisplayHelper):
  // with IntermixIntersectingGeometry the nearest depth of the volume's bounds, so
  // geometry in front of the whole volume still hides it, kept in front of the far
  // plane and behind the near one; else the depth of the volume's centre.
  double depth = 0.0;
  if (this->IntermixIntersectingGeometry)
    depth = 2.0 * std::min(1.0, std::max(this->MinimumBoundsDepth(ren, vol), 1e-6)) - 1.0;
  else
  {
    const double* c = vol->GetCenter();
    ren->SetWorldPoint(c[0], c[1], c[2], 1.0);
    ren->WorldToDisplay();
    depth = ren->GetDisplayPoint()[2];
  }
  vtkInternals& in = *this->Internals;
  static_assert(sizeof(glm::vec4) == 4 * sizeof(float), "the image is w x h x 4 floats");
  if (in.Image.rgba8OnDevice)
    in.ImageDisplay.drawFromPixelBuffer(ren, in.View, in.DeviceImage.handle(), depth);
  else if (this->LastDisplayEightBit)
    in.ImageDisplay.draw(ren, in.View, in.Image.rgba8, depth);
  else
    in.ImageDisplay.draw(ren, in.View, &in.Image.rgba[0][0], depth);
}

double vtkVFRayMapper::MinimumBoundsDepth(vtkRenderer* ren, vtkVolume* vol)
{
  double bounds[6];
  vol->GetBounds(bounds);
  ren->ComputeAspect();
  const double* aspect = ren->GetAspect();
  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkTransform> perspective;
  perspective->Concatenate(cam->GetProjectionTransformMatrix(aspect[0] / aspect[1], 0.0, 1.0));
  perspective->Concatenate(cam->GetViewTransformMatrix());
  double minZ = 1.0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
      {
        const double p[4] = { bounds[i], bounds[2 + j], bounds[4 + k], 1.0 };
        double q[4];
        perspective->GetMatrix()->MultiplyPoint(p, q);
        minZ = std::min(minZ, q[2] / q[3]);
      }
  return minZ;
}

void vtkVFRayMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Backend: " << GetBackendAsString(this->Backend) << "\n";
  os << indent << "ActiveBackend: " << GetBackendAsString(this->ActiveBackend) << "\n";
  os << indent << "DeviceIndex: " << this->DeviceIndex << (this->DeviceIndex < 0 ? " (Auto)" : "") << "\n";
  os << indent << "ActiveDevice: " << this->ActiveDevice << "\n";
  os << indent << "IntegrationMode: " << GetIntegrationModeAsString(this->IntegrationMode) << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << (this->AutoAdjustSampleDistances ? "On" : "Off") << "\n";
  os << indent << "IntermixIntersectingGeometry: " << (this->IntermixIntersectingGeometry ? "On" : "Off") << "\n";
  os << indent << "EarlyTerminationThreshold: " << this->EarlyTerminationThreshold << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "EightBitDisplay: " << (this->EightBitDisplay ? "On" : "Off") << "\n";
  os << indent << "LastDisplayEightBit: " << (this->LastDisplayEightBit ? "On" : "Off") << "\n";
  os << indent << "CudaOpenGLInterop: " << (this->CudaOpenGLInterop ? "On" : "Off") << "\n";
  os << indent << "LastCudaOpenGLInterop: " << (this->LastCudaOpenGLInterop ? "On" : "Off") << "\n";
  os << indent << "CudaOpenGLInteropReason: " << this->Internals->InteropReason << "\n";
  os << indent << "LastZBufferRead: " << (this->LastZBufferRead ? "On" : "Off") << "\n";
  os << indent << "NumberOfLayoutBuilds: " << this->NumberOfLayoutBuilds << "\n";
  os << indent << "NumberOfScalarUpdates: " << this->NumberOfScalarUpdates << "\n";
  os << indent << "BytesUploaded: " << this->BytesUploaded << "\n";
  os << indent << "DeviceBytesUploaded: " << this->DeviceBytesUploaded << "\n";
  os << indent << "LastFrameUploadedBytes: " << this->LastFrameUploadedBytes << "\n";
  os << indent << "LayoutBytes: " << this->GetLayoutBytes() << "\n";
  os << indent << "BytesPerTet: " << this->GetBytesPerTet() << "\n";
  os << indent << "NumberOfTets: " << this->GetNumberOfTets() << "\n";
  os << indent << "NumberOfBoundaryFaces: " << this->GetNumberOfBoundaryFaces() << "\n";
  os << indent << "NumberOfZeroVolumeTets: " << this->GetNumberOfZeroVolumeTets() << "\n";
  os << indent << "NumberOfReorientedTets: " << this->GetNumberOfReorientedTets() << "\n";
  os << indent << "NumberOfFoldedFaces: " << this->GetNumberOfFoldedFaces() << "\n";
  os << indent << "NumberOfCollapsedTets: " << this->GetNumberOfCollapsedTets() << "\n";
  os << indent << "LastRenderTimeMs: " << this->LastRenderTimeMs << "\n";
  os << indent << "LastRayCastTimeMs: " << this->LastRayCastTimeMs << "\n";
  os << indent << "LastDeviceTimeMs: " << this->LastDeviceTimeMs << "\n";
  os << indent << "LastCopyBackTimeMs: " << this->LastCopyBackTimeMs << "\n";
  os << indent << "LastDisplayTimeMs: " << this->LastDisplayTimeMs << "\n";
  os << indent << "LastLayoutBuildTimeMs: " << this->LastLayoutBuildTimeMs << "\n";
  os << indent << "LastImageSize: " << this->LastImageSize[0] << " x " << this->LastImageSize[1] << "\n";
}
