/**
 * @class   pqVFRayArrayPicker
 * @brief   the GUI's part of the plugin: picks an array for VF-Ray Volume as ParaView
 *          picks one for Volume.
 *
 * ParaView's client, switching a display to Volume while it is shown in Solid Color,
 * colours it by the first point array (or the first array) and rescales the colour map
 * to it (vtkSMPVRepresentationProxy::SetRepresentationType). It does that for its own
 * representation types only, so VF-Ray Volume would draw nothing. This auto-start
 * component watches each display's Representation property and does the same when it
 * becomes "VF-Ray Volume".
 */
#ifndef pqVFRayArrayPicker_h
#define pqVFRayArrayPicker_h

#include <QList>
#include <QObject>
#include <QPointer>

#include "vtkNew.h"

class pqDataRepresentation;
class pqRepresentation;
class vtkEventQtSlotConnect;
class vtkObject;

class pqVFRayArrayPicker : public QObject
{
  Q_OBJECT
  typedef QObject Superclass;

public:
  pqVFRayArrayPicker(QObject* parent = nullptr);
  ~pqVFRayArrayPicker() override;

  /// Called by the plugin's auto-start interface when the plugin loads and at exit.
  void startup();
  void shutdown();

private Q_SLOTS:
  void watch(pqRepresentation* representation);
  void forget(pqRepresentation* representation);
  void representationTypeModified(vtkObject* property, unsigned long event, void* display, void* callData);
  void pickPending();

private:
  Q_DISABLE_COPY(pqVFRayArrayPicker)

  /// Colours the display by an array if it is VF-Ray Volume in Solid Color.
  static void pick(pqDataRepresentation* display);

  vtkNew<vtkEventQtSlotConnect> Connections;
  // Displays whose type changed, picked once the change is complete (outside the
  // property's own notification).
  QList<QPointer<pqDataRepresentation>> Pending;
};

#endif
