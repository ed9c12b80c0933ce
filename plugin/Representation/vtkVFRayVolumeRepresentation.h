/**
 * @class   vtkVFRayVolumeRepresentation
 * @brief   ParaView's unstructured-grid volume representation, rendered by VF-Ray
 *
 * vtkVFRayVolumeRepresentation is vtkUnstructuredGridVolumeRepresentation with
 * vtkVFRayMapper as its one volume mapper. Everything else is inherited: the colour
 * map, the scalar opacity function and unit distance, the colouring array (point or
 * cell), the actor's transform, the LOD surface shown while interacting, and, in
 * parallel, the redistribution of the data over the ranks with ordered compositing
 * (each rank renders its piece, which may be non-convex; the pieces are composited in
 * depth order). One thing differs there: cells that straddle the boundary of a rank's
 * region are clipped at it (SPLIT_BOUNDARY_CELLS, where the superclass gives them whole
 * to one region), so that each piece lies inside its region, as the order of the
 * compositing assumes (plugin/README.md, "In parallel").
 *
 * The mapper's own settings are forwarded: the backend, the integration mode, the
 * early-termination threshold, the image sample distance and the number of OpenMP
 * threads. Sample
 * distances are not adjusted to the desired update rate: ParaView's LOD takes that
 * role, and a still render always uses ImageSampleDistance.
 *
 * A rank whose piece holds no cells draws nothing and reports nothing (in parallel
 * that is a normal state, not bad input). Without a colouring array (Solid Color) it
 * draws nothing and warns once, saying to colour by an array: ParaView 5.11 picks one
 * itself only for its own Volume.
 *
 * It takes what ParaView's Volume takes of the datasets VF-Ray can draw: unstructured
 * grids, structured grids (the PLOT3D reader's, say) and composite datasets (multiblock
 * or partitioned) of them, whose blocks the inherited preprocessor merges into one grid
 * and splits into tetrahedra, drawn as one volume.
 */
#ifndef vtkVFRayVolumeRepresentation_h
#define vtkVFRayVolumeRepresentation_h

#include "vtkSmartPointer.h" // For Mapper
#include "vtkUnstructuredGridVolumeRepresentation.h"
#include "vtkVFRayRepresentationModule.h" // For export macro

class vtkVFRayMapper;

class VTKVFRAYREPRESENTATION_EXPORT vtkVFRayVolumeRepresentation : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkVFRayVolumeRepresentation* New();
  vtkTypeMacro(vtkVFRayVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Forwarded to vtkVFRayMapper: backend and integration mode (its BackendType and
   * IntegrationModeType), early ray termination opacity (1 disables it),
   * image sample distance (pixels per ray, 1 casts one ray per pixel), OpenMP threads
   * (0: all) and the CUDA device (-1: Auto, the process's local rank modulo the node's
   * devices; vtkVFRayMapper::SetDeviceIndex). They change the mapper only, not this representation's data, so the next
   * render uses them without re-running the pipeline or rebuilding the layout.
   */
  void SetBackend(int backend);
  int GetBackend();
  void SetIntegrationMode(int mode);
  int GetIntegrationMode();
  void SetEarlyTerminationThreshold(double threshold);
  double GetEarlyTerminationThreshold();
  void SetImageSampleDistance(double distance);
  double GetImageSampleDistance();
  void SetNumberOfThreads(int threads);
  int GetNumberOfThreads();
  void SetDeviceIndex(int device);
  int GetDeviceIndex();
  ///@}

  ///@{
  /**
   * What the last frame of this process used: the backend that ran ("CUDA" or
   * "OpenMP"), the CUDA device it drew on (-1 where not on CUDA), its time in
   * milliseconds and the tets of this process's piece.
   */
  const char* GetActiveBackendAsString();
  int GetActiveDevice();
  double GetLastRenderTimeMs();
  vtkIdType GetNumberOfTets();
  ///@}

  /**
   * The region of space this process draws in parallel: its box of the view's k-d tree
   * for ordered compositing (vtkPVRenderViewDataDeliveryManager's cuts, one a rank), as
   * of the last render. Uninitialized bounds (vtkMath::UninitializeBounds) where the view
   * has none (one process, or no ordered compositing). For tests (the information
   * property VFRayRegionBounds).
   */
  double* GetRegionBounds() VTK_SIZEHINT(6);

  /**
   * The mapper, for scripts that inspect it (its counters and last image).
   */
  vtkVFRayMapper* GetVFRayMapper();

  /**
   * VF-Ray is the only mapper of this representation; any other name is ignored.
   */
  void SetActiveVolumeMapper(const char* name) override;

  int ProcessViewRequest(
    vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo) override;

protected:
  vtkVFRayVolumeRepresentation();
  ~vtkVFRayVolumeRepresentation() override;

  /**
   * Unstructured grids, structured grids and composite datasets.
   */
  int FillInputPortInformation(int port, vtkInformation* info) override;

private:
  vtkVFRayVolumeRepresentation(const vtkVFRayVolumeRepresentation&) = delete;
  void operator=(const vtkVFRayVolumeRepresentation&) = delete;

  /// Whether the colouring array (ParaView's ColorArrayName) names an array.
  bool HasColorArray();

  vtkSmartPointer<vtkVFRayMapper> Mapper;
  bool WarnedNoColorArray = false; ///< once until an array is chosen
  double RegionBounds[6];          ///< what GetRegionBounds returned last
};

#endif
