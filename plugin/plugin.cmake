# Builds the ParaView plugin VFRay (plugin/CMakeLists.txt) with ParaView's plugin
# macros. In the build tree it lands in lib/paraview-X.Y/plugins/VFRay/ (X.Y: ParaView's
# version), with lib/paraview-X.Y/plugins/vfray.plugins.xml naming it; `cmake --install`
# puts both under <prefix>/<libdir>/paraview-X.Y/plugins, which is ParaView's own plugin
# folder for the prefix /usr and libdir lib/<arch> (Debian's ParaView).
set(VFRAY_PARAVIEW_PLUGIN_SUBDIR "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins")
# The installed plugin finds libvtkVFRay three folders up.
list(APPEND CMAKE_INSTALL_RPATH "$ORIGIN/../../..")

# A loadable plugin is a shared library (ParaView builds plugins static otherwise).
set(_vfray_shared "${BUILD_SHARED_LIBS}")
set(BUILD_SHARED_LIBS ON)
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_LIST_DIR}/paraview.plugin"
  PROVIDES_PLUGINS vfray_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
paraview_plugin_build(
  PLUGINS ${vfray_plugins}
  TARGET VFRay::ParaViewPlugins
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${VFRAY_PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME "vfray.plugins.xml"
  # Marked to load at start where a list of lists names it (the package's, package.cmake).
  AUTOLOAD VFRay
  INSTALL_HEADERS OFF
  ADD_INSTALL_RPATHS ON)
set(BUILD_SHARED_LIBS "${_vfray_shared}")

set(VFRAY_HAVE_PARAVIEW ON)
set(VFRAY_PARAVIEW_PLUGIN_DIR "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${VFRAY_PARAVIEW_PLUGIN_SUBDIR}/VFRay")
message(STATUS "VF-Ray: ParaView ${ParaView_VERSION} plugin VFRay in ${VFRAY_PARAVIEW_PLUGIN_DIR}")
