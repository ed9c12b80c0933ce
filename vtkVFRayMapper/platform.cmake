# The VTK and ParaView SDKs VF-Ray builds against, and the one place where they differ:
#
# | platform  | ParaView | VTK   | Qt | OpenGL loader |
# |-----------|----------|-------|----|---------------|
# | Debian 12 | 5.11     | 9.2   | 5  | GLEW          |
# | Debian 13 | 5.13     | 9.3   | 6  | GLEW          |
# | forky     | 6.1      | 9.6   | 6  | glad          |
#
# Debian 12 and 13 ship ParaView's SDK with the VTK it is built on, under
# <libdir>/cmake/paraview-X.Y/ (its VTK in vtk/); forky's ParaView is built on Debian's
# own VTK (libvtk9-dev, <libdir>/cmake/vtk-9.6/, where CMake looks by itself). The C++
# side of the differences is vtk_compat.h (this folder); the plugin needs none.
set(VFRAY_PARAVIEW_MINIMUM 5.11)

file(GLOB _vfray_sdk_dirs LIST_DIRECTORIES true "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-*")
set(VFRAY_PARAVIEW_HINTS ${_vfray_sdk_dirs})
set(VFRAY_VTK_HINTS)
foreach(_dir IN LISTS _vfray_sdk_dirs)
  list(APPEND VFRAY_VTK_HINTS "${_dir}/vtk")
endforeach()

# Debian 13's and forky's SDKs name their Python modules' files without Python's ABI tag
# (vtkmodules/vtkCommonCore.so for vtkCommonCore.cpython-313-x86_64-linux-gnu.so), so VTK's
# and ParaView's packages refuse to load. Where an export set of such modules (its
# <set>-targets.cmake: VTKPython, ParaViewPython, ParaViewPythonIncubator) names files that
# are missing and whose tagged twins exist, its targets are made here first, on the files
# that exist; the package then takes the set as loaded. VF-Ray links none of these
# modules: Python imports them.
function(_vfray_import_tagged_python_modules targets_file)
  get_filename_component(_dir "${targets_file}" DIRECTORY)
  get_filename_component(_set "${targets_file}" NAME_WE)
  file(GLOB _configs "${_dir}/${_set}-*.cmake")
  if(NOT EXISTS "${targets_file}" OR NOT _configs OR NOT VFRAY_PYTHON_SOABI)
    return()
  endif()
  # The prefix, as the targets file computes it: one folder up per get_filename_component.
  file(STRINGS "${targets_file}" _ups REGEX "^get_filename_component\\(_IMPORT_PREFIX ")
  set(_prefix "${targets_file}")
  foreach(_up IN LISTS _ups)
    get_filename_component(_prefix "${_prefix}" DIRECTORY)
  endforeach()
  set(_targets)
  set(_fixed)
  foreach(_config IN LISTS _configs)
    file(READ "${_config}" _text)
    string(REGEX MATCHALL "set_target_properties\\([^ ]+ PROPERTIES[^)]*IMPORTED_LOCATION_[A-Z]+ \"[^\"]+\"" _blocks "${_text}")
    foreach(_block IN LISTS _blocks)
      string(REGEX REPLACE "^set_target_properties\\(([^ ]+) .*IMPORTED_LOCATION_[A-Z]+ \"([^\"]+)\"$" "\\1;\\2" _pair "${_block}")
      list(GET _pair 0 _target)
      list(GET _pair 1 _file)
      if(TARGET "${_target}")
        return() # made already (an earlier find)
      endif()
      string(REPLACE "\${_IMPORT_PREFIX}" "${_prefix}" _file "${_file}")
      string(REGEX REPLACE "\\.so$" ".${VFRAY_PYTHON_SOABI}.so" _tagged "${_file}")
      if(EXISTS "${_file}")
        return() # the set's files are where it says: nothing to mend
      elseif(NOT EXISTS "${_tagged}")
        return() # missing altogether: leave the package's own error
      endif()
      list(APPEND _targets "${_target}")
      list(APPEND _fixed "${_tagged}")
    endforeach()
  endforeach()
  # The set's other targets (interface ones, without files), as the targets file makes them.
  file(STRINGS "${targets_file}" _interfaces REGEX "^add_library\\([^ ]+ INTERFACE IMPORTED\\)")
  foreach(_line IN LISTS _interfaces)
    string(REGEX REPLACE "^add_library\\(([^ ]+) .*" "\\1" _target "${_line}")
    if(NOT TARGET "${_target}")
      add_library("${_target}" INTERFACE IMPORTED)
    endif()
  endforeach()
  foreach(_target _file IN ZIP_LISTS _targets _fixed)
    if(NOT TARGET "${_target}")
      add_library("${_target}" MODULE IMPORTED)
      set_target_properties("${_target}" PROPERTIES IMPORTED_LOCATION "${_file}" IMPORTED_NO_SONAME TRUE)
    endif()
  endforeach()
  list(LENGTH _targets _count)
  message(STATUS "VF-Ray: ${_set}: ${_count} Python modules named without their ABI tag "
    "(${VFRAY_PYTHON_SOABI}); imported from the tagged files")
endfunction()

