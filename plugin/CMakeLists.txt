# The ParaView plugin VFRay: the representation module and the server-manager XML that
# adds "VF-Ray Volume" to the representations of unstructured grids, and, where the SDK
# has ParaView's Qt client (Qt's development files, vtkVFRayMapper/platform.cmake), the
# GUI's part: an auto-start component that picks an array when a
# display in Solid Color becomes VF-Ray Volume, as ParaView does for Volume.
set(_vfray_ui_interfaces)
set(_vfray_ui_sources)
if(PARAVIEW_USE_QT AND VFRAY_QT_FOUND AND TARGET ParaView::pqComponents)
  paraview_plugin_add_auto_start(
    CLASS_NAME pqVFRayArrayPicker
    INTERFACES _vfray_ui_interfaces
    SOURCES _vfray_ui_sources)
  list(APPEND _vfray_ui_sources
    ${CMAKE_CURRENT_SOURCE_DIR}/Client/pqVFRayArrayPicker.cxx
    ${CMAKE_CURRENT_SOURCE_DIR}/Client/pqVFRayArrayPicker.h)
  set_property(GLOBAL PROPERTY VFRAY_PLUGIN_GUI ON)
  message(STATUS "VF-Ray: the plugin's GUI part (the array pick) with Qt ${VFRAY_QT_VERSION}")
else()
  set_property(GLOBAL PROPERTY VFRAY_PLUGIN_GUI OFF)
  message(STATUS "VF-Ray: the plugin without its GUI part (no Qt development files): "
    "VF-Ray Volume will not pick an array itself")
endif()

paraview_add_plugin(VFRay
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES VFRay::vtkVFRayRepresentation
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML "${PROJECT_SOURCE_DIR}/xml/VFRay.xml"
  UI_INTERFACES ${_vfray_ui_interfaces}
  SOURCES ${_vfray_ui_sources}
  XML_DOCUMENTATION OFF)
if(_vfray_ui_sources)
  target_include_directories(VFRay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/Client)
  target_compile_options(VFRay PRIVATE ${VFRAY_WARNINGS})
endif()
