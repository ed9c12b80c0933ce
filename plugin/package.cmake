# The Debian package (`make package`: CPack's DEB generator) for the platform it is built
# on: every install rule of the project under /usr (the VTK module and its headers, the
# Python package vfray, the plugin, vfray-convert and vfray-bench), with dependencies that
# dpkg-shlibdeps reads off its libraries and programs, and the plugin listed where
# ParaView reads its plugins to load at start. Included last from the top-level
# CMakeLists; what the package holds and how it is checked: README.md#the-debian-package
# (this folder).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME vfray)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "VF-Ray")
set(CPACK_PACKAGE_CONTACT "VF-Ray developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "memory-efficient ray caster for tetrahedral volumes, for VTK and ParaView")
set(CPACK_PACKAGE_DESCRIPTION
  "VF-Ray casts rays through unstructured (tetrahedral) grids on CUDA GPUs and with OpenMP.
The package holds the VTK volume mapper vtkVFRayMapper (C++ and
the Python package vfray), the ParaView plugin VFRay (the representation VF-Ray Volume,
loaded at start) and the tools vfray-convert and vfray-bench.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

set(_vfray_depends)
if(VFRAY_PYTHON_VERSION)
  # The wrapped module is built for one Python.
  string(REGEX REPLACE "^([0-9]+)\\.([0-9]+)$" "\\1;\\2" _py "${VFRAY_PYTHON_VERSION}")
  list(GET _py 1 _minor)
  math(EXPR _next "${_minor} + 1")
  list(APPEND _vfray_depends "python3 (>= ${VFRAY_PYTHON_VERSION})" "python3 (<< 3.${_next})")
endif()
if(VFRAY_HAVE_PARAVIEW)
  # vfray's Python imports VTK's modules, which ParaView's Python package brings (the
  # plugin's tie to its ParaView comes from the libraries' shlibs).
  list(APPEND _vfray_depends python3-paraview)

  # The plugin's list (vfray.plugins.xml, auto_load on) goes into the list of lists that
  # ParaView reads at start (vfray_paraview_conf) in postinst, and out of it in postrm.
  vfray_paraview_conf()
  set(VFRAY_PACKAGE_PLUGINS_XML
    "${CPACK_PACKAGING_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/${VFRAY_PARAVIEW_PLUGIN_SUBDIR}/vfray.plugins.xml")
  set(_vfray_control "${PROJECT_BINARY_DIR}/debian")
  foreach(_script postinst postrm)
    configure_file("${CMAKE_CURRENT_LIST_DIR}/debian/${_script}.in" "${_vfray_control}/${_script}" @ONLY
      FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_vfray_control}/${_script}")
  endforeach()
  if(VFRAY_PARAVIEW_CONF_SHIPPED)
    # ParaView's package installing its list anew (an upgrade) writes it to the diverted
    # name: postinst then makes the copy with the plugin's line again.
    file(WRITE "${_vfray_control}/triggers" "interest-noawait ${VFRAY_PARAVIEW_CONF}.vfray-distrib\n")
    list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_vfray_control}/triggers")
  endif()
  message(STATUS "VF-Ray: the package lists the plugin in ${VFRAY_PARAVIEW_CONF}")
endif()
list(JOIN _vfray_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)

include(CPack)
