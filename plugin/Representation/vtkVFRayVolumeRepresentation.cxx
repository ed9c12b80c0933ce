#include "vtkVFRayVolumeRepresentation.h"

#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPVRenderViewDataDeliveryManager.h"
#include "vtkVFRayMapper.h"

namespace
{
// The name this representation registers its mapper under with its superclass.
constexpr const char* MapperName = "VF-Ray";
} // namespace

vtkStandardNewMacro(vtkVFRayVolumeRepresentation);

//------------------------------------------------------------------------------
vtkVFRayVolumeRepresentation::vtkVFRayVolumeRepresentation()
  : Mapper(vtkSmartPointer<vtkVFRayMapper>::New())
{
  vtkMath::UninitializeBounds(this->RegionBounds);
  // A still render casts the rays ImageSampleDistance asks for; interaction is ParaView's
  // LOD's business, not the mapper's frame-rate heuristics.
  this->Mapper->AutoAdjustSampleDistancesOff();
  // The float image whatever ParaView draws into: its render passes, compositing and
  // image delivery blend the volume's image again (over other ranks' and, in client-
  // server, over the client's background), where colour and alpha rounded before the
  // first blend would add up.
  this->Mapper->EightBitDisplayOff();
  this->AddVolumeMapper(MapperName, this->Mapper);
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

//------------------------------------------------------------------------------
vtkVFRayVolumeRepresentation::~vtkVFRayVolumeRepresentation() = default;

//------------------------------------------------------------------------------
void vtkVFRayVolumeRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

//------------------------------------------------------------------------------
int vtkVFRayVolumeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  // The superclass's types and vtkStructuredGridVolumeRepresentation's: the
  // preprocessor merges blocks and splits every cell into tetrahedra.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGridBase");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

//------------------------------------------------------------------------------
vtkVFRayMapper* vtkVFRayVolumeRepresentation::GetVFRayMapper()
{
  return this->Mapper;
}

//------------------------------------------------------------------------------
void vtkVFRayVolumeRepresentation::SetBackend(int backend)
{
  this->Mapper->SetBackend(backend);
}

int vtkVFRayVolumeRepresentation::GetBackend()
{
  return this->Mapper->GetBackend();
}

void vtkVFRayVolumeRepresentation::SetIntegrationMode(int mode)
{
  this->Mapper->SetIntegrationMode(mode);
}

int vtkVFRayVolumeRepresentation::GetIntegrationMode()
{
  return this->Mapper->GetIntegrationMode();
}

void vtkVFRayVolumeRepresentation::SetEarlyTerminationThreshold(double threshold)
{
  this->Mapper->SetEarlyTerminationThreshold(static_cast<float>(threshold));
}

double vtkVFRayVolumeRepresentation::GetEarlyTerminationThreshold()
{
  return this->Mapper->GetEarlyTerminationThreshold();
}

void vtkVFRayVolumeRepresentation::SetImageSampleDistance(double distance)
{
  this->Mapper->SetImageSampleDistance(static_cast<float>(distance));
}

double vtkVFRayVolumeRepresentation::GetImageSampleDistance()
{
  return this->Mapper->GetImageSampleDistance();
}

void vtkVFRayVolumeRepresentation::SetNumberOfThreads(int threads)
{
  this->Mapper->SetNumberOfThreads(threads);
}

int vtkVFRayVolumeRepresentation::GetNumberOfThreads()
{
  return this->Mapper->GetNumberOfThreads();
}

void vtkVFRayVolumeRepresentation::SetDeviceIndex(int device)
{
  this->Mapper->SetDeviceIndex(device);
}

int vtkVFRayVolumeRepresentation::GetDeviceIndex()
{
  return this->Mapper->GetDeviceIndex();
}

//------------------------------------------------------------------------------
const char* vtkVFRayVolumeRepresentation::GetActiveBackendAsString()
{
  return vtkVFRayMapper::GetBackendAsString(this->Mapper->GetActiveBackend());
}

int vtkVFRayVolumeRepresentation::GetActiveDevice()
{
  return this->Mapper->GetActiveDevice();
}

double vtkVFRayVolumeRepresentation::GetLastRenderTimeMs()
{
  return this->Mapper->GetLastRenderTimeMs();
}

vtkIdType vtkVFRayVolumeRepresentation::GetNumberOfTets()
{
  return this->Mapper->GetNumberOfTets();
}

//------------------------------------------------------------------------------
double* vtkVFRayVolumeRepresentation::GetRegionBounds()
{
  vtkMath::UninitializeBounds(this->RegionBounds);
  auto* view = vtkPVRenderView::SafeDownCast(this->GetView());
  auto* delivery = view ? vtkPVRenderViewDataDeliveryManager::SafeDownCast(view->GetDeliveryManager()) : nullptr;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (delivery && controller)
  {
    // One cut a rendering rank, in rank order: vtkOrderedCompositeDistributor sends the
    // cells of cut i to rank i.
    const std::vector<vtkBoundingBox>& cuts = delivery->GetCuts();
    const int rank = controller->GetLocalProcessId();
    if (rank >= 0 && rank < static_cast<int>(cuts.size()) && cuts[rank].IsValid())
    {
      cuts[rank].GetBounds(this->RegionBounds);
    }
  }
  return this->RegionBounds;
}

//------------------------------------------------------------------------------
int vtkVFRayVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    // Ordered compositing blends the ranks' images in the order of their k-d regions,
    // which is right only where each rank's piece lies inside its region. The superclass
    // hands each cell that straddles a region boundary whole to the region of its centre
    // (its mappers take tetrahedra only; clipped tetrahedra are wedges and pyramids), so
    // pieces stick out into their neighbours' regions and what sticks out is blended in
    // the wrong order. VF-Ray takes the clipped cells: each piece is then cut to its
    // region (see plugin/README.md, "In parallel").
    vtkPVRenderView::SetRedistributionModeToSplitBoundaryCells(inInfo, this);
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    // After redistribution a rank may hold no cells of this dataset: it then has nothing
    // to draw, which the mapper alone would report as bad input.
    vtkAlgorithmOutput* port = vtkPVRenderView::GetPieceProducer(inInfo, this);
    vtkDataSet* piece = port && port->GetProducer()
      ? vtkDataSet::SafeDownCast(port->GetProducer()->GetOutputDataObject(port->GetIndex()))
      : nullptr;
    if (!piece || piece->GetNumberOfCells() == 0)
    {
      this->Actor->SetMapper(nullptr);
    }
    else if (!this->HasColorArray())
    {
      // In the GUI the plugin's client part picks an array (plugin/Client); in
      // pvpython, or for data without arrays, say so rather than draw an empty view.
      if (!this->WarnedNoColorArray)
      {
        vtkWarningMacro(<< "VF-Ray Volume has no array to draw: colour the data by a point or cell "
                           "array (the colour toolbar, or ColorBy in Python)");
        this->WarnedNoColorArray = true;
      }
      this->Actor->SetMapper(nullptr);
    }
    else
    {
      this->WarnedNoColorArray = false;
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
bool vtkVFRayVolumeRepresentation::HasColorArray()
{
  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* name = info && info->Has(vtkDataObject::FIELD_NAME()) ? info->Get(vtkDataObject::FIELD_NAME()) : nullptr;
  return name && name[0];
}

//------------------------------------------------------------------------------
void vtkVFRayVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
