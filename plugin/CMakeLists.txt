# The ParaView plugin VFRay: the representation module and the server-manager XML that
# adds "VF-Ray Volume" to the representations of unstructured grids.
paraview_add_plugin(VFRay
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES VFRay::vtkVFRayRepresentation
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML "${PROJECT_SOURCE_DIR}/xml/VFRay.xml"
  XML_DOCUMENTATION OFF)
