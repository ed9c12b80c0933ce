/**
 * @class   vtkVFRayMapper
 * @brief   ray caster for tetrahedral unstructured grids (VF-Ray)
 *
 * vtkVFRayMapper renders a vtkUnstructuredGrid with the VF-Ray kernel library: a
 * compact tet/face layout, a watertight traversal through face neighbours and an
 * integration that is exact for piecewise-linear transfer functions (attenuation =
 * opacity / ScalarOpacityUnitDistance, as VTK's unstructured-grid mappers define it).
 *
 * Input: tetrahedra; hexahedra, voxels, wedges and pyramids are split into tetrahedra
 * by vtkDataSetTriangleFilter, whose ordered triangulation (by global point id) splits
 * a quad face shared by two cells the same way in both, so the tets stay conforming.
 * Quadratic tetrahedra, wedges, pyramids and hexahedra, triquadratic hexahedra, Lagrange
 * tetrahedra, wedges and hexahedra of a uniform order, and polyhedra are split by the
 * same filter on their own points (no point is added). Bezier tetrahedra, wedges and
 * hexahedra, whose control points are off the cell, are tessellated by
 * vtkTessellatorFilter, which evaluates them (adding points). Cells that are not 3D (vertices,
 * lines, faces) are left out, with one warning giving their count. Point or cell scalars are chosen as in every VTK
 * volume mapper (SetScalarMode, SelectScalarArray). Cell scalars are rendered exactly, as constant in each cell.
 *
 * Volume property: RGB or gray colour and scalar opacity of component 0, and the
 * scalar opacity unit distance. Of a multi-component array with independent components
 * and an RGB colour function, the mapper renders what the colour function's vector
 * mode asks for (vtkScalarsToColors::GetVectorMode, as ParaView sets it): the magnitude
 * (MAGNITUDE) or component VectorComponent (COMPONENT, RGBCOLORS), through the
 * functions of component 0, and warns what it renders once per change. Not supported,
 * and warned about once: shading, gradient opacity, dependent components
 * (IndependentComponents off: component 0 is rendered), vector modes with a gray
 * function (component 0), blend modes other than composite, clipping planes. Colour functions in
 * colour spaces other than RGB (ParaView's default Diverging, Lab, HSV) are sampled
 * into a piecewise-linear table (1024 pieces); so are colour and opacity functions with
 * non-default midpoints, sharpness or log scale, with a warning, once.
 *
 * The layout is built once per change of the input or between point and cell scalars
 * (NumberOfLayoutBuilds counts the builds); choosing another array of the same kind
 * (another point array, another cell array), or another vector mode or component,
 * replaces only the scalars (NumberOfScalarUpdates), and a device backend then moves only them; a change of
 * camera, transfer function or sample distance reuses the layout. The volume's matrix goes into the camera when it is a
 * rotation, translation and uniform scale (moving the volume reuses the layout); any
 * other invertible matrix (non-uniform scale, shear, reflection) moves the points, and
 * the layout is rebuilt when it changes.
 *
 * ImageSampleDistance, Minimum/MaximumImageSampleDistance, AutoAdjustSampleDistances
 * and IntermixIntersectingGeometry mean what they mean in
 * vtkUnstructuredGridVolumeRayCastMapper. At ImageSampleDistance 1 ray (i, j) goes through
 * the centre of viewport pixel (i, j), and the image is drawn as a texture, one texel per
 * pixel without filtering: each pixel gets exactly its ray's premultiplied colour,
 * composited over what is there. At other sample distances the image's square texels
 * span the viewport's height, each ray at its texel's centre, and are filtered linearly.
 * The texture is float, or 8 bits a channel where the framebuffer drawn into holds no
 * more (EightBitDisplay).
 *
 * IntegrationMode picks how each segment is integrated: exactly (the default), with
 * mean values (Bunyk's segment) or with Moreland and Angel's Psi table; cuda/README.md gives
 * each mode's error bound.
 *
 * Bad input (no cells, no scalars, a missing array, NaN coordinates or scalars,
 * out-of-range point ids, faces shared by more than two cells, other 3D cell types,
 * no 3D cell at all, a singular volume matrix, running out of memory) is reported with
 * vtkErrorMacro, once per change of the input, its property or the mapper (not every
 * frame), and the volume is not drawn; the rest of the scene renders. A float setting
 * given NaN is refused with an error and keeps its value. Zero-volume and inverted tetrahedra
 * are not errors: they are kept (and reoriented) by the layout and counted
 * (GetNumberOfZeroVolumeTets, GetNumberOfReorientedTets), each reported with one
 * vtkWarningMacro per layout build. Nor are tangled meshes, whose cells overlap: a face
 * whose two cells lie on one side of it is folded and cut (GetNumberOfFoldedFaces), and
 * where cells overlap each point of a ray takes the largest scalar of the cells holding
 * it, integrated once (cuda/README.md, "Tangled meshes"), with one warning per layout build giving the
 * counts of folded faces and inverted tets. Nor are tets that repeat a point
 * id (collapsed cells, which merging coincident points makes, as ParaView's parallel
 * redistribution does): they are left out, with one warning per layout build
 * (GetNumberOfCollapsedTets).
 *
 * @sa
 * vtkUnstructuredGridVolumeRayCastMapper vtkUnstructuredGridVolumeMapper
 */
