#include "pqVFRayArrayPicker.h"

#include "pqApplicationCore.h"
#include "pqDataRepresentation.h"
#include "pqServerManagerModel.h"
#include "pqUndoStack.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkEventQtSlotConnect.h"
#include "vtkSMArrayListDomain.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"

#include <QTimer>

#include <cstring>

namespace
{
// The representation type's name, as xml/VFRay.xml gives it.
const char* const kVFRayVolume = "VF-Ray Volume";

vtkSMProperty* representationType(pqRepresentation* representation)
{
  vtkSMProxy* proxy = representation ? representation->getProxy() : nullptr;
  return proxy ? proxy->GetProperty("Representation") : nullptr;
}
} // namespace

//-----------------------------------------------------------------------------
pqVFRayArrayPicker::pqVFRayArrayPicker(QObject* parent)
  : Superclass(parent)
{
}

//-----------------------------------------------------------------------------
pqVFRayArrayPicker::~pqVFRayArrayPicker() = default;

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(model, &pqServerManagerModel::representationAdded, this, &pqVFRayArrayPicker::watch);
  QObject::connect(model, &pqServerManagerModel::preRepresentationRemoved, this, &pqVFRayArrayPicker::forget);
  // The plugin may load after data is shown (Tools > Manage Plugins).
  for (pqDataRepresentation* display : model->findItems<pqDataRepresentation*>())
  {
    this->watch(display);
  }
}

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::shutdown()
{
  this->Connections->Disconnect();
  this->Pending.clear();
}

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::watch(pqRepresentation* representation)
{
  auto* display = qobject_cast<pqDataRepresentation*>(representation);
  if (vtkSMProperty* type = representationType(display))
  {
    this->Connections->Connect(type, vtkCommand::ModifiedEvent, this,
      SLOT(representationTypeModified(vtkObject*, unsigned long, void*, void*)), display);
  }
}

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::forget(pqRepresentation* representation)
{
  if (vtkSMProperty* type = representationType(representation))
  {
    this->Connections->Disconnect(type);
  }
}

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::representationTypeModified(vtkObject*, unsigned long, void* display, void*)
{
  // The GUI sets the type and then updates the proxy: colouring now would come between.
  this->Pending.push_back(static_cast<pqDataRepresentation*>(display));
  QTimer::singleShot(0, this, &pqVFRayArrayPicker::pickPending);
}

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::pickPending()
{
  const QList<QPointer<pqDataRepresentation>> pending = this->Pending;
  this->Pending.clear();
  for (const QPointer<pqDataRepresentation>& display : pending)
  {
    if (display)
    {
      pqVFRayArrayPicker::pick(display);
    }
  }
}

//-----------------------------------------------------------------------------
void pqVFRayArrayPicker::pick(pqDataRepresentation* display)
{
  vtkSMProxy* proxy = display->getProxy();
  // The member functions: ParaView 5.13 and later no longer have the static ones.
  auto* representation = vtkSMPVRepresentationProxy::SafeDownCast(proxy);
  vtkSMProperty* type = proxy->GetProperty("Representation");
  const char* name = type ? vtkSMPropertyHelper(type).GetAsString() : nullptr;
  if (!representation || !name || std::strcmp(name, kVFRayVolume) != 0 || representation->GetUsingScalarColoring())
  {
    return;
  }
  vtkSMProperty* colorArray = proxy->GetProperty("ColorArrayName");
  auto* arrays = colorArray ? colorArray->FindDomain<vtkSMArrayListDomain>() : nullptr;
  if (!arrays || arrays->GetNumberOfStrings() == 0)
  {
    return; // Nothing to pick: the representation says so when it renders.
  }
  // The first point array, else the first array, as ParaView picks for Volume.
  unsigned int index = 0;
  for (unsigned int i = 0; i < arrays->GetNumberOfStrings(); ++i)
  {
    if (arrays->GetFieldAssociation(i) == vtkDataObject::POINT)
    {
      index = i;
      break;
    }
  }
  pqScopedUndoSet undo(QString("Colour by %1 for %2").arg(arrays->GetString(index)).arg(kVFRayVolume));
  if (representation->SetScalarColoring(arrays->GetString(index), arrays->GetFieldAssociation(index)))
  {
    // As if the array had been chosen in the colour toolbar; extends the range only.
    representation->RescaleTransferFunctionToDataRange(true);
    proxy->UpdateVTKObjects();
    display->renderViewEventually();
  }
}