# find_package(VTK) with the SDK's folders as hints: vfray_find_vtk(<find_package args>).
macro(vfray_find_vtk)
  # Python's ABI tag, from the interpreter VTK's wrapping uses (finding Python here would
  # keep VTK's package from finding it with the components it asks for).
  if(NOT DEFINED VFRAY_PYTHON_SOABI AND Python3_EXECUTABLE)
    execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_config_var('SOABI'))"
      OUTPUT_VARIABLE VFRAY_PYTHON_SOABI OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  foreach(_dir IN LISTS VFRAY_VTK_HINTS)
    _vfray_import_tagged_python_modules("${_dir}/VTKPython-targets.cmake")
  endforeach()
  find_package(VTK CONFIG QUIET ${ARGN} HINTS ${VFRAY_VTK_HINTS})
endmacro()

# Qt: the major version the SDK's ParaView was built with (PARAVIEW_QT_MAJOR_VERSION in
# its package; Qt 5 where the package does not say, as 5.11's). Sets VFRAY_QT_FOUND and
# VFRAY_QT_VERSION for the plugin's GUI part.
macro(vfray_find_qt)
  set(VFRAY_QT_MAJOR 5)
  foreach(_dir IN LISTS VFRAY_PARAVIEW_HINTS)
    if(EXISTS "${_dir}/paraview-config.cmake")
      file(STRINGS "${_dir}/paraview-config.cmake" _qt REGEX "^set\\(PARAVIEW_QT_MAJOR_VERSION \"[0-9]+\"\\)")
      if(_qt)
        string(REGEX REPLACE ".*\"([0-9]+)\".*" "\\1" VFRAY_QT_MAJOR "${_qt}")
      endif()
    endif()
  endforeach()
  set(VFRAY_QT_FOUND OFF)
  if(VFRAY_QT_MAJOR EQUAL 6)
    find_package(Qt6 QUIET COMPONENTS Widgets Network Svg Help OpenGL OpenGLWidgets Core5Compat)
    if(Qt6_FOUND)
      set(VFRAY_QT_FOUND ON)
      set(VFRAY_QT_VERSION ${Qt6_VERSION})
    endif()
  else()
    find_package(Qt5 5.15 QUIET COMPONENTS Widgets Network Svg Help OpenGL)
    if(Qt5_FOUND)
      set(VFRAY_QT_FOUND ON)
      set(VFRAY_QT_VERSION ${Qt5_VERSION})
    endif()
  endif()
endmacro()

# ParaView of at least VFRAY_PARAVIEW_MINIMUM: vfray_find_paraview(<find_package args>).
# A ParaView package accepts only its own major version, so none is asked for here.
macro(vfray_find_paraview)
  foreach(_dir IN LISTS VFRAY_PARAVIEW_HINTS)
    foreach(_set ParaViewPython ParaViewPythonIncubator)
      _vfray_import_tagged_python_modules("${_dir}/${_set}-targets.cmake")
    endforeach()
  endforeach()
  find_package(ParaView CONFIG QUIET ${ARGN} HINTS ${VFRAY_PARAVIEW_HINTS})
  if(ParaView_FOUND AND ParaView_VERSION VERSION_LESS VFRAY_PARAVIEW_MINIMUM)
    message(STATUS "VF-Ray: ParaView ${ParaView_VERSION} is older than ${VFRAY_PARAVIEW_MINIMUM}; "
      "the plugin is not built")
    set(ParaView_FOUND OFF)
  endif()
  # The GUI test's path to the plugin manager's file dialog
  # (Testing/ParaView/gui_select_vfray.xml.in): ParaView 5.12 put the dialog's view in
  # a tab, ParaView 6 names the tab's page by its file system (tried on 5.11, 5.13, 6.1).
  if(ParaView_VERSION VERSION_GREATER_EQUAL 6.0)
    set(VFRAY_PARAVIEW_FILE_DIALOG "pqFileDialog/tabWidget/qt_tabwidget_stackedwidget/Filesystem_0")
  elseif(ParaView_VERSION VERSION_GREATER_EQUAL 5.12)
    set(VFRAY_PARAVIEW_FILE_DIALOG "1pqFileDialog0/tabWidget/qt_tabwidget_stackedwidget/pqFileDialog")
  else()
    set(VFRAY_PARAVIEW_FILE_DIALOG "pqFileDialog")
  endif()
endmacro()

# The list of plugin lists that ParaView reads at start (vtkPVPluginTracker reads the first
# `paraview.conf` it finds, one plugin list's path a line), where the package adds the
# plugin's (plugin/package.cmake): Debian 13's and forky's ParaView read the one in its
# library folder, which their package ships; Debian 12's reads the one beside its programs,
# which no package ships. Sets VFRAY_PARAVIEW_CONF and VFRAY_PARAVIEW_CONF_SHIPPED (ON
# where ParaView's package ships it, so that the plugin's package diverts it).
function(vfray_paraview_conf)
  set(_libdir_conf "${ParaView_PREFIX_PATH}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/paraview.conf")
  if(EXISTS "${_libdir_conf}")
    set(VFRAY_PARAVIEW_CONF "${_libdir_conf}" PARENT_SCOPE)
    set(VFRAY_PARAVIEW_CONF_SHIPPED ON PARENT_SCOPE)
  else()
    set(VFRAY_PARAVIEW_CONF "${ParaView_PREFIX_PATH}/bin/paraview.conf" PARENT_SCOPE)
    set(VFRAY_PARAVIEW_CONF_SHIPPED OFF PARENT_SCOPE)
  endif()
endfunction()