#ifndef vtkVFRayMapper_h
#define vtkVFRayMapper_h

#include "vtkUnstructuredGridVolumeMapper.h"
#include "vtkVFRayModule.h" // For export macro

#include <string> // For WarnOnce

class vtkDataArray;
class vtkDataSet;
class vtkFloatArray;
class vtkRenderer;
class vtkUnstructuredGridBase;
class vtkVolume;
class vtkVolumeProperty;
class vtkWindow;

class VTKVFRAY_EXPORT vtkVFRayMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkVFRayMapper* New();
  vtkTypeMacro(vtkVFRayMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Backends of the kernel library: the rows of its table (vfray::kBackends), whose
  /// index is the value here.
  enum BackendType
  {
    Auto = 0,  ///< CUDA where a device is present, else OpenMP
    CUDA = 1,  ///< the CUDA backend
    OpenMP = 2 ///< the OpenMP backend (CPU threads)
  };

  ///@{
  /**
   * The backend asked for (default Auto). A backend this build does not have is an
   * error at render time and nothing is drawn.
   */
  vtkSetClampMacro(Backend, int, 0, GetNumberOfBackends() - 1);
  vtkGetMacro(Backend, int);
  void SetBackendToAuto() { this->SetBackend(Auto); }
  void SetBackendToCUDA() { this->SetBackend(CUDA); }
  void SetBackendToOpenMP() { this->SetBackend(OpenMP); }
  ///@}

  /**
   * The backend the last render used, or -1 before the first render and after a
   * render that failed.
   */
  int GetActiveBackend() const { return this->ActiveBackend; }
  /// The backend's VTK name ("Auto", "CUDA", "OpenMP"), "none" for no backend.
  static const char* GetBackendAsString(int backend);

  ///@{
  /**
   * The CUDA device to render on. -1 (default, Auto): the process's local rank on its
   * node, as the MPI launcher sets it (OMPI_COMM_WORLD_LOCAL_RANK, MV2_COMM_WORLD_LOCAL_RANK,
   * MPI_LOCALRANKID or SLURM_LOCALID), modulo the devices it sees, so each rank of
   * `mpiexec -n N pvbatch` or `pvserver` on a node of several GPUs takes its own; device
   * 0 without a launcher. A device that does not exist is an error under the CUDA
   * backend (nothing drawn, the message names the devices found); under Auto the volume
   * is drawn on OpenMP with a warning. GetActiveDevice: the device the last render drew
   * on, -1 where it did not draw on CUDA.
   */
  vtkSetClampMacro(DeviceIndex, int, -1, VTK_INT_MAX);
  vtkGetMacro(DeviceIndex, int);
  int GetActiveDevice() const { return this->ActiveDevice; }
  ///@}
  /// Backends there are: the values 0 to GetNumberOfBackends() - 1.
  static int GetNumberOfBackends();

  /// Integration modes of the kernel library (error bounds in cuda/README.md): the rows of
  /// its table (vfray::kIntegrationModes), whose index is the value here.
  enum IntegrationModeType
  {
    IntegrationExact = 0,    ///< the closed form, exact for piecewise-linear functions
    IntegrationAveraged = 1, ///< mean colour and attenuation per piece (Bunyk's segment)
    IntegrationPsiTable = 2  ///< Moreland and Angel's partial pre-integration (Psi table)
  };

  ///@{
  /**
   * How each cell's segment of a ray is integrated (default IntegrationExact). Averaged
   * and PsiTable trade colour accuracy for speed; opacity is exact in every mode.
   * Changing it re-renders without rebuilding the layout.
   */
  vtkSetClampMacro(IntegrationMode, int, 0, GetNumberOfIntegrationModes() - 1);
  vtkGetMacro(IntegrationMode, int);
  void SetIntegrationModeToExact() { this->SetIntegrationMode(IntegrationExact); }
  void SetIntegrationModeToAveraged() { this->SetIntegrationMode(IntegrationAveraged); }
  void SetIntegrationModeToPsiTable() { this->SetIntegrationMode(IntegrationPsiTable); }
  /// The mode's VTK name ("Exact", "Averaged", "PsiTable"), "none" for no mode.
  static const char* GetIntegrationModeAsString(int mode);
  /// Integration modes there are: the values 0 to GetNumberOfIntegrationModes() - 1.
  static int GetNumberOfIntegrationModes();
  ///@}

  ///@{
  /**
   * Distance in screen pixels between rays (default 1). With AutoAdjustSampleDistances
   * on, the mapper scales it every frame by sqrt(last render time / allocated render
   * time) of this renderer and volume, kept in [Minimum, Maximum]ImageSampleDistance.
   * Each is clamped to [0.1, 100]; NaN is refused with an error, and the value kept.
   */
  void SetImageSampleDistance(float distance);
  vtkGetMacro(ImageSampleDistance, float);
  void SetMinimumImageSampleDistance(float distance);
  vtkGetMacro(MinimumImageSampleDistance, float);
  void SetMaximumImageSampleDistance(float distance);
  vtkGetMacro(MaximumImageSampleDistance, float);
  vtkSetClampMacro(AutoAdjustSampleDistances, vtkTypeBool, 0, 1);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Stop rays at the opaque geometry already drawn (read from the Z-buffer); on by
   * default.
   */
  vtkSetClampMacro(IntermixIntersectingGeometry, vtkTypeBool, 0, 1);
  vtkGetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkBooleanMacro(IntermixIntersectingGeometry, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Opacity at which a ray stops (early ray termination; default 0.999); 1 disables it.
   * Clamped to [0, 1]; NaN is refused with an error, and the value kept.
   */
  void SetEarlyTerminationThreshold(float threshold);
  vtkGetMacro(EarlyTerminationThreshold, float);
  ///@}

  ///@{
  /**
   * Threads of the OpenMP backend; 0 (default): OpenMP's default (OMP_NUM_THREADS).
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 4096);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * On (default): where the framebuffer drawn into stores colour in 8 unsigned
   * normalized, linear bits a channel or fewer (a window's RGBA8; not a float, 10-bit,
   * 16-bit or sRGB one, such as a render pass's float framebuffer) and the image has one
   * texel per viewport pixel (a magnified one is filtered, which rounded texels would
   * spoil), the backend gives the image back rounded to 8 bits a channel (a quarter of
   * the bytes to copy back and upload) and it is drawn as an 8-bit texture. Over black the window is then exactly
   * what the float texture gives; over other content colour and alpha were rounded to 8
   * bits before the blend, which moves a pixel by at most one 8-bit step. Off: always the
   * float image and texture. LastDisplayEightBit says which the last render drew.
   * GetLastImage gives the float image either way.
   */
  vtkSetClampMacro(EightBitDisplay, vtkTypeBool, 0, 1);
  vtkGetMacro(EightBitDisplay, vtkTypeBool);
  vtkBooleanMacro(EightBitDisplay, vtkTypeBool);
  vtkGetMacro(LastDisplayEightBit, vtkTypeBool);
  ///@}

  ///@{
  /**
   * On (default): where the image is 8-bit (LastDisplayEightBit), the CUDA backend draws
   * it and the window's OpenGL runs on the same device (NVIDIA's OpenGL on that card),
   * the backend writes the image into an OpenGL pixel buffer that CUDA maps, and the
   * texture is made from it on the GPU: nothing goes to the host and back, and the window
   * is the same, byte for byte. Elsewhere (Mesa's OpenGL, another GPU, the OpenMP
   * backend), or Off, the image is copied to the host and uploaded.
   * LastCudaOpenGLInterop says whether the last render shared its image;
   * GetCudaOpenGLInteropReason says why not (empty where it did).
   */
  vtkSetClampMacro(CudaOpenGLInterop, vtkTypeBool, 0, 1);
  vtkGetMacro(CudaOpenGLInterop, vtkTypeBool);
  vtkBooleanMacro(CudaOpenGLInterop, vtkTypeBool);
  vtkGetMacro(LastCudaOpenGLInterop, vtkTypeBool);
  const char* GetCudaOpenGLInteropReason();
  ///@}

  ///@{
  /**
   * Counters. NumberOfLayoutBuilds: layouts built (once per input change, or a switch
   * between point and cell scalars). NumberOfScalarUpdates: scalars replaced in the
   * layout without a rebuild (another array of the same kind). BytesUploaded: bytes of
   * layout handed to the backend, summed: the layout's size at each build and the
   * scalars' (4 bytes a point or tet) at each scalar update, whatever the backend (a
   * camera or transfer-function change adds nothing). DeviceBytesUploaded: the bytes the
   * backend really moved to the device, summed over the renders (layout, scalars,
   * transfer-function table, opaque depth, Psi table, each only when it changed); 0 on
   * the OpenMP backend, which reads the host layout in place. LastFrameUploadedBytes:
   * the same for the last render alone.
   */
  vtkGetMacro(NumberOfLayoutBuilds, vtkIdType);
  vtkGetMacro(NumberOfScalarUpdates, vtkIdType);
  vtkGetMacro(BytesUploaded, vtkTypeUInt64);
  vtkGetMacro(DeviceBytesUploaded, vtkTypeUInt64);
  vtkGetMacro(LastFrameUploadedBytes, vtkTypeUInt64);
  ///@}

  ///@{
  /**
   * Figures of the current layout: bytes per tet (all memory the backend holds for the
   * mesh over the tet count), tets, boundary faces, zero-volume and reoriented tets,
   * folded faces (a tangled mesh's, cut into boundary faces), and the input's tets left
   * out for repeating a point. 0 without a layout.
   */
  double GetBytesPerTet();
  vtkTypeUInt64 GetLayoutBytes();
  vtkIdType GetNumberOfTets();
  vtkIdType GetNumberOfBoundaryFaces();
  vtkIdType GetNumberOfZeroVolumeTets();
  vtkIdType GetNumberOfReorientedTets();
  vtkIdType GetNumberOfFoldedFaces();
  vtkIdType GetNumberOfCollapsedTets();
  ///@}

  ///@{
  /**
   * Timings of the last render, in milliseconds: the whole Render call
   * (LastRenderTimeMs, without the layout build); of it, the ray casting
   * (LastRayCastTimeMs: the kernel library's frame up to its image, where the backend made
   * it), the copy back (LastCopyBackTimeMs: that image in the format drawn, on the host:
   * on CUDA the copy from the device, and the 8-bit conversion; on OpenMP the 8-bit
   * conversion, 0 for a float image), and the display (LastDisplayTimeMs: the texture's
   * upload, or with CudaOpenGLInterop the pixel buffer's map and unmap and the texture
   * made from it, and the draw as OpenGL takes the calls, which may finish later); and the last
   * layout build. LastDeviceTimeMs: on CUDA the ray casting's kernels on the device, as
   * CUDA events time them (part of LastRayCastTimeMs); 0 on OpenMP.
   */
  vtkGetMacro(LastRenderTimeMs, double);
  vtkGetMacro(LastRayCastTimeMs, double);
  vtkGetMacro(LastDeviceTimeMs, double);
  vtkGetMacro(LastCopyBackTimeMs, double);
  vtkGetMacro(LastDisplayTimeMs, double);
  vtkGetMacro(LastLayoutBuildTimeMs, double);
  ///@}

  ///@{
  /**
   * The image of the last render: width x height premultiplied RGBA float tuples (row 0
   * at the bottom), before display. Ray (i, j) goes through the centre of texel (i, j) as
   * it is drawn: at ImageSampleDistance 1, the centre of viewport pixel (i, j). After an
   * 8-bit display (LastDisplayEightBit) the float image is fetched from the backend on
   * the first call (on CUDA, copied from the device, where it stays until the next
   * render). For tests and benchmarks.
   */
  vtkGetVector2Macro(LastImageSize, int);
  void GetLastImage(vtkFloatArray* rgba);
  ///@}

  /**
   * Whether the last render read the Z-buffer: with IntermixIntersectingGeometry on, where
   * another prop of the renderer may have drawn opaque geometry (not volumes, 2D overlays
   * or actors without opaque geometry, which leave no surface to stop rays at).
   */
  vtkGetMacro(LastZBufferRead, vtkTypeBool);

  /**
   * Renders the volume. Called by vtkVolume.
   */
  void Render(vtkRenderer* ren, vtkVolume* vol) override;

  /**
   * Releases the image's texture and shader.
   */
  void ReleaseGraphicsResources(vtkWindow* win) override;

protected:
  vtkVFRayMapper();
  ~vtkVFRayMapper() override;

  int Backend = Auto;
  int ActiveBackend = -1;
  int DeviceIndex = -1;
  int ActiveDevice = -1;
  int IntegrationMode = IntegrationExact;
  float ImageSampleDistance = 1.0f;
  float MinimumImageSampleDistance = 1.0f;
  float MaximumImageSampleDistance = 10.0f;
  vtkTypeBool AutoAdjustSampleDistances = 1;
  vtkTypeBool IntermixIntersectingGeometry = 1;
  float EarlyTerminationThreshold = 0.999f;
  int NumberOfThreads = 0;
  vtkTypeBool EightBitDisplay = 1;
  vtkTypeBool LastDisplayEightBit = 0;
  vtkTypeBool CudaOpenGLInterop = 1;
  vtkTypeBool LastCudaOpenGLInterop = 0;
  vtkTypeBool LastZBufferRead = 0;

  vtkIdType NumberOfLayoutBuilds = 0;
  vtkIdType NumberOfScalarUpdates = 0;
  vtkTypeUInt64 BytesUploaded = 0;
  vtkTypeUInt64 DeviceBytesUploaded = 0;
  vtkTypeUInt64 LastFrameUploadedBytes = 0;
  double LastRenderTimeMs = 0.0;
  double LastRayCastTimeMs = 0.0;
  double LastDeviceTimeMs = 0.0;
  double LastCopyBackTimeMs = 0.0;
  double LastDisplayTimeMs = 0.0;
  double LastLayoutBuildTimeMs = 0.0;
  int LastImageSize[2] = { 0, 0 };

  /// The scalars to render; throws vfray::Error naming what is missing.
  vtkDataArray* ChooseScalars(vtkDataSet* input, int& cellFlag);
  /// Builds the layout unless the cached one fits, or replaces only its scalars when
  /// only they changed; returns the build time in ms (0 when cached or updated) and the
  /// scale of the volume matrix left to the camera (1 when the points were moved by it).
  /// Throws vfray::Error for bad input.
  double UpdateLayout(vtkUnstructuredGridBase* input, vtkDataArray* scalars, int cellFlag, int component,
    vtkVolume* vol, double& volumeScale);
  /// The component of `scalars` to render, or vtkvfray::kMagnitude for their magnitude:
  /// with independent components and an RGB colour function, as its VectorMode and
  /// VectorComponent say (MAGNITUDE: the magnitude; COMPONENT and RGBCOLORS: the
  /// component), else 0. Warns what it renders of a multi-component array, once per change.
  int ChooseComponent(vtkDataArray* scalars, int cellFlag, vtkVolumeProperty* property);
  /// The transfer-function table for this property, unless the cached one fits.
  void UpdateTransferFunction(vtkVolumeProperty* property, double volumeScale);
  /// Sets a float property clamped to [lo, hi]; NaN, which passes a clamp, is refused
  /// with an error and the value kept.
  void SetClampedFloat(const char* name, float& member, float value, float lo, float hi);

  /// A vtkWarningMacro, once per message and mapper.
  void WarnOnce(const std::string& what);
  /// AutoAdjustSampleDistances: the new ImageSampleDistance for this frame.
  void AdjustSampleDistance(vtkRenderer* ren, vtkVolume* vol);
  /// Draws the last image into the current framebuffer.
  void Display(vtkRenderer* ren, vtkVolume* vol);
  /// Nearest normalized depth (0 at the near plane) of the volume's bounds' corners.
  double MinimumBoundsDepth(vtkRenderer* ren, vtkVolume* vol);

  class vtkInternals;
  vtkInternals* Internals = nullptr;

private:
  vtkVFRayMapper(const vtkVFRayMapper&) = delete;
  void operator=(const vtkVFRayMapper&) = delete;
};

#endif
